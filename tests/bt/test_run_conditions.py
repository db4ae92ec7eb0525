"""Run-level guards on the brain's state: is the rest of the plan still about the scene it
was made from?"""
from __future__ import annotations

import copy
from types import SimpleNamespace

from bt_arbrain.bt.conditions import SCENE_DRIFT, scene_as_planned
from bt_arbrain.eval.bench_planning import pyramid


def brain(planned, now, touched=()):
    """What scene_as_planned reads of a Brain: the plan's scene, the latest, what it acted on."""
    return SimpleNamespace(planned_scene=planned, scene=now, touched=set(touched))


def moved(scene, oid, dx):
    out = copy.deepcopy(scene)
    out.objects[oid].pose[0, 3] += dx
    return out


def test_an_untouched_object_moved_by_someone_makes_the_plan_stale():
    planned = pyramid("irregular")
    assert scene_as_planned(brain(planned, planned)) == (True, "scene as planned")
    assert scene_as_planned(brain(planned, moved(planned, "brick_5", SCENE_DRIFT / 2)))[0]  # perception jitter
    ok, why = scene_as_planned(brain(planned, moved(planned, "brick_5", 0.10)))
    assert not ok and why == "brick_5 moved 10.0 cm since the plan was made"


def test_objects_the_plan_moved_itself_are_not_judged():
    planned = pyramid("irregular")
    assert scene_as_planned(brain(planned, moved(planned, "brick_0", 0.10), touched={"brick_0"}))[0]


def test_a_vanished_or_knocked_over_object_makes_the_plan_stale():
    planned = pyramid("irregular")
    gone = copy.deepcopy(planned)
    del gone.objects["brick_3"]
    assert scene_as_planned(brain(planned, gone)) == (False, "brick_3 is no longer seen")
    fallen = copy.deepcopy(planned)
    fallen.objects["brick_1"].state = "flat"
    assert scene_as_planned(brain(planned, fallen)) == (False, "brick_1 is flat, the plan found it side")

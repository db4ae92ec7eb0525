"""Run-level guards on the run's state: is the rest of the plan still about the scene it
was made from? Does the hand still hold what the plan thinks? Are the supports verified?"""
from __future__ import annotations

import copy

import numpy as np

from bt_arbrain.eval.bench_planning import pyramid
from bt_arbrain.grounding import RulesGrounder
from bt_arbrain.hand import HandState
from bt_arbrain.types import Condition, RobotState, RunState, SceneState
from bt_arbrain.verification import ConditionContext, evaluate
from bt_arbrain.verification.run import SCENE_DRIFT


def context(planned: SceneState, now: SceneState, touched=()) -> ConditionContext:
    """What scene_as_planned reads: the plan's scene, the latest, what the plan acted on."""
    robot = RobotState(q=np.zeros(7), gripper_width=0.08, ee_pose=np.eye(4))
    run = RunState(planned_scene=planned, scene=now, touched=set(touched))
    return ConditionContext(robot=robot, scene=now, run=run)


def scene_as_planned(ctx: ConditionContext) -> tuple[bool, str]:
    return evaluate(Condition("scene_as_planned"), ctx)


def moved(scene, oid, dx):
    out = copy.deepcopy(scene)
    out.objects[oid].pose[0, 3] += dx
    return out


def test_an_untouched_object_moved_by_someone_makes_the_plan_stale():
    planned = pyramid("irregular")
    assert scene_as_planned(context(planned, planned)) == (True, "scene as planned")
    assert scene_as_planned(context(planned, moved(planned, "brick_5", SCENE_DRIFT / 2)))[0]  # perception jitter
    ok, why = scene_as_planned(context(planned, moved(planned, "brick_5", 0.10)))
    assert not ok and why == "brick_5 moved 10.0 cm since the plan was made"


def test_objects_the_plan_moved_itself_are_not_judged():
    planned = pyramid("irregular")
    assert scene_as_planned(context(planned, moved(planned, "brick_0", 0.10), touched={"brick_0"}))[0]


def test_a_vanished_or_knocked_over_object_makes_the_plan_stale():
    planned = pyramid("irregular")
    gone = copy.deepcopy(planned)
    del gone.objects["brick_3"]
    assert scene_as_planned(context(planned, gone)) == (False, "brick_3 is no longer seen")
    fallen = copy.deepcopy(planned)
    fallen.objects["brick_1"].state = "flat"
    assert scene_as_planned(context(planned, fallen)) == (False, "brick_1 is flat, the plan found it side")


def guard(name: str, ctx: ConditionContext, **args) -> tuple[bool, str]:
    return evaluate(Condition(name, args), ctx)


def robot_state(width: float) -> RobotState:
    return RobotState(q=np.zeros(7), gripper_width=width, ee_pose=np.eye(4))


def test_plan_intact_is_false_once_the_plan_failed():
    run = RunState()
    assert guard("plan_intact", ConditionContext(robot=robot_state(0.08), run=run)) == (True, "plan intact")
    run.plan_failed = True
    assert guard("plan_intact", ConditionContext(robot=robot_state(0.08), run=run)) == \
        (False, "the plan failed; waiting for a new one")


def test_holding_consistent_catches_a_slip_but_not_an_empty_hand():
    held, empty = HandState((0.5, 0.0, 0.2, 0.0), "closed", "red_block"), HandState((0.5, 0.0, 0.2, 0.0))
    assert guard("holding_consistent", ConditionContext(robot=robot_state(0.039), hand=held)) == \
        (True, "holding red_block (39.0 mm)")
    assert guard("holding_consistent", ConditionContext(robot=robot_state(0.001), hand=held)) == \
        (False, "red_block slipped: gripper closed to 1.0 mm")
    assert guard("holding_consistent", ConditionContext(robot=robot_state(0.001), hand=empty)) == (True, "hand empty")


def test_supports_verified_needs_both_supports_in_the_record():
    scene = pyramid("flat")
    task = RulesGrounder().ground("build a pyramid", scene)
    l1 = next(g for g in task.goals if g.params["slot"] == "L1_0")
    run = RunState(task=task)
    ctx = ConditionContext(robot=robot_state(0.08), run=run)
    assert guard("supports_verified", ctx, goal=l1.id) == (False, "supports not verified: L0_0, L0_1")
    run.record.mark_verified("at_slot:L0_0")
    assert guard("supports_verified", ctx, goal=l1.id) == (False, "supports not verified: L0_1")
    run.record.mark_verified("at_slot:L0_1")
    assert guard("supports_verified", ctx, goal=l1.id) == (True, "supports verified")
    assert guard("supports_verified", ctx, goal="at_slot:L9_9") == (False, "unknown goal 'at_slot:L9_9'")

"""Descend: specification (pure) and execution in the simulator."""
from __future__ import annotations

import numpy as np
import pytest
from py_trees.common import Status
from skill_helpers import HOME, act, grasp_yaw

from bt_arbrain import skills

Descend = skills.get("descend")


def test_descend_spec():
    a = act("descend", xi={"z": 0.02}, kappa={"contact_force": 4.0})
    Descend.validate(a)
    assert Descend.predict(HOME, a).pose == (0.45, 0.0, 0.02, 0.0)
    assert Descend.cost_terms(HOME, a).d == pytest.approx(0.28)
    (cond,) = Descend.verification(a)
    assert cond.name == "depth_reached_or_contact" and cond.args == {"z": 0.02, "contact_force": 4.0}


# ---- in the simulator -------------------------------------------------------------------
FREE_SPOT = (0.45, 0.22)  # clear of the block and the bowl in pick-place seed 0


def test_descend_stops_on_contact_with_the_table(skill_bench):
    bench = skill_bench("pick-place", blocks="1")
    assert bench.run(act("move", xi={"pose": [*FREE_SPOT, 0.10, 0.0]})).status == Status.SUCCESS
    a = act("descend", xi={"z": -0.03})
    run = bench.run(a)
    assert run.status == Status.SUCCESS, run.message
    assert run.outcome.get("contact") is True
    assert 0.0 < run.state.ee_pose[2, 3] < 0.03  # the fingertips rest on the table
    assert bench.check(Descend.verification(a)[0])[0]


def test_descend_without_contact_reaches_its_depth(skill_bench):
    bench = skill_bench("pick-place", blocks="1")
    assert bench.run(act("move", xi={"pose": [*FREE_SPOT, 0.20, 0.0]})).status == Status.SUCCESS
    run = bench.run(act("descend", xi={"z": 0.08}))
    assert run.status == Status.SUCCESS and "contact" not in run.outcome
    assert abs(run.state.ee_pose[2, 3] - 0.08) < 0.002


def test_descend_stops_on_a_brick(skill_bench):
    bench = skill_bench("pyramid-flat")
    brick = bench.truth("brick_0")["pose"]
    x, y, top = brick[0, 3], brick[1, 3], brick[2, 3] + 0.015
    setup = [act("move", xi={"pose": [x, y, 0.12, grasp_yaw(brick)]}), act("close", kappa={"width": 0.0})]
    assert [r.status for r in bench.run_all(setup)] == [Status.SUCCESS] * 2
    run = bench.run(act("descend", xi={"z": 0.0}))
    assert run.status == Status.SUCCESS and run.outcome.get("contact") is True
    assert top < run.state.ee_pose[2, 3] < top + 0.02  # closed fingertips on the brick's top face
    assert np.linalg.norm(bench.position("brick_0") - brick[:3, 3]) < 0.005  # not knocked away

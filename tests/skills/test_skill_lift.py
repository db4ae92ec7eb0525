"""Lift: specification (pure) and carrying a held block in the simulator."""
from __future__ import annotations

import pytest
from py_trees.common import Status
from skill_helpers import act, pick

from bt_arbrain import skills
from bt_arbrain.hand import HandState
from bt_arbrain.types import Condition

Lift = skills.get("lift")


def test_lift_spec_keeps_what_is_held():
    start = HandState((0.5, 0.1, 0.02, 0.3), "closed", "red_block")
    a = act("lift", "red_block", xi={"z": 0.2}, kappa={"width": 0.04})
    Lift.validate(a)
    assert Lift.predict(start, a) == HandState((0.5, 0.1, 0.2, 0.3), "closed", "red_block")
    assert Lift.cost_terms(start, a).d == pytest.approx(0.18)
    (cond,) = Lift.verification(a)
    assert cond.args == {"z": 0.2, "object": "red_block", "width": 0.04}


def test_lift_without_width_checks_only_height_and_a_non_empty_grip():
    (cond,) = Lift.verification(act("lift", xi={"z": 0.2}))
    assert "width" not in cond.args


# ---- in the simulator -------------------------------------------------------------------
def test_lift_carries_the_held_block(skill_bench):
    bench = skill_bench("pick-place", blocks="1")
    origin = bench.position("red_block")
    *grasp, lift = pick("red_block", bench.truth("red_block")["pose"], 0.04, lift_z=0.20)
    assert [r.status for r in bench.run_all(grasp)] == [Status.SUCCESS] * 3
    run = bench.run(lift)
    assert run.status == Status.SUCCESS, run.message
    block = bench.position("red_block")
    assert block[2] > origin[2] + 0.15  # rose with the hand
    assert abs(block[2] - 0.20) < 0.02  # grasped at its centre, so it rides at the grasp frame
    check = Condition("object_lifted", {**Lift.verification(lift)[0].args, "origin": origin.tolist()})
    ok, reason = bench.check(check)
    assert ok, reason

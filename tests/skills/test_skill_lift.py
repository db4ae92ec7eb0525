"""Lift: specification (pure) and execution in the simulator."""
from __future__ import annotations

import pytest

import skills
from skills.base import HandState
from skill_helpers import act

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

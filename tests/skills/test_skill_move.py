"""Move: specification (pure) and execution in the simulator."""
from __future__ import annotations

import math

import pytest

import skills
from bt_arbrain.types import Condition
from skills.base import HandState
from skill_helpers import HOME, act

Move = skills.get("move")


def test_pose_move_spec():
    a = act("move", xi={"pose": [0.55, 0.1, 0.2, math.pi / 2]})
    Move.validate(a)
    assert Move.predict(HOME, a) == HandState((0.55, 0.1, 0.2, math.pi / 2))
    terms = Move.cost_terms(HOME, a)
    assert terms.d == pytest.approx(math.dist(HOME.pose[:3], (0.55, 0.1, 0.2)))
    assert terms.theta == pytest.approx(math.pi / 2) and terms.g == 0
    assert Move.verification(a) == [Condition("ee_at_pose", {"pose": [0.55, 0.1, 0.2, math.pi / 2]})]


def test_path_costs_are_summed_along_the_path():
    path = [[0.45, 0.1, 0.3, 0.5], [0.55, 0.1, 0.3, 0.0], [0.55, 0.0, 0.3, 0.0]]
    terms = Move.cost_terms(HOME, act("move", xi={"path": path}))
    assert terms.d == pytest.approx(0.3) and terms.theta == pytest.approx(1.0)


def test_contact_move_checks_position_in_the_plane_and_the_contact():
    a = act("move", xi={"path": [[0.5, 0, 0.01, 0], [0.6, 0, 0.01, 0]]}, kappa={"mode": "contact", "force": 10.0})
    Move.validate(a)
    names = [c.name for c in Move.verification(a)]
    assert names == ["ee_at_pose", "in_contact"]
    assert Move.verification(a)[0].args["check_z"] is False

"""Rotate: specification (pure) and execution in the simulator."""
from __future__ import annotations

import math

import pytest

import skills
from skill_helpers import HOME, act

Rotate = skills.get("rotate")


@pytest.mark.parametrize("yaw", [math.pi / 2, -math.pi / 2])
def test_rotate_spec(yaw):
    a = act("rotate", xi={"yaw": yaw})
    Rotate.validate(a)
    assert Rotate.predict(HOME, a).pose == (0.45, 0.0, 0.3, yaw)
    terms = Rotate.cost_terms(HOME, a)
    assert terms.d == 0.0 and terms.theta == pytest.approx(math.pi / 2)
    assert Rotate.verification(a)[0].name == "ee_yaw_at"


def test_theta_is_the_shortest_way_round():
    start = HOME.moved_to((0.45, 0.0, 0.3, 3.0))
    assert Rotate.cost_terms(start, act("rotate", xi={"yaw": -3.0})).theta == pytest.approx(2 * math.pi - 6.0)

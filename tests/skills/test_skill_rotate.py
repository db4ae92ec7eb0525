"""Rotate: specification (pure) and turning in place in the simulator."""
from __future__ import annotations

import math

import numpy as np
import pytest
from py_trees.common import Status
from skill_helpers import HOME, act

from bt_arbrain import skills
from bt_arbrain.geometry import yaw_of
from bt_arbrain.verification.arm import grasp_yaw_error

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


# ---- in the simulator -------------------------------------------------------------------
def test_rotate_turns_plus_and_minus_90_degrees_in_place(skill_bench):
    """Each rotation ends at its yaw modulo the grasp's half-turn symmetry, in place."""
    bench = skill_bench("pick-place", blocks="1")
    assert bench.run(act("move", xi={"pose": [0.45, 0.15, 0.20, 0.0]})).status == Status.SUCCESS
    for yaw in (math.pi / 2, 0.0, -math.pi / 2):
        before = bench.ctx.robot_state().ee_pose[:3, 3]
        a = act("rotate", xi={"yaw": yaw})
        run = bench.run(a)
        assert run.status == Status.SUCCESS, run.message
        # The same grasp: the yaw or, where it would run joint 7 near its limit (-90 deg
        # here), its half-turn twin (control.wrist).
        assert grasp_yaw_error(yaw, yaw_of(run.state.ee_pose)) < 0.01
        assert np.linalg.norm(run.state.ee_pose[:3, 3] - before) < 0.002  # in place
        assert bench.check(Rotate.verification(a)[0])[0]

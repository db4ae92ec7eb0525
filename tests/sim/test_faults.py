"""Fault and disturbance hooks."""
from __future__ import annotations

import numpy as np
import pytest

from bt_arbrain.geometry import yaw_of
from bt_arbrain.sim import HOME_Q, move_hand


def test_move_object_teleports_and_settles_keeping_its_state(scene_factory):
    s = scene_factory("pyramid-irregular", 0, irregular=6)
    gt = s.ground_truth()
    brick = next(k for k, v in gt.items() if v["state"] in ("side", "vertical"))
    state, z = gt[brick]["state"], gt[brick]["pose"][2, 3]
    t = s.world.time
    s.faults.move_object(brick, [0.40, -0.25, z, 0.7])
    after = s.ground_truth()[brick]
    assert after["state"] == state and s.world.time == pytest.approx(t + 0.5)
    np.testing.assert_allclose(after["pose"][:2, 3], (0.40, -0.25), atol=3e-3)
    assert yaw_of(after["pose"]) == pytest.approx(0.7, abs=0.03) or state == "vertical"
    with pytest.raises(KeyError):
        s.faults.move_object("pink_block", [0.4, 0.0, 0.02, 0.0])


def test_scheduled_slip_drops_the_block_mid_transport(scene_factory):
    s = scene_factory("pick-place", 0)
    r, w = s.robot, s.world
    T = w.pose("red_block")
    move_hand(r, [T[0, 3], T[1, 3], 0.12, 0.0], seconds=0.8)
    move_hand(r, [T[0, 3], T[1, 3], 0.02, 0.0], seconds=0.5)
    r.gripper_grasp(0.04)
    r.hold(90)
    move_hand(r, [T[0, 3], T[1, 3], 0.2, 0.0], seconds=0.5)
    s.faults.schedule(w.time + 0.3, s.faults.slip)
    move_hand(r, [0.45, 0.0, 0.2, 0.0], seconds=1.0)
    assert r.held_body() is None and w.pose("red_block")[2, 3] < 0.05


def test_actuation_noise_is_seeded(scene_factory):
    runs = []
    for _ in range(2):
        s = scene_factory("pick-place", 9, actuation_noise="0.01")
        assert s.faults.actuation_noise == 0.01
        s.robot.command(HOME_Q)
        runs.append(s.robot.last_command())
    np.testing.assert_array_equal(runs[0], runs[1])
    assert 0.0 < np.abs(runs[0] - HOME_Q).max() < 0.05
    s.faults.actuation_noise = 0.0
    s.robot.command(HOME_Q)
    np.testing.assert_array_equal(s.robot.last_command(), HOME_Q)
    with pytest.raises(ValueError):
        s.faults.actuation_noise = -0.1

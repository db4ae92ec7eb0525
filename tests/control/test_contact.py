"""Contact mode on the pybullet Panda pressing a static board (box top at z = TOP)."""
from __future__ import annotations

import numpy as np
import pytest

from bt_arbrain.control import (
    ContactController,
    ContactParams,
    ControlError,
    LinearTrajectory,
    MotionExecutor,
    PathTrajectory,
    execute,
)
from bt_arbrain.geometry import pose_from_xyzyaw

TOP = 0.05


def above_board(arm, kin, ctrl, height: float = 0.01):
    """Free move to just above the board; returns the pose and the joint command there."""
    arm.add_box([0.5, 0.0, TOP / 2], [0.15, 0.2, TOP / 2])
    T = pose_from_xyzyaw((0.45, 0.0, TOP + height, 0.0))
    execute(arm, ctrl, LinearTrajectory(kin.fk(arm.joint_positions()), T))
    return T, arm.joint_positions()


def press(arm, cc: ContactController, T, q, steps: int) -> np.ndarray:
    """Hold x, y, yaw at T while the admittance loop finds the surface."""
    for _ in range(steps):
        q = cc.step(q, T, np.zeros(6), arm.contact_force())
        arm.command(q)
    return q


def test_wipe_holds_the_normal_force(arm, kin, sim_ctrl):
    T0, q = above_board(arm, kin, sim_ctrl)
    cc = ContactController(sim_ctrl, z_contact=TOP)
    q = press(arm, cc, T0, q, 240)
    assert abs(cc.force_error) < 1.0
    T1 = pose_from_xyzyaw((0.55, 0.0, TOP, 0.0))
    ex = MotionExecutor(arm, sim_ctrl, PathTrajectory([T0, T1, T0], v_max=0.1), contact=cc, q_start=q)
    forces = []
    while not ex.step():
        forces.append(arm.contact_force()[2])
    assert ex.result.converged
    assert np.all(np.abs(np.array(forces) - 10.0) <= 3.0), (min(forces), max(forces))


def test_force_over_bound_is_a_safe_stop(arm, kin, sim_ctrl):
    """A target force beyond the bound (here: a bound below the 10 N target is rejected;
    a low bound with a stiff surface trips the stop during the press)."""
    with pytest.raises(ValueError):
        ContactController(sim_ctrl, TOP, ContactParams(force=10.0, max_force=5.0))
    T0, q = above_board(arm, kin, sim_ctrl)
    cc = ContactController(sim_ctrl, z_contact=TOP, params=ContactParams(force=10.0, max_force=10.5, filter_tau=0.0))
    cc.z_ref = TOP - 0.002  # commanded 2 mm into the surface: ~100 N under position control
    with pytest.raises(ControlError, match="over its bound"):
        press(arm, cc, T0, q, 240)


def test_missing_surface_is_a_safe_stop(arm, kin, sim_ctrl):
    T0, q = above_board(arm, kin, sim_ctrl)
    cc = ContactController(sim_ctrl, z_contact=TOP + 0.05, params=ContactParams(max_depth=0.005))
    with pytest.raises(ControlError, match="no contact"):
        press(arm, cc, pose_from_xyzyaw((0.45, 0.0, TOP + 0.05, 0.0)), q, 2000)

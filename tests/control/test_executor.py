"""MotionExecutor: stepwise running, stop/hold, safety stops."""
from __future__ import annotations

import numpy as np
import pytest

from bt_arbrain.control import CartesianQPController, ControlError, LinearTrajectory, MotionExecutor, Tolerances
from bt_arbrain.geometry import pose_from_xyzyaw


def test_one_command_per_step_and_stop_holds(arm, kin, sim_ctrl):
    T_goal = pose_from_xyzyaw((0.5, 0.1, 0.2, 0.3))
    ex = MotionExecutor(arm, sim_ctrl, LinearTrajectory(kin.fk(arm.joint_positions()), T_goal))
    for k in range(60):
        assert not ex.step()
    assert arm.time() == pytest.approx(60 * arm.control_period)
    ex.stop()
    assert ex.done and ex.result.stopped and not ex.result.converged
    q_held = ex.q_command.copy()
    for _ in range(120):
        arm.command(q_held)
    assert np.max(np.abs(arm.joint_positions() - q_held)) < 1e-3
    t = arm.time()
    assert ex.step() and arm.time() == t  # a finished motion sends nothing


def test_period_mismatch_is_rejected(arm, kin):
    with pytest.raises(ValueError):
        MotionExecutor(arm, CartesianQPController(kin, dt=1e-3), LinearTrajectory(np.eye(4), np.eye(4)))


def test_collision_in_free_motion_is_a_safe_stop(arm, kin, sim_ctrl):
    """Driving the hand down into a box raises (force bound or tracking fault), never a jump."""
    arm.add_box([0.5, 0.0, 0.05], [0.1, 0.1, 0.05])
    T_goal = pose_from_xyzyaw((0.5, 0.0, 0.0, 0.0))
    ex = MotionExecutor(arm, sim_ctrl, LinearTrajectory(kin.fk(arm.joint_positions()), T_goal),
                        tolerances=Tolerances(max_force=30.0))
    with pytest.raises(ControlError):
        while not ex.step():
            pass
    ex.stop()
    assert np.max(np.abs(arm.joint_positions() - ex.q_command)) < 0.1

"""MotionExecutor on the simulated Panda: stepwise running, stop/hold, safety stops."""
from __future__ import annotations

import numpy as np
import pytest
from control_helpers import hold

from bt_arbrain.control import CartesianQPController, ControlError, LinearTrajectory, MotionExecutor, Tolerances
from bt_arbrain.geometry import pose_from_xyzyaw


def test_one_command_per_step_and_stop_holds(pick_place, kin, sim_ctrl):
    robot = pick_place.robot
    T_goal = pose_from_xyzyaw((0.5, 0.1, 0.3, 0.3))
    ex = MotionExecutor(robot, sim_ctrl, LinearTrajectory(kin.fk(robot.joint_positions()), T_goal))
    t0 = robot.time()
    for _ in range(60):
        assert not ex.step()
    assert robot.time() - t0 == pytest.approx(60 * robot.control_period)
    ex.stop()
    assert ex.done and ex.result.stopped and not ex.result.converged
    hold(robot, ex.q_command, 120)
    assert np.max(np.abs(robot.joint_positions() - ex.q_command)) < 1e-3
    t = robot.time()
    assert ex.step() and robot.time() == t  # a finished motion sends nothing


def test_period_mismatch_is_rejected(pick_place, kin):
    with pytest.raises(ValueError):
        MotionExecutor(pick_place.robot, CartesianQPController(kin, dt=1e-3), LinearTrajectory(np.eye(4), np.eye(4)))


def test_collision_in_free_motion_is_a_safe_stop(pick_place, kin, sim_ctrl):
    """Driving the hand down into the table (at a free spot) raises on the force bound, and
    the arm stays where it was commanded last: no jump."""
    robot = pick_place.robot
    T_goal = pose_from_xyzyaw((0.4, 0.22, -0.02, 0.0))
    ex = MotionExecutor(robot, sim_ctrl, LinearTrajectory(kin.fk(robot.joint_positions()), T_goal),
                        tolerances=Tolerances(max_force=30.0))
    with pytest.raises(ControlError, match="force"):
        while not ex.step():
            pass
    ex.stop()
    assert np.max(np.abs(robot.joint_positions() - ex.q_command)) < 0.01


class _LaggingArm:
    """The simulated arm, reporting joint 7 `offset` rad behind where it is on the periods
    `lagging(n)` says (n: joint reads so far): a stream that was late, or an arm held back."""

    def __init__(self, robot, offset: float, lagging) -> None:
        self._robot, self._offset, self._lagging, self.reads = robot, offset, lagging, 0

    def joint_positions(self) -> np.ndarray:
        q = self._robot.joint_positions().copy()
        self.reads += 1
        if self._lagging(self.reads):
            q[6] -= self._offset
        return q

    def __getattr__(self, name: str):
        return getattr(self._robot, name)


def test_a_late_sample_is_no_tracking_fault_but_an_arm_held_back_is(pick_place, kin, sim_ctrl):
    """0.15 rad of lag for 5 periods (20 ms) is ridden out; held for good it stops the
    motion once the grace (50 ms) has passed, not before."""
    robot = pick_place.robot
    T_goal = pose_from_xyzyaw((0.5, 0.1, 0.3, 0.3))
    start = kin.fk(robot.joint_positions())
    late = _LaggingArm(robot, 0.15, lambda n: 10 <= n < 15)
    ex = MotionExecutor(late, sim_ctrl, LinearTrajectory(start, T_goal))
    for _ in range(40):
        ex.step()
    ex.stop()
    held = _LaggingArm(robot, 0.15, lambda n: n >= 10)
    ex = MotionExecutor(held, sim_ctrl, LinearTrajectory(kin.fk(robot.joint_positions()), T_goal))
    grace = Tolerances().tracking_grace
    with pytest.raises(ControlError, match="tracking fault"):
        for _ in range(40):
            ex.step()
    lagging = held.reads - 9  # reads 10, 11, ... lagged (read 1 was the start's)
    assert (lagging - 1) * sim_ctrl.dt <= grace < lagging * sim_ctrl.dt
    ex.stop()

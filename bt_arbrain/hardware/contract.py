"""Measurements every `Robot` implementation is held to when the brain drives it: the
contract suite's (tests/hardware) and `arbrain bench franka`'s.

The arm is driven the way the brain drives it: the Cartesian QP controller stepping a
straight-line trajectory through `MotionExecutor`, one `command` per control period.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from bt_arbrain.control import CartesianQPController, LinearTrajectory, MotionExecutor, PandaKinematics
from bt_arbrain.control.limits import JointLimits
from bt_arbrain.robot import Robot


@dataclass(frozen=True)
class LineRun:
    """A Cartesian line driven on a robot: the largest distance (m) of the measured grasp
    point from the line, its final distance (m) from the goal, the largest measured joint
    speed as a fraction of the datasheet's, the farthest (rad) a measured joint lay beyond
    the datasheet limits (0 = never), and the robot seconds it took."""

    cross_track: float
    final_error: float
    speed_fraction: float
    beyond_limits: float
    seconds: float
    reached: bool


def kinematics(robot: Robot) -> PandaKinematics:
    return PandaKinematics.for_robot(robot)


def hold(robot: Robot, q: np.ndarray, seconds: float) -> None:
    """Command q (rad) for `seconds` of robot time."""
    for _ in range(max(1, int(round(seconds / robot.control_period)))):
        robot.command(q)


def static_error(robot: Robot, seconds: float = 1.0) -> float:
    """How far (m) the measured grasp point settles from a held joint target's."""
    kin = kinematics(robot)
    q = robot.joint_positions()
    hold(robot, q, seconds)
    return float(np.linalg.norm(kin.fk(robot.joint_positions())[:3, 3] - kin.fk(q)[:3, 3]))


def drive_line(robot: Robot, offset: tuple[float, float, float], v_max: float = 0.15,
               stop_after: float | None = None) -> LineRun:
    """Drive the grasp frame from where it is by `offset` (m, base frame), orientation
    kept; with `stop_after` (s) the motion is preempted then (the executor's stop()) and
    the arm held at its last command until the end of the planned duration + 0.5 s."""
    kin = kinematics(robot)
    limits = JointLimits.of(robot.arm_model)
    ctrl = CartesianQPController(kin, robot.control_period)
    q0 = robot.joint_positions()
    T0 = kin.fk(q0)
    T1 = T0.copy()
    T1[:3, 3] += offset
    traj = LinearTrajectory(T0, T1, v_max=v_max)
    ex = MotionExecutor(robot, ctrl, traj)
    p0, axis = T0[:3, 3], np.asarray(offset, float) / np.linalg.norm(offset)
    cross, speed, beyond = 0.0, 0.0, 0.0
    t0 = robot.time()

    def measure() -> None:
        nonlocal cross, speed, beyond
        q, dq = robot.joint_positions(), robot.joint_velocities()
        d = kin.fk(q)[:3, 3] - p0
        cross = max(cross, float(np.linalg.norm(d - (d @ axis) * axis)))
        speed = max(speed, float(np.max(np.abs(dq) / (limits.velocity / 0.5))))
        beyond = max(beyond, float(np.max(np.maximum(limits.hard_lower - q, q - limits.hard_upper))))

    while not ex.step():
        measure()
        if stop_after is not None and ex.time >= stop_after:
            ex.stop()
            for _ in range(int(round((traj.duration - stop_after + 0.5) / robot.control_period))):
                robot.command(ex.q_command)
                measure()
            break
    result = ex.result
    final = float(np.linalg.norm(kin.fk(robot.joint_positions())[:3, 3] - T1[:3, 3]))
    return LineRun(cross, final, speed, beyond, robot.time() - t0, bool(result and result.converged))

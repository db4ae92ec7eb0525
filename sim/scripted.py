"""Scripted motion for tests and scene set-up (never used by the brain).

pybullet's own IK moves the hand to top-down poses [x, y, z, yaw] (m, rad, base frame,
R = Rz(yaw) Rx(pi) as in `bt_arbrain.geometry`), so sim tests need no controller. The IK
runs on a private kinematic copy of the Panda (one extra DIRECT client per process).
"""
from __future__ import annotations

from typing import Sequence

import numpy as np
import pybullet as p

from bt_arbrain.geometry import top_down_rotation, yaw_of

from .robot import ARM_JOINTS, GRASP_LINK, URDF, SimRobot
from .world import quat_from_matrix

_LOWER = [-2.9671, -1.8326, -2.9671, -3.1416, -2.9671, -0.0873, -2.9671]
_UPPER = [2.9671, 1.8326, 2.9671, 0.0, 2.9671, 3.8223, 2.9671]


class _Solver:
    """A kinematic Panda in a private physics client: IK there never disturbs the scene."""

    def __init__(self) -> None:
        self.cid = p.connect(p.DIRECT)
        self.uid = p.loadURDF(URDF, useFixedBase=True, physicsClientId=self.cid)

    def solve(self, q_seed: np.ndarray, pos: Sequence[float], quat: Sequence[float], iterations: int = 5,
              tol: float = 1e-5) -> np.ndarray:
        """Damped least-squares IK from q_seed, re-linearised until within tol (m)."""
        q = np.asarray(q_seed, dtype=float)
        for _ in range(iterations):
            for j, v in zip(ARM_JOINTS, q):
                p.resetJointState(self.uid, j, float(v), physicsClientId=self.cid)
            s = p.getLinkState(self.uid, GRASP_LINK, computeForwardKinematics=True, physicsClientId=self.cid)
            if np.linalg.norm(np.subtract(s[4], pos)) < tol and _quat_close(s[5], quat):
                break
            full = p.calculateInverseKinematics(self.uid, GRASP_LINK, list(pos), list(quat), maxNumIterations=100,
                                                residualThreshold=1e-8, physicsClientId=self.cid)
            q = np.clip(np.asarray(full[: len(ARM_JOINTS)]), _LOWER, _UPPER)
        return q


def _quat_close(a: Sequence[float], b: Sequence[float], tol: float = 1e-4) -> bool:
    return abs(abs(float(np.dot(a, b))) - 1.0) < tol


_solver: _Solver | None = None


def hold(robot: SimRobot, steps: int) -> None:
    """Keep the arm at its last target for `steps` physics steps."""
    robot.hold(steps)


def ik(robot: SimRobot, xyzyaw: Sequence[float], q_seed: np.ndarray | None = None) -> np.ndarray:
    """Joint targets (rad, 7) putting the grasp frame at top-down [x, y, z, yaw], solved
    from q_seed (default: the robot's last command, so successive targets stay close)."""
    global _solver
    if _solver is None:
        _solver = _Solver()
    x, y, z, yaw = (float(v) for v in xyzyaw)
    seed = robot.last_command() if q_seed is None else q_seed
    return _solver.solve(seed, (x, y, z), quat_from_matrix(top_down_rotation(yaw)))


def move_hand(robot: SimRobot, xyzyaw: Sequence[float], seconds: float = 1.0, settle_steps: int = 30) -> None:
    """Move the grasp frame along a straight line (smooth timing) to top-down [x, y, z, yaw],
    re-solving IK every step, then hold `settle_steps`."""
    T0 = robot.ee_pose()
    start = np.array([*T0[:3, 3], yaw_of(T0)])
    goal = np.asarray(xyzyaw, dtype=float)
    goal[3] = start[3] + (goal[3] - start[3] + np.pi) % (2 * np.pi) - np.pi  # shortest turn
    n = max(1, int(round(seconds / robot.control_period)))
    for k in range(1, n + 1):
        s = k / n
        s = s * s * (3.0 - 2.0 * s)
        robot.command(ik(robot, start + s * (goal - start)))
    robot.hold(settle_steps)

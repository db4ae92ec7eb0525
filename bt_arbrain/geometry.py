"""Small pure helpers for poses in the base frame (metres, radians).

The brain commands top-down grasps only: the grasp frame's z axis points down (roll = pi
about x), so an end-effector pose is fully given by (x, y, z, yaw).
"""
from __future__ import annotations

import math
from typing import Sequence

import numpy as np


def wrap_angle(a: float) -> float:
    """Wrap an angle to [-pi, pi)."""
    return (a + math.pi) % (2.0 * math.pi) - math.pi


def rot_z(yaw: float) -> np.ndarray:
    """3x3 rotation about z by yaw (rad)."""
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def top_down_rotation(yaw: float) -> np.ndarray:
    """Grasp-frame orientation pointing down with the fingers' closing axis at `yaw`.

    R = Rz(yaw) @ Rx(pi): the grasp frame's x axis lies along yaw, its z axis points down.
    """
    return rot_z(yaw) @ np.diag([1.0, -1.0, -1.0])


def pose_from_xyzyaw(xyzyaw: Sequence[float]) -> np.ndarray:
    """4x4 top-down end-effector pose from [x, y, z, yaw]."""
    x, y, z, yaw = (float(v) for v in xyzyaw)
    T = np.eye(4)
    T[:3, :3] = top_down_rotation(yaw)
    T[:3, 3] = (x, y, z)
    return T


def yaw_of(T: np.ndarray) -> float:
    """Yaw (rad) of a pose's x axis projected on the base xy plane."""
    return math.atan2(T[1, 0], T[0, 0])


def xyzyaw_of(T: np.ndarray) -> list[float]:
    """[x, y, z, yaw] of a pose."""
    return [float(T[0, 3]), float(T[1, 3]), float(T[2, 3]), yaw_of(T)]


def object_pose(position: Sequence[float], yaw: float) -> np.ndarray:
    """4x4 pose of an upright object: position (m) and yaw (rad) about base z."""
    T = np.eye(4)
    T[:3, :3] = rot_z(yaw)
    T[:3, 3] = np.asarray(position, dtype=float)
    return T


def yaw_distance(a: float, b: float, symmetry: int = 1) -> float:
    """Absolute yaw difference (rad) modulo an n-fold symmetry (2 for a brick, 4 for a cube)."""
    period = 2.0 * math.pi / symmetry
    d = (a - b) % period
    return min(d, period - d)


def rotation_angle(R_a: np.ndarray, R_b: np.ndarray) -> float:
    """Angle (rad) of the relative rotation between two 3x3 rotations."""
    c = (np.trace(R_a.T @ R_b) - 1.0) / 2.0
    return math.acos(max(-1.0, min(1.0, c)))

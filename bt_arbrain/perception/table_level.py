"""Refining the camera's calibrated pose from the table it sees.

The robot stands on the table, so the table top is the base frame's z = 0 plane. A
camera pose that is slightly off (a hand-eye calibration leaves a few millimetres and a
fraction of a degree) shows the table tilted and shifted: half a degree of tilt at 1.2 m
moves every point on the table by 10 mm sideways, enough to miss a grasp. Two of the
pose's rotations and its height are observable from the plane, so the frame's pose is
turned about the camera centre until the fitted plane is level and moved until it lies
at z = 0. What the plane cannot show (yaw about the vertical, horizontal offset) stays as
calibrated: at most a few millimetres with a careful calibration.
"""
from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from ..types import RGBD
from .backprojection import Rays, fit_table_plane, validate_frame

#: Below this tilt (deg) and height offset (m) the calibration is left alone.
MIN_TILT_DEG = 0.01
MIN_OFFSET = 1e-4


def leveling_rotation(plane: np.ndarray) -> np.ndarray:
    """The smallest rotation (3x3) taking the normal of z = a x + b y + c to +z."""
    a, b, _ = (float(v) for v in plane)
    n = np.array([-a, -b, 1.0]) / math.sqrt(a * a + b * b + 1.0)
    axis = np.cross(n, [0.0, 0.0, 1.0])
    s, c = float(np.linalg.norm(axis)), float(n[2])
    if s < 1e-12:
        return np.eye(3)
    k = axis / s
    K = np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
    return np.eye(3) + s * K + (1.0 - c) * (K @ K)


def leveled_pose(T_base_cam: np.ndarray, plane: np.ndarray) -> np.ndarray:
    """T_base_cam turned about its own centre so the fitted plane (a, b, c), seen through
    it, becomes level, then moved along z so that the plane is z = 0."""
    T = np.array(T_base_cam, dtype=float)
    R = leveling_rotation(plane)
    t = T[:3, 3]
    # The plane's height under the camera centre, after the rotation about that centre.
    z_below = float(plane[0] * t[0] + plane[1] * t[1] + plane[2])
    n = np.array([-plane[0], -plane[1], 1.0])
    n /= np.linalg.norm(n)
    height = float(n @ (t - np.array([t[0], t[1], z_below])))  # camera above the plane (m)
    out = np.eye(4)
    out[:3, :3] = R @ T[:3, :3]
    out[:3, 3] = [t[0], t[1], height]
    return out


def leveled(rgbd: RGBD, plane_settings: dict[str, float]) -> RGBD:
    """The frame with its pose refined on the table (the same frame when already level).
    Raises PerceptionError as the plane fit does (no table in view, or far off)."""
    valid = validate_frame(rgbd)
    depth = np.where(valid, rgbd.depth, np.nan).astype(np.float32)
    T = np.asarray(rgbd.T_base_cam, dtype=np.float64)
    plane = fit_table_plane(depth, valid, Rays.of(np.asarray(rgbd.K, dtype=np.float64), T, depth.shape),
                            plane_settings)
    tilt = math.degrees(math.atan(math.hypot(plane[0], plane[1])))
    z_below = float(plane[0] * T[0, 3] + plane[1] * T[1, 3] + plane[2])
    if tilt < MIN_TILT_DEG and abs(z_below) < MIN_OFFSET:
        return rgbd
    return replace(rgbd, T_base_cam=leveled_pose(T, plane))

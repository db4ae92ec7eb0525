"""Task regions from their segments: the pyramid's marked target area (rectangle fit);
bowls have their own module (bowls.py). Base frame, metres."""
from __future__ import annotations

import math

import cv2
import numpy as np

from .. import catalog
from ..geometry import object_pose, wrap_angle


def rectangle_pose(xy: np.ndarray, z: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """Minimum-area rectangle of points (N, 2): 4x4 pose at its centre (x along the long
    side, yaw in [-pi/2, pi/2)) at height z, and its measured size (long, short) in m.
    The convex hull makes it insensitive to objects covering the rectangle's interior."""
    (cx, cy), (w, h), ang = cv2.minAreaRect(xy.astype(np.float32))
    yaw = math.radians(ang)
    if h > w:
        yaw += math.pi / 2.0
        w, h = h, w
    yaw = wrap_angle(2.0 * yaw) / 2.0  # a rectangle is symmetric under a half turn
    return object_pose((cx, cy, z), yaw), np.array([w, h])


def pyramid_area_region(points: np.ndarray, model: catalog.PyramidModel = catalog.PYRAMID) -> dict | None:
    """regions["pyramid_area"] = {"pose": 4x4 (centre on the table), "size": [lx, ly]}."""
    if len(points) < 20:
        return None
    pose, measured = rectangle_pose(points[:, :2])
    return {"pose": pose, "size": list(model.area_size), "measured_size": measured.tolist()}

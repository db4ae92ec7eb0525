"""Task regions from their segments: the bowl (circle fit on its rim) and the pyramid's
marked target area (rectangle fit). Base frame, metres."""
from __future__ import annotations

import math

import cv2
import numpy as np

from .. import catalog
from ..geometry import object_pose, wrap_angle


def fit_circle(xy: np.ndarray) -> tuple[np.ndarray, float]:
    """Algebraic least-squares circle (Kasa) through points (N, 2): centre (2,), radius (m).
    Works on partial arcs, e.g. a rim partly hidden behind a block."""
    A = np.c_[2.0 * xy, np.ones(len(xy))]
    b = (xy ** 2).sum(1)
    (cx, cy, c), *_ = np.linalg.lstsq(A, b, rcond=None)
    return np.array([cx, cy]), math.sqrt(max(c + cx * cx + cy * cy, 0.0))


def bowl_region(points: np.ndarray, heights: np.ndarray, model: catalog.BowlModel = catalog.BOWL) -> dict | None:
    """regions["bowl"] = {"center": [x, y, z_rim], "radius": inner radius} from the bowl's
    points (N, 3) and heights (N,); None when too little of the wall is seen.

    Only the upper wall is used (the floor looks like the table from above); the rim
    height is measured, the inner radius is the catalog's (the fit checks it).
    """
    wall = heights > model.wall_height * 0.5
    if wall.sum() < 20:
        return None
    center, r = fit_circle(points[wall, :2])
    if abs(r - (model.inner_radius + model.wall_thickness / 2.0)) > model.wall_thickness * 2:
        return None
    top = heights[wall]
    z_rim = float(np.median(top[top > np.percentile(top, 90) - 0.005]))
    return {"center": [float(center[0]), float(center[1]), z_rim], "radius": model.inner_radius,
            "fit_radius": r}


def bowl_pose(region: dict, model: catalog.BowlModel = catalog.BOWL) -> tuple[np.ndarray, np.ndarray]:
    """Pose (centre of its bounding cylinder) and extent (m) of the bowl object."""
    x, y, z_rim = region["center"]
    outer = 2.0 * (model.inner_radius + model.wall_thickness)
    return object_pose((x, y, z_rim / 2.0), 0.0), np.array([outer, outer, z_rim])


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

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


def footprint(pose: np.ndarray, extent: Sequence[float]) -> np.ndarray:
    """Top-down outline of a box (size `extent`, m, at `pose`, 4x4 centre): the convex hull
    of its corners projected on base xy, (K, 2) counter-clockwise."""
    R, half = np.asarray(pose)[:3, :3], np.asarray(extent, dtype=float) / 2.0
    centre = np.asarray(pose)[:2, 3]
    up = int(np.argmax(np.abs(R[2])))
    if abs(R[2, up]) > 1.0 - 1e-6:  # an axis is vertical (every resting box): a rectangle
        u, v = (R[:2, k] * half[k] for k in range(3) if k != up)
        if u[0] * v[1] - u[1] * v[0] < 0.0:
            u, v = v, u
        return centre + np.array([-u - v, u - v, u + v, v - u])
    signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)], dtype=float)
    return convex_hull((signs * half) @ R[:2].T + centre)


def convex_hull(points: np.ndarray) -> np.ndarray:
    """Counter-clockwise convex hull of 2-D points (monotone chain)."""
    pts = sorted(set(map(tuple, np.round(points, 9))))
    if len(pts) <= 2:
        return np.array(pts, dtype=float)

    def half(seq: list) -> list:
        out: list = []
        for p in seq:
            while len(out) >= 2 and ((out[-1][0] - out[-2][0]) * (p[1] - out[-2][1])
                                     - (out[-1][1] - out[-2][1]) * (p[0] - out[-2][0])) <= 0:
                out.pop()
            out.append(p)
        return out[:-1]

    return np.array(half(pts) + half(pts[::-1]), dtype=float)


def _edges(P: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Start points and vectors (K, 2) of a closed polygon's edges."""
    return P, np.roll(P, -1, axis=0) - P


def _vertex_edge_distance(X: np.ndarray, Y: np.ndarray) -> float:
    """Least distance from the vertices of X to the edges of polygon Y."""
    a, ab = _edges(Y)
    t = np.clip(np.einsum("pkd,kd->pk", X[:, None, :] - a[None], ab) / np.maximum((ab * ab).sum(1), 1e-18), 0.0, 1.0)
    return float(np.linalg.norm(X[:, None, :] - (a[None] + t[..., None] * ab[None]), axis=2).min())


def _edge_normals(P: np.ndarray, Q: np.ndarray) -> np.ndarray:
    """The edge normals (K, 2, not unit) of two polygons: the candidate separating axes."""
    return np.vstack([_edges(P)[1], _edges(Q)[1]]) @ np.array([[0.0, -1.0], [1.0, 0.0]])


def footprint_gap(P: np.ndarray, Q: np.ndarray) -> float:
    """Distance (m) between two convex outlines (K, 2); 0 when they touch or overlap."""
    normals = _edge_normals(P, Q)
    p, q = P @ normals.T, Q @ normals.T
    if not np.any((p.max(0) < q.min(0)) | (q.max(0) < p.min(0))):  # no separating axis
        return 0.0
    return min(_vertex_edge_distance(P, Q), _vertex_edge_distance(Q, P))


def signed_gap(P: np.ndarray, Q: np.ndarray) -> float:
    """footprint_gap when the outlines are apart; when they overlap, minus how deep (the
    shortest push along an edge normal that separates them), so less overlap ranks as a
    wider gap (m)."""
    gap = footprint_gap(P, Q)
    if gap > 0.0:
        return gap
    normals = _edge_normals(P, Q)
    normals = normals / np.maximum(np.linalg.norm(normals, axis=1, keepdims=True), 1e-12)
    p, q = P @ normals.T, Q @ normals.T
    return -float(np.minimum(p.max(0) - q.min(0), q.max(0) - p.min(0)).min())


def half_extent_along(pose: np.ndarray, extent: Sequence[float], direction_xy: Sequence[float]) -> float:
    """Half the size (m) of an oriented box along a horizontal unit direction: how far its
    edge lies from its centre that way."""
    d = np.array([direction_xy[0], direction_xy[1], 0.0])
    local = np.asarray(pose)[:3, :3].T @ d
    return float(np.abs(local) @ (np.asarray(extent, dtype=float) / 2.0))


def bottom_z(pose: np.ndarray, extent: Sequence[float]) -> float:
    """Lowest point (m) of an oriented box."""
    return float(np.asarray(pose)[2, 3] - _half_height(pose, extent))


def top_z(pose: np.ndarray, extent: Sequence[float]) -> float:
    """Highest point (m) of an oriented box."""
    return float(np.asarray(pose)[2, 3] + _half_height(pose, extent))


def _half_height(pose: np.ndarray, extent: Sequence[float]) -> float:
    """Half the vertical extent (m) of an oriented box."""
    return float((np.abs(np.asarray(pose)[:3, :3]) @ (np.asarray(extent, dtype=float) / 2.0))[2])

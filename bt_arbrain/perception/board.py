"""The whiteboard: its plane and pose, and the residual ink as a grid in board coordinates.

Board frame: origin at the centre of the top surface, x along the long side; cell (i, j)
of catalog.BOARD.grid covers x in [-lx/2 + i c, -lx/2 + (i+1) c), likewise y with j.
"""
from __future__ import annotations

import math

import cv2
import numpy as np

from .. import catalog
from ..geometry import rot_z, wrap_angle, yaw_distance, yaw_of
from .regions import rectangle_pose

#: A cell is inked when more than this share of its observed pixels is ink.
INK_SHARE = 0.5
#: The white surface is the board only when its outline's sides (long, short) are within
#: these fractions of the catalog board's: a board partly covered by the eraser still spans
#: its outline, while the bowl's white floor (17 cm across) does not.
SIZE_RANGE = (0.8, 1.15)


def looks_like_board(surface_xyz: np.ndarray, model: catalog.BoardModel = catalog.BOARD) -> bool:
    """Whether white surface points (N, 3) outline a board of the catalog size."""
    _, size = rectangle_pose(surface_xyz[:, :2])
    ratio = size / np.asarray(model.size[:2])
    return bool(np.all((ratio > SIZE_RANGE[0]) & (ratio < SIZE_RANGE[1])))


def board_pose(surface_xyz: np.ndarray, previous_yaw: float | None = None) -> np.ndarray:
    """4x4 pose of the board's top-surface centre from its top-surface points (N, 3) (white
    and ink). The height is the median surface height; of the two yaws a rectangle allows,
    the one nearer the previous estimate is kept so the ink grid does not flip."""
    T, _ = rectangle_pose(surface_xyz[:, :2], float(np.median(surface_xyz[:, 2])))
    yaw = yaw_of(T)
    if previous_yaw is not None and yaw_distance(yaw, previous_yaw) > math.pi / 2:
        T[:3, :3] = rot_z(wrap_angle(yaw + math.pi))
    return T


def board_coordinates(xyz: np.ndarray, pose: np.ndarray) -> np.ndarray:
    """(N, 2) positions (m) of base-frame points in the board frame's x, y."""
    return (xyz - pose[:3, 3]) @ pose[:3, :2]


def residual_grid(surface_xy: np.ndarray, is_ink: np.ndarray, previous: np.ndarray | None = None,
                  model: catalog.BoardModel = catalog.BOARD) -> np.ndarray:
    """bool (grid_x, grid_y): cells still inked, from board-frame points (N, 2) of the
    observed surface and which of them are ink (N,).

    Cells with no observed pixel (under the eraser or the arm) take the previous grid's
    value when there is one, else the majority of their observed neighbours.
    """
    gx, gy = model.grid
    lx, ly = model.size[:2]
    i = np.floor((surface_xy[:, 0] + lx / 2) / lx * gx).astype(int)
    j = np.floor((surface_xy[:, 1] + ly / 2) / ly * gy).astype(int)
    inside = (i >= 0) & (i < gx) & (j >= 0) & (j < gy)
    flat = i[inside] * gy + j[inside]
    seen = np.bincount(flat, minlength=gx * gy).reshape(gx, gy).astype(np.float32)
    ink = np.bincount(flat, weights=is_ink[inside], minlength=gx * gy).reshape(gx, gy).astype(np.float32)
    grid = ink > INK_SHARE * seen
    unseen = seen == 0
    if unseen.any():
        if previous is not None and previous.shape == grid.shape:
            grid[unseen] = previous[unseen]
        else:
            k = (5, 5)
            share = cv2.blur(ink, k) / np.maximum(cv2.blur(seen, k), 1e-6)
            grid[unseen] = share[unseen] > INK_SHARE
    return grid


def board_region(surface_xyz: np.ndarray, is_ink: np.ndarray, previous: dict | None = None,
                 model: catalog.BoardModel = catalog.BOARD) -> dict:
    """regions["board"]: {"pose", "size", "residual" (bool grid), "residual_area" (fraction)}."""
    prev_yaw = yaw_of(np.asarray(previous["pose"])) if previous else None
    pose = board_pose(surface_xyz, prev_yaw)
    residual = residual_grid(board_coordinates(surface_xyz, pose), is_ink,
                             previous.get("residual") if previous else None, model)
    return {"pose": pose, "size": list(model.size[:2]), "residual": residual,
            "residual_area": float(residual.mean())}

"""Boxes hidden under other boxes: a brick stacked on a brick of its own colour covers
most of it, and what sticks out is too small to be segmented on its own.

The hidden box is put where it best explains the view around the box on top: a
rectangle of the known size, near the top box's footprint, that covers the points seen at
the hidden box's top height ("fragments") and none of the points seen on the table below
("free"). Base frame, metres.
"""
from __future__ import annotations

import math

import numpy as np

#: Search around the top box (m, rad): coarse grid, then a fine one around the best.
SHIFT = 0.015
TURN = math.radians(30.0)
COARSE = (0.004, math.radians(4.0))
FINE = (0.001, math.radians(1.0))


def _candidates(center: np.ndarray, yaw: float, shift: float, turn: float, step: tuple[float, float]) -> np.ndarray:
    """(n, 3) candidate (x, y, yaw) on a grid around a pose."""
    d = np.arange(-shift, shift + 1e-9, step[0])
    a = np.arange(-turn, turn + 1e-9, step[1])
    dx, dy, da = np.meshgrid(d, d, a, indexing="ij")
    return np.stack([center[0] + dx.ravel(), center[1] + dy.ravel(), yaw + da.ravel()], axis=1)


def _scores(cands: np.ndarray, frag: np.ndarray, free: np.ndarray, size: tuple[float, float]) -> np.ndarray:
    """Fragments inside minus free points inside each candidate rectangle."""
    def inside(pts: np.ndarray) -> np.ndarray:
        if len(pts) == 0:
            return np.zeros(len(cands))
        c, s = np.cos(cands[:, 2])[:, None], np.sin(cands[:, 2])[:, None]
        dx = pts[None, :, 0] - cands[:, 0, None]
        dy = pts[None, :, 1] - cands[:, 1, None]
        lx, ly = c * dx + s * dy, -s * dx + c * dy
        return ((np.abs(lx) < size[0] / 2) & (np.abs(ly) < size[1] / 2)).sum(1)
    return inside(frag) - inside(free)


def fit_hidden_box(center: np.ndarray, yaw: float, size: tuple[float, float], frag: np.ndarray,
                   free: np.ndarray, max_points: int = 150) -> tuple[np.ndarray, float]:
    """(centre (2,), yaw) of a hidden box of `size` (long, short) whose first guess is
    (center, yaw) -- the box on top. frag, free: (N, 2) points (see module doc)."""
    rng = np.random.default_rng(0)  # subsampling only; fixed so results are reproducible
    frag = frag[rng.permutation(len(frag))[:max_points]]
    free = free[rng.permutation(len(free))[:max_points]]
    if len(frag) < 5:
        return np.asarray(center, float), yaw
    best = np.array([center[0], center[1], yaw])
    for shift, turn, step in ((SHIFT, TURN, COARSE), (COARSE[0], COARSE[1], FINE)):
        cands = _candidates(best[:2], best[2], shift, turn, step)
        s = _scores(cands, frag, free, size)
        # Among equally good rectangles take the one nearest the first guess.
        top = np.flatnonzero(s == s.max())
        dist = np.linalg.norm(cands[top, :2] - center, axis=1) + 0.01 * np.abs(cands[top, 2] - yaw)
        best = cands[top[np.argmin(dist)]]
        # The fine pass searches one coarse step around the coarse optimum.
    return best[:2], float(best[2])

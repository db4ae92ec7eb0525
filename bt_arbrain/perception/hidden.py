"""Boxes hidden under other boxes: a brick stacked on a brick of its own colour covers
most of it, a block on top of a tower hides the blocks below, and what sticks out is too
small to be segmented on its own.

Where: the hidden box is put where it best explains the view around the box on top: a
rectangle of the known size, near the top box's footprint, that covers the points seen at
the hidden box's top height ("fragments") and none of the points seen on the table below
("free").

Which colour: the overhead camera sees a tower's side faces in perspective, the more the
further the tower stands from the point below the camera (at 30 cm off, about 1 cm of
each 4 cm face). The pixels at a hidden level's heights around the top box's footprint
vote for their colour; directly below the camera nothing is seen and the colour stays
open. Base frame, metres.
"""
from __future__ import annotations

import math

import numpy as np

from .backprojection import FrameGeometry, pixels
from .occlusion import Rect
from .segmentation import color_mask

#: Search around the top box (m, rad): coarse grid, then a fine one around the best.
SHIFT = 0.015
TURN = math.radians(30.0)
COARSE = (0.004, math.radians(4.0))
FINE = (0.001, math.radians(1.0))
#: Fragments this far (m) outside a candidate count for it (_scores): less than a pixel,
#: more and the ties it makes pull a brick's fit towards the brick on top.
FRAG_BORDER = 0.001


def _candidates(center: np.ndarray, yaw: float, shift: float, turn: float, step: tuple[float, float]) -> np.ndarray:
    """(n, 3) candidate (x, y, yaw) on a grid around a pose."""
    d = np.arange(-shift, shift + 1e-9, step[0])
    a = np.arange(-turn, turn + 1e-9, step[1])
    dx, dy, da = np.meshgrid(d, d, a, indexing="ij")
    return np.stack([center[0] + dx.ravel(), center[1] + dy.ravel(), yaw + da.ravel()], axis=1)


def _scores(cands: np.ndarray, frag: np.ndarray, free: np.ndarray, size: tuple[float, float]) -> np.ndarray:
    """Fragments inside minus free points inside each candidate rectangle."""
    c, s = np.cos(cands[:, 2]), np.sin(cands[:, 2])
    # Each candidate's local coordinates of a point are affine in it: one matrix product
    # per axis (rows: candidates) instead of broadcast temporaries.
    to_x = np.stack([c, s, -(c * cands[:, 0] + s * cands[:, 1])], 1).astype(np.float32)
    to_y = np.stack([-s, c, s * cands[:, 0] - c * cands[:, 1]], 1).astype(np.float32)

    def inside(pts: np.ndarray, grow: float) -> np.ndarray:
        if len(pts) == 0:
            return np.zeros(len(cands))
        P = np.c_[pts, np.ones(len(pts))].T.astype(np.float32)
        return ((np.abs(to_x @ P) < size[0] / 2 + grow) & (np.abs(to_y @ P) < size[1] / 2 + grow)).sum(1)
    # Fragments on the border (a side face's top edge, a corner sticking out by a hair)
    # count for a candidate a little outside it too: else rectangles turn and slide to take
    # them in, towards the table that a tall tower hides in perspective, where no free point
    # holds them back.
    return inside(frag, FRAG_BORDER) - inside(free, 0.0)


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


#: Side faces lie on the footprint of the box on top, within this (m): towers stacked by
#: the arm are off by a few millimetres level to level.
SIDE_MARGIN = 0.008
#: Heights this close (m) to a level's bottom or top are left out: they may belong to the
#: level above or below.
SIDE_TRIM = 0.004
#: Least pixels of one colour, and its least share of the coloured pixels, to decide it.
MIN_SIDE_PIXELS = 12
MIN_SIDE_SHARE = 0.6


def side_color(colors: dict[str, np.ndarray], hsv: np.ndarray, geom: FrameGeometry, win: tuple[slice, slice],
               free: np.ndarray, top: Rect, span: tuple[float, float]) -> str | None:
    """The colour of a hidden box from its side faces, or None when they do not tell.

    colors: the concept's HSV ranges by colour name; hsv: the HSV image of the window
    `win` of the frame; free: bool, the window's pixels no other object holds; top: the
    footprint of the box on top; span: the hidden box's (bottom, top) heights (m)."""
    hgt = geom.height[win]
    sel = geom.valid[win] & free & (hgt > span[0] + SIDE_TRIM) & (hgt < span[1] - SIDE_TRIM)
    rows, cols = pixels(sel)
    if len(rows) < MIN_SIDE_PIXELS:
        return None
    r, c = rows + win[0].start, cols + win[1].start
    near = top.contains(geom.rays.points(geom.depth[r, c], r, c)[:, :2], SIDE_MARGIN)
    if int(near.sum()) < MIN_SIDE_PIXELS:
        return None  # the side pixels at these heights belong to something beside it, not under the top
    px = hsv[rows[near], cols[near]].reshape(-1, 1, 3)
    counts = {name: int(color_mask(px, ranges).sum()) for name, ranges in colors.items()}
    best = max(counts, key=lambda k: counts[k])
    if counts[best] >= MIN_SIDE_PIXELS and counts[best] >= MIN_SIDE_SHARE * sum(counts.values()):
        return best
    return None

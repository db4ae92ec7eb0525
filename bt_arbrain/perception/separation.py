"""Splitting one colour's pixels into object instances, in a top-down height map.

Pixels are rasterised by their base-frame (x, y) into square cells keeping the highest
point, so each object's top face appears undistorted and un-occluded by perspective.
Instances are then cut where neighbouring cells differ in height by more than a layer step
(a brick on a brick, a side brick touching a flat one), and a region whose area holds
several known faces (bricks touching at equal height) is split into that many rectangles
of the known face size.
"""
from __future__ import annotations

import math
from typing import Callable

import cv2
import numpy as np

from .backprojection import principal_yaw

#: Maps a top height (m) to the expected top-face size (long, short) in m.
FaceOf = Callable[[float], tuple[float, float]]


def rasterise(xy: np.ndarray, h: np.ndarray, cell: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Top-down max-height grid of points. Returns (grid (gh, gw) float32 m, 0 where empty;
    cell index (N,) of each point into grid.ravel(); origin (2,) of cell (0, 0), m)."""
    origin = xy.min(0) - cell
    ij = ((xy - origin) / cell).astype(np.int64)
    gw, gh = ij.max(0) + 2
    flat = ij[:, 1] * gw + ij[:, 0]
    grid = np.zeros(gh * gw, np.float32)
    np.maximum.at(grid, flat, np.maximum(h, 1e-4).astype(np.float32))
    return grid.reshape(gh, gw), flat, origin


#: Cells on a height jump join a region at most this many cells away.
MAX_ATTACH = 3


def layer_labels(grid: np.ndarray, step: float) -> np.ndarray:
    """Connected regions of occupied cells whose neighbours differ by less than `step` (m).

    Regions grow from cells that hold points: closing (for the holes between sparse
    samples) would bridge the few millimetres between bricks laid end to end. Cells on a
    height jump and the closed holes are given to the nearest region within MAX_ATTACH
    cells so no object loses its border. Returns int32 labels (0 = empty or unattached).
    """
    seen = grid > 0
    occ = seen.astype(np.uint8)
    filled = np.where(occ > 0, grid, cv2.dilate(grid, np.ones((3, 3), np.uint8)))
    occ = cv2.morphologyEx(occ, cv2.MORPH_CLOSE, np.ones((3, 3), np.uint8))
    smooth = cv2.medianBlur(filled.astype(np.float32), 5) * occ
    jump = np.zeros(grid.shape, bool)
    for axis in (0, 1):
        d = np.abs(np.diff(smooth, axis=axis)) > step
        lo = [slice(None)] * 2
        hi = [slice(None)] * 2
        lo[axis], hi[axis] = slice(0, -1), slice(1, None)
        jump[tuple(lo)] |= d
        jump[tuple(hi)] |= d
    core = seen & ~jump
    n, labels = cv2.connectedComponents(core.astype(np.uint8), connectivity=4)
    if n <= 1:
        return labels
    # Nearest labelled cell for every cell (distance transform to the labelled set), within
    # a few cells: a strip of jump cells alone (the side face of a block hidden in a tower)
    # belongs to no region, however far the nearest one.
    dist, nearest = cv2.distanceTransformWithLabels((labels == 0).astype(np.uint8), cv2.DIST_L2, 3,
                                                    labelType=cv2.DIST_LABEL_PIXEL)
    lut = np.concatenate([[0], labels.ravel()[labels.ravel() > 0]])
    return np.where((occ > 0) & (dist <= MAX_ATTACH), lut[nearest], 0).astype(np.int32)


def rect_distance(xy: np.ndarray, center: np.ndarray, yaw: float, size: tuple[float, float]) -> np.ndarray:
    """Signed distance (m) of points to a rectangle's border in its own axes (< 0 inside)."""
    c, s = math.cos(yaw), math.sin(yaw)
    d = xy - center
    lx, ly = d @ [c, s], d @ [-s, c]
    return np.maximum(np.abs(lx) - size[0] / 2.0, np.abs(ly) - size[1] / 2.0)


def split_rectangles(xy: np.ndarray, n: int, size: tuple[float, float], iters: int = 10) -> np.ndarray:
    """Partition points (N, 2) into n rectangles of a known size (long, short, m).

    k-means seeds the partition; then each point goes to the rectangle it lies deepest in
    and each rectangle is refitted (mean, principal axis) until nothing changes: a
    k-means whose clusters are rectangles, so bricks side by side split along their seam.
    Returns labels (N,) in 0..n-1.
    """
    crit = (cv2.TERM_CRITERIA_EPS + cv2.TERM_CRITERIA_MAX_ITER, 30, 1e-4)
    _, labels, _ = cv2.kmeans(xy.astype(np.float32), n, None, crit, 3, cv2.KMEANS_PP_CENTERS)
    labels = labels.ravel()
    square = abs(size[0] - size[1]) < 0.2 * size[0]
    for _ in range(iters):
        dists = []
        for k in range(n):
            part = xy[labels == k]
            if len(part) < 3:
                return labels
            dists.append(rect_distance(xy, part.mean(0), principal_yaw(part, square), size))
        new = np.argmin(np.stack(dists), axis=0)
        if np.array_equal(new, labels):
            break
        labels = new
    return labels


def _rect_fill(pts: np.ndarray) -> tuple[float, float]:
    """(fill, long side m) of points (N, 2): their convex hull's area over its tightest
    rectangle's, and that rectangle's longer side."""
    hull = cv2.convexHull(pts.astype(np.float32))
    (_, _), (w, h), _ = cv2.minAreaRect(hull)
    return float(cv2.contourArea(hull)) / max(w * h, 1e-12), max(w, h)


def _partition_score(xy: np.ndarray, labels: np.ndarray, n: int, size: tuple[float, float]) -> float:
    """How well a partition explains the points as boxes of one face: the least fill of a
    part's rectangle, or -1 when a part is longer than the face (or has too few points)."""
    worst = 1.0
    for k in range(n):
        part = xy[labels == k]
        if len(part) < 3:
            return -1.0
        fill, long = _rect_fill(part)
        if long > size[0] + JOIN_TOL:
            return -1.0
        worst = min(worst, fill)
    return worst


def end_anchored_splits(xy: np.ndarray, n: int, size: tuple[float, float]) -> list[np.ndarray]:
    """Partitions of a line of boxes laid end to end (points (N, 2)) into n parts: full
    faces counted from one end and the rest, the visible part of a box covered at the
    other end -- one candidate per end. Empty when the points are not one face wide."""
    yaw = principal_yaw(xy, square=False)
    axis = np.array([math.cos(yaw), math.sin(yaw)])
    along, across = xy @ axis, xy @ np.array([-axis[1], axis[0]])
    lo, hi = np.percentile(across, [1.0, 99.0])
    if hi - lo > size[1] + JOIN_TOL:
        return []
    t0, t1 = float(along.min()), float(along.max())
    from_low = np.minimum(((along - t0) // size[0]).astype(int), n - 1)
    from_high = np.minimum(((t1 - along) // size[0]).astype(int), n - 1)
    return [from_low, from_high]


#: A k-means partition replaces an end-anchored one only when it fits this much better
#: (fill): boxes come whole, so a line of 1.7 faces is a face and a covered box's visible
#: part far more often than two 0.85-face halves.
ANCHOR_PREFERENCE = 0.02


def split_boxes(xy: np.ndarray, n: int, size: tuple[float, float]) -> np.ndarray:
    """Partition points (N, 2) of boxes touching at one height into n parts (labels 0..n-1):
    the end-anchored partitions of a line and the rectangle k-means one, the best fitting
    by `_partition_score`."""
    candidates = end_anchored_splits(xy, n, size)
    best, best_score = None, -math.inf
    for labels in candidates:
        score = _partition_score(xy, labels, n, size)
        if score > best_score:
            best, best_score = labels, score
    kmeans = split_rectangles(xy, n, size)
    if best is None or _partition_score(xy, kmeans, n, size) > best_score + ANCHOR_PREFERENCE:
        return kmeans
    return best


#: Two parts of one face: their union's rectangle may exceed the face by this (m) (cells
#: on its border hold side faces and pixel noise; about three 2 mm cells),
#: and their convex hull must fill this much of it (two ends of a brick under a block do;
#: two opposite corners sticking out from under a turned box do not).
JOIN_TOL = 0.008
JOIN_FILL = 0.85


def _fits_face(pts: np.ndarray, face: tuple[float, float]) -> bool:
    """Whether points (N, 2) fill one rectangle of the known face (long, short, m)."""
    (_, _), (w, h), _ = cv2.minAreaRect(pts.astype(np.float32))
    long, short = max(w, h), min(w, h)
    if long > face[0] + JOIN_TOL or short > face[1] + JOIN_TOL:
        return False
    return _rect_fill(pts)[0] >= JOIN_FILL


def join_parts(cells: np.ndarray, grid: np.ndarray, centers: np.ndarray, cell: float, step: float,
               face_of: FaceOf) -> np.ndarray:
    """Relabel, in place, regions that are parts of one face cut apart by something on top
    (a block across the middle of a brick leaves its two ends): regions at one height
    (within `step`, m), each smaller than the face, whose union fits the face."""
    flat_grid = grid.ravel()
    groups: list[tuple[int, float, tuple[float, float], np.ndarray]] = []  # label, top, face, cells
    for region in range(1, int(cells.max(initial=0)) + 1):
        idx = np.flatnonzero(cells == region)
        heights = flat_grid[idx]
        heights = heights[heights > 0]
        if heights.size == 0:
            continue
        top = float(np.median(heights))
        face = face_of(top)
        area = face[0] * face[1]
        if idx.size * cell * cell >= area:
            continue
        for k, (label, g_top, g_face, g_idx) in enumerate(groups):
            union = np.concatenate([g_idx, idx])
            if (abs(g_top - top) <= step and union.size * cell * cell < area
                    and _fits_face(centers[union], g_face)):
                cells[idx] = label
                groups[k] = (label, g_top, g_face, union)
                break
        else:
            groups.append((region, top, face, idx))
    return cells


def separate(xy: np.ndarray, h: np.ndarray, cell: float, step: float, face_of: FaceOf | None,
             min_face_fraction: float) -> np.ndarray:
    """Instance label (0 = dropped, 1..n) for each point of one colour (xy (N, 2), h (N,) m).

    With face_of (boxes of known size), parts of one face cut apart are joined, regions
    holding several faces are split and regions much smaller than a face are dropped as
    fragments.
    """
    grid, flat, origin = rasterise(xy, h, cell)
    cells = layer_labels(grid, step).ravel()
    out = np.zeros(cells.shape, np.int32)
    next_label = 1
    ys, xs = np.divmod(np.arange(cells.size), grid.shape[1])
    centers = origin + (np.stack([xs, ys], 1) + 0.5) * cell
    if face_of is not None:
        cells = join_parts(cells, grid, centers, cell, step, face_of)
    for region in range(1, int(cells.max()) + 1):
        idx = np.flatnonzero(cells == region)
        if idx.size == 0:
            continue
        if face_of is None:
            out[idx] = next_label
            next_label += 1
            continue
        heights = grid.ravel()[idx]
        heights = heights[heights > 0]  # closing may add cells that hold no point
        if heights.size == 0:
            continue
        face = face_of(float(np.median(heights)))
        n_faces = idx.size * cell * cell / (face[0] * face[1])
        if n_faces < min_face_fraction:
            continue
        n = max(1, int(round(n_faces)))
        parts = split_boxes(centers[idx], n, face) if n > 1 else np.zeros(idx.size, int)
        out[idx] = next_label + parts
        next_label += n
    return out[flat]

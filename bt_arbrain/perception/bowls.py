"""Bowls: finding each open bowl of one colour, its rim circle, and the pixels it explains.

A bowl (catalog.BOWL) seen from above is a floor disk 6 mm above the table inside a ring
wall 4.5 cm high. The floor is the cue that finds it: no block, brick or distractor shows
a horizontal face that low and that large, and a block standing in the bowl hides only a
small part of it. The rim (the wall's top face) then fixes the centre: a circle of the
known mid-wall radius is fitted to the points near the rim height, trimming those that
do not lie on it (a block of the bowl's colour standing inside, level with the rim).
Knowing the circle, the bowl's own points are the wall annulus and the floor disk below
the floor band, so a block of the same colour inside or beside it keeps its pixels.

Base frame (x, y m), heights in m above the table plane.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import cv2
import numpy as np

from .. import catalog
from ..geometry import object_pose

#: Floor points are those lower than the floor's top plus this (m): depth noise, not walls.
FLOOR_BAND = 0.008
#: Least seen part of the floor disk (blocks stand on the rest) for a bowl candidate.
MIN_FLOOR_SHARE = 0.25
#: Raster cell (m) for the floor's connected regions.
FLOOR_CELL = 0.005
#: Rim points are those within this (m) of the catalog wall height (the bowl stands on the
#: table; a tower of its colour inside reaches higher).
RIM_BAND = 0.006
#: Trimming bands (m) of the rim fit, widest first: points further than this from the circle
#: are dropped before the next step (the first guess, the floor's centroid, can be off by
#: the part of the floor that blocks and the near wall hide).
TRIM = (0.03, 0.015, 0.008, 0.006)
#: Rim points used for the fit (subsampled evenly beyond this).
MAX_RIM_POINTS = 600
#: Least share of 10-degree sectors of the fitted circle holding a rim point.
MIN_RIM_COVERAGE = 0.5
#: Membership margin (m) around the wall annulus and above the rim (a pixel's footprint).
MARGIN = 0.002


@dataclass(frozen=True)
class Ring:
    """A bowl found: rim circle centre (x, y, m), its fitted mid-wall radius (m), the rim
    height (m above the table) and the share of the circle where the rim was seen."""

    center: np.ndarray
    radius: float
    z_rim: float
    coverage: float


def _min_floor_area(model: catalog.BowlModel) -> float:
    """Least floor area (m^2) seen of a bowl."""
    return MIN_FLOOR_SHARE * math.pi * model.inner_radius ** 2


def may_hold_bowl(h: np.ndarray, pixel_size: float, model: catalog.BowlModel = catalog.BOWL) -> bool:
    """Whether pixels of heights h (m), each about pixel_size (m) across on the table, show
    enough floor for a bowl: a cheap test before the points are formed."""
    return np.count_nonzero(h < model.floor_thickness + FLOOR_BAND) * pixel_size ** 2 >= _min_floor_area(model)


def _floor_candidates(xy: np.ndarray, h: np.ndarray, model: catalog.BowlModel) -> list[np.ndarray]:
    """Centroids (x, y) of the connected floor-height regions of about a floor's size."""
    # Every third point still fills the 5 mm cells (pixels are about 1.5 mm apart).
    floor = xy[::3][h[::3] < model.floor_thickness + FLOOR_BAND]
    if len(floor) == 0:
        return []
    origin = floor.min(0) - FLOOR_CELL
    ij = ((floor - origin) / FLOOR_CELL).astype(np.int64)
    grid = np.zeros((ij[:, 1].max() + 2, ij[:, 0].max() + 2), np.uint8)
    grid[ij[:, 1], ij[:, 0]] = 1
    grid = cv2.morphologyEx(grid, cv2.MORPH_CLOSE, np.ones((3, 3), np.uint8))
    n, labels, stats, centroids = cv2.connectedComponentsWithStats(grid, connectivity=8)
    min_cells = _min_floor_area(model) / FLOOR_CELL ** 2
    return [origin + (centroids[k] + 0.5) * FLOOR_CELL for k in range(1, n)
            if stats[k, cv2.CC_STAT_AREA] >= min_cells]


def fit_ring(xy: np.ndarray, guess: np.ndarray, radius: float) -> tuple[np.ndarray, np.ndarray]:
    """Centre (2,) of the circle of known `radius` (m) through points (N, 2), from a first
    guess, by Gauss-Newton steps on the trimmed points (TRIM); and the inlier mask (N,)."""
    c = np.asarray(guess, float)
    keep = np.zeros(len(xy), bool)
    for band in TRIM:
        for _ in range(2):
            d = xy - c
            r = np.hypot(d[:, 0], d[:, 1])
            keep = np.abs(r - radius) < band
            if keep.sum() < 10:
                return c, keep
            u = d[keep] / np.maximum(r[keep], 1e-9)[:, None]
            # Residual r_i - radius, Jacobian -u_i: the step solves (U^T U) dc = U^T res.
            A = u.T @ u
            if abs(np.linalg.det(A)) < 1e-12:  # all points on one line: no centre
                return c, keep
            c = c + np.linalg.solve(A, u.T @ (r[keep] - radius))
    return c, keep


def _coverage(xy: np.ndarray, center: np.ndarray, sectors: int = 36) -> float:
    """Share of the circle's angular sectors that hold at least one of the points."""
    if len(xy) == 0:
        return 0.0
    ang = np.arctan2(xy[:, 1] - center[1], xy[:, 0] - center[0])
    k = ((ang + math.pi) / (2 * math.pi) * sectors).astype(int) % sectors
    return float(np.unique(k).size) / sectors


def find_bowls(xy: np.ndarray, h: np.ndarray, model: catalog.BowlModel = catalog.BOWL) -> list[Ring]:
    """Every bowl among the points (N, 2) and heights (N,) of one colour, largest floor
    first; bowls whose centres would lie closer than a radius are one bowl."""
    r_mid = model.inner_radius + model.wall_thickness / 2.0
    reach = model.inner_radius + model.wall_thickness + TRIM[0]
    at_rim = np.abs(h - model.wall_height) < RIM_BAND
    rim_xy, rim_h = xy[at_rim], h[at_rim]
    rings: list[Ring] = []
    for guess in _floor_candidates(xy, h, model):
        near = np.hypot(rim_xy[:, 0] - guess[0], rim_xy[:, 1] - guess[1]) < reach
        if near.sum() < 20:
            continue
        # A few hundred rim points fix a circle to well under a millimetre: subsample.
        every = max(1, int(near.sum()) // MAX_RIM_POINTS)
        pts, hts = rim_xy[near][::every], rim_h[near][::every]
        center, keep = fit_ring(pts, guess, r_mid)
        coverage = _coverage(pts[keep], center)
        if coverage < MIN_RIM_COVERAGE or any(np.linalg.norm(center - o.center) < r_mid for o in rings):
            continue
        z_rim = float(np.median(hts[keep]))
        radius = float(np.median(np.hypot(*(pts[keep] - center).T)))
        rings.append(Ring(center, radius, z_rim, coverage))
    return rings


def ring_members(xy: np.ndarray, h: np.ndarray, ring: Ring, model: catalog.BowlModel = catalog.BOWL) -> np.ndarray:
    """bool (N,): the points a bowl explains -- its wall annulus up to the rim, and its
    floor disk below the floor band. A block inside stands higher than the floor band
    inside the annulus, so its points stay out."""
    r = np.hypot(xy[:, 0] - ring.center[0], xy[:, 1] - ring.center[1])
    in_wall = (r > model.inner_radius - MARGIN) & (r < model.inner_radius + model.wall_thickness + MARGIN)
    on_floor = (r <= model.inner_radius) & (h < model.floor_thickness + FLOOR_BAND)
    return (in_wall & (h < ring.z_rim + RIM_BAND)) | on_floor


def ring_region(ring: Ring, model: catalog.BowlModel = catalog.BOWL) -> dict | None:
    """A bowl's region {"center": [x, y, z_rim], "radius": inner radius} from its ring;
    None when the fitted mid-wall radius ("fit_radius") is not the catalog bowl's. The rim
    height and centre are measured, the inner radius is the catalog's."""
    if abs(ring.radius - (model.inner_radius + model.wall_thickness / 2.0)) > model.wall_thickness:
        return None
    return {"center": [float(ring.center[0]), float(ring.center[1]), ring.z_rim], "radius": model.inner_radius,
            "fit_radius": ring.radius}


def bowl_region(points: np.ndarray, heights: np.ndarray, model: catalog.BowlModel = catalog.BOWL) -> dict | None:
    """A bowl's region (ring_region) from the points (N, 3) and heights (N,) of its
    segment; None when no bowl is found in them."""
    rings = find_bowls(points[:, :2], heights, model)
    return ring_region(rings[0], model) if rings else None


def bowl_pose(region: dict, model: catalog.BowlModel = catalog.BOWL) -> tuple[np.ndarray, np.ndarray]:
    """Pose (centre of its bounding cylinder) and extent (m) of the bowl object."""
    x, y, z_rim = region["center"]
    outer = 2.0 * (model.inner_radius + model.wall_thickness)
    return object_pose((x, y, z_rim / 2.0), 0.0), np.array([outer, outer, z_rim])


def inside(region: dict, xy: np.ndarray) -> bool:
    """Whether a point's (x, y) (m; z, if given, is ignored) lies within a bowl region's inner radius."""
    c = region["center"]
    return bool(math.hypot(xy[0] - c[0], xy[1] - c[1]) < region["radius"])

"""Depth back-projection into the base frame, the table plane, and box footprints.

Frames: pixels (u = column, v = row; OpenCV convention, the centre of pixel column i is
u = i), camera optical frame (x right, y down, z forward), base frame (z up, table z = 0).
Units: metres.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import cv2
import numpy as np

from ..types import RGBD
from .errors import PerceptionError


@dataclass(frozen=True)
class FrameGeometry:
    """Per-pixel geometry of one frame.

    depth: (H, W) float32 m, NaN where invalid; valid: (H, W) bool; height: (H, W) float32
    height above the fitted table plane (m), NaN where invalid; plane: (a, b, c) of the
    table plane z = a x + b y + c (base frame); pixel_size: median metric footprint of one
    pixel at the observed depths (m). Base-frame points are computed on demand (`points`)
    because most pixels only ever need their height.
    """

    depth: np.ndarray
    valid: np.ndarray
    height: np.ndarray
    plane: np.ndarray
    pixel_size: float
    rays: "Rays"

    def points(self, mask: np.ndarray) -> np.ndarray:
        """(N, 3) base-frame points (m) of the pixels of a bool (H, W) mask, row-major order."""
        rows, cols = pixels(mask)
        return self.rays.points(self.depth[rows, cols], rows, cols)


def pixels(mask: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(rows, cols) of a bool mask's pixels, row-major (cv2.findNonZero: many times
    faster than np.nonzero on sparse full-size masks)."""
    nz = cv2.findNonZero(np.ascontiguousarray(mask, dtype=bool).view(np.uint8))
    if nz is None:
        return np.zeros(0, np.intp), np.zeros(0, np.intp)
    nz = nz.reshape(-1, 2)
    return nz[:, 1].astype(np.intp), nz[:, 0].astype(np.intp)


@dataclass(frozen=True)
class Rays:
    """Back-projection of one camera: p_base = d * (un[u] R_x + vn[v] R_y + R_z) + t, with
    un, vn the normalised image coordinates of each column and row."""

    un: np.ndarray
    vn: np.ndarray
    R: np.ndarray
    t: np.ndarray

    @classmethod
    def of(cls, K: np.ndarray, T_base_cam: np.ndarray, shape: tuple[int, int]) -> "Rays":
        H, W = shape
        un = ((np.arange(W) - K[0, 2]) / K[0, 0]).astype(np.float32)
        vn = ((np.arange(H) - K[1, 2]) / K[1, 1]).astype(np.float32)
        return cls(un, vn, T_base_cam[:3, :3].astype(np.float32), T_base_cam[:3, 3].astype(np.float32))

    def points(self, d: np.ndarray, rows: np.ndarray, cols: np.ndarray) -> np.ndarray:
        """(N, 3) base-frame points of depths d (N,) at pixels (rows, cols)."""
        dirs = self.un[cols, None] * self.R[:, 0] + self.vn[rows, None] * self.R[:, 1] + self.R[:, 2]
        return d[:, None] * dirs + self.t

    def linear(self, depth: np.ndarray, w: np.ndarray, w0: float) -> np.ndarray:
        """(H, W) value of w . p_base + w0 at every pixel (e.g. the height above a plane),
        without forming the points: it is linear in depth along each ray."""
        wR = np.asarray(w, np.float32) @ self.R
        return depth * (self.un[None, :] * wR[0] + self.vn[:, None] * wR[1] + wR[2]) + float(w @ self.t + w0)


def validate_frame(rgbd: RGBD) -> np.ndarray:
    """Check shapes and dtypes; return the valid-depth mask. Raises PerceptionError."""
    rgb, depth = rgbd.rgb, rgbd.depth
    if depth is None or rgb is None:
        raise PerceptionError("frame has no depth" if depth is None else "frame has no colour image")
    rgb, depth = np.asarray(rgb), np.asarray(depth)
    if rgb.ndim != 3 or rgb.shape[2] != 3 or rgb.dtype != np.uint8:
        raise PerceptionError(f"rgb must be uint8 (H, W, 3), got {rgb.dtype} {rgb.shape}")
    if depth.ndim != 2:
        raise PerceptionError(f"depth must be (H, W), got {depth.shape}")
    if depth.shape != rgb.shape[:2]:
        raise PerceptionError(f"depth {depth.shape} and rgb {rgb.shape[:2]} sizes differ")
    if np.shape(rgbd.K) != (3, 3) or np.shape(rgbd.T_base_cam) != (4, 4):
        raise PerceptionError("K must be 3x3 and T_base_cam 4x4")
    if not (np.all(np.isfinite(rgbd.K)) and np.all(np.isfinite(rgbd.T_base_cam))):
        raise PerceptionError("K or T_base_cam is not finite")
    valid = np.isfinite(depth) & (depth > 0.0)
    if not valid.any():
        raise PerceptionError("depth has no valid pixel (all NaN, zero or negative)")
    return valid


def fit_table_plane(depth: np.ndarray, valid: np.ndarray, rays: Rays, settings: dict[str, float]) -> np.ndarray:
    """Least-squares plane z = a x + b y + c through the points near base z = 0.

    Fitted on every fifth pixel; two passes (the second keeps points within 3 sigma of
    the first fit) so thin objects on the table do not bias it. Verifies the plane agrees
    with calibration (tilt, offset) and raises PerceptionError otherwise. Returns (a, b, c).
    """
    band = settings["inlier_band"]
    sub = np.zeros(valid.shape, bool)
    sub[::5, ::5] = True
    rows, cols = pixels(sub & valid)
    pts = rays.points(depth[rows, cols], rows, cols)
    near = pts[np.abs(pts[:, 2]) < band]
    if len(near) < settings["min_inliers"]:
        raise PerceptionError(f"table plane not visible: {len(near)} sampled points within {band} m of z = 0")
    for _ in range(2):
        A = np.c_[near[:, 0], near[:, 1], np.ones(len(near))]
        coef, *_ = np.linalg.lstsq(A, near[:, 2], rcond=None)
        resid = near[:, 2] - A @ coef
        near = near[np.abs(resid) < max(3.0 * resid.std(), 1e-3)]
    tilt = math.degrees(math.atan(math.hypot(coef[0], coef[1])))
    offset = float(coef @ [near[:, 0].mean(), near[:, 1].mean(), 1.0])
    if tilt > settings["max_tilt_deg"] or abs(offset) > settings["max_offset"]:
        raise PerceptionError(f"table plane tilt {tilt:.1f} deg, offset {offset * 1e3:.1f} mm: check T_base_cam")
    return coef


_last: tuple[RGBD, dict[str, float], FrameGeometry] | None = None


def frame_geometry(rgbd: RGBD, plane_settings: dict[str, float]) -> FrameGeometry:
    """Back-project and fit the table once per frame (cached for the last frame object, so
    the segmenter and the pose fit share the work; frames are immutable by contract)."""
    global _last
    if _last is not None and _last[0] is rgbd and _last[1] is plane_settings:
        return _last[2]
    valid = validate_frame(rgbd)
    K = np.asarray(rgbd.K, dtype=np.float64)
    depth = np.where(valid, rgbd.depth, np.nan).astype(np.float32)
    rays = Rays.of(K, np.asarray(rgbd.T_base_cam, dtype=np.float64), depth.shape)
    plane = fit_table_plane(depth, valid, rays, plane_settings)
    height = rays.linear(depth, np.array([-plane[0], -plane[1], 1.0]), -plane[2])
    pixel = float(np.nanmedian(depth[::8, ::8])) / float(K[0, 0])
    geom = FrameGeometry(depth, valid, height.astype(np.float32), plane, pixel, rays)
    _last = (rgbd, plane_settings, geom)
    return geom


@dataclass(frozen=True)
class Footprint:
    """A box's footprint seen from above: centre (x, y) in m (base frame), yaw (rad) of its
    longer side, size (long, short) in m, top height above the table (m), and how well a
    rectangle explains the top face."""

    center: np.ndarray
    yaw: float
    size: np.ndarray
    top: float
    fill: float  # convex-hull area of the top face over its rectangle's: ~1 for a box, pi/4 for a disc


def principal_yaw(xy: np.ndarray, square: bool) -> float:
    """Yaw (rad) of a point set's long axis: PCA, or for a square face the minimum-area
    rectangle (whose orientation PCA cannot see)."""
    if square:
        return math.radians(cv2.minAreaRect(xy.astype(np.float32))[2])
    v = np.linalg.eigh(np.cov((xy - xy.mean(0)).T))[1][:, 1]  # eigenvector of the largest eigenvalue
    return math.atan2(v[1], v[0])


def fit_footprint(points: np.ndarray, heights: np.ndarray, square: bool, top_band: float = 0.006) -> Footprint:
    """Footprint of one box from its points (N, 3) and heights (N,).

    The top is the median height of the upper band of points (robust to depth noise);
    yaw, centre and size come from the top-face points (side faces, where seen, project
    onto its border), the latter two from trimmed extremes along the box axes.
    """
    top_ref = float(np.percentile(heights, 97))
    top_pts = points[heights > top_ref - top_band]
    top = float(np.median(heights[heights > top_ref - top_band]))
    yaw = principal_yaw(top_pts[:, :2], square)
    c, s = math.cos(yaw), math.sin(yaw)
    axes = np.array([[c, s], [-s, c]])
    local = top_pts[:, :2] @ axes.T
    lo, hi = np.percentile(local, [1.0, 99.0], axis=0)
    center_local = (lo + hi) / 2.0
    size = hi - lo
    if size[1] > size[0]:  # keep yaw on the longer side
        yaw += math.pi / 2.0
        size = size[::-1]
    center = center_local @ axes
    hull = cv2.convexHull(top_pts[:, :2].astype(np.float32))
    (_, _), (w, h), _ = cv2.minAreaRect(hull)
    fill = float(cv2.contourArea(hull)) / max(w * h, 1e-12)
    return Footprint(center=center, yaw=yaw, size=size, top=top, fill=fill)

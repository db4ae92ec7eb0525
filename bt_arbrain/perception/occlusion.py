"""Boxes partly or wholly covered by boxes on top of them (a pyramid under construction).

Two pure inferences on top-down rectangles (base frame xy, metres, yaw in rad):

* completion: a box whose visible top face is shorter than its known face, with a higher
  box covering the missing part, continues under that box. Its far (visible) end is a
  true end, so the full rectangle starts there and runs the known length towards the
  occluder.
* support: a box resting on others must have its centre of mass above the convex hull of
  its contacts. When the visible boxes below do not provide that, something hidden below
  does: the sample points of its footprint outside every visible support are where a
  hidden support may be.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import cv2
import numpy as np

from .separation import rect_distance

#: A face this much (m) shorter than the known length is a fragment.
SHORT_BY = 0.012
#: Tolerance (m) on the fragment's width against the known width.
WIDTH_TOL = 0.007
#: Occluders hide a little beyond their footprint (perspective, their side faces), m.
OCCLUDER_MARGIN = 0.006
#: Least fraction of the completed part that the occluders must cover.
MIN_COVER = 0.8
#: The centre of mass must lie this far (m) inside the contact hull to count as supported.
SUPPORT_MARGIN = 0.003
#: Sample spacing (m) of rectangles.
SAMPLE = 0.004


@dataclass(frozen=True)
class Rect:
    """A top-down rectangle: centre (x, y) m, yaw (rad) of its first side, size (m)."""

    center: np.ndarray
    yaw: float
    size: tuple[float, float]

    def axis(self) -> np.ndarray:
        """Unit vector of the first side."""
        return np.array([math.cos(self.yaw), math.sin(self.yaw)])

    def samples(self) -> np.ndarray:
        """(N, 2) grid points covering the rectangle at SAMPLE spacing."""
        u = np.arange(SAMPLE / 2 - self.size[0] / 2, self.size[0] / 2, SAMPLE)
        v = np.arange(SAMPLE / 2 - self.size[1] / 2, self.size[1] / 2, SAMPLE)
        uu, vv = (g.ravel() for g in np.meshgrid(u, v))
        a = self.axis()
        return self.center + np.outer(uu, a) + np.outer(vv, (-a[1], a[0]))

    def contains(self, pts: np.ndarray, margin: float = 0.0) -> np.ndarray:
        """bool (N,): points within `margin` (m) of the rectangle."""
        return rect_distance(pts, self.center, self.yaw, self.size) < margin


def covered(pts: np.ndarray, rects: list[Rect], margin: float = 0.0) -> np.ndarray:
    """bool (N,): points inside any of the rectangles (grown by margin, m)."""
    out = np.zeros(len(pts), bool)
    for r in rects:
        out |= r.contains(pts, margin)
    return out


def complete_fragment(frag: Rect, face: tuple[float, float], occluders: list[Rect]) -> Rect | None:
    """The full rectangle of known face (long, short, m) of which `frag` is the visible
    part, or None when frag is no fragment or no occluder covers what is missing.

    Each side of frag whose across-extent matches the known width may be the long axis
    (a near-square fragment does not tell which); either direction along it may lead
    under an occluder. The candidate whose hidden part the occluders cover best wins.
    """
    best, best_cover = None, MIN_COVER
    for k in (0, 1):
        along, across = frag.size[k], frag.size[1 - k]
        if along > face[0] - SHORT_BY or abs(across - face[1]) > WIDTH_TOL:
            continue
        yaw = frag.yaw + k * math.pi / 2.0
        axis = np.array([math.cos(yaw), math.sin(yaw)])
        for sign in (1.0, -1.0):
            far_end = frag.center - sign * axis * along / 2.0
            hidden = Rect(far_end + sign * axis * (along + (face[0] - along) / 2.0), yaw, (face[0] - along, face[1]))
            cover = float(covered(hidden.samples(), occluders, OCCLUDER_MARGIN).mean())
            if cover >= best_cover:
                best, best_cover = Rect(far_end + sign * axis * face[0] / 2.0, yaw, face), cover
    return best


def unsupported_part(top: Rect, supports: list[Rect]) -> np.ndarray | None:
    """Sample points (N, 2) of `top`'s footprint outside its visible supports when those
    cannot hold it (centre of mass outside their contact hull); None when they can."""
    pts = top.samples()
    under = covered(pts, supports)
    if under.sum() >= 3:
        hull = cv2.convexHull(pts[under].astype(np.float32))
        inside = cv2.pointPolygonTest(hull, (float(top.center[0]), float(top.center[1])), True)
        if inside > SUPPORT_MARGIN:
            return None
    return pts[~under]

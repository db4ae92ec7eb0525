"""Round objects: a cylinder standing on its end or a sphere, found among the segments of a
box concept's colour whose top is a disc rather than a rectangle (a yellow cylinder is
segmented with the yellow blocks; `pipeline._box_detection` turns it down as no box).

From above, a cylinder shows its flat end: the points of the upper 6 mm band (the top
face) span nearly the whole object. A sphere shows a dome: the upper band is a cap,
about 0.7 of the object's width on a 4 cm sphere (measured in the tabletop scene: 0.026 of
0.037 m, against 0.040 of 0.040 m for a cylinder). The share between them tells which.

Frames: points and poses in the base frame (m); heights above the table.
"""
from __future__ import annotations

from typing import Mapping, NamedTuple

import cv2
import numpy as np

from .. import catalog
from ..types import ObjectDescriptor
from .backprojection import Footprint
from .bowls import inside
from .concepts import ConceptModel
from .segmentation import Segment

#: Fill of its bounding rectangle a round top may have (a disc fills pi/4 = 0.785; boxes
#: fill >= pipeline.MIN_FILL, the upper bound).
ROUND_FILL = (0.68, 0.88)
#: Width (m) of the round objects looked for: a block's size, give or take.
DIAMETER = (0.025, 0.07)
#: A top band narrower than this share of the whole object is a sphere's cap.
CAP_SHARE = 0.85
#: Least points for a fit.
MIN_POINTS = 30
#: The top band (m) fit_footprint takes as the top face.
TOP_BAND = 0.006
#: Least share of its enclosing circle a round top fills (a disc 1, a square 2/pi = 0.64).
MIN_ROUNDNESS = 0.8


class MeasuredTop(NamedTuple):
    """A segment's points (N, 3, base frame, m), their heights above the table (N,) and its
    top face's footprint (fit_footprint, square)."""

    points: np.ndarray
    heights: np.ndarray
    footprint: Footprint


def round_detection(seg: Segment, top: MeasuredTop, bowl_regions: list[dict],
                    concepts: Mapping[str, ConceptModel]) -> ObjectDescriptor | None:
    """A cylinder or a sphere from a segment that is no box, or None. Its pose is the
    centre of its bounding box (resting on the table or a bowl's floor), its extent
    (d, d, height), its state "in_bowl" or "on_table"; attrs carry its colour and top."""
    color = str(seg.attrs.get("color", ""))
    pts, _, fp = top
    if len(pts) < MIN_POINTS:
        return None
    width = float(np.mean(np.percentile(pts[:, :2], 99.0, axis=0) - np.percentile(pts[:, :2], 1.0, axis=0)))
    top_width = float(np.mean(fp.size))
    if not ROUND_FILL[0] <= fp.fill < ROUND_FILL[1] or abs(float(fp.size[0] - fp.size[1])) > 0.25 * top_width \
            or not DIAMETER[0] <= width <= DIAMETER[1]:
        return None
    if not looks_round(top):
        return None  # a box's fragment (a corner cut off, a face half hidden) is no disc
    concept = "sphere" if top_width < CAP_SHARE * width else "cylinder"
    if concept not in concepts or color not in concepts[concept].colors:
        return None
    xy = np.asarray(fp.center, dtype=float)
    in_bowl = any(inside(region, xy) for region in bowl_regions)
    support = catalog.BOWL.floor_thickness if in_bowl else 0.0  # what it rests on: a bowl's floor, or the table
    if concept == "sphere":
        # The silhouette's edge runs into the table: the top, a diameter above the support, is surer.
        height = diameter = max(width, fp.top - support)
    else:
        height, diameter = fp.top - support, top_width
    pose = np.eye(4)
    pose[:3, 3] = (xy[0], xy[1], support + height / 2.0)
    return ObjectDescriptor(id="", concept=concept, pose=pose, extent=np.array([diameter, diameter, height]),
                            state="in_bowl" if in_bowl else "on_table", mask=seg.mask, score=seg.score,
                            attrs={**seg.attrs, "top": fp.top})


def looks_round(top: MeasuredTop) -> bool:
    """Whether the top face (points within TOP_BAND of the footprint's top) is a disc."""
    points, heights, fp = top
    return _roundness(points[heights > fp.top - TOP_BAND][:, :2]) >= MIN_ROUNDNESS


def _roundness(xy: np.ndarray) -> float:
    """Area of the points' convex hull over that of their smallest enclosing circle."""
    if len(xy) < 3:
        return 0.0
    hull = cv2.convexHull(xy.astype(np.float32))
    (_, _), radius = cv2.minEnclosingCircle(hull)
    return float(cv2.contourArea(hull)) / max(np.pi * radius * radius, 1e-12)

"""Concept-conditioned instance segmentation: the Segmenter protocol and its default.

A Segmenter turns one RGB-D frame and a list of concept names into instance masks. The
default, ColorDepthSegmenter, needs nothing but colour and registered depth (so it runs
on a real RGB-D camera): table-plane removal, per-concept HSV colour models from
concepts.yaml, bowls found by their floor and rim (bowls.py), and instance separation of
boxes in a top-down height map (separation.py). Bowls go first and claim their pixels, so
a block of a bowl's colour inside or beside it is segmented apart from it. A learned
segmenter (e.g. SAM 3 prompted with the concept names) implements the same protocol; see
docs/perception.md.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Protocol, Sequence, runtime_checkable

import cv2
import numpy as np

from ..types import RGBD
from .backprojection import FrameGeometry, frame_geometry, pixels
from .bowls import find_bowls, may_hold_bowl, ring_members
from .concepts import ConceptModel, PerceptionConfig, load_config
from .errors import PerceptionError
from .separation import separate
from .states import face_for_height
from .white_balance import balanced, table_gains


@dataclass
class Segment:
    """One instance: mask bool (H, W) in the frame's image, concept name, score in [0, 1],
    attrs (at least {"color": name} for colour-modelled concepts)."""

    mask: np.ndarray
    concept: str
    score: float = 1.0
    attrs: dict[str, Any] = field(default_factory=dict)


@runtime_checkable
class Segmenter(Protocol):
    """segment(rgbd, concepts) -> one Segment per instance of each requested concept.

    Concepts are the names of concepts.yaml; a segmenter raises PerceptionError for a
    name it cannot handle and returns [] when nothing is seen. Region concepts ("board",
    "ink", "pyramid_area") come back as one segment each; every bowl and box as its own,
    with attrs["color"], and a bowl's mask holds its floor and wall only (not a block of
    its colour inside it).
    """

    def segment(self, rgbd: RGBD, concepts: Sequence[str]) -> list[Segment]: ...


def color_mask(hsv: np.ndarray, ranges: np.ndarray) -> np.ndarray:
    """bool (H, W): pixels inside any of the HSV ranges (n, 6); all False for no pixels."""
    out = np.zeros(hsv.shape[:2], np.uint8)
    if out.size == 0:
        return out > 0  # OpenCV refuses an empty image
    for r in ranges:
        out |= cv2.inRange(hsv, r[:3], r[3:])
    return out > 0


_last_hsv: tuple[RGBD, np.ndarray] | None = None


def frame_hsv(rgbd: RGBD, height: np.ndarray | None = None, balance: dict[str, Any] | None = None) -> np.ndarray:
    """The frame's OpenCV HSV image (uint8 (H, W, 3)), white-balanced on the table when
    `balance` (PerceptionConfig.white_balance) and the frame's `height` map (m) are given;
    cached for the last frame object (the segmenter and the hidden-block colour evidence
    share it)."""
    global _last_hsv
    if _last_hsv is None or _last_hsv[0] is not rgbd:
        rgb = np.ascontiguousarray(rgbd.rgb)
        if balance is not None and height is not None:
            rgb = balanced(rgb, table_gains(rgb, height, np.asarray(balance["table_rgb"]), float(balance["max_gain"])))
        _last_hsv = (rgbd, cv2.cvtColor(rgb, cv2.COLOR_RGB2HSV))
    return _last_hsv[1]


def _opened(rows: np.ndarray, cols: np.ndarray, shape: tuple[int, int], kernel: np.ndarray) -> np.ndarray:
    """bool mask (shape) of the pixels (rows, cols) after a morphological opening, which
    drops speckle and anti-aliased edge pixels of other colours; computed in the pixels'
    bounding box (plus a margin), the rest of the frame being empty."""
    pad = kernel.shape[0]
    r0, c0 = max(int(rows.min()) - pad, 0), max(int(cols.min()) - pad, 0)
    r1, c1 = min(int(rows.max()) + pad + 1, shape[0]), min(int(cols.max()) + pad + 1, shape[1])
    sub = np.zeros((r1 - r0, c1 - c0), np.uint8)
    sub[rows - r0, cols - c0] = 1
    out = np.zeros(shape, bool)
    out[r0:r1, c0:c1] = cv2.morphologyEx(sub, cv2.MORPH_OPEN, kernel) > 0
    return out


#: Concept kinds segmented first: their pixels are taken from the boxes' masks.
CLAIMING_KINDS = ("bowl",)
#: A concept's height band covering less than this share of the frame has its colours
#: tested on its pixels alone (see ColorDepthSegmenter.segment).
SPARSE_SHARE = 0.25


class ColorDepthSegmenter:
    """Colour + depth segmentation (the default; no simulator internals)."""

    def __init__(self, config: PerceptionConfig | None = None) -> None:
        self.config = config or load_config()

    def segment(self, rgbd: RGBD, concepts: Sequence[str]) -> list[Segment]:
        models = sorted(self.config.resolve(concepts), key=lambda m: m.kind not in CLAIMING_KINDS)
        geom = frame_geometry(rgbd, self.config.plane)
        hsv = frame_hsv(rgbd, geom.height, self.config.white_balance)
        height = np.nan_to_num(geom.height, nan=-1.0)
        kernel = np.ones((3, 3), np.uint8)
        claimed = np.zeros(height.shape, bool)
        segments: list[Segment] = []
        min_pixels = self.config.segmentation["min_pixels"]
        flat_hsv = hsv.reshape(-1, 1, 3)
        for model in models:
            if model.kind == "round":
                continue  # found among the boxes' segments (pipeline.round_detection)
            # One pass over the frame (invalid pixels are at -1 m, below every band).
            in_band = cv2.inRange(height, model.height[0], model.height[1]) > 0
            if model.kind == "box":
                in_band &= ~claimed
            # The colour test runs on the pixels of the concept's height band only where
            # that is a small part of the frame (objects above the table): ten colours on
            # whole frames cost more than the rest of perception. A band that is mostly
            # table (the marked area's) is tested on the whole frame, which is cheaper then.
            n_band = cv2.countNonZero(in_band.view(np.uint8))
            if n_band < min_pixels:
                continue
            sparse = n_band < SPARSE_SHARE * in_band.size
            if sparse:
                rows, cols = pixels(in_band)
                idx = rows * hsv.shape[1] + cols
                band_hsv = flat_hsv[idx]
            for color, ranges in model.colors.items():
                if sparse:
                    hit = color_mask(band_hsv, ranges)[:, 0]
                    if np.count_nonzero(hit) < min_pixels:
                        continue
                    mask = _opened(rows[hit], cols[hit], height.shape, kernel)
                else:
                    # Opening drops speckle and anti-aliased edge pixels of other colours.
                    mask = cv2.morphologyEx((color_mask(hsv, ranges) & in_band).view(np.uint8), cv2.MORPH_OPEN,
                                            kernel) > 0
                if cv2.countNonZero(mask.view(np.uint8)) < min_pixels:
                    continue
                found = self._instances(mask, geom, height, model, color)
                if model.kind in CLAIMING_KINDS:
                    for f in found:
                        claimed |= f.mask
                segments += found
        return segments

    def _instances(self, mask: np.ndarray, geom: FrameGeometry, height: np.ndarray, model: ConceptModel,
                   color: str) -> list[Segment]:
        """Split one concept colour's mask into instance segments."""
        attrs = {"color": color}
        if model.kind == "bowl":
            return self._bowls(mask, geom, height, model, color)
        if model.kind in ("ink", "board", "area"):
            # Regions are single entities; keep the largest blob (for ink, every blob:
            # residual ink is scattered by nature).
            if model.kind != "ink":
                mask = largest_component(mask)
            return [Segment(mask, model.name, 1.0, attrs)]
        seg = self.config.segmentation
        rows, cols = pixels(mask)
        xy = geom.rays.points(geom.depth[rows, cols], rows, cols)[:, :2]
        h = height[rows, cols]
        cell = max(0.002, 1.2 * geom.pixel_size)
        box = model.model
        face_of = (lambda top: face_for_height(box, top)) if box is not None else None
        labels = separate(xy, h, cell, seg["layer_step"], face_of, seg["min_face_fraction"])
        out: list[Segment] = []
        for k in range(1, int(labels.max(initial=0)) + 1):
            sel = labels == k
            if sel.sum() < seg["min_pixels"]:
                continue
            m = np.zeros(mask.shape, bool)
            m[rows[sel], cols[sel]] = True
            out.append(Segment(m, model.name, 1.0, dict(attrs)))
        return out

    @staticmethod
    def _bowls(mask: np.ndarray, geom: FrameGeometry, height: np.ndarray, model: ConceptModel,
               color: str) -> list[Segment]:
        """One segment per bowl of this colour: the pixels its floor and wall explain; the
        ring found comes along in attrs["ring"] (bowls.Ring), so it is not fitted twice."""
        rows, cols = pixels(mask)
        h = height[rows, cols]
        if not may_hold_bowl(h, geom.pixel_size):  # blocks of a bowl colour, no bowl
            return []
        xy = geom.rays.points(geom.depth[rows, cols], rows, cols)[:, :2]
        out = []
        for ring in find_bowls(xy, h):
            sel = ring_members(xy, h, ring)
            m = np.zeros(mask.shape, bool)
            m[rows[sel], cols[sel]] = True
            out.append(Segment(m, model.name, 1.0, {"color": color, "ring": ring}))
        return out


def largest_component(mask: np.ndarray) -> np.ndarray:
    """bool mask of the largest 8-connected blob of a mask (labelled in its bounding box)."""
    x, y, w, h = cv2.boundingRect(np.ascontiguousarray(mask, dtype=bool).view(np.uint8))
    n, labels, stats, _ = cv2.connectedComponentsWithStats(mask[y:y + h, x:x + w].astype(np.uint8), connectivity=8)
    if n <= 2:
        return mask
    out = np.zeros_like(mask, dtype=bool)
    out[y:y + h, x:x + w] = labels == 1 + int(np.argmax(stats[1:, cv2.CC_STAT_AREA]))
    return out


class GroundTruthSegmenter:
    """Segments from a simulator's segmentation buffer, for tests and ablations only.

    The caller passes the buffer (int (H, W) body ids) and which body id is which concept
    for every frame; perception never reads a simulator itself.
    """

    def __init__(self) -> None:
        self.seg: np.ndarray | None = None
        self.bodies: dict[int, tuple[str, dict[str, Any]]] = {}

    def set_frame(self, seg: np.ndarray, bodies: dict[int, tuple[str, dict[str, Any]]]) -> None:
        """Buffer of body ids for the next frame and {body id: (concept, attrs)}."""
        self.seg, self.bodies = np.asarray(seg), dict(bodies)

    def segment(self, rgbd: RGBD, concepts: Sequence[str]) -> list[Segment]:
        if self.seg is None or self.seg.shape != np.shape(rgbd.depth):
            raise PerceptionError("GroundTruthSegmenter has no segmentation buffer for this frame")
        wanted = set(concepts)
        return [Segment(self.seg == body, concept, 1.0, dict(attrs))
                for body, (concept, attrs) in sorted(self.bodies.items())
                if concept in wanted and (self.seg == body).any()]

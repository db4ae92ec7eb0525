"""Concept-conditioned instance segmentation: the Segmenter protocol and its default.

A Segmenter turns one RGB-D frame and a list of concept names into instance masks. The
default, ColorDepthSegmenter, needs nothing but colour and registered depth (so it runs
on a real RGB-D camera): table-plane removal, per-concept HSV colour models from
concepts.yaml, and instance separation in a top-down height map (separation.py). A
learned segmenter (e.g. SAM 3 prompted with the concept names) implements the same
protocol; see docs/perception.md.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Protocol, Sequence, runtime_checkable

import cv2
import numpy as np

from ..types import RGBD
from .backprojection import FrameGeometry, frame_geometry, pixels
from .concepts import ConceptModel, PerceptionConfig, load_config
from .errors import PerceptionError
from .separation import separate
from .states import face_for_height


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
    "ink", "pyramid_area") come back as one segment each.
    """

    def segment(self, rgbd: RGBD, concepts: Sequence[str]) -> list[Segment]: ...


def color_mask(hsv: np.ndarray, ranges: np.ndarray) -> np.ndarray:
    """bool (H, W): pixels inside any of the HSV ranges (n, 6)."""
    out = np.zeros(hsv.shape[:2], np.uint8)
    for r in ranges:
        out |= cv2.inRange(hsv, r[:3], r[3:])
    return out > 0


class ColorDepthSegmenter:
    """Colour + depth segmentation (the default; no simulator internals)."""

    def __init__(self, config: PerceptionConfig | None = None) -> None:
        self.config = config or load_config()

    def segment(self, rgbd: RGBD, concepts: Sequence[str]) -> list[Segment]:
        models = self.config.resolve(concepts)
        geom = frame_geometry(rgbd, self.config.plane)
        hsv = cv2.cvtColor(np.ascontiguousarray(rgbd.rgb), cv2.COLOR_RGB2HSV)
        height = np.nan_to_num(geom.height, nan=-1.0)
        kernel = np.ones((3, 3), np.uint8)
        segments: list[Segment] = []
        for model in models:
            in_band = geom.valid & (height > model.height[0]) & (height < model.height[1])
            for color, ranges in model.colors.items():
                mask = color_mask(hsv, ranges) & in_band
                # Opening drops speckle and anti-aliased edge pixels of other colours.
                mask = cv2.morphologyEx(mask.astype(np.uint8), cv2.MORPH_OPEN, kernel) > 0
                if cv2.countNonZero(mask.view(np.uint8)) < self.config.segmentation["min_pixels"]:
                    continue
                segments += self._instances(mask, geom, height, model, color)
        return segments

    def _instances(self, mask: np.ndarray, geom: FrameGeometry, height: np.ndarray, model: ConceptModel,
                   color: str) -> list[Segment]:
        """Split one concept colour's mask into instance segments."""
        attrs = {"color": color}
        if model.kind in ("ink", "board", "area", "bowl"):
            # Regions and the bowl are single entities; keep the largest blob (plus, for
            # ink, every blob: residual ink is scattered by nature).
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

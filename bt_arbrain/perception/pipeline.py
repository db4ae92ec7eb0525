"""perceive(): S_t = Phi(O_t, q_t) -- segments -> 3-D geometry -> states -> ids -> relations."""
from __future__ import annotations

from typing import Sequence

import cv2
import numpy as np

from .. import catalog
from ..types import RGBD, ObjectDescriptor, RobotState, SceneState
from .backprojection import FrameGeometry, fit_footprint, frame_geometry
from .board import board_region, looks_like_board
from .bowls import Ring, bowl_pose, bowl_region, ring_region
from .concepts import ConceptModel, PerceptionConfig, load_config
from .occlusion import SHORT_BY
from .placement import FrameView, Surfaces, complete_covered, place_boxes
from .regions import pyramid_area_region
from .relations import infer_relations, support_of
from .rounds import MeasuredTop, looks_round, round_detection
from .segmentation import ColorDepthSegmenter, Segment, Segmenter, frame_hsv, largest_component
from .states import block_state, face_for_height
from .table_level import leveled
from .tracking import assign_ids

#: Least top-face fill of its rectangle for a box (a disc fills pi/4 = 0.79).
MIN_FILL = 0.88
#: A square top this full that is no disc (rounds.looks_round) is a block too: colour noise
#: in dim light leaves a block's top ragged (0.87, tabletop seed 8 under the combined fault).
NOISY_FILL = 0.8

_DEFAULT_SEGMENTER: ColorDepthSegmenter | None = None


def _segmenter(config: PerceptionConfig) -> Segmenter:
    global _DEFAULT_SEGMENTER
    if _DEFAULT_SEGMENTER is None or _DEFAULT_SEGMENTER.config is not config:
        _DEFAULT_SEGMENTER = ColorDepthSegmenter(config)
    return _DEFAULT_SEGMENTER


def _measured_top(seg: Segment, model: ConceptModel, geom: FrameGeometry) -> MeasuredTop | None:
    """The segment's points and its top face's footprint, measured once for the box test and
    the round one (None: too few points)."""
    sel = seg.mask & geom.valid
    if cv2.countNonZero(sel.view(np.uint8)) < 10:
        return None
    pts, hgt = geom.points(sel), geom.height[sel]
    return MeasuredTop(pts, hgt, fit_footprint(pts, hgt, square=model.symmetry == 4))


def _box_detection(seg: Segment, model: ConceptModel, top: MeasuredTop) -> ObjectDescriptor | None:
    """A box with its footprint measured; orientation and state are decided later, once
    every box's top is known (supports)."""
    box = model.model
    pts, hgt, fp = top
    if fp.fill < MIN_FILL and not (model.symmetry == 4 and fp.fill >= NOISY_FILL and not looks_round(top)):
        return None  # a cylinder or a sphere of a block's colour, not a box
    if fp.size[0] < face_for_height(box, fp.top)[0] - SHORT_BY:
        # A fragment (the rest is covered) may be near square: PCA cannot see its axes.
        fp = fit_footprint(pts, hgt, square=True)
    pose = np.eye(4)
    pose[:3, 3] = (fp.center[0], fp.center[1], fp.top)
    return ObjectDescriptor(id="", concept=model.name, pose=pose, extent=box.extent.copy(), mask=seg.mask,
                            score=seg.score, attrs={**seg.attrs, "top": fp.top, "face": fp.size, "yaw": fp.yaw})


def _bowl(seg: Segment, model: ConceptModel, geom: FrameGeometry) -> ObjectDescriptor | None:
    """A bowl object from its segment, its region (rim circle) in attrs["region"]: from the
    ring the default segmenter found, else fitted to the segment (another segmenter's)."""
    attrs = dict(seg.attrs)
    ring = attrs.pop("ring", None)
    if isinstance(ring, Ring):
        region = ring_region(ring)
    else:
        sel = seg.mask & geom.valid
        region = bowl_region(geom.points(sel), geom.height[sel])
    if region is None:
        return None
    pose, extent = bowl_pose(region)
    return ObjectDescriptor("", model.name, pose, extent, "on_table", seg.mask, seg.score, {**attrs, "region": region})


def perceive(rgbd: RGBD, robot_state: RobotState | None = None, concepts: Sequence[str] | None = None,
             previous: SceneState | None = None, segmenter: Segmenter | None = None,
             config: PerceptionConfig | None = None) -> SceneState:
    """Phi(O_t, q_t): the scene state of one RGB-D frame.

    rgbd: a registered frame (depth m, K, T_base_cam); robot_state: q_t (held objects are
    decided from its gripper and end-effector pose); concepts: names from concepts.yaml
    (None = all); previous: the last SceneState, whose ids are kept (and with them the
    identities of blocks covered since); segmenter: defaults to ColorDepthSegmenter.
    Raises PerceptionError (a ValueError) on bad input; an empty table gives a SceneState
    without objects.
    """
    config = config or load_config()
    # The table is z = 0: refine the calibrated camera pose on it before anything is measured.
    rgbd = leveled(rgbd, config.plane)
    models = config.resolve(concepts)
    geom = frame_geometry(rgbd, config.plane)
    seg = segmenter or _segmenter(config)
    segments = seg.segment(rgbd, [m.name for m in models])
    by_kind: dict[str, list[tuple[Segment, ConceptModel]]] = {}
    for s in segments:
        model = config.concepts[s.concept]
        by_kind.setdefault(model.kind, []).append((s, model))
    prev_regions = previous.regions if previous else {}
    regions: dict[str, dict] = {}
    detections: list[ObjectDescriptor] = []

    bowls = [b for s, m in by_kind.get("bowl", []) if (b := _bowl(s, m, geom)) is not None]
    detections += bowls
    for s, model in by_kind.get("area", [])[:1]:
        region = pyramid_area_region(geom.points(s.mask & geom.valid))
        if region is not None:
            regions["pyramid_area"] = region
    board_top = None
    for s, model in by_kind.get("board", [])[:1]:
        ink = np.zeros_like(s.mask)
        for i, _ in by_kind.get("ink", []):
            ink |= i.mask
        surface = largest_component(s.mask | ink) & geom.valid
        if surface.sum() < 100 or not looks_like_board(geom.points(surface)):
            continue
        region = board_region(geom.points(surface), ink[surface], prev_regions.get("board"))
        regions["board"] = region
        board_top = float(region["pose"][2, 3])
        pose = region["pose"].copy()
        pose[2, 3] -= catalog.BOARD.size[2] / 2.0
        detections.append(ObjectDescriptor("", model.name, pose, np.array(catalog.BOARD.size), "on_table", surface,
                                           s.score, dict(s.attrs)))

    bowl_regions = [b.attrs["region"] for b in bowls]
    boxes: list[ObjectDescriptor] = []
    rounds: list[ObjectDescriptor] = []  # cylinders and spheres: no box, and no part of the box placement
    for s, model in by_kind.get("box", []):
        if (top := _measured_top(s, model, geom)) is None:
            continue
        if (d := _box_detection(s, model, top)) is not None:
            boxes.append(d)
        elif model.symmetry == 4 and (r := round_detection(s, top, bowl_regions, config.concepts)) is not None:
            rounds.append(r)  # a disc is looked for only among square-topped boxes' colours (blocks)
    # What the objects found hold; the rest (a box's fragments too small to be one) is
    # evidence for what they hide.
    claimed = np.zeros(geom.valid.shape, bool)
    for d in detections + boxes + rounds:
        claimed |= d.mask
    complete_covered(boxes, config.concepts)
    boxes = place_boxes(boxes, config.concepts, Surfaces(board_top, bowl_regions),
                        FrameView(geom, frame_hsv(rgbd, geom.height, config.white_balance), claimed))
    ee = robot_state.ee_pose[:3, 3] if robot_state is not None else None
    width = robot_state.gripper_width if robot_state is not None else None
    for b in boxes:
        if b.concept == "block":
            b.state = block_state(b.position, b.attrs.get("support_height"), bowl_regions, ee, width,
                                  catalog.BLOCK.size[0])
    detections += boxes + rounds

    objects = assign_ids(detections, config.concepts, previous.objects if previous else {}, rgbd)
    for obj in objects.values():
        # A bowl carried over hidden (the arm above it) keeps its last region.
        region = obj.attrs.pop("region", None) if obj.concept == "bowl" else None
        if region is not None or (obj.concept == "bowl" and obj.id in prev_regions):
            regions[obj.id] = region if region is not None else prev_regions[obj.id]
    bowl_by_id = {o.id: regions[o.id] for o in objects.values() if o.concept == "bowl" and o.id in regions}
    relations = infer_relations(objects, bowl_by_id)
    for obj in objects.values():
        if obj.concept == "block" or obj.concept == "brick":
            obj.attrs["support"] = support_of(obj, objects, relations, bowl_by_id)
    return SceneState(objects=objects, relations=relations, robot=robot_state, regions=regions, stamp=rgbd.stamp)

"""perceive(): S_t = Phi(O_t, q_t) -- segments -> 3-D geometry -> states -> ids -> relations."""
from __future__ import annotations

from typing import Sequence

import cv2
import numpy as np

from .. import catalog
from ..geometry import object_pose
from ..types import RGBD, ObjectDescriptor, RobotState, SceneState
from .backprojection import FrameGeometry, fit_footprint, frame_geometry, pixels
from .board import board_region, looks_like_board
from .hidden import fit_hidden_box
from .occlusion import SHORT_BY, Rect, complete_fragment, unsupported_part
from .concepts import ConceptModel, PerceptionConfig, load_config
from .regions import bowl_pose, bowl_region, pyramid_area_region
from .relations import infer_relations, overlap_fraction, vertical_span
from .segmentation import ColorDepthSegmenter, Segment, Segmenter, largest_component
from .states import block_state, box_rotation, brick_state, classify_box, face_for_height
from .tracking import assign_ids

#: Height band (m) of the points that show a hidden box's top (about the layer step).
HIDDEN_BAND = 0.006
#: Least top-face fill of its rectangle for a box (a disc fills pi/4 = 0.79).
MIN_FILL = 0.88
#: Tops closer than this (m) are one layer (less than a brick's 3 cm thickness).
SAME_LAYER = 0.01
#: Table points (a few pixels) tolerated inside a box inferred hidden.
MAX_TABLE_SEEN = 10

_DEFAULT_SEGMENTER: ColorDepthSegmenter | None = None


def _segmenter(config: PerceptionConfig) -> Segmenter:
    global _DEFAULT_SEGMENTER
    if _DEFAULT_SEGMENTER is None or _DEFAULT_SEGMENTER.config is not config:
        _DEFAULT_SEGMENTER = ColorDepthSegmenter(config)
    return _DEFAULT_SEGMENTER


def _box_detection(seg: Segment, model: ConceptModel, geom: FrameGeometry) -> ObjectDescriptor | None:
    """A box with its footprint measured; orientation and state are decided later, once
    every box's top is known (supports)."""
    sel = seg.mask & geom.valid
    if cv2.countNonZero(sel.view(np.uint8)) < 10:
        return None
    box = model.model
    pts, hgt = geom.points(sel), geom.height[sel]
    fp = fit_footprint(pts, hgt, square=model.symmetry == 4)
    if fp.fill < MIN_FILL:  # a cylinder or a sphere of a block's colour, not a box
        return None
    if fp.size[0] < face_for_height(box, fp.top)[0] - SHORT_BY:
        # A fragment (the rest is covered) may be near square: PCA cannot see its axes.
        fp = fit_footprint(pts, hgt, square=True)
    pose = np.eye(4)
    pose[:3, 3] = (fp.center[0], fp.center[1], fp.top)
    return ObjectDescriptor(id="", concept=model.name, pose=pose, extent=box.extent.copy(), mask=seg.mask,
                            score=seg.score, attrs={**seg.attrs, "top": fp.top, "face": fp.size, "yaw": fp.yaw})


def _rect(obj: ObjectDescriptor) -> Rect:
    """The measured top face of a box, seen from above (base xy, m)."""
    return Rect(obj.pose[:2, 3].copy(), float(obj.attrs["yaw"]), tuple(obj.attrs["face"]))


def _complete_covered(boxes: list[ObjectDescriptor], models: dict[str, ConceptModel]) -> None:
    """Extend, in place, the top faces of boxes partly covered by higher boxes to their
    known size (occlusion.complete_fragment). Highest first, so an occluder that is
    itself covered (a level-1 brick under the top one) is complete when used."""
    done: list[ObjectDescriptor] = []
    for obj in sorted(boxes, key=lambda o: -o.attrs["top"]):
        occluders = [_rect(o) for o in done if o.attrs["top"] > obj.attrs["top"] + SAME_LAYER]
        face = face_for_height(models[obj.concept].model, obj.attrs["top"])
        full = complete_fragment(_rect(obj), face, occluders) if occluders else None
        if full is not None:
            obj.pose[:2, 3] = full.center
            obj.attrs.update(yaw=full.yaw, face=np.array(full.size), completed=True)
        done.append(obj)


def _view_around(obj: ObjectDescriptor, geom: FrameGeometry, claimed: np.ndarray, level: float,
                 reach: float = 0.04) -> tuple[np.ndarray, np.ndarray]:
    """xy (m) of the unclaimed points at height `level` (m, +- the layer step) and of the
    table points, within `reach` (m) of a box's image mask: the evidence for what it hides."""
    x, y, w, h = cv2.boundingRect(obj.mask.view(np.uint8))
    m = int(reach / geom.pixel_size)
    r0, c0 = max(y - m, 0), max(x - m, 0)
    win = np.s_[r0:y + h + m, c0:x + w + m]
    hgt, ok = geom.height[win], geom.valid[win]
    out = []
    for sel in (ok & ~claimed[win] & (np.abs(hgt - level) < HIDDEN_BAND), ok & (hgt < HIDDEN_BAND)):
        rows, cols = pixels(sel)
        rows, cols = rows + r0, cols + c0
        out.append(geom.rays.points(geom.depth[rows, cols], rows, cols)[:, :2])
    return out[0], out[1]


def _inferred(obj: ObjectDescriptor, xy: np.ndarray, yaw: float, z_table: float, top: float,
              thickness: float) -> ObjectDescriptor:
    """A flat copy of obj's model, inferred hidden with its top at `top` (m above the
    table), flagged attrs["inferred"] and scored half as sure."""
    pose = object_pose((xy[0], xy[1], z_table + top - thickness / 2.0), yaw)
    state = "flat" if top < thickness + SAME_LAYER else "stacked"
    return ObjectDescriptor("", obj.concept, pose, obj.extent.copy(), state, None, 0.5 * obj.score,
                            {**obj.attrs, "inferred": True, "top": top, "yaw": yaw})


def _hidden_stack(obj: ObjectDescriptor, support: float, thickness: float, z_table: float,
                  geom: FrameGeometry, claimed: np.ndarray) -> list[ObjectDescriptor]:
    """Boxes inferred under a box that rests on a stack of its own kind it hides: flat
    copies of its model. The one just below is fitted to what sticks out around the top
    box (hidden.py); lower ones are put under it."""
    n = int(round(support / thickness))
    frag, free = _view_around(obj, geom, claimed, support)
    face = tuple(sorted(obj.extent[:2], reverse=True))
    xy, yaw = fit_hidden_box(obj.pose[:2, 3], obj.attrs["yaw"], face, frag, free)
    return [_inferred(obj, xy, yaw, z_table, (k + 1) * thickness, thickness) for k in range(n)]


def _hidden_support(obj: ObjectDescriptor, support: float, peers: list[ObjectDescriptor],
                    placed: list[ObjectDescriptor], z_table: float, geom: FrameGeometry,
                    claimed: np.ndarray) -> ObjectDescriptor | None:
    """The box hidden under `obj` when the visible boxes at its support height cannot
    hold it (its centre of mass is outside their contacts), else None.

    Boxes of obj's layer (`peers`) within two box lengths that lack support too rest on
    the same hidden box (a pyramid's middle brick under both level-1 bricks): it fills
    the middle of their unsupported parts, at obj's yaw. Nothing is inferred where the
    table is seen inside that rectangle."""
    supports = [_rect(p) for p in placed if abs(p.attrs["top"] - support) < SAME_LAYER]
    if unsupported_part(_rect(obj), supports) is None:
        return None
    near = [p for p in peers if np.linalg.norm(p.pose[:2, 3] - obj.pose[:2, 3]) < 2 * obj.extent[0]]
    parts = [part for p in near if (part := unsupported_part(_rect(p), supports)) is not None]
    face = tuple(sorted(obj.extent[:2], reverse=True))
    guess = Rect(np.concatenate(parts).mean(0), float(obj.attrs["yaw"]), face)
    _, table = _view_around(obj, geom, claimed, support)
    if guess.contains(table, -HIDDEN_BAND).sum() > MAX_TABLE_SEEN:
        return None
    return _inferred(obj, guess.center, guess.yaw, z_table, support, obj.extent[2])


def _place_boxes(boxes: list[ObjectDescriptor], models: dict[str, ConceptModel], base_supports: list[float],
                 geom: FrameGeometry) -> list[ObjectDescriptor]:
    """Decide each box's orientation and support, lowest first, so a box's candidate
    supports are the table, the board, the tops of the boxes below it and -- for a box
    on a stack of its own kind that it hides completely -- the stack's height. Returns
    the boxes plus the inferred hidden ones."""
    placed: list[ObjectDescriptor] = []
    claimed = np.zeros(geom.valid.shape, bool)
    for obj in boxes:
        claimed |= obj.mask
    for obj in sorted(boxes, key=lambda o: o.attrs["top"]):
        model = models[obj.concept].model
        top = obj.attrs["top"]
        # The measured top face as a thin box: what lies below it overlaps its footprint.
        probe = ObjectDescriptor("", obj.concept, object_pose(obj.pose[:3, 3], obj.attrs["yaw"]),
                                 np.array([*obj.attrs["face"], 0.01]))
        below = [vertical_span(p)[1] for p in placed if vertical_span(p)[1] < top - 0.01
                 and overlap_fraction(probe, p) > 0.1]
        stack = [] if below else [k * model.size[2] for k in (1, 2)]
        st = classify_box(model, top, np.asarray(obj.attrs["face"]), base_supports + below + stack)
        x, y = obj.pose[:2, 3]
        # Heights are above the fitted table plane; the pose is in the base frame.
        z_table = geom.plane @ (x, y, 1.0)
        obj.pose[:3, :3] = box_rotation(st.orientation, obj.attrs["yaw"])
        obj.pose[2, 3] = z_table + top - st.orientation.thickness / 2.0
        obj.attrs.update(orientation=st.orientation.name, support=st.support)
        obj.state = brick_state(st) if obj.concept == "brick" else st.orientation.name
        if st.support in stack:
            placed += _hidden_stack(obj, st.support, model.size[2], z_table, geom, claimed)
        elif obj.state == "stacked":
            peers = [b for b in boxes if b.concept == obj.concept and abs(b.attrs["top"] - top) < SAME_LAYER]
            hidden = _hidden_support(obj, st.support, peers, placed, z_table, geom, claimed)
            placed += [hidden] if hidden is not None else []
        placed.append(obj)
    return placed


def perceive(rgbd: RGBD, robot_state: RobotState | None = None, concepts: Sequence[str] | None = None,
             previous: SceneState | None = None, segmenter: Segmenter | None = None,
             config: PerceptionConfig | None = None) -> SceneState:
    """Phi(O_t, q_t): the scene state of one RGB-D frame.

    rgbd: a registered frame (depth m, K, T_base_cam); robot_state: q_t (held objects are
    decided from its gripper and end-effector pose); concepts: names from concepts.yaml
    (None = all); previous: the last SceneState, whose ids are kept; segmenter: defaults
    to ColorDepthSegmenter. Raises PerceptionError (a ValueError) on bad input; an empty
    table gives a SceneState without objects.
    """
    config = config or load_config()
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

    for s, model in by_kind.get("bowl", [])[:1]:
        sel = s.mask & geom.valid
        region = bowl_region(geom.points(sel), geom.height[sel])
        if region is not None:
            regions["bowl"] = region
            pose, extent = bowl_pose(region)
            detections.append(ObjectDescriptor("", model.name, pose, extent, "on_table", s.mask, s.score, dict(s.attrs)))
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

    boxes = [d for s, m in by_kind.get("box", []) if (d := _box_detection(s, m, geom)) is not None]
    supports = [0.0] + ([board_top] if board_top is not None else [])
    if "bowl" in regions:
        supports.append(catalog.BOWL.floor_thickness)
    _complete_covered(boxes, config.concepts)
    boxes = _place_boxes(boxes, config.concepts, supports, geom)
    ee = robot_state.ee_pose[:3, 3] if robot_state is not None else None
    width = robot_state.gripper_width if robot_state is not None else None
    for b in boxes:
        if b.concept == "block":
            b.state = block_state(b.position, regions.get("bowl"), ee, width, catalog.BLOCK.size[0])
    detections += boxes

    templates = {m.name: m.id_template for m in config.concepts.values()}
    objects = assign_ids(detections, templates, previous.objects if previous else {}, rgbd)
    relations = infer_relations(objects, regions.get("bowl"))
    return SceneState(objects=objects, relations=relations, robot=robot_state, regions=regions, stamp=rgbd.stamp)


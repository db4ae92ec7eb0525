"""Where each box rests: its support, orientation and state, and the boxes it hides.

Boxes are placed lowest first, so a box's candidate supports are the surfaces under it
(the table, the board, the floor of a bowl it stands in), the tops of the boxes already
placed whose footprints lie under it, and -- for a box on a stack of its own kind that it
hides completely (a tower of blocks seen from straight above, a brick on a brick) -- that
stack's height: the number of hidden levels is what the top's height leaves between it and
the highest visible support. Hidden boxes are reported as inferred (attrs["inferred"]),
their colour from the side faces that perspective shows (hidden.side_color) or, for a
one-colour concept, the concept's; else UNKNOWN_COLOR, for tracking to resolve from the
previous scene. A box whose top is far from every candidate (held in the air) rests on
nothing and hides nothing.

Base frame (x, y m), heights in m above the fitted table plane.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

import cv2
import numpy as np

from .. import catalog
from ..geometry import object_pose
from ..types import UNKNOWN_COLOR, ObjectDescriptor
from .backprojection import FrameGeometry, pixels
from .bowls import inside
from .concepts import ConceptModel
from .hidden import fit_hidden_box, side_color
from .occlusion import Rect, complete_fragment, unsupported_part
from .relations import overlap_fraction, vertical_span
from .states import SUPPORT_MIN, box_rotation, brick_state, classify_box, face_for_height

#: Height band (m) of the points that show a hidden box's top (about the layer step).
HIDDEN_BAND = 0.006
#: The fragments of a hidden box's top face lie this close (m) to its height: a wider
#: band would take in the box's own side faces, which stand on its border (they are
#: vertical) and, where a tall tower hides the table behind it in perspective, pull the
#: fit towards them. Seen from 1.1 m, 3 mm of a side face 30 cm off the camera's axis
#: spans less than a pixel.
TOP_BAND = 0.003
#: Tops closer than this (m) are one layer (less than a brick's 3 cm thickness).
SAME_LAYER = 0.01
#: Table points (a few pixels) tolerated inside a box inferred hidden.
MAX_TABLE_SEEN = 10
#: A box whose bottom is further than this (m) from every candidate support rests on none.
SUPPORT_GATE = 0.008


@dataclass(frozen=True)
class Surfaces:
    """What boxes may stand on besides other boxes: the table (0), the board's top (m, or
    None; anywhere, as before bowls came) and the bowls' regions (a bowl's floor holds
    only what stands inside it)."""

    board_top: float | None
    bowls: Sequence[dict]

    def under(self, xy: np.ndarray) -> list[float]:
        """Support heights (m) of the surfaces at (x, y)."""
        out = [0.0] + ([self.board_top] if self.board_top is not None else [])
        return out + [catalog.BOWL.floor_thickness for b in self.bowls if inside(b, xy)][:1]


@dataclass(frozen=True)
class FrameView:
    """What the hidden-box inferences read of the frame: its geometry, its HSV image and
    `claimed`, bool (H, W): the pixels some segment holds."""

    geom: FrameGeometry
    hsv: np.ndarray
    claimed: np.ndarray


def rect_of(obj: ObjectDescriptor) -> Rect:
    """The measured top face of a box, seen from above (base xy, m)."""
    return Rect(obj.pose[:2, 3].copy(), float(obj.attrs["yaw"]), tuple(obj.attrs["face"]))


def complete_covered(boxes: list[ObjectDescriptor], models: dict[str, ConceptModel]) -> None:
    """Extend, in place, the top faces of boxes partly covered by higher boxes to their
    known size (occlusion.complete_fragment). Highest first, so an occluder that is
    itself covered (a level-1 brick under the top one) is complete when used."""
    done: list[ObjectDescriptor] = []
    for obj in sorted(boxes, key=lambda o: -o.attrs["top"]):
        occluders = [rect_of(o) for o in done if o.attrs["top"] > obj.attrs["top"] + SAME_LAYER]
        face = face_for_height(models[obj.concept].model, obj.attrs["top"])
        full = complete_fragment(rect_of(obj), face, occluders) if occluders else None
        if full is not None:
            obj.pose[:2, 3] = full.center
            obj.attrs.update(yaw=full.yaw, face=np.array(full.size), completed=True)
        done.append(obj)


def _window(obj: ObjectDescriptor, geom: FrameGeometry, reach: float) -> tuple[slice, slice]:
    """Image window around a box's mask, grown by `reach` (m)."""
    x, y, w, h = cv2.boundingRect(obj.mask.view(np.uint8))
    m = int(reach / geom.pixel_size)
    return np.s_[max(y - m, 0):y + h + m, max(x - m, 0):x + w + m]


def _view_around(obj: ObjectDescriptor, view: FrameView, level: float, band: float = HIDDEN_BAND,
                 reach: float = 0.04) -> tuple[np.ndarray, np.ndarray]:
    """xy (m) of the unclaimed points at height `level` (m, +- band) and of the table
    points, within `reach` (m) of a box's image mask: the evidence for what it hides."""
    geom = view.geom
    win = _window(obj, geom, reach)
    r0, c0 = win[0].start, win[1].start
    hgt, ok = geom.height[win], geom.valid[win]
    out = []
    for sel in (ok & ~view.claimed[win] & (np.abs(hgt - level) < band), ok & (hgt < HIDDEN_BAND)):
        rows, cols = pixels(sel)
        rows, cols = rows + r0, cols + c0
        out.append(geom.rays.points(geom.depth[rows, cols], rows, cols)[:, :2])
    return out[0], out[1]


def _inferred(obj: ObjectDescriptor, xy: np.ndarray, yaw: float, z_table: float, top: float, thickness: float,
              color: str) -> ObjectDescriptor:
    """A flat copy of obj's model of colour `color`, inferred hidden with its top at `top`
    (m above the table), flagged attrs["inferred"] and scored half as sure."""
    pose = object_pose((xy[0], xy[1], z_table + top - thickness / 2.0), yaw)
    attrs = {**obj.attrs, "inferred": True, "top": top, "yaw": yaw, "color": color, "orientation": "flat",
             "support_height": top - thickness}
    attrs.pop("completed", None)
    state = "stacked" if top - thickness > SUPPORT_MIN else "flat"
    return ObjectDescriptor("", obj.concept, pose, obj.extent.copy(), state, None, 0.5 * obj.score, attrs)


def _hidden_color(obj: ObjectDescriptor, model: ConceptModel, view: FrameView, top: float) -> str:
    """The colour of the box hidden under `obj` with its top at `top` (m): the concept's
    only colour, else what its side faces show, else UNKNOWN_COLOR."""
    if len(model.colors) == 1:
        return next(iter(model.colors))
    win = _window(obj, view.geom, 0.02)
    # The top box's own mask may hold the side faces below it (a tower of one colour).
    free = ~view.claimed[win] | obj.mask[win]
    found = side_color(model.colors, view.hsv[win], view.geom, win, free, rect_of(obj),
                       (top - model.model.size[2], top))
    return found or UNKNOWN_COLOR


def _hidden_stack(obj: ObjectDescriptor, model: ConceptModel, base: float, n: int, z_table: float,
                  view: FrameView) -> list[ObjectDescriptor]:
    """The n boxes of obj's kind hidden under it, on a support at height `base` (m): flat
    copies of its model, top down. Each is fitted to what sticks out around the tower at
    its top height (hidden.py), from the pose of the box above it; one showing nothing
    stays under that box."""
    thickness = model.model.size[2]
    face = tuple(sorted(obj.extent[:2], reverse=True))
    xy, yaw = obj.pose[:2, 3], float(obj.attrs["yaw"])
    out = []
    for k in range(n, 0, -1):
        top = base + k * thickness
        frag, free = _view_around(obj, view, top, TOP_BAND)
        xy, yaw = fit_hidden_box(xy, yaw, face, frag, free)
        out.append(_inferred(obj, xy, yaw, z_table, top, thickness, _hidden_color(obj, model, view, top)))
    return out


def _hidden_support(obj: ObjectDescriptor, support: float, peers: list[ObjectDescriptor],
                    placed: list[ObjectDescriptor], z_table: float, view: FrameView) -> ObjectDescriptor | None:
    """The box hidden under `obj` when the visible boxes at its support height cannot
    hold it (its centre of mass is outside their contacts), else None.

    Boxes of obj's layer (`peers`) within two box lengths that lack support too rest on
    the same hidden box (a pyramid's middle brick under both level-1 bricks): it fills
    the middle of their unsupported parts, at obj's yaw. Nothing is inferred where the
    table is seen inside that rectangle."""
    supports = [rect_of(p) for p in placed if abs(p.attrs["top"] - support) < SAME_LAYER]
    if unsupported_part(rect_of(obj), supports) is None:
        return None
    near = [p for p in peers if np.linalg.norm(p.pose[:2, 3] - obj.pose[:2, 3]) < 2 * obj.extent[0]]
    parts = [part for p in near if (part := unsupported_part(rect_of(p), supports)) is not None]
    face = tuple(sorted(obj.extent[:2], reverse=True))
    guess = Rect(np.concatenate(parts).mean(0), float(obj.attrs["yaw"]), face)
    _, table = _view_around(obj, view, support)
    if guess.contains(table, -HIDDEN_BAND).sum() > MAX_TABLE_SEEN:
        return None
    return _inferred(obj, guess.center, guess.yaw, z_table, support, obj.extent[2], str(obj.attrs.get("color", "")))


def _candidates(model: ConceptModel, surfaces: list[float],
                below: list[float]) -> tuple[list[float], dict[float, tuple[float, int]]]:
    """Support heights (m) a box may rest on, and for the hidden-stack ones (base, count):
    n boxes of its kind on the highest visible box below it, or on each surface when no
    box is seen below."""
    step = model.model.size[2]
    bases = [max(below)] if below else surfaces
    stack = {b + n * step: (b, n) for b in bases for n in range(1, model.stack + 1)}
    return surfaces + below + list(stack), stack


def place_boxes(boxes: list[ObjectDescriptor], models: dict[str, ConceptModel], surfaces: Surfaces,
                view: FrameView) -> list[ObjectDescriptor]:
    """Decide each box's orientation, support and state, lowest first; return the boxes
    plus the inferred hidden ones. Sets attrs orientation and support_height (m, None for
    a box resting on nothing seen)."""
    placed: list[ObjectDescriptor] = []
    geom = view.geom
    for obj in sorted(boxes, key=lambda o: o.attrs["top"]):
        model = models[obj.concept]
        top = obj.attrs["top"]
        # The measured top face as a thin box: what lies below it overlaps its footprint.
        probe = ObjectDescriptor("", obj.concept, object_pose(obj.pose[:3, 3], obj.attrs["yaw"]),
                                 np.array([*obj.attrs["face"], 0.01]))
        below = [vertical_span(p)[1] for p in placed if vertical_span(p)[1] < top - 0.01
                 and overlap_fraction(probe, p) > 0.1]
        candidates, stack = _candidates(model, surfaces.under(obj.pose[:2, 3]), below)
        st = classify_box(model.model, top, np.asarray(obj.attrs["face"]), candidates)
        x, y = obj.pose[:2, 3]
        # Heights are above the fitted table plane; the pose is in the base frame.
        z_table = geom.plane @ (x, y, 1.0)
        obj.pose[:3, :3] = box_rotation(st.orientation, obj.attrs["yaw"])
        obj.pose[2, 3] = z_table + top - st.orientation.thickness / 2.0
        resting = abs(top - st.orientation.thickness - st.support) < SUPPORT_GATE
        obj.attrs.update(orientation=st.orientation.name, support_height=st.support if resting else None)
        obj.state = brick_state(st) if obj.concept == "brick" else st.orientation.name
        if resting and st.support in stack:
            base, n = stack[st.support]
            placed += _hidden_stack(obj, model, base, n, z_table, view)
        elif resting and obj.state == "stacked":
            peers = [b for b in boxes if b.concept == obj.concept and abs(b.attrs["top"] - top) < SAME_LAYER]
            hidden = _hidden_support(obj, st.support, peers, placed, z_table, view)
            placed += [hidden] if hidden is not None else []
        placed.append(obj)
    return placed

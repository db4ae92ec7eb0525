"""Landing clear of the neighbours: where a placing descent drifts to, chosen as it starts.

A pyramid row leaves 8 mm between brick ends, and every placed brick carries the errors
of the arm, the camera and the grasp (a few mm and a few degrees each): a brick lowered at
its slot's nominal pose may land with one end on its neighbour's and tip when released.
The plan cannot know where the neighbours ended up (they were placed after it was made);
the latest perceived scene does. So a placing Descend (`clearance` set) keeps the held
object's outline at its landing height at least `clearance` from the outline of every
object beside it (its vertical extent overlapping the held object's), by the smallest
sideways drift of at most FIRST_SHIFT; when no drift clears them all, the one leaving the
least overlap. A landing that stops on something anyway was held off-centre towards it
by more than the outlines show: the next try widens the clearance by ESCALATION and may
drift up to MAX_SHIFT.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Iterable

import numpy as np

from bt_arbrain.geometry import bottom_z, footprint, object_pose, signed_gap, top_z
from bt_arbrain.types import ObjectDescriptor, SceneState

#: The largest sideways drift (m) of a first landing, judged from perceived outlines alone:
#: under camera miscalibration and perception noise a neighbour's outline can be 5-7 mm
#: off, and a drift it does not need moves the brick off its slot (the referee allows
#: 10 mm). After a landing that stopped on something (physical evidence) it may drift up to
#: MAX_SHIFT, inside that tolerance with room for the rest of the placing error.
FIRST_SHIFT = 0.003
MAX_SHIFT = 0.008
#: Grid step of the drifts tried (m).
STEP = 0.001
#: Clearance added per landing that stopped on something (m).
ESCALATION = 0.004
#: An object counts as beside the landing one when its top is this far (m) above the
#: landing object's bottom: lower ones are what it lands on.
SUPPORT_MARGIN = 0.004


@dataclass(frozen=True)
class Drift:
    """A sideways drift (m, base frame) and the smallest gap (m) it leaves to the objects
    beside the landing spot (inf when there are none; negative: still overlapping by that
    much)."""

    dx: float
    dy: float
    gap: float


def beside(objects: Iterable[ObjectDescriptor], bottom: float, top: float) -> list[np.ndarray]:
    """Outlines of the objects whose vertical extent overlaps [bottom + SUPPORT_MARGIN, top]."""
    return [footprint(o.pose, o.extent) for o in objects
            if top_z(o.pose, o.extent) > bottom + SUPPORT_MARGIN and bottom_z(o.pose, o.extent) < top]


def clear_drift(xy: np.ndarray, yaw: float, z: float, extent: np.ndarray, outlines: list[np.ndarray],
                clearance: float, max_shift: float = MAX_SHIFT) -> Drift:
    """The smallest drift of an upright box (centre xy at height z, yaw, extent; m, rad)
    leaving at least `clearance` to every outline; else the one with the widest gap."""

    def gap_at(dx: float, dy: float) -> float:
        own = footprint(object_pose((xy[0] + dx, xy[1] + dy, z), yaw), extent)
        return min(signed_gap(own, o) for o in outlines)

    if not outlines:
        return Drift(0.0, 0.0, float("inf"))
    steps = np.arange(-max_shift, max_shift + STEP / 2, STEP)
    drifts = sorted(((float(np.hypot(dx, dy)), float(dx), float(dy)) for dx in steps for dy in steps
                     if np.hypot(dx, dy) <= max_shift + 1e-9))
    widest = (-np.inf, 0.0, 0.0)
    for _, dx, dy in drifts:  # nearest first: the first that clears is the smallest
        gap = gap_at(dx, dy)
        if gap >= clearance - 1e-6:  # (a drift on the grid lands exactly on it up to rounding)
            return Drift(dx, dy, gap)
        if gap > widest[0] + 1e-9:
            widest = (gap, dx, dy)
    return Drift(widest[1], widest[2], widest[0])


def landing_drift(scene: SceneState | None, held_id: str, hand_xy: np.ndarray, hand_yaw: float, landing_z: float,
                  clearance: float, max_shift: float = MAX_SHIFT) -> Drift:
    """The drift for landing the held object (its perceived extent, lying as the hand
    holds it: its x axis along the hand's yaw) at height landing_z (its centre, m), from
    the scene last perceived; no drift without a scene or a perceived held object."""
    if scene is None or held_id not in scene.objects:
        return Drift(0.0, 0.0, float("inf"))
    extent = np.asarray(scene.objects[held_id].extent, dtype=float)
    half_h = float(extent[2]) / 2.0
    outlines = beside((o for o in scene.objects.values() if o.id != held_id), landing_z - half_h,
                      landing_z + half_h)
    return clear_drift(np.asarray(hand_xy, dtype=float), hand_yaw, landing_z, extent, outlines, clearance,
                       max_shift)

"""Building blocks shared by the family composers: validated actions, chaining, the
approach Move, the pick and place bodies, grasp-yaw symmetry and safe heights.

Poses are [x, y, z, yaw] of the grasp frame in the base frame (m, rad), top-down.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Iterable, Sequence

import numpy as np

from bt_arbrain import skills
from bt_arbrain.catalog import GRIPPER_MAX_WIDTH
from bt_arbrain.control.kinematics import WRIST_MAX, wrist_angle
from bt_arbrain.errors import ArbrainError
from bt_arbrain.geometry import wrap_angle
from bt_arbrain.hand import HandState
from bt_arbrain.skills.descend import LAND_WITHIN
from bt_arbrain.types import AtomicAction, Condition, ObjectDescriptor

Pose = tuple[float, float, float, float]

CLEARANCE = 0.05  # m: held object's bottom above the tallest obstacle while transporting
MIN_SAFE_Z = 0.15  # m: never transport lower than this
GRASP_MIN_Z = 0.012  # m: keep the fingertips off the table
RELEASE_GAP = 0.003  # m: release a brick this far above its resting height


class CompositionError(ArbrainError, ValueError):
    """No candidate can be composed for the grounded task in this scene (one-line reason)."""


def act(kind: str, target: str = "", xi: dict[str, Any] | None = None, kappa: dict[str, Any] | None = None,
        goal: str = "", extra: Sequence[Condition] = (), checked: bool = True) -> AtomicAction:
    """A validated atomic action whose verify lists the skill's conditions plus `extra`
    (checked=False: a bare action for costing only)."""
    action = AtomicAction(kind, target, dict(xi or {}), dict(kappa or {}), [], goal)
    if not checked:
        return action
    skill = skills.get(kind)
    skill.validate(action)
    action.verify = skill.verification(AtomicAction(kind, target, action.xi, action.kappa, list(extra), goal))
    return action


def chain(start: HandState, actions: Iterable[AtomicAction]) -> HandState:
    """The hand state after running `actions` from `start` (Skill.predict)."""
    state = start
    for a in actions:
        state = skills.get(a.kind).predict(state, a)
    return state


def approach(start: HandState, entry: Pose, safe_z: float, target: str = "", goal: str = "",
             checked: bool = True) -> AtomicAction:
    """Move to `entry`; from below safe_z the hand first rises straight up, so it never
    drags what it holds (or its fingers) through a bowl wall or a neighbouring brick."""
    entry = tuple(float(v) for v in entry)  # type: ignore[assignment]
    x, y, z, yaw = start.pose
    if z < safe_z - 1e-3 and math.dist((x, y), entry[:2]) > 1e-3:
        return act("move", target, {"path": [[x, y, safe_z, yaw], list(entry)]}, goal=goal, checked=checked)
    return act("move", target, {"pose": list(entry)}, goal=goal, checked=checked)


def symmetric_yaws(yaw: float, order: int) -> list[float]:
    """The `order` equivalent yaws of a symmetric grasp, each wrapped to [-pi, pi)."""
    return sorted(wrap_angle(yaw + 2.0 * math.pi * k / order) for k in range(order))


def wrist_fits(yaws: Iterable[float], at: Sequence[float]) -> list[float]:
    """The yaws a top-down hand at `at` ([x, y]) can take without driving joint 7 near its
    limit (all of them if none fits). The IK reaches either of a brick's two grasp yaws in
    isolation, but the controller, turning the shortest way from where the hand is, can
    run joint 7 (+-2.9 rad) into its stop for the wrong one."""
    yaws = list(yaws)
    return [y for y in yaws if abs(wrist_angle(at[0], at[1], y)) <= WRIST_MAX] or yaws


def closest_yaw(options: Iterable[float], current: float, at: Sequence[float] | None = None) -> float:
    """The yaw among `options` needing the smallest rotation from `current`; with `at`,
    only among those that fit the wrist there (wrist_fits)."""
    options = wrist_fits(options, at) if at is not None else list(options)
    return min(options, key=lambda y: (abs(wrap_angle(y - current)), y))


def top_z(obj: ObjectDescriptor) -> float:
    """Highest point (m) of an object's oriented box."""
    half = np.abs(obj.pose[:3, :3]) @ (np.asarray(obj.extent) / 2.0)
    return float(obj.pose[2, 3] + half[2])


def safe_height(objects: Iterable[ObjectDescriptor], held_height: float, also: float = 0.0) -> float:
    """Transport height (m) of the grasp frame: a held object of `held_height` clears every
    object (and the height `also`, e.g. a finished pyramid or a bowl rim) by CLEARANCE."""
    tallest = max([also, *(top_z(o) for o in objects)], default=also)
    return max(MIN_SAFE_Z, tallest + held_height + CLEARANCE)


#: How far the Panda's fingertips reach below the grasp frame (m, measured on the URDF's
#: collision shapes), and the gap (m) they keep above whatever the object stands on.
FINGERTIP_DEPTH = 0.0112
SUPPORT_CLEARANCE = 0.008


def grasp_z(obj: ObjectDescriptor) -> float:
    """Grasp-frame height (m) for a top-down grasp: at the object's centre, but high enough
    that the fingertips clear its support (a stacked brick's lower brick, the table)."""
    half = np.abs(obj.pose[:3, :3]) @ (np.asarray(obj.extent) / 2.0)
    bottom = float(obj.pose[2, 3] - half[2])
    return max(float(obj.pose[2, 3]), bottom + FINGERTIP_DEPTH + SUPPORT_CLEARANCE, GRASP_MIN_Z)


#: The palm's reach over a grasp (from the URDF hand): an object whose top is above
#: PALM_Z (m above the table) and whose centre lies within PALM_REACH (m, along the closing
#: axis / across it, the object's half size included) of a grasp point is under the palm.
PALM_Z = 0.05
PALM_REACH = (0.125, 0.08)

#: Opening (m) beyond the object's width the fingers are pre-shaped to for a grasp descent.
PREGRASP_MARGIN = 0.024


def pick_body(obj_id: str, z_grasp: float, width: float, safe_z: float, goal: str = "") -> list[AtomicAction]:
    """Descend -> Close -> Lift at the current xy (the hand is already above the object).
    The descent pre-shapes the fingers to the object's width plus a margin and does not
    stop on contact: touching the object's top is expected."""
    pregrasp = min(GRIPPER_MAX_WIDTH, width + PREGRASP_MARGIN)
    return [
        act("descend", obj_id, {"z": z_grasp}, {"stop_on_contact": False, "pregrasp_width": pregrasp}, goal=goal),
        act("close", obj_id, kappa={"width": width}, goal=goal),
        act("lift", obj_id, {"z": safe_z}, {"width": width}, goal=goal),
    ]


def release_opening(width: float) -> float:
    """How far to open the fingers (m) to let go of an object `width` wide: as far as for
    grasping it (PREGRASP_MARGIN beyond), not fully, so they do not sweep into neighbours."""
    return min(GRIPPER_MAX_WIDTH, width + PREGRASP_MARGIN)


@dataclass(frozen=True)
class Landing:
    """A precise place among neighbours: the held object's centre height where it lands
    (z, m), the clearance (m) kept to the objects beside it, and how far (m) above its
    height the descent may stop before it counts as landed on something."""

    z: float
    clearance: float = 0.005
    within: float = LAND_WITHIN


def place_body(obj_id: str, above: Pose, z_release: float, goal: str, release_xi: dict[str, Any],
               extra: Sequence[Condition] = (), opening: float | None = None,
               landing: Landing | None = None) -> list[AtomicAction]:
    """Move (above the target, rotating to its yaw) -> Descend (stops on contact) -> Release
    (opening the fingers to `opening` m, fully by default), whose verification includes
    `extra` (the goal's condition). With a `landing`, the descent drifts clear of the
    neighbours seen when it starts and must end near its height (else it landed on one)."""
    xi: dict[str, Any] = {"z": z_release}
    landed: list[Condition] = []
    if landing is not None:
        xi.update(clearance=landing.clearance, landing_z=landing.z)
        landed = [Condition("landed_near", {"z": z_release, "within": landing.within})]
    return [
        act("move", obj_id, {"pose": list(above)}, goal=goal),
        act("descend", obj_id, xi, goal=goal, extra=landed),
        act("release", obj_id, release_xi, {"width": opening} if opening is not None else None, goal=goal,
            extra=extra),
    ]

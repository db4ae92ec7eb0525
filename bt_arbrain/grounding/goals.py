"""Goal conventions g = (omega, tau, epsilon, v) shared by every grounder.

One relation per task family:
- "in"      (pick-place):  target = block id, params {"region": "bowl"};
- "at_slot" (pyramid):     target = brick id, or "" to let selection assign the brick,
                           params {"slot": "L1_0", "pose": [x, y, z, yaw], "supports": [...]};
- "clean"   (clean-board): target = "board", params {"tool": "eraser", "min_progress": 0.8,
                           "initial_residual_area": fraction when grounded}.
Goal ids are stable across replans (they key the execution record): "in:<block>:<region>",
"at_slot:<slot>", "clean:<board>".
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Mapping

import numpy as np

from bt_arbrain.catalog import PYRAMID
from bt_arbrain.geometry import yaw_of
from bt_arbrain.types import Condition, GroundedGoal, SceneState

from .base import GroundingError

FAMILY_RELATION = {"pick-place": "in", "pyramid": "at_slot", "clean-board": "clean"}
RELATIONS = tuple(FAMILY_RELATION.values())

#: epsilon per relation: "in" margin inside the region's rim (m); "at_slot" position (m) and
#: yaw (rad, ~15 deg) of the placed brick; "clean" allowed deviation of the wiping force (N).
DEFAULT_TOLERANCE: dict[str, dict[str, float]] = {
    "in": {"margin": 0.01},
    "at_slot": {"pos": 0.01, "yaw": 0.26},
    "clean": {"force": 5.0},
}
DEFAULT_MIN_PROGRESS = 0.9  # the brain aims above the paper's TP > 80 % success bar: its own ink estimate has error
PYRAMID_REGION = "pyramid_area"


@dataclass(frozen=True)
class SlotSpec:
    """One pyramid slot: the brick centre pose [x, y, z, yaw] (base frame, m / rad) and the
    slots it rests on."""

    name: str
    pose: tuple[float, float, float, float]
    supports: tuple[str, ...]


def pyramid_slots(scene: SceneState) -> dict[str, SlotSpec]:
    """Slots of the catalog pyramid in the scene's pyramid area, in precedence order
    (level 0 first). The brick's long axis lies along the area's x axis."""
    area = scene.regions.get(PYRAMID_REGION)
    if area is None or "pose" not in area:
        raise GroundingError(f"no {PYRAMID_REGION!r} region in the scene to build the pyramid on")
    T = np.asarray(area["pose"], dtype=float)
    yaw = yaw_of(T)
    supports = PYRAMID.supports()
    slots = {}
    for name, offset in sorted(PYRAMID.slot_offsets().items(), key=lambda kv: (kv[0][1], kv[0])):
        x, y, z = (T @ np.append(offset, 1.0))[:3]
        slots[name] = SlotSpec(name, (float(x), float(y), float(z), yaw), supports[name])
    return slots


def goal_id(relation: str, target: str, params: Mapping[str, Any]) -> str:
    """The stable id of a goal (see the module docstring)."""
    if relation == "in":
        return f"in:{target}:{params.get('region', '')}"
    if relation == "at_slot":
        return f"at_slot:{params.get('slot', '')}"
    return f"{relation}:{target}"


def verify_condition(relation: str, target: str, params: Mapping[str, Any], tol: Mapping[str, float]) -> Condition:
    """The verification condition v that decides a goal from a refreshed scene."""
    if relation == "in":
        return Condition("in_region", {"object": target, "region": params["region"], "margin": tol["margin"]})
    if relation == "at_slot":
        # object "" means: any brick lying flat within tolerance of the slot pose.
        return Condition("at_slot", {"object": target, "slot": params["slot"], "pose": list(params["pose"]),
                                     "pos_tol": tol["pos"], "yaw_tol": tol["yaw"]})
    return Condition("board_clean", {"region": target, "min_progress": params["min_progress"],
                                     "initial_residual_area": params["initial_residual_area"]})


def make_goal(
    target: str,
    relation: str,
    params: Mapping[str, Any],
    scene: SceneState,
    tolerance: Mapping[str, float] | None = None,
) -> GroundedGoal:
    """A complete goal from its essentials: defaults for tolerance, derived params (slot pose
    and supports from the scene's pyramid area, the board's residual area) and v."""
    if relation not in RELATIONS:
        raise GroundingError(f"unknown relation {relation!r} (known: {', '.join(RELATIONS)})")
    params = dict(params)
    tol = {**DEFAULT_TOLERANCE[relation], **(tolerance or {})}
    if relation == "in":
        params.setdefault("region", "bowl")
    elif relation == "at_slot":
        slot = pyramid_slots(scene).get(str(params.get("slot", "")))
        if slot is None:
            raise GroundingError(f"unknown pyramid slot {params.get('slot')!r} (known: {', '.join(PYRAMID.supports())})")
        params.setdefault("pose", list(slot.pose))
        params.setdefault("supports", list(slot.supports))
    else:
        params.setdefault("tool", "eraser")
        params.setdefault("min_progress", DEFAULT_MIN_PROGRESS)
        params.setdefault("initial_residual_area", float(scene.regions.get(target, {}).get("residual_area", 0.0)))
    try:
        verify = verify_condition(relation, target, params, tol)
    except KeyError as exc:
        raise GroundingError(f"goal {relation}:{target} lacks parameter {exc}") from None
    return GroundedGoal(goal_id(relation, target, params), target, relation, params, tol, verify)

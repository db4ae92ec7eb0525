"""Goal conventions g = (omega, tau, epsilon, v) shared by every grounder.

Relations, their params and the families that compose them:
- "in"      (pick-place, tabletop): target = the object, params {"region": container id};
- "on"      (tabletop):             target = the object, params {"support": object id};
- "at"      (tabletop):             target = the object, params {"place": label, "point": [x, y]},
                                    or a point beside an object {"place", "ref", "direction", "gap"};
- "at_slot" (pyramid):              target = brick id, or "" to let selection assign the brick,
                                    params {"slot": "L1_0", "pose": [x, y, z, yaw], "supports": [...]};
- "clean"   (clean-board):          target = "board", params {"tool": "eraser", "min_progress": 0.8,
                                    "initial_residual_area": fraction when grounded}.
A role left open carries a `Choice` in `goal.choices` (and params["points"] maps the
candidate place labels to their points); `bind_goal` fixes the roles selection chose.

Goal ids are stable across replans (they key the execution record): "in:<object>:<region>",
"on:<object>:<support>", "at:<object>:<place>", "at_slot:<slot>", "clean:<board>"; an open
role shows its candidates ({a|b|c}, or "any of N" with a digest when there are many).
"""
from __future__ import annotations

import hashlib
from dataclasses import dataclass, replace
from typing import Any, Mapping

import numpy as np

from bt_arbrain.catalog import PYRAMID
from bt_arbrain.geometry import yaw_of
from bt_arbrain.types import Choice, Condition, GroundedGoal, SceneState

from .base import GroundingError

#: The relations each task family composes.
FAMILY_RELATIONS: dict[str, tuple[str, ...]] = {
    "pick-place": ("in",), "tabletop": ("in", "on", "at"), "pyramid": ("at_slot",), "clean-board": ("clean",)}
RELATIONS = ("in", "on", "at", "at_slot", "clean")

#: epsilon per relation, the brain's own (the referee keeps its own thresholds): "in" margin
#: inside the region's rim (m); "on" centre offset and height mismatch on the support (m);
#: "at" distance from the place (m); "at_slot" position (m) and yaw (rad, ~15 deg) of the
#: placed brick; "clean" allowed deviation of the wiping force (N).
DEFAULT_TOLERANCE: dict[str, dict[str, float]] = {
    "in": {"margin": 0.01},
    "on": {"xy": 0.02, "z": 0.015},
    "at": {"pos": 0.03},
    "at_slot": {"pos": 0.01, "yaw": 0.26},
    "clean": {"force": 5.0},
}
DEFAULT_MIN_PROGRESS = 0.9  # the brain aims above the paper's TP > 80 % success bar: its own ink estimate has error
PYRAMID_REGION = "pyramid_area"
#: An open role with more candidates than this shows as "any of N" in a goal id.
MAX_LISTED = 4
#: The params entry that holds an open role's value for each relation.
ROLE_PARAM = {"container": "region", "support": "support", "place": "place"}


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


def _role_text(value: str, choice: Choice | None) -> str:
    if choice is None:
        return value
    options = sorted(choice.options)
    if len(options) <= MAX_LISTED:
        text = "{" + "|".join(options) + "}"
    else:
        text = f"any of {len(options)} " + hashlib.sha1("|".join(options).encode()).hexdigest()[:6]
    return text + (f"#{choice.distinct}" if choice.distinct else "") + (f"${choice.var}" if choice.var else "")


def goal_id(relation: str, target: str, params: Mapping[str, Any], choices: Mapping[str, Choice] | None = None) -> str:
    """The stable id of a goal (see the module docstring)."""
    choices = choices or {}
    obj = _role_text(target, choices.get("object"))
    if relation == "in":
        return f"in:{obj}:{_role_text(params.get('region', ''), choices.get('container'))}"
    if relation == "on":
        return f"on:{obj}:{_role_text(params.get('support', ''), choices.get('support'))}"
    if relation == "at":
        return f"at:{obj}:{_role_text(params.get('place', ''), choices.get('place'))}"
    if relation == "at_slot":
        return f"at_slot:{params.get('slot', '')}"
    return f"{relation}:{target}"


def verify_condition(relation: str, target: str, params: Mapping[str, Any], tol: Mapping[str, float]) -> Condition:
    """The verification condition v that decides a (fully bound) goal from a refreshed scene."""
    if relation == "in":
        return Condition("in_region", {"object": target, "region": params["region"], "margin": tol["margin"]})
    if relation == "on":
        return Condition("on_support", {"object": target, "support": params["support"], "xy_tol": tol["xy"],
                                        "z_tol": tol["z"]})
    if relation == "at":
        where: dict[str, Any] = ({"point": [float(v) for v in params["point"]]} if "point" in params else
                                 {"ref": params["ref"], "direction": params["direction"], "gap": float(params["gap"])})
        return Condition("at_place", {"object": target, **where, "tol": tol["pos"], "place": params["place"]})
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
    choices: Mapping[str, Choice] | None = None,
) -> GroundedGoal:
    """A complete goal from its essentials: defaults for tolerance, derived params (slot pose
    and supports from the scene's pyramid area, the board's residual area) and v (left
    None while a role is open: `bind_goal` builds it)."""
    if relation not in RELATIONS:
        raise GroundingError(f"unknown relation {relation!r} (known: {', '.join(RELATIONS)})")
    params = dict(params)
    choices = dict(choices or {})
    tol = {**DEFAULT_TOLERANCE[relation], **(tolerance or {})}
    if relation == "in" and "container" not in choices:
        params.setdefault("region", "bowl")
    elif relation == "at_slot":
        slot = pyramid_slots(scene).get(str(params.get("slot", "")))
        if slot is None:
            known = ", ".join(PYRAMID.supports())
            raise GroundingError(f"unknown pyramid slot {params.get('slot')!r} (known: {known})")
        params.setdefault("pose", list(slot.pose))
        params.setdefault("supports", list(slot.supports))
    elif relation == "clean":
        params.setdefault("tool", "eraser")
        params.setdefault("min_progress", DEFAULT_MIN_PROGRESS)
        params.setdefault("initial_residual_area", float(scene.regions.get(target, {}).get("residual_area", 0.0)))
    verify = None
    if not choices:
        try:
            verify = verify_condition(relation, target, params, tol)
        except KeyError as exc:
            raise GroundingError(f"goal {relation}:{target} lacks parameter {exc}") from None
    return GroundedGoal(goal_id(relation, target, params, choices), target, relation, params, tol, verify, choices)


def bind_goal(goal: GroundedGoal, binding: Mapping[str, str]) -> GroundedGoal:
    """The goal with its open roles fixed to `binding` (role -> chosen id or place label),
    its id kept and its verification condition built; unchanged when nothing is open."""
    if not goal.choices:
        return goal
    missing = sorted(set(goal.choices) - set(binding))
    if missing:
        raise GroundingError(f"goal {goal.id}: no value chosen for {', '.join(missing)}")
    target = binding.get("object", goal.target)
    params = {k: v for k, v in goal.params.items() if k != "points"}
    for role, value in binding.items():
        if role in ROLE_PARAM:
            params[ROLE_PARAM[role]] = value
        if role == "place":
            params.update(dict(goal.params["points"][value]))
    verify = verify_condition(goal.relation, target, params, goal.tolerance)
    return replace(goal, target=target, params=params, verify=verify, choices={})

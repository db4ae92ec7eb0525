"""Scene validation of a grounded task: every reference resolves, every value is sane.

Whatever produced the task (rules or an LLM), it reaches composition only after this
check; a violation raises GroundingError with a one-line reason.
"""
from __future__ import annotations

import math

import numpy as np

from bt_arbrain.catalog import NOT_GRASPABLE
from bt_arbrain.types import GroundedGoal, GroundedTask, SceneState

from .base import GroundingError
from .goals import FAMILY_RELATIONS, goal_id, pyramid_slots

#: How far (m, rad) a stated slot pose may differ from the pyramid area's geometry.
SLOT_POSE_TOL = (0.005, 0.05)


def validate_task(task: GroundedTask, scene: SceneState) -> None:
    """Raise GroundingError unless `task` is consistent with itself and with `scene`."""
    relations = FAMILY_RELATIONS.get(task.family)
    if relations is None:
        raise GroundingError(f"unknown task family {task.family!r} (known: {', '.join(FAMILY_RELATIONS)})")
    if not task.goals:
        raise GroundingError("the task has no goals")
    seen: set[str] = set()
    for goal in task.goals:
        if goal.relation not in relations:
            raise GroundingError(f"goal {goal.id}: relation {goal.relation!r} does not belong to family {task.family}")
        if goal.id.split("#")[0] != goal_id(goal.relation, goal.target, goal.params, goal.choices).split("#")[0]:
            raise GroundingError(f"goal id {goal.id!r} does not match its content")
        if goal.id in seen:
            raise GroundingError(f"goal {goal.id} appears twice")
        seen.add(goal.id)
        for name, value in goal.tolerance.items():
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) or value <= 0:
                raise GroundingError(f"goal {goal.id}: tolerance {name}={value!r} must be a positive number")
        _CHECKS[goal.relation](goal, scene)
    if task.family == "pyramid":
        bricks = [g.target for g in task.goals if g.target]
        if len(bricks) != len(set(bricks)):
            raise GroundingError("one brick is assigned to two pyramid slots")
    if task.family in ("tabletop", "pick-place"):
        check_arrangement(task.goals)


def _object(scene: SceneState, obj_id: str, what: str) -> None:
    if obj_id not in scene.objects:
        raise GroundingError(f"{what} {obj_id!r} is not in the scene")


def _values(goal: GroundedGoal, role: str, constant: str) -> tuple[str, ...]:
    """A role's possible values: its Choice's options, or the constant."""
    choice = goal.choices.get(role)
    return choice.options if choice is not None else (constant,)


def _check_movable(goal: GroundedGoal, scene: SceneState) -> None:
    for obj_id in _values(goal, "object", goal.target):
        _object(scene, obj_id, "object")
        concept = scene.objects[obj_id].concept
        if concept in NOT_GRASPABLE:
            raise GroundingError(f"{obj_id} is a {concept}, not something to carry")


def _check_in(goal: GroundedGoal, scene: SceneState) -> None:
    _check_movable(goal, scene)
    for region in _values(goal, "container", goal.params.get("region", "")):
        if region not in scene.regions or "radius" not in scene.regions[region]:
            raise GroundingError(f"destination region {region!r} is not in the scene")


def _check_on(goal: GroundedGoal, scene: SceneState) -> None:
    _check_movable(goal, scene)
    for support in _values(goal, "support", goal.params.get("support", "")):
        _object(scene, support, "support")
        if scene.objects[support].concept not in ("block", "brick", "bowl"):
            raise GroundingError(f"{support} is a {scene.objects[support].concept}: nothing can rest on it")
        if support == goal.target:
            raise GroundingError(f"{support} cannot be on itself")


def _check_at(goal: GroundedGoal, scene: SceneState) -> None:
    _check_movable(goal, scene)
    points = goal.params.get("points") or {goal.params.get("place", ""): goal.params}
    for label in _values(goal, "place", goal.params.get("place", "")):
        spec = points.get(label, {})
        if "point" in spec:
            continue
        if spec.get("ref") not in scene.objects:
            raise GroundingError(f"place {label!r}: its reference is not in the scene")


def check_arrangement(goals: list[GroundedGoal]) -> None:
    """Goals that no arrangement of the objects can meet at once, refused with the reason:
    one object sent to two places, two objects on one support, a support chain that loops,
    or a distinct group with fewer values than members ("four blocks in two corners")."""
    placed: dict[str, GroundedGoal] = {}
    supports: dict[str, str] = {}
    for goal in goals:
        if goal.target:
            if goal.target in placed:
                raise GroundingError(f"{goal.target} cannot meet both {placed[goal.target].id} and {goal.id}")
            placed[goal.target] = goal
        support = goal.params.get("support") if goal.relation == "on" and "support" not in goal.choices else None
        if support:
            if support in supports and goal.target != supports[support]:
                raise GroundingError(f"{support} can hold one object on top, not "
                                     f"{supports[support] or 'one'} and {goal.target or 'another'}")
            supports[support] = goal.target
    for start in supports.values():  # follow object -> its support: a loop never ends on the table
        below, chain = start, []
        while below in placed and placed[below].relation == "on" and "support" not in placed[below].choices:
            chain.append(below)
            below = placed[below].params["support"]
            if below in chain:
                raise GroundingError(f"{' on '.join([*chain, below])}: a stack cannot loop")
    groups: dict[str, dict[str, tuple[str, ...]]] = {}
    for goal in goals:
        for role, choice in goal.choices.items():
            if choice.distinct:
                member = choice.var or f"{goal.id}.{role}"
                groups.setdefault(choice.distinct, {})[member] = choice.options
    for name, members in groups.items():
        if not _distinct_possible(list(members.values())):
            values = sorted({v for options in members.values() for v in options})
            raise GroundingError(f"{len(members)} choices must all differ (group {name!r}) but only "
                                 f"{len(values)} values are possible: {', '.join(values)}")


def _distinct_possible(options: list[tuple[str, ...]]) -> bool:
    """Whether every member can take a different value (a bipartite matching, by augmenting paths)."""
    match: dict[str, int] = {}

    def assign(i: int, seen: set[str]) -> bool:
        for value in options[i]:
            if value in seen:
                continue
            seen.add(value)
            if value not in match or assign(match[value], seen):
                match[value] = i
                return True
        return False

    return all(assign(i, set()) for i in range(len(options)))


def _check_at_slot(goal: GroundedGoal, scene: SceneState) -> None:
    slots = pyramid_slots(scene)
    slot = slots.get(goal.params.get("slot", ""))
    if slot is None:
        raise GroundingError(f"unknown pyramid slot {goal.params.get('slot')!r}")
    if goal.target:
        _object(scene, goal.target, "brick")
        if scene.objects[goal.target].concept != "brick":
            raise GroundingError(f"{goal.target} is not a brick")
    pose = np.asarray(goal.params.get("pose", ()), dtype=float)
    if pose.shape != (4,) or not np.all(np.isfinite(pose)):
        raise GroundingError(f"slot {slot.name}: pose must be [x, y, z, yaw]")
    if (np.linalg.norm(pose[:3] - slot.pose[:3]) > SLOT_POSE_TOL[0]
            or abs(math.remainder(pose[3] - slot.pose[3], math.pi)) > SLOT_POSE_TOL[1]):
        raise GroundingError(f"slot {slot.name}: pose {pose.round(3).tolist()} disagrees with the pyramid area")
    if tuple(goal.params.get("supports", ())) != slot.supports:
        raise GroundingError(f"slot {slot.name}: supports must be {list(slot.supports)}")
    if not {"pos", "yaw"} <= goal.tolerance.keys():
        raise GroundingError(f"slot {slot.name}: tolerance needs 'pos' (m) and 'yaw' (rad)")


def _check_clean(goal: GroundedGoal, scene: SceneState) -> None:
    if goal.target not in scene.objects and goal.target not in scene.regions:
        raise GroundingError(f"surface {goal.target!r} is not in the scene")
    board = scene.regions.get(goal.target)
    if board is None or "residual" not in board:
        raise GroundingError(f"no residual mask for {goal.target!r} in the scene regions")
    _object(scene, goal.params.get("tool", ""), "cleaning tool")
    progress = goal.params.get("min_progress")
    if isinstance(progress, bool) or not isinstance(progress, (int, float)) or not 0.0 < progress <= 1.0:
        raise GroundingError(f"min_progress={progress!r} must be in (0, 1]")


_CHECKS = {"in": _check_in, "on": _check_on, "at": _check_at, "at_slot": _check_at_slot, "clean": _check_clean}

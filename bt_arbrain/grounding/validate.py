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
from .goals import FAMILY_RELATION, goal_id, pyramid_slots

#: How far (m, rad) a stated slot pose may differ from the pyramid area's geometry.
SLOT_POSE_TOL = (0.005, 0.05)


def validate_task(task: GroundedTask, scene: SceneState) -> None:
    """Raise GroundingError unless `task` is consistent with itself and with `scene`."""
    relation = FAMILY_RELATION.get(task.family)
    if relation is None:
        raise GroundingError(f"unknown task family {task.family!r} (known: {', '.join(FAMILY_RELATION)})")
    if not task.goals:
        raise GroundingError("the task has no goals")
    seen: set[str] = set()
    for goal in task.goals:
        if goal.relation != relation:
            raise GroundingError(f"goal {goal.id}: relation {goal.relation!r} does not belong to family {task.family}")
        if goal.id != goal_id(goal.relation, goal.target, goal.params):
            raise GroundingError(f"goal id {goal.id!r} does not match its content")
        if goal.id in seen:
            raise GroundingError(f"goal {goal.id} appears twice")
        seen.add(goal.id)
        for name, value in goal.tolerance.items():
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) or value <= 0:
                raise GroundingError(f"goal {goal.id}: tolerance {name}={value!r} must be a positive number")
        _CHECKS[relation](goal, scene)
    if relation == "at_slot":
        bricks = [g.target for g in task.goals if g.target]
        if len(bricks) != len(set(bricks)):
            raise GroundingError("one brick is assigned to two pyramid slots")


def _object(scene: SceneState, obj_id: str, what: str) -> None:
    if obj_id not in scene.objects:
        raise GroundingError(f"{what} {obj_id!r} is not in the scene")


def _check_in(goal: GroundedGoal, scene: SceneState) -> None:
    _object(scene, goal.target, "object")
    concept = scene.objects[goal.target].concept
    if concept in NOT_GRASPABLE:
        raise GroundingError(f"{goal.target} is a {concept}, not something to carry")
    region = goal.params.get("region", "")
    if region not in scene.regions:
        raise GroundingError(f"destination region {region!r} is not in the scene")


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


_CHECKS = {"in": _check_in, "at_slot": _check_at_slot, "clean": _check_clean}

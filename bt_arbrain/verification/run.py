"""Run-level guards: about the run itself rather than one action's outcome. They read
the run's state (the task, the verified record M_t, the installed plan's bookkeeping) and
the hand belief; the root tree and the goal templates check them (docs/trees.md)."""
from __future__ import annotations

import numpy as np

from bt_arbrain.catalog import GRIPPER_FULLY_CLOSED, NOT_GRASPABLE

from .context import ConditionContext
from .observed import Result
from .registry import predicate

#: An object the plan has not acted on that moved more than this (m) makes the plan stale
#: (perception repeats a resting object's position to about 2 mm).
SCENE_DRIFT = 0.02


@predicate("plan_intact")
def plan_intact(ctx: ConditionContext) -> Result:
    """The installed plan has not failed. A failed plan stays failed until Replan swaps in
    a new one; without this latch the memoryless root would restart the old plan and
    preempt the replanning subtree on the next tick."""
    if ctx.run is not None and ctx.run.plan_failed:
        return False, "the plan failed; waiting for a new one"
    return True, "plan intact"


@predicate("holding_consistent")
def holding_consistent(ctx: ConditionContext) -> Result:
    """While the plan believes an object is held, the fingers must still be apart (a slip
    closes them fully) - checked every tick, so a drop is caught mid-transport."""
    held = ctx.hand.holding if ctx.hand is not None else ""
    if not held:
        return True, "hand empty"
    width = ctx.robot.gripper_width
    if width < GRIPPER_FULLY_CLOSED:
        return False, f"{held} slipped: gripper closed to {width * 1000:.1f} mm"
    return True, f"holding {held} ({width * 1000:.1f} mm)"


@predicate("supports_verified")
def supports_verified(ctx: ConditionContext, goal: str) -> Result:
    """A goal whose params list supporting goals (a pyramid slot's "supports") is acted on
    only once those supports are verified from observation."""
    task = ctx.run.task if ctx.run is not None else None
    goals = {g.id: g for g in (task.goals if task else [])}
    if goal not in goals:
        return False, f"unknown goal {goal!r}"
    slot_goal = {g.params.get("slot"): g.id for g in goals.values()}
    record = ctx.run.record  # type: ignore[union-attr]  # task is None without a run
    missing = [s for s in goals[goal].params.get("supports", []) if not record.is_verified(slot_goal.get(s, ""))]
    if missing:
        return False, f"supports not verified: {', '.join(missing)}"
    return True, "supports verified"


@predicate("scene_as_planned")
def scene_as_planned(ctx: ConditionContext) -> Result:
    """Every object the plan has not acted on yet is, in the latest observation, where and
    as the plan found it. A person who moved one, or a neighbour knocked over, makes the
    rest of the plan stale: replanning from the verified record is cheaper than failing
    at the grasp (or rolling a brick onto the newcomer). Objects the plan saw only by
    inference (hidden, occluded), and the bowl and board, are not judged."""
    planned = ctx.run.planned_scene if ctx.run is not None else None
    now = ctx.scene
    if planned is None or now is None or now is planned:
        return True, "scene as planned"
    touched = ctx.run.touched  # type: ignore[union-attr]  # planned is None without a run
    for oid, before in sorted(planned.objects.items()):
        if (oid in touched or before.concept in NOT_GRASPABLE
                or before.attrs.get("inferred") or before.attrs.get("occluded")):
            continue  # the bowl's and board's fitted poses shift as objects cover them
        after = now.objects.get(oid)
        if after is None:
            return False, f"{oid} is no longer seen"
        moved = float(np.linalg.norm(after.position - before.position))
        if moved > SCENE_DRIFT:
            return False, f"{oid} moved {moved * 100:.1f} cm since the plan was made"
        if after.state != before.state:
            return False, f"{oid} is {after.state}, the plan found it {before.state}"
    return True, "scene as planned"

"""Guards about the run itself rather than one action's outcome: they read the verified
record M_t and the hand belief, which skill predicates do not see."""
from __future__ import annotations

from typing import TYPE_CHECKING, Callable

import numpy as np

from bt_arbrain.grounding.validate import NOT_GRASPABLE

if TYPE_CHECKING:  # pragma: no cover
    from .brain import Brain

#: Below this opening (m) the fingers have closed on nothing.
EMPTY_GRIPPER_WIDTH = 0.004
#: An object the plan has not acted on that moved more than this (m) makes the plan stale
#: (perception repeats a resting object's position to about 2 mm).
SCENE_DRIFT = 0.02

Result = tuple[bool, str]


def holding_consistent(brain: "Brain") -> Result:
    """While the plan believes an object is held, the fingers must still be apart (a slip
    closes them fully) - checked every tick, so a drop is caught mid-transport."""
    held = brain.skill_ctx.hand.holding
    if not held:
        return True, "hand empty"
    width = brain.robot.gripper_width()
    if width < EMPTY_GRIPPER_WIDTH:
        return False, f"{held} slipped: gripper closed to {width * 1000:.1f} mm"
    return True, f"holding {held} ({width * 1000:.1f} mm)"


def supports_verified(brain: "Brain", goal: str) -> Result:
    """A pyramid slot is built only on supports whose goals are verified from observation."""
    task = brain.task
    goals = {g.id: g for g in (task.goals if task else [])}
    if goal not in goals:
        return False, f"unknown goal {goal!r}"
    slot_goal = {g.params.get("slot"): g.id for g in goals.values()}
    missing = [s for s in goals[goal].params.get("supports", []) if not brain.record.is_verified(slot_goal.get(s, ""))]
    if missing:
        return False, f"supports not verified: {', '.join(missing)}"
    return True, "supports verified"


def scene_as_planned(brain: "Brain") -> Result:
    """Every object the plan has not acted on yet is, in the latest observation, where and
    as the plan found it. A person who moved one, or a neighbour knocked over, makes the
    rest of the plan stale: replanning from the verified record is cheaper than failing
    at the grasp (or rolling a brick onto the newcomer). Objects the plan saw only by
    inference (hidden, occluded), and the bowl and board, are not judged."""
    planned, now = brain.planned_scene, brain.scene
    if planned is None or now is None or now is planned:
        return True, "scene as planned"
    for oid, before in sorted(planned.objects.items()):
        if (oid in brain.touched or before.concept in NOT_GRASPABLE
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


def plan_intact(brain: "Brain") -> Result:
    """The installed plan has not failed. A failed plan stays failed until Replan swaps in
    a new one; without this latch the memoryless root would restart the old plan and
    preempt the replanning subtree on the next tick."""
    if brain.plan_failed:
        return False, "the plan failed; waiting for a new one"
    return True, "plan intact"


BRAIN_CONDITIONS: dict[str, Callable[..., Result]] = {
    "plan_intact": plan_intact,
    "holding_consistent": holding_consistent,
    "supports_verified": supports_verified,
    "scene_as_planned": scene_as_planned,
}

"""One atomic action run alone on a robot: its behaviour ticked until it ends, then its
verification conditions checked on what the robot measures.

This is how a skill is tried on new hardware (`arbrain skill run NAME --robot ...`) and
tested on its own: no tree, no planner, no camera unless the context has one.
"""
from __future__ import annotations

from dataclasses import dataclass

from py_trees.common import Status

from bt_arbrain import verification
from bt_arbrain.types import AtomicAction

from . import registry
from .context import SkillContext


@dataclass(frozen=True)
class AloneRun:
    """status: the behaviour's end status (INVALID when it ran out of ticks); seconds of
    robot time; message: its feedback; checks: (condition name, held, reason) for each of
    its verification conditions, those needing a scene skipped where there is none."""

    status: Status
    seconds: float
    message: str
    checks: tuple[tuple[str, bool, str], ...]

    @property
    def verified(self) -> bool:
        return self.status == Status.SUCCESS and all(ok for _, ok, _ in self.checks)


def run_alone(action: AtomicAction, ctx: SkillContext, max_seconds: float = 30.0) -> AloneRun:
    """Run `action` on ctx.robot until its behaviour ends or `max_seconds` of robot time
    pass (then it is stopped, the arm held at its last command)."""
    skill = registry.get(action.kind)
    skill.validate(action)
    node = skill.behaviour(action, ctx)
    robot = ctx.robot
    t0 = robot.time()
    while robot.time() - t0 < max_seconds:
        node.tick_once()
        if node.status != Status.RUNNING:
            break
    else:
        node.stop(Status.INVALID)
    scene = ctx.perceive()
    cond_ctx = verification.ConditionContext(robot=ctx.robot_state(), scene=scene, outcome=dict(ctx.outcome))
    checks = []
    for cond in skill.verification(action):
        if scene is None and verification.needs_scene(cond):
            continue
        ok, reason = verification.evaluate(cond, cond_ctx)
        checks.append((cond.name, bool(ok), reason))
    return AloneRun(node.status, robot.time() - t0, node.feedback_message, tuple(checks))

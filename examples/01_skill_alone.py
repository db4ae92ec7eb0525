"""Run one atomic action alone: a Move above a block, then a Close on nothing.

Each skill is usable without the planner or a tree: build a SkillContext on a robot, get
the skill's behaviour for an action and tick it until it ends. Its verification
conditions are evaluated on what the robot measures.

    python examples/01_skill_alone.py
"""
from __future__ import annotations

from py_trees.common import Status

from bt_arbrain import sim, skills, verification
from bt_arbrain.skills.context import SkillContext
from bt_arbrain.types import AtomicAction


def run(action: AtomicAction, ctx: SkillContext) -> Status:
    """Tick the skill's behaviour until it succeeds or fails; print its conditions."""
    skill = skills.get(action.kind)
    behaviour = skill.behaviour(action, ctx)
    while behaviour.status not in (Status.SUCCESS, Status.FAILURE):
        behaviour.tick_once()
    print(f"{action.kind}: {behaviour.status.name} -- {behaviour.feedback_message}")
    for condition in skill.verification(action):
        ok, reason = verification.evaluate(condition, ctx.condition_context())
        print(f"    {condition.name}: {'holds' if ok else 'FAILS'} ({reason})")
    return behaviour.status


def main() -> None:
    with sim.make_scene("pick-place", seed=0, options={"blocks": "1"}) as scene:
        ctx = SkillContext.create(scene.robot)
        block = scene.ground_truth()["red_block"]["pose"]  # the example knows where; the brain would perceive it
        above = [float(block[0][3]), float(block[1][3]), 0.15, 0.0]
        assert run(AtomicAction("move", "red_block", xi={"pose": above}), ctx) == Status.SUCCESS
        # Closing on nothing: the skill succeeds (the fingers settle), its object_held check does not.
        run(AtomicAction("close", "red_block", kappa={"width": 0.04}), ctx)
        print(f"robot clock: {scene.robot.time():.2f} s")


if __name__ == "__main__":
    main()

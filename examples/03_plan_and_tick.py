"""Perceive, plan, compile and watch the tree tick: the whole loop on one command.

The brain perceives the scene, grounds the command into goals, composes candidate
action sequences, selects the cheapest (J in seconds), compiles it into a py_trees tree
and ticks it; the live view redraws whenever a status changes. The simulator's referee
judges the result.

    python examples/03_plan_and_tick.py
"""
from __future__ import annotations

import sys

from bt_arbrain import sim
from bt_arbrain.bt import Brain, BrainConfig, Runner, TreeView
from bt_arbrain.grounding import make_grounder


def main() -> None:
    with sim.make_scene("pick-place", seed=0, options={"blocks": "1"}) as scene:
        brain = Brain(scene.robot, scene.camera, "put the red block in the bowl", BrainConfig(), make_grounder("rules"))
        brain.perceive_scene()
        plan = brain.make_plan()
        print(f"plan: {len(plan.sequence.actions)} actions, J = {plan.sequence.cost:.1f} s ({plan.report.method})")
        runner = Runner(brain, plan)
        view = TreeView(sys.stdout, status_line=runner.status_line)
        runner.observe(view)
        outcome = runner.run()
        scene.world.settle(1.0)
        print(f"brain: {'done' if outcome.success else outcome.reason}; "
              f"referee: progress {scene.referee.progress():.0f} %, success {scene.referee.success()}; "
              f"{view.snapshots} snapshots drawn")


if __name__ == "__main__":
    main()

"""Time to the first motion: from `arbrain run` being started to the arm's first command.

Measured as a user meets it, in a fresh interpreter per try: the parent notes the wall
clock and starts the interpreter (CHILD_CODE), which does what `arbrain run` does --
imports the command line and the trial, builds the scene, perceives, grounds, plans and
builds the tree -- with one more observer on the run. That observer ends the run after the first tick in which an atomic
action (a `SkillNode`) has started: the action's first update commands the arm, so the
measure errs late by at most one tick (a few physics steps). The child prints the wall
clock then; the difference is the time to first motion, interpreter start included.
"""
from __future__ import annotations

import json
import statistics
import subprocess
import sys
import time
from typing import Any

from py_trees.common import Status

from bt_arbrain.bt.nodes.skill import SkillNode
from bt_arbrain.eval.trial import RunOptions, TrialSpec, run_trial

#: What the user types, per scene (the scenes' default commands, and the tabletop's).
COMMANDS = {"pick-place": "put all blocks in the bowl", "pyramid-flat": "build a pyramid",
            "pyramid-irregular": "build a pyramid", "clean-board": "clean the board",
            "tabletop": "stack all the blocks"}
#: The child's program: `arbrain run`'s imports (the command line first), then the run.
CHILD_CODE = "import sys, bt_arbrain.cli; from bt_arbrain.eval.first_motion import child; child(*sys.argv[1:])"


class _FirstMotion(Exception):
    """Raised by the observer to end the run; carries the wall clock (s, epoch)."""

    def __init__(self, wall: float) -> None:
        super().__init__("first motion")
        self.wall = wall


def _stop_at_first_action(tree: Any) -> None:
    """Observer: end the run once an atomic action has started (it has commanded the arm)."""
    for node in tree.root.iterate():
        if isinstance(node, SkillNode) and node.status in (Status.RUNNING, Status.SUCCESS):
            raise _FirstMotion(time.time())


def child(scene: str, command: str) -> None:
    """The measured process: run COMMAND on SCENE (seed 0) until the first motion, and
    print {"moved_at": wall clock}."""
    spec = TrialSpec(scene=scene, seed=0, command=command)
    try:
        run_trial(spec, RunOptions(observers=(_stop_at_first_action,)))
    except _FirstMotion as moved:
        print(json.dumps({"moved_at": moved.wall}))
        return
    raise SystemExit("the run ended without starting an action")


def measure(scene: str, command: str | None = None) -> float:
    """Wall seconds from starting a fresh interpreter to the arm's first command."""
    t0 = time.time()
    done = subprocess.run([sys.executable, "-c", CHILD_CODE, scene, command or COMMANDS[scene]], check=True,
                          capture_output=True, text=True)
    return json.loads(done.stdout.strip().splitlines()[-1])["moved_at"] - t0


def run(scenes: tuple[str, ...] = tuple(COMMANDS), repeats: int = 3) -> dict[str, Any]:
    """{"scenes": [{"scene", "command", "first_motion_s" (median), "worst_s", "tries"}], "worst_s"}."""
    rows = []
    for scene in scenes:
        tries = [round(measure(scene), 3) for _ in range(repeats)]
        rows.append({"scene": scene, "command": COMMANDS[scene], "first_motion_s": statistics.median(tries),
                     "worst_s": max(tries), "tries": tries})
    return {"scenes": rows, "worst_s": max(r["worst_s"] for r in rows)}


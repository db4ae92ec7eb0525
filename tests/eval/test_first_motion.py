"""The time-to-first-motion measure (`arbrain bench trial`'s `first_motion`): the run is
ended right after the first tick in which an atomic action started, and by then the arm
has been commanded (the robot's clock ran inside that action)."""
from __future__ import annotations

import pytest

from bt_arbrain.bt.nodes.skill import SkillNode
from bt_arbrain.eval import first_motion
from bt_arbrain.eval.trial import RunOptions, TrialSpec, run_trial


def test_the_run_ends_at_the_first_tick_that_moved_the_arm():
    seen = {}

    def probe(tree):  # runs before the stop in the same tick
        started = [n for n in tree.root.iterate() if isinstance(n, SkillNode) and n.started is not None]
        if started:
            seen["moved_s"] = started[0].brain.robot.time() - started[0]._t0
            seen["kind"] = started[0].started.kind

    with pytest.raises(first_motion._FirstMotion) as stop:
        run_trial(TrialSpec(scene="pick-place", seed=3),
                  RunOptions(observers=(probe, first_motion._stop_at_first_action)))
    assert stop.value.wall > 0
    assert seen["kind"] == "move"
    assert seen["moved_s"] > 0  # the arm was stepped under the action's commands


def test_measure_in_a_fresh_interpreter():
    seconds = first_motion.measure("pick-place")
    assert 0.1 < seconds < 60.0  # a fresh process really ran up to the arm's first command

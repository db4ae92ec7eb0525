"""End to end (slow): commands the replaced grounder refused, carried out in the simulator
and judged by the referee; and the tabletop family's command set grounded on simulated
scenes (ground truth as a perfect perception would report it) to its expected goals. The
full measured runs are `python -m bt_arbrain.eval.bench_language --e2e` and `--session 10`."""
from __future__ import annotations

import pytest

from bt_arbrain import sim
from bt_arbrain.eval import bench_language as bl
from bt_arbrain.eval.session import Line, Session
from bt_arbrain.goal_language import parse_task
from bt_arbrain.grounding import RulesGrounder
from bt_arbrain.grounding.equivalence import describe, same_task
from bt_arbrain.sim.tasks import tabletop_trial
from bt_arbrain.sim.tasks.tabletop import CATEGORIES

pytestmark = pytest.mark.slow

#: One command per family of the issue's list (all 14: the benchmark run above).
SAMPLE = ["place the block closest to you in the bowl", "put the blocks in the bowl except the red one",
          "wipe the writing off the board"]


@pytest.mark.parametrize("command", SAMPLE)
def test_an_issue_command_is_carried_out(command):
    (scene_name, spec), = [(s, e) for c, s, e in bl.ISSUE_COMMANDS if c == command]
    with Session(scene_name, seed=1) as session:
        record = session.run(Line(command, bl._expected(spec, session.scene)))
    assert record["success"], record["failure_reason"]
    assert record["judged_against"] in ("expectation", "scene")


@pytest.mark.parametrize("category", sorted(CATEGORIES))
def test_the_command_set_grounds_to_its_goals_on_simulated_scenes(category):
    grounder = RulesGrounder()
    for seed in (0, 1):
        trial = tabletop_trial(seed, category)
        with sim.make_scene("tabletop", seed, trial.scene_options) as scene:
            state = bl.scene_from_truth(scene)
        got = grounder.to_spec(trial.command, state)
        assert same_task(got, parse_task(trial.expected)), f"{trial.command!r}: {describe(got)}"

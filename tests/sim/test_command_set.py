"""The tabletop command set: every category instantiates, parses and names only its scene's ids."""
from __future__ import annotations

import ast
from pathlib import Path

import pytest

from bt_arbrain.goal_language import PLACE_NAMES, parse_task
from bt_arbrain.sim import make_scene, scene_options
from bt_arbrain.sim.scenes import tabletop
from bt_arbrain.sim.tasks import CATEGORIES, TARGET_CATEGORIES, tabletop_trial, tabletop_trials

SEEDS = range(20)


@pytest.mark.parametrize("category", sorted(CATEGORIES))
def test_every_category_instantiates_for_twenty_seeds(category):
    for seed in SEEDS:
        trial = tabletop_trial(seed, category)
        assert trial.category == category and trial.seed == seed and trial.command.strip()
        spec = parse_task(trial.expected)
        ids = set(tabletop.object_ids(scene_options("tabletop", trial.scene_options)))
        assert spec.objects() <= ids, (seed, trial.command)
        assert trial == tabletop_trial(seed, category)  # deterministic
    commands = {tabletop_trial(seed, category).command for seed in SEEDS}
    assert len(commands) > 1  # the seeds vary the colours and phrasings


def test_the_targets_are_covered():
    assert set(TARGET_CATEGORIES) == {
        "block_on_block", "block_on_bowl", "block_in_bowl", "block_at_place", "matching_colors", "mismatched_colors",
        "different_corners", "tower_3_named_bottom", "tower_3_named_top", "tower_4_named_bottom", "tower_4_named_top",
        "line_along_side", "sussman"}
    places = {tabletop_trial(seed, "block_at_place").expected["goals"][0]["place"] for seed in range(9)}
    assert places == set(PLACE_NAMES)
    sides = {tabletop_trial(seed, "line_along_side").expected["goals"][0]["place"]["one_of"][0]["along"]
             for seed in range(4)}
    assert len(sides) == 4
    per_bowl = {len(tabletop_trial(seed, "block_in_bowl").expected["goals"]) for seed in range(3)}
    assert per_bowl == {1, 2, 3}
    assert [t.category for t in tabletop_trials(range(2), ["sussman", "block_on_bowl"])] == \
        ["sussman", "sussman", "block_on_bowl", "block_on_bowl"]
    assert tabletop_trial(len(TARGET_CATEGORIES) + 1).category == TARGET_CATEGORIES[1]
    with pytest.raises(ValueError, match="unknown tabletop category"):
        tabletop_trial(0, "juggling")


def test_expectations_mean_what_the_sentence_says():
    sussman = tabletop_trial(3, "sussman")
    goals = sussman.expected["goals"]
    a, b, c = goals[0]["object"], goals[0]["support"], goals[1]["support"]
    assert goals[1]["object"] == b
    top, bottom = sussman.scene_options["stacks"].split("/")
    assert (f"{top}_block", f"{bottom}_block") == (c, a)  # C starts on A; the goal is A on B on C
    top4 = tabletop_trial(5, "tower_4_named_top").expected["goals"]
    assert len(top4) == 3 and isinstance(top4[0]["object"], str)  # named top, three open levels below
    assert [g["support"]["var"] for g in top4] == ["l1", "l2", "l3"]
    corners = tabletop_trial(0, "different_corners").expected["goals"]
    assert len(corners) == 4 and all(g["place"]["distinct"] == "corner" for g in corners)
    mismatch = tabletop_trial(0, "mismatched_colors").expected["goals"]
    assert all(g["object"].replace("_block", "_bowl") not in g["container"]["one_of"] for g in mismatch)


@pytest.mark.parametrize("category", sorted(CATEGORIES))
def test_scenes_build_and_do_not_start_done(category):
    for seed in range(3):
        trial = tabletop_trial(seed, category)
        with make_scene("tabletop", seed, trial.scene_options) as scene:
            referee = scene.expect(trial.expected)
            assert referee.progress() < 100.0, (seed, trial.command)
            assert not referee.outside_disturbed()


def test_the_command_set_never_imports_the_brain():
    brain = ("grounding", "composition", "selection", "bt")
    for path in (Path(tabletop.__file__).parents[1] / "tasks").glob("*.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            names = [a.name for a in node.names] if isinstance(node, ast.Import) else \
                [node.module or ""] if isinstance(node, ast.ImportFrom) else []
            for name in names:
                parts = name.split(".")
                assert not any(p in brain for p in parts), f"{path.name} imports {name}"

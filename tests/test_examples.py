"""Every script in examples/ runs headless and ends cleanly."""
from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

EXAMPLES = sorted((Path(__file__).resolve().parents[1] / "examples").glob("*.py"))


@pytest.mark.slow
@pytest.mark.parametrize("script", EXAMPLES, ids=lambda p: p.name)
def test_example_runs(script: Path) -> None:
    env = {**os.environ, "PYTHONHASHSEED": "0"}
    done = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, timeout=300, env=env)
    assert done.returncode == 0, done.stderr[-2000:]
    assert done.stdout.strip(), "an example says what it did"
    assert "Traceback" not in done.stderr


def test_there_are_five_examples_one_idea_each() -> None:
    assert [p.name[:3] for p in EXAMPLES] == ["01_", "02_", "03_", "04_", "05_"]


GOAL_FILES = sorted((Path(__file__).resolve().parents[1] / "examples" / "goals").glob("*.json"))


@pytest.mark.parametrize("path", GOAL_FILES, ids=lambda p: p.name)
def test_example_goal_files_are_valid_goal_language(path: Path) -> None:
    """The README's --goals / --expect examples read as tasks in the goal language."""
    from bt_arbrain.goal_language import parse_task
    task = parse_task(json.loads(path.read_text()))
    assert task.goals


def test_the_readme_tower_example_grounds_in_its_scene() -> None:
    """examples/goals/tower_blue_on_top.json resolves against the README's tabletop scene."""
    from bt_arbrain.eval.bench_planning import block, tabletop
    from bt_arbrain.goal_language import parse_task
    from bt_arbrain.grounding import resolve_task
    colors = ("red", "green", "blue", "yellow")
    scene = tabletop([block(c, 0.40 + 0.08 * k, -0.1 + 0.07 * k) for k, c in enumerate(colors)])
    spec = json.loads(next(p for p in GOAL_FILES if p.name == "tower_blue_on_top.json").read_text())
    task = resolve_task(parse_task(spec), "a tower", scene)
    assert task.family == "tabletop" and len(task.goals) == 2

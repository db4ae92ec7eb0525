"""Tasks and expectations in the goal language at the command line: --goals runs a task
with no grounding, --expect tells the referee what to expect, a misread command fails by
the referee, and a file that does not follow the language is bad input (exit 2)."""
from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

pytestmark = pytest.mark.slow


def arbrain(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "bt_arbrain.cli", *args], capture_output=True, text=True, timeout=300)


def task_file(tmp_path: Path, name: str, goals: list[dict]) -> str:
    path = tmp_path / name
    path.write_text(json.dumps({"goals": goals}))
    return str(path)


def result(out: subprocess.CompletedProcess) -> dict:
    return json.loads(out.stdout.strip().splitlines()[-1])


def test_a_stacking_task_given_as_goals_runs_and_is_judged_against_them(tmp_path):
    goals = task_file(tmp_path, "stack.json", [{"relation": "on", "object": "yellow_block", "support": "green_block"}])
    out = arbrain("run", "--goals", goals, "--scene", "tabletop", "--scene-opt", "blocks=yellow,green,red", "--json")
    assert out.returncode == 0, out.stderr
    rec = result(out)
    assert rec["success"] and rec["judged_against"] == "goals" and rec["task_from"] == "goals"
    referee = rec["referee"]
    assert set(referee["places"]) >= {"top left corner", "middle"} and referee["workspace"]["x"] == [0.35, 0.7]


def test_a_misread_command_fails_by_the_referee(tmp_path):
    """The brain grounds "the red block"; the expectation says green: the referee judges the
    world against the expectation, never against the brain's reading."""
    expect = task_file(tmp_path, "expect.json", [{"relation": "in", "object": "green_block", "container": "bowl"}])
    out = arbrain("run", "put the red block in the bowl", "--scene", "pick-place", "--scene-opt", "blocks=2",
                  "--expect", expect, "--json")
    assert out.returncode == 1, out.stderr
    rec = result(out)
    assert rec["brain_success"] and not rec["success"] and rec["task_progress"] == 0.0
    assert rec["judged_against"] == "expectation"


def test_a_command_without_an_expectation_says_it_is_judged_against_the_grounding():
    out = arbrain("run", "put the red block in the bowl", "--scene", "pick-place", "--scene-opt", "blocks=2", "--json")
    assert out.returncode == 0, out.stderr
    assert result(out)["judged_against"] == "grounding"
    default = arbrain("run", "put all blocks in the bowl", "--scene", "pick-place", "--scene-opt", "blocks=1", "--json")
    assert result(default)["judged_against"] == "scene"


@pytest.mark.parametrize("content, reason", [
    ('{"goals": [{"relation": "under", "object": "red_block"}]}', "$.goals[0].relation: 'under' is not one of"),
    ('{"goals": [{"relation": "at", "object": "red_block", "place": "centre"}]}',
     "$.goals[0].place: unknown place 'centre'"),
    ('{"goals": [', "not JSON"),
    ('{"goals": [{"relation": "on", "object": "red_block", "support": "red_block"}]}', "cannot be on itself"),
    ('{"goals": [{"relation": "in", "object": "purple_block", "container": "bowl"}]}', "no 'purple_block'"),
])
def test_a_bad_task_file_exits_2_with_file_path_and_reason(tmp_path, content, reason):
    path = tmp_path / "task.json"
    path.write_text(content)
    out = arbrain("run", "--goals", str(path), "--scene", "pick-place")
    assert out.returncode == 2, out.stderr
    lines = out.stderr.strip().splitlines()
    assert len(lines) == 1 and reason in lines[0] and "Traceback" not in out.stderr


def test_an_expectation_naming_what_the_scene_lacks_exits_2(tmp_path):
    expect = task_file(tmp_path, "expect.json", [{"relation": "in", "object": "red_block", "container": "blue_bowl"}])
    out = arbrain("run", "put the red block in the bowl", "--scene", "pick-place", "--expect", expect)
    assert out.returncode == 2 and "expectation:" in out.stderr and "blue_bowl" in out.stderr


def test_run_needs_a_command_or_goals():
    out = arbrain("run", "--scene", "tabletop")
    assert out.returncode == 2 and "say what to do" in out.stderr

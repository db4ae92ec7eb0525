"""The `arbrain` command line: exit codes 0 / 1 / 2, the --json contract, one-line reasons
and no motion on bad input."""
from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from bt_arbrain import sim
from bt_arbrain.eval.trial import BadInput, TrialSpec, run_trial

pytestmark = pytest.mark.slow

JSON_KEYS = {"command", "scene", "seed", "planner", "success", "task_progress", "sim_time_s", "wall_time_s",
             "replans", "actions_executed", "plan_cost_s", "failure_reason", "referee"}


def arbrain(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "bt_arbrain.cli", *args], capture_output=True, text=True,
                          timeout=300)


def test_success_exits_0_with_the_json_contract():
    out = arbrain("run", "put the red block in the bowl", "--scene", "pick-place", "--scene-opt", "blocks=1",
                  "--json")
    assert out.returncode == 0, out.stderr
    result = json.loads(out.stdout.strip().splitlines()[-1])
    assert JSON_KEYS <= set(result)
    assert result["success"] is True and result["task_progress"] == 100.0
    assert result["referee"]["objects"]["red_block"]["pose"]
    assert "bowl" in result["referee"]["regions"]


def test_a_task_that_fails_exits_1():
    # Open loop (no guards, no replanning) cannot notice the dropped block.
    out = arbrain("run", "put all blocks in the bowl", "--scene", "pick-place", "--scene-opt", "blocks=1",
                  "--variant", "open-loop", "--fault", "grasp-slip", "--json")
    assert out.returncode == 1, out.stderr
    result = json.loads(out.stdout.strip().splitlines()[-1])
    assert result["success"] is False and result["failure_reason"]


@pytest.mark.parametrize("args, reason", [
    (("run", "put the purple block in the bowl", "--scene", "pick-place"), "purple"),
    (("run", "dance a little", "--scene", "pick-place"), "no action verb"),
    (("run", "", "--scene", "pick-place"), "the command is empty"),
    (("run", "   ", "--scene", "pick-place"), "the command is empty"),
    (("run", "build a pyramid", "--scene", "moon"), "unknown scene"),
    (("run", "build a pyramid", "--scene", "pyramid-flat", "--scene-opt", "bricks=banana"), "bricks"),
    (("run", "build a pyramid", "--scene", "pyramid-flat", "--scene-opt", "oops"), "KEY=VALUE"),
    (("run", "build a pyramid", "--scene", "pyramid-flat", "--variant", "single-call"), "single-call"),
    (("run", "build a pyramid", "--scene", "pyramid-flat", "--planner", "gpt9"), "unknown planner 'gpt9'"),
    (("run", "build a pyramid", "--scene", "pyramid-flat", "--fault", "earthquake"), "unknown fault 'earthquake'"),
    (("run", "build a pyramid", "--scene", "pyramid-flat", "--variant", "psychic"), "unknown variant 'psychic'"),
    (("eval", "--scene", "moon", "--out", "/tmp/never"), "unknown scene 'moon'"),
    (("eval", "--scene", "pick-place", "--trials", "0", "--out", "/tmp/never"), "trials must be at least 1"),
    (("eval", "--scene", "pick-place", "--fault", "earthquake", "--out", "/tmp/never"), "unknown fault"),
    (("calibrate", "/nonexistent/trials.jsonl"), "No such file"),
])
def test_bad_input_exits_2_with_one_line(args, reason):
    out = arbrain(*args)
    assert out.returncode == 2
    lines = out.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("arbrain: ") and reason in lines[0]
    assert "Traceback" not in out.stderr


def test_gui_without_a_display_exits_2(monkeypatch):
    env = {k: v for k, v in __import__("os").environ.items() if k != "DISPLAY"}
    out = subprocess.run([sys.executable, "-m", "bt_arbrain.cli", "run", "build a pyramid", "--scene", "pyramid-flat",
                          "--gui"], capture_output=True, text=True, timeout=300, env=env)
    assert out.returncode == 2 and out.stderr.strip() == ("arbrain: --gui needs a display (DISPLAY is not set); "
                                                          "drop --gui to run headless")


def test_a_python_tag_in_a_tree_file_is_refused_by_name(tmp_path: Path):
    bad = tmp_path / "tag.yaml"
    bad.write_text("root:\n  type: Sequence\n  memory: !!python/object:os.system true\n  children:\n"
                   "    - type: TaskComplete\n")
    out = arbrain("tree", "validate", str(bad))
    assert out.returncode == 2 and out.stderr.strip() == (
        f"arbrain: {bad}:3: memory: the tag !!python/object:os.system is not allowed: a tree file is plain data "
        "(numbers, strings, lists, mappings)")


def test_exec_of_a_root_tree_runs_it_around_the_plan(tmp_path: Path):
    """A file with a PlanSlot is run as the root tree: here one without a replanning
    subtree, whose plan (the grounded command's) fills the slot."""
    root = tmp_path / "root.yaml"
    root.write_text("root:\n  type: Selector\n  memory: false\n  children:\n    - type: TaskComplete\n"
                    "    - type: PlanSlot\n      name: Plan\n")
    out = arbrain("exec", str(root), "--scene", "pick-place", "--scene-opt", "blocks=1", "--command",
                  "put all blocks in the bowl", "--json")
    assert out.returncode == 0, out.stderr
    rec = json.loads(out.stdout.strip().splitlines()[-1])
    assert rec["success"] and rec["replans"] == 0


def test_invalid_tree_file_exits_2_with_file_line(tmp_path: Path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("root:\n  type: Sequence\n  memory: true\n  children:\n    - type: Skill\n      kind: teleport\n")
    for cmd in (("tree", "validate", str(bad)), ("exec", str(bad), "--scene", "pick-place")):
        out = arbrain(*cmd)
        assert out.returncode == 2
        assert out.stderr.strip() == f"arbrain: {bad}:5: kind: unknown skill 'teleport'; known skills: " \
                                     "move, descend, rotate, close, lift, release, push"


def test_bad_input_moves_nothing(monkeypatch):
    built = []
    make_scene = sim.make_scene

    def spy(*args, **kwargs):
        scene = make_scene(*args, **kwargs)
        built.append(scene)
        return scene

    monkeypatch.setattr(sim, "make_scene", spy)
    with pytest.raises(BadInput, match="purple"):
        run_trial(TrialSpec("pick-place", command="put the purple block in the bowl"))
    assert built and built[0].world.time == 0.0  # not one physics step was taken


def test_saved_plan_runs_with_exec(tmp_path: Path):
    plan = tmp_path / "plan.yaml"
    first = arbrain("run", "put the green block in the bowl", "--scene", "pick-place", "--scene-opt", "blocks=1",
                    "--scene-opt", "colors=green", "--save-tree", str(plan))
    assert first.returncode == 0, first.stderr
    out = arbrain("exec", str(plan), "--scene", "pick-place", "--scene-opt", "blocks=1", "--scene-opt",
                  "colors=green", "--json")
    assert out.returncode == 0, out.stderr
    assert json.loads(out.stdout.strip().splitlines()[-1])["success"] is True


def test_exec_of_an_unreachable_pose_exits_2_before_moving(tmp_path: Path):
    far = tmp_path / "far.yaml"
    far.write_text("root:\n  type: Sequence\n  memory: true\n  children:\n    - type: Skill\n      kind: move\n"
                   "      xi: {pose: [1.5, 0.0, 0.2, 0.0]}\n")
    out = arbrain("exec", str(far), "--scene", "pick-place", "--command", "put all blocks in the bowl")
    assert out.returncode == 2
    assert out.stderr.strip().startswith(f"arbrain: {far}:5: xi: unreachable target pose")


def test_help_teaches():
    out = arbrain("--help")
    assert out.returncode == 0 and "examples:" in out.stdout and "arbrain run" in out.stdout

"""The soak: commands in a row on one world, a person undoing each result in between."""
from __future__ import annotations

import json

import numpy as np

from bt_arbrain.cli import main
from bt_arbrain.eval.faults.undo import undo_result
from bt_arbrain.eval.soak import run_soak, soak_plan
from bt_arbrain.sim import make_scene
from bt_arbrain.sim.tasks import tabletop_trial


def test_undo_scatters_what_the_robot_can_pick_up_and_rewrites_the_board():
    with make_scene("pick-place", 3) as scene:
        bowl = scene.world.pose("bowl")[:3, 3].copy()
        before = {k: scene.world.pose(k)[:3, 3].copy() for k, o in scene.world.objects.items() if o.concept == "block"}
        records = undo_result(scene, np.random.default_rng(0))
        moved = {r["object"] for r in records if "to" in r}
        assert moved == set(before)
        assert np.allclose(scene.world.pose("bowl")[:3, 3], bowl, atol=1e-3)  # containers stay
        after = [scene.world.pose(k)[:3, 3] for k in before]
        assert min(np.linalg.norm(a[:2] - b[:2]) for i, a in enumerate(after) for b in after[i + 1:]) > 0.04
        assert any(np.linalg.norm(after[i] - before[k]) > 1e-3 for i, k in enumerate(before))
    with make_scene("clean-board", 1) as scene:
        ink = scene.referee.ink
        ink.set(np.zeros_like(ink.cells))  # wiped clean
        records = undo_result(scene, np.random.default_rng(1))
        assert ink.cells.sum() > 0 and np.array_equal(ink.cells, ink.initial)
        assert any(r.get("board") == "rewritten" for r in records)
        assert scene.referee.progress() == 0.0  # a fresh task for the next command


def test_a_short_soak_runs_each_command_on_the_same_world(tmp_path):
    plan = soak_plan("tabletop", 1)
    assert plan.command == tabletop_trial(1).command
    summary = run_soak("tabletop", 2, seed=1, out=tmp_path, progress=False)
    records = [json.loads(line) for line in (tmp_path / "soak.jsonl").read_text().splitlines()]
    assert [r["index"] for r in records] == [1, 2]
    assert records[0]["undone"] == [] and any("to" in r for r in records[1]["undone"])
    # Judged against the command set's goals, never the grounding.
    assert {r["judged_against"] for r in records} == {"expectation"}
    assert all(r["success"] for r in records), [r["failure_reason"] for r in records]
    assert all(r["joint_margin_rad"] > 0.1 for r in records)
    assert summary["commands"] == 2 and summary["success_rate"] == 1.0
    assert summary["joint_margin_rad"] == min(r["joint_margin_rad"] for r in records)
    assert "| 2 | 2 | 100 % |" in (tmp_path / "summary.md").read_text()
    assert json.loads((tmp_path / "summary.json").read_text())["replans"] == sum(r["replans"] for r in records)


def test_soak_refuses_what_it_cannot_run(tmp_path, capsys):
    assert main(["eval", "--soak", "0", "--scene", "pick-place", "--out", str(tmp_path)]) == 2
    assert main(["eval", "--soak", "3", "--scene", "pick-place", "--scene", "tabletop", "--out", str(tmp_path)]) == 2
    assert main(["eval", "--soak", "3", "--fault", "earthquake", "--out", str(tmp_path)]) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 3 and all(line.startswith("arbrain: ") for line in lines)

"""End to end: a real two-trial campaign through bt_arbrain.eval.trial.run_trial, in two
spawned worker processes, then its reports. Needs the whole simulator + brain stack."""
from __future__ import annotations

import json

import pytest

from bt_arbrain.eval.campaign import run_campaign
from bt_arbrain.eval.report import write_reports

CONTRACT_FIELDS = {"command", "scene", "seed", "planner", "variant", "fault", "success", "task_progress",
                   "sim_time_s", "wall_time_s", "replans", "actions_executed", "plan_cost_s", "failure_reason",
                   "sticky_grasp", "actions"}


@pytest.mark.slow
def test_real_two_trial_campaign(tmp_path):
    result = run_campaign(["pick-place"], ["full"], 2, tmp_path, workers=2, progress=False)
    assert result.ran == 2 and len(result.records) == 2
    for r in result.records:
        assert not r.get("error"), r["failure_reason"]
        assert CONTRACT_FIELDS <= set(r)
        # Pick-and-place seeds 0 and 1 succeed (docs/evaluation.md): a failure here is a regression.
        assert r["success"] is True and r["task_progress"] == 100.0, r["failure_reason"]
        assert r["judged_against"] == "scene"
        assert r["actions_executed"] == len(r["actions"]) > 0
        assert all({"kind", "sim_time_s", "terms"} <= set(a) for a in r["actions"])

    paths = write_reports(tmp_path)
    summary = json.loads(paths["json"].read_text())
    (cond,) = summary["conditions"]
    assert (cond["scene"], cond["n"]) == ("pick-place", 2)
    assert summary["calibration"] is not None and summary["calibration"]["n"] > 0
    assert "bt_arbrain [Full, planner=rules]" in paths["markdown"].read_text()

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


@pytest.mark.slow
def test_ctrl_c_stops_a_campaign_on_one_line_with_no_trial_left_running(tmp_path):
    """Ctrl-C reaches the whole process group: the campaign says so on one line (exit 130),
    the trial processes print no traceback of their own and none outlives the campaign."""
    import os
    import signal
    import subprocess
    import sys
    import time

    proc = subprocess.Popen([sys.executable, "-m", "bt_arbrain.cli", "eval", "--scene", "pick-place", "--trials", "2",
                             "--workers", "2", "--out", str(tmp_path / "run")], start_new_session=True,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    time.sleep(6.0)  # both trials are under way (each takes about 12 s)
    os.killpg(proc.pid, signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130 and "Traceback" not in err and err.strip().endswith("arbrain: interrupted"), err
    deadline = time.monotonic() + 10.0
    while time.monotonic() < deadline:  # the group empties: no trial process left behind
        try:
            os.killpg(proc.pid, 0)
        except ProcessLookupError:
            break
        time.sleep(0.2)
    else:
        pytest.fail("a process of the campaign outlived it")

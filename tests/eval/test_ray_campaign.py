"""Campaigns as Ray tasks: the same records as --workers, crashes and dead workers become
failure records, and a rerun resumes from the store."""
from __future__ import annotations

import pytest
from eval_fakes import crashing_trial, fake_trial

from bt_arbrain.eval.campaign import run_campaign
from bt_arbrain.eval.store import TrialKey

pytest.importorskip("ray", reason="the ray extra (in dev) is not installed")


def comparable(records: list[dict]) -> dict[TrialKey, dict]:
    """Records by key, without what differs run to run (wall time)."""
    return {TrialKey.of(r): {k: v for k, v in r.items() if k != "wall_time_s"} for r in records}


def test_ray_runs_the_same_trials_to_the_same_records_and_resumes(tmp_path):
    """A 4-trial campaign under --ray, stopped after 2 (a campaign of the first 2 seeds) and
    resumed: only the other 2 run, and the records equal --workers' (but for how a dead
    trial's process is named)."""
    scenes = ["pick-place"]
    first = run_campaign(scenes, ["full"], 2, tmp_path / "ray", workers=2, run_trial=crashing_trial,
                         progress=False, ray="")
    assert first.ran == 2
    by_ray = run_campaign(scenes, ["full"], 4, tmp_path / "ray", workers=2, run_trial=crashing_trial,
                          progress=False, ray="")
    assert by_ray.ran == 2 and by_ray.skipped == 2
    by_processes = run_campaign(scenes, ["full"], 4, tmp_path / "mp", workers=2, run_trial=crashing_trial,
                                progress=False)
    ray_records, mp_records = comparable(by_ray.records), comparable(by_processes.records)
    assert set(ray_records) == set(mp_records) and len(ray_records) == 4
    for key, record in ray_records.items():
        if key.seed == 2:  # the trial kills its own process: a failure either way, the reason says how
            assert record["error"] and "died" in record["failure_reason"]
            assert mp_records[key]["error"] and "exited with code 3" in mp_records[key]["failure_reason"]
        else:
            assert record == mp_records[key]
    assert ray_records[TrialKey("pick-place", "full", "rules", "none", 0)]["command"] == \
        fake_trial(TrialKey("pick-place", "full", "rules", "none", 0))["command"]

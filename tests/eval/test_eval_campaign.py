"""Campaign planning, resumption after interruption, crash isolation and parallel workers."""
from __future__ import annotations

import io
import json
from collections import Counter

import pytest
from eval_fakes import InterruptAfter, crashing_trial, fake_trial

from bt_arbrain.eval import campaign
from bt_arbrain.eval.campaign import StoreMismatch, plan_trials, run_campaign
from bt_arbrain.eval.metrics import by_category
from bt_arbrain.eval.progress import Progress, format_duration, terminal_bar
from bt_arbrain.eval.store import TRIALS_FILE, TrialKey, append_record, load_records
from bt_arbrain.eval.version import code_version


def stored_keys(out_dir) -> list[TrialKey]:
    lines = (out_dir / TRIALS_FILE).read_text().splitlines()
    return [TrialKey.of(json.loads(line)) for line in lines if line.strip()]


def test_default_trial_counts_follow_the_paper():
    keys = plan_trials(["clean-board", "pick-place", "pyramid-flat", "pyramid-irregular"], ["full"], None)
    assert Counter(k.scene for k in keys) == {"clean-board": 10, "pick-place": 10,
                                             "pyramid-flat": 5, "pyramid-irregular": 5}
    assert [k.seed for k in keys if k.scene == "pyramid-flat"] == [0, 1, 2, 3, 4]


def test_plan_crosses_variants_and_faults_with_shared_seeds():
    keys = plan_trials(["pick-place"], ["full", "open-loop"], 3, faults=("none", "grasp-slip"))
    assert len(keys) == 2 * 2 * 3
    assert {k.seed for k in keys if k.variant == "open-loop" and k.fault == "grasp-slip"} == {0, 1, 2}


def test_first_seed_shifts_every_condition_to_held_out_scenes():
    keys = plan_trials(["pick-place", "pyramid-flat"], ["full"], 3, first_seed=20)
    assert sorted({k.seed for k in keys}) == [20, 21, 22]
    with pytest.raises(ValueError, match="first seed"):
        plan_trials(["pick-place"], ["full"], 3, first_seed=-1)


@pytest.mark.parametrize("kwargs", [dict(scenes=["moon"], variants=["full"]),
                                    dict(scenes=["pick-place"], variants=["half"]),
                                    dict(scenes=["pick-place"], variants=["full"], faults=("meteor",)),
                                    dict(scenes=["pick-place"], variants=["full"], trials=0),
                                    dict(scenes=["tabletop:moon"], variants=["full"]),
                                    dict(scenes=["pick-place:swap"], variants=["full"])])
def test_bad_names_and_counts_are_refused_before_running(kwargs, tmp_path):
    with pytest.raises(ValueError):
        run_campaign(**{"trials": 2, **kwargs}, out_dir=tmp_path, run_trial=fake_trial, workers=0, progress=False)
    assert not (tmp_path / TRIALS_FILE).exists()


def test_interrupted_campaign_resumes_without_duplicates(tmp_path):
    args = dict(scenes=["pick-place", "pyramid-flat"], variants=["full", "no-cost-selection"], trials=3,
                out_dir=tmp_path, workers=0, progress=False)
    with pytest.raises(KeyboardInterrupt):
        run_campaign(run_trial=InterruptAfter(5), **args)
    assert len(stored_keys(tmp_path)) == 5  # every finished trial is on disk

    result = run_campaign(run_trial=fake_trial, **args)
    keys = stored_keys(tmp_path)
    assert (result.ran, result.skipped) == (7, 5)
    assert len(keys) == len(set(keys)) == 12
    assert set(keys) == set(plan_trials(["pick-place", "pyramid-flat"], ["full", "no-cost-selection"], 3))
    assert [TrialKey.of(r) for r in result.records] == plan_trials(
        ["pick-place", "pyramid-flat"], ["full", "no-cost-selection"], 3)

    again = run_campaign(run_trial=fake_trial, **args)
    assert (again.ran, again.skipped) == (0, 12) and len(stored_keys(tmp_path)) == 12


def test_raising_trial_is_a_failure_not_an_abort(tmp_path):
    result = run_campaign(["pick-place"], ["full"], 2, tmp_path, workers=0, run_trial=crashing_trial,
                          progress=False)
    ok, crashed = result.records
    assert ok["success"] is True
    assert crashed["success"] is False and crashed["error"] is True
    assert crashed["failure_reason"] == "error: RuntimeError: synthetic crash"
    assert crashed["task_progress"] == 0.0 and crashed["seed"] == 1


def test_two_workers_run_every_trial_once_and_survive_a_dead_process(tmp_path):
    result = run_campaign(["pick-place", "clean-board"], ["full"], 4, tmp_path, workers=2,
                          run_trial=crashing_trial, progress=False)
    keys = stored_keys(tmp_path)
    assert len(keys) == len(set(keys)) == 8 and result.ran == 8
    by_seed = {(r["scene"], r["seed"]): r for r in result.records}
    ok = dict(by_seed[("pick-place", 0)])
    assert {ok.pop("code_version"), len(ok.pop("definition"))} == {code_version(), 16}
    assert ok == fake_trial(TrialKey("pick-place", "full", "rules", "none", 0))
    assert by_seed[("clean-board", 1)]["failure_reason"] == "error: RuntimeError: synthetic crash"
    assert by_seed[("clean-board", 2)]["failure_reason"] == "error: trial process exited with code 3"


def test_store_survives_a_torn_last_line(tmp_path):
    path = tmp_path / TRIALS_FILE
    first = fake_trial(TrialKey("pick-place", "full", "rules", "none", 0))
    append_record(path, first)
    with open(path, "a") as f:
        f.write('{"scene": "pick-pl')  # a write cut short by a kill
    second = fake_trial(TrialKey("pick-place", "full", "rules", "none", 1))
    append_record(path, second)
    assert set(load_records(path)) == {TrialKey.of(first), TrialKey.of(second)}


class FakeTTY(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_progress_prints_a_line_per_trial_off_a_terminal():
    stream = io.StringIO()
    bar = Progress(3, skipped=1, stream=stream)
    bar.update(fake_trial(TrialKey("pick-place", "full", "rules", "none", 1)))
    line = stream.getvalue()
    assert line.startswith("[2/3] pick-place full fault=none seed=1: failure TP=50.0%")
    assert "synthetic failure" in line and line.count("\n") == 1


def test_progress_redraws_a_bar_with_eta_on_a_terminal():
    stream = FakeTTY()
    bar = Progress(4, stream=stream)
    assert "ETA --" in stream.getvalue()
    bar.update(fake_trial(TrialKey("pick-place", "full", "rules", "none", 0)))
    assert "1/4" in bar.status() and "ETA 0s" in bar.status()
    bar.close()
    assert stream.getvalue().count("\r") == 2 and stream.getvalue().endswith("\n")
    assert format_duration(3725) == "1h02m" and format_duration(185) == "3m05s"


def test_a_benchmarks_bar_draws_on_a_terminal_and_is_silent_elsewhere():
    tty, log = FakeTTY(), io.StringIO()
    for stream in (tty, log):
        bar = terminal_bar(2, stream=stream)
        bar.advance()
        bar.advance()
        bar.close()
    assert "2/2" in tty.getvalue() and "100%" in tty.getvalue() and tty.getvalue().endswith("\n")
    assert log.getvalue() == ""


def test_trials_the_runner_would_refuse_stop_the_campaign_before_it_starts(tmp_path):
    with pytest.raises(ValueError, match="single-call"):
        run_campaign(["pick-place"], ["single-call"], 1, tmp_path, planner="rules", progress=False)
    assert not (tmp_path / TRIALS_FILE).exists()


def test_a_folder_of_another_code_version_is_refused_unless_appending(tmp_path, monkeypatch):
    args = dict(scenes=["pick-place"], variants=["full"], trials=2, out_dir=tmp_path, workers=0, progress=False,
                run_trial=fake_trial)
    run_campaign(**args)
    monkeypatch.setattr(campaign, "code_version", lambda: "0.1.0+differentcode")
    with pytest.raises(StoreMismatch, match="pick-place full none seed 0 was run by code version 0.1.0"):
        run_campaign(**args)
    appended = run_campaign(**args, append=True)
    assert (appended.ran, appended.skipped) == (0, 2)  # appending keeps the old records as they are
    more = run_campaign(**{**args, "trials": 3}, append=True)
    assert more.ran == 1 and {r["code_version"] for r in more.records} == {code_version(), "0.1.0+differentcode"}


def test_a_record_of_another_trial_definition_is_refused(tmp_path):
    args = dict(scenes=["pick-place"], variants=["full"], trials=1, out_dir=tmp_path, workers=0, progress=False,
                run_trial=fake_trial)
    run_campaign(**args)
    record = json.loads((tmp_path / TRIALS_FILE).read_text())
    (tmp_path / TRIALS_FILE).write_text(json.dumps({**record, "definition": "0" * 16}) + "\n")
    with pytest.raises(StoreMismatch, match="was defined differently"):
        run_campaign(**args)


def test_crashed_trials_stand_as_failures_unless_retried(tmp_path):
    args = dict(scenes=["pick-place"], variants=["full"], trials=2, out_dir=tmp_path, workers=0, progress=False)
    run_campaign(**args, run_trial=crashing_trial)
    again = run_campaign(**args, run_trial=crashing_trial)
    assert again.ran == 0 and again.records[1]["error"]
    retried = run_campaign(**args, run_trial=fake_trial, retry_errors=True)
    assert retried.ran == 1 and not retried.records[1].get("error")
    assert len(load_records(tmp_path / TRIALS_FILE)) == 2  # the retry's record supersedes the crash


def test_a_tabletop_trial_that_raised_still_names_its_category():
    """The category comes with the key's stamp, not from the trial's own record, so a
    tabletop trial that raised (perception missed a block its goals name) still counts in
    its category's row."""
    key = TrialKey("tabletop", "full", "rules", "none", 12)
    stamp = campaign.stamp_of(key, True, "v")
    assert stamp["category"] == campaign.tabletop_trial(12).category and stamp["code_version"] == "v"
    crashed = {**campaign.failure_record(key, "error: BadInput: no brown_block", 0.1), **stamp}
    assert [c for c, _ in by_category([crashed])] == [stamp["category"]]
    assert "category" not in campaign.stamp_of(TrialKey("pick-place", "full", "rules", "none", 12), True, "v")


def test_one_tabletop_category_runs_its_own_trials_under_its_own_name():
    """"tabletop:swap": every seed is a trial of that category (extras included), run on
    the tabletop scene, recorded and reported under the key's scene name."""
    keys = plan_trials(["tabletop:swap"], ["full"], None)
    assert len(keys) == campaign.CATEGORY_TRIALS and {k.scene for k in keys} == {"tabletop:swap"}
    spec = campaign.trial_spec(keys[4])
    trial = campaign.tabletop_trial(4, "swap")
    assert spec.scene == "tabletop" and spec.command == trial.command
    assert json.loads(spec.expect) == trial.expected
    assert campaign.stamp_of(keys[4], True, "v")["category"] == "swap"

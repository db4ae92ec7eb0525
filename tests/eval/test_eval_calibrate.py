"""Cost-model calibration recovers known coefficients."""
from __future__ import annotations

import json
import random

import numpy as np
import pytest
from eval_fakes import NOISE_SD_S, TRUE_ALPHA, synthetic_actions

from bt_arbrain.eval.calibrate import action_samples, calibrate, calibrate_from_files, nnls


def test_recovers_known_coefficients_from_noisy_actions():
    records = [{"actions": synthetic_actions(random.Random(seed), 40)} for seed in range(5)]
    fit = calibrate(records)
    assert fit.n == 200
    for name, true in TRUE_ALPHA.items():
        assert getattr(fit, name) == pytest.approx(true, rel=0.03), name
    assert fit.rmse_s == pytest.approx(NOISE_SD_S, rel=0.25)
    assert fit.r2 > 0.99
    assert fit.v_bar == pytest.approx(1 / TRUE_ALPHA["alpha_d"], rel=0.03)
    assert fit.versus_paper()["alpha_d"]["paper"] == 27.39


def test_intercept_absorbs_a_constant_overhead_per_action():
    actions = synthetic_actions(random.Random(7), 300)
    for a in actions:
        a["sim_time_s"] += 0.8
    without, with_c0 = calibrate([{"actions": actions}]), calibrate([{"actions": actions}], fit_intercept=True)
    assert with_c0.intercept_s == pytest.approx(0.8, abs=0.05)
    assert with_c0.alpha_g == pytest.approx(TRUE_ALPHA["alpha_g"], rel=0.05)
    assert with_c0.rmse_s < without.rmse_s


def test_nnls_clamps_a_coefficient_the_data_would_make_negative():
    rng = np.random.default_rng(0)
    A = rng.uniform(0, 1, size=(50, 2))
    b = 2.0 * A[:, 0] - 1.0 * A[:, 1]
    x = nnls(A, b)
    assert x[1] == 0.0 and x[0] > 0
    assert np.all(np.linalg.lstsq(A, b, rcond=None)[0] == pytest.approx([2.0, -1.0]))


def test_unfinished_actions_and_unexercised_terms():
    actions = [{"kind": "move", "sim_time_s": 10 * d, "terms": {"d": d, "theta": 0.0, "g": 0}}
               for d in (0.1, 0.2, 0.3, 0.4)]
    actions.append({"kind": "move", "status": "FAILURE", "sim_time_s": 99.0, "terms": {"d": 0.1}})
    fit = calibrate([{"actions": actions}])
    assert fit.n == 4 and fit.alpha_d == pytest.approx(10.0)
    assert fit.unidentified == ("theta", "g")
    with pytest.raises(ValueError):
        calibrate([{"actions": actions[:2]}])


def test_from_files_reads_trial_records_and_bare_action_lines(tmp_path):
    actions = synthetic_actions(random.Random(3), 60)
    trials, log = tmp_path / "trials.jsonl", tmp_path / "run.jsonl"
    trials.write_text(json.dumps({"scene": "pick-place", "actions": actions[:30]}) + "\n")
    log.write_text("".join(json.dumps(a) + "\n" for a in actions[30:]) + json.dumps({"event": "tick"}) + "\n")
    assert len(action_samples([json.loads(log.read_text().splitlines()[-1])])) == 0
    result = calibrate_from_files([trials, log])
    assert result["n"] == 60
    assert result["alpha_theta"] == pytest.approx(TRUE_ALPHA["alpha_theta"], rel=0.1)
    json.dumps(result, allow_nan=False)  # JSON-ready

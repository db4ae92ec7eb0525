"""The per-skill cost model: calibration recovers known per-kind times from synthetic logs,
the model file round-trips and is refused when malformed, and selection prices each action
by its kind."""
from __future__ import annotations

import json
import random

import pytest

from bt_arbrain.cli import main
from bt_arbrain.eval.calibrate import action_samples, calibrate_per_skill, fit_per_skill, plans_of, quality
from bt_arbrain.hand import HandState
from bt_arbrain.selection import PAPER_COST, PerSkillCostModel, SkillTime, cost_model, sequence_cost
from bt_arbrain.skills import CostTerms
from bt_arbrain.types import AtomicAction

#: Per-kind truths: a slow descend, a quick move with a settling constant, a gripper wait.
TRUTH = {"move": SkillTime(alpha_d=4.0, alpha_theta=0.5, intercept_s=0.2),
         "descend": SkillTime(alpha_d=20.0),
         "close": SkillTime(alpha_g=0.45)}


def plan_record(rng: random.Random, noise_s: float = 0.02) -> dict:
    """A trial record of one pick: move, descend, close, with times from TRUTH plus noise."""
    actions = []
    for kind in ("move", "descend", "close"):
        terms = {"move": CostTerms(rng.uniform(0.1, 0.8), rng.uniform(0.0, 1.5), 0),
                 "descend": CostTerms(rng.uniform(0.05, 0.15), 0.0, 0),
                 "close": CostTerms(0.0, 0.0, 1)}[kind]
        t = TRUTH[kind].of(terms) + rng.gauss(0.0, noise_s)
        actions.append({"kind": kind, "status": "SUCCESS", "sim_time_s": t,
                        "terms": {"d": terms.d, "theta": terms.theta, "g": terms.g}})
    return {"scene": "pick-place", "actions": actions}


def test_recovers_each_kinds_coefficients():
    rng = random.Random(1)
    model = fit_per_skill(action_samples(plan_record(rng) for _ in range(200)))
    for kind, truth in TRUTH.items():
        fitted = model.skills[kind]
        for name in ("alpha_d", "alpha_theta", "alpha_g", "intercept_s"):
            assert getattr(fitted, name) == pytest.approx(getattr(truth, name), abs=0.03 + 0.03 * getattr(truth, name))


def test_fit_quality_is_reported_in_sample_cross_validated_and_against_the_paper():
    rng = random.Random(2)
    records = [plan_record(rng) for _ in range(120)]
    result = calibrate_per_skill(records)
    fit = result["fit"]
    assert fit["in_sample"]["r2"] > 0.99 and fit["in_sample"]["plans"] == 120
    assert fit["in_sample"]["plan_median_rel_error"] < 0.02
    assert len(fit["cross_validated"]) == 2 and all(f["r2"] > 0.99 for f in fit["cross_validated"])
    # The paper's real-robot α do not predict these times (R² far below the fit's).
    assert fit["paper_alpha_on_same_actions"]["r2"] < 0.5
    json.dumps(result, allow_nan=False)


def test_a_plan_with_a_failed_action_is_no_plan():
    rng = random.Random(3)
    ok, broken = plan_record(rng), plan_record(rng)
    broken["actions"][1]["status"] = "FAILURE"
    assert len(plans_of([ok, broken, {"kind": "move", "terms": {}}])) == 1


def test_model_file_round_trips_and_is_chosen_by_cost(tmp_path):
    rng = random.Random(4)
    result = calibrate_per_skill([plan_record(rng) for _ in range(40)])
    path = tmp_path / "cost.json"
    path.write_text(json.dumps(result))
    model = cost_model(str(path))
    assert isinstance(model, PerSkillCostModel) and model.name == str(path)
    assert model.skills["descend"].alpha_d == pytest.approx(result["skills"]["descend"]["alpha_d"])
    assert cost_model("paper") is PAPER_COST
    assert isinstance(cost_model("calibrated"), PerSkillCostModel)  # the packaged fit
    samples = action_samples([plan_record(rng) for _ in range(30)])
    assert quality(model, samples, []).r2 > 0.99


@pytest.mark.parametrize("content, why", [("{", "not JSON"), ('{"model": "linear"}', "not a per-skill"),
                                          ('{"model": "per-skill", "skills": {"move": {"alpha_d": -1}}, '
                                           '"fallback": {}}', ">= 0")])
def test_a_bad_model_file_is_a_one_line_error(tmp_path, content, why):
    path = tmp_path / "bad.json"
    path.write_text(content)
    with pytest.raises(ValueError, match=why):
        cost_model(str(path))
    with pytest.raises(ValueError, match="neither paper nor calibrated"):
        cost_model(str(tmp_path / "missing.json"))


def test_run_with_an_unknown_cost_model_is_bad_input(capsys):
    assert main(["run", "put all blocks in the bowl", "--scene", "pick-place", "--cost", "fastest"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--cost" in err[0]


def test_sequence_cost_prices_each_action_by_its_kind():
    model = PerSkillCostModel(TRUTH, fallback=SkillTime(alpha_d=1.0))
    start = HandState((0.4, 0.0, 0.3, 0.0))
    actions = [AtomicAction("move", target="b", xi={"pose": [0.5, 0.0, 0.3, 0.0]}),
               AtomicAction("descend", target="b", xi={"z": 0.2}),
               AtomicAction("close", target="b")]
    cost, terms = sequence_cost(model, start, actions)
    assert terms.d == pytest.approx(0.2) and terms.g == 1
    assert cost == pytest.approx((0.2 + 4.0 * 0.1) + 20.0 * 0.1 + 0.45)
    assert sequence_cost(PAPER_COST, start, actions)[0] == pytest.approx(27.39 * 0.2 + 1.23)

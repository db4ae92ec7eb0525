"""The paper's metric formulas on hand-made records."""
from __future__ import annotations

import math
import statistics

import pytest

from bt_arbrain.eval.metrics import by_category, condition_stats, mean_sd, summarize, wilson_interval
from bt_arbrain.eval.report import fmt_mean_sd, fmt_sr_ablation, fmt_sr_comparison, fmt_time

GROUP = ("pyramid-flat", "full", "rules", "none")


def rec(success: bool, tp: float, sim_time: float | None = 100.0, **extra) -> dict:
    return {"scene": "pyramid-flat", "variant": "full", "planner": "rules", "fault": "none", "seed": 0,
            "success": success, "task_progress": tp, "sim_time_s": sim_time, "wall_time_s": 2.0,
            "replans": 1, "plan_cost_s": 80.0, **extra}


def test_mean_sd_is_the_sample_standard_deviation():
    values = [100.0, 100.0, 100.0, 100.0, 83.33]
    mean, sd = mean_sd(values)
    assert mean == pytest.approx(statistics.mean(values))
    assert sd == pytest.approx(statistics.stdev(values))  # ddof = 1, not pstdev
    assert sd != pytest.approx(statistics.pstdev(values))


def test_mean_sd_of_one_value_has_zero_sd_and_empty_raises():
    assert mean_sd([42.0]) == (42.0, 0.0)
    with pytest.raises(ValueError):
        mean_sd([])


def test_paper_row_is_reproduced_from_its_trials():
    # Pyramid–Flat, ActionReasoning 2.0: 4/5 succeed, TP 96.67 ± 7.45 (one trial at 5/6 bricks).
    records = [rec(True, 100.0)] * 4 + [rec(False, 100 * 5 / 6, sim_time=400.0)]
    s = condition_stats(GROUP, records)
    assert (s.n_success, s.n, s.sr_pct) == (4, 5, 80.0)
    assert fmt_mean_sd(s.tp_mean, s.tp_sd) == "96.67 ± 7.45"
    assert fmt_sr_comparison(s.n_success, s.n) == "80; 4/5"
    assert fmt_sr_ablation(s.n_success, s.n) == "4/5 (80)"


def test_completion_time_is_over_successful_trials_only():
    records = [rec(True, 100.0, 300.0), rec(True, 100.0, 320.0), rec(False, 40.0, 1000.0)]
    s = condition_stats(GROUP, records)
    assert s.n_time == 2
    assert s.time_mean_s == pytest.approx(310.0)
    assert s.time_sd_s == pytest.approx(statistics.stdev([300.0, 320.0]))
    assert s.tp_mean == pytest.approx(80.0)  # TP still over all trials


def test_no_success_gives_dashes_and_one_success_a_bare_mean():
    none_ok = condition_stats(GROUP, [rec(False, 10.0), rec(False, 20.0)])
    assert none_ok.time_mean_s is None and none_ok.cost_ratio_mean is None
    assert fmt_time(none_ok.time_mean_s, none_ok.time_sd_s, none_ok.n_time) == "--"
    one_ok = condition_stats(GROUP, [rec(True, 100.0, 93.0), rec(False, 20.0)])
    assert fmt_time(one_ok.time_mean_s, one_ok.time_sd_s, one_ok.n_time) == "93.0"


def test_missing_or_null_fields_count_as_zero_progress_and_no_time():
    s = condition_stats(GROUP, [rec(True, 100.0, sim_time=None), rec(False, None)])  # type: ignore[arg-type]
    assert s.tp_mean == 50.0 and s.n_time == 0 and s.time_mean_s is None


def test_cost_ratio_is_executed_over_predicted_for_successes():
    s = condition_stats(GROUP, [rec(True, 100.0, 100.0), rec(True, 100.0, 120.0), rec(False, 0.0, 500.0)])
    assert s.cost_ratio_mean == pytest.approx((100 / 80 + 120 / 80) / 2)
    assert s.n_cost_ratio == 2


def test_wilson_interval_brackets_the_rate_and_stays_in_range():
    lo, hi = wilson_interval(10, 10)
    assert hi == pytest.approx(100.0) and 65 < lo < 75  # 95 % lower bound for 10/10 is about 72 %
    lo, hi = wilson_interval(0, 5)
    assert lo == 0.0 and 0 < hi < 100
    lo, hi = wilson_interval(2, 5)
    assert lo < 40 < hi


def test_summarize_groups_and_orders_like_the_paper():
    records = [{**rec(True, 100.0), "scene": sc, "variant": v}
               for sc in ("pyramid-irregular", "pick-place", "clean-board")
               for v in ("no-cost-selection", "full")]
    stats = summarize(records)
    assert [(s.scene, s.variant) for s in stats] == [
        ("clean-board", "full"), ("clean-board", "no-cost-selection"),
        ("pick-place", "full"), ("pick-place", "no-cost-selection"),
        ("pyramid-irregular", "full"), ("pyramid-irregular", "no-cost-selection")]
    assert all(s.n == 1 and not math.isnan(s.tp_sd) for s in stats)


def test_tabletop_records_are_broken_down_by_their_category():
    records = [rec(True, 100.0, scene="tabletop", category="sussman"),
               rec(False, 50.0, scene="tabletop", category="sussman"),
               rec(True, 100.0, scene="tabletop", category="block_on_block"),
               rec(True, 100.0, scene="pick-place")]
    rows = by_category(records)
    assert [(c, s.n, s.n_success) for c, s in rows] == [("block_on_block", 1, 1), ("sussman", 2, 1)]
    assert rows[1][1].tp_mean == 75.0
    assert by_category([rec(True, 100.0)]) == []

"""bench_controller.run(): the keys the CLI reports, and the accuracy targets (timing
targets live in `arbrain bench controller`, not in a timed test)."""
from __future__ import annotations

from bt_arbrain.eval import bench_controller


def test_run_reports_accuracy_within_targets():
    r = bench_controller.run()
    for key in ("step_us_median", "step_us_p99", "max_limit_violation", "final_pos_err_mm", "final_rot_err_deg"):
        assert isinstance(r[key], float)
    assert r["max_limit_violation"] <= 1e-6
    assert r["final_pos_err_mm"] <= 0.5 and r["final_rot_err_deg"] <= 0.1
    assert 0.0 < r["step_us_median"] <= r["step_us_p99"]

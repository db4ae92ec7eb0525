"""bench_controller.run(): the keys the CLI reports, the accuracy targets, and limit figures
that mean something: in the limit cases the bounds are reached and still hold (timing
targets live in `arbrain bench controller`, not in a timed test)."""
from __future__ import annotations

import pytest

from bt_arbrain.eval import bench_controller


@pytest.fixture(scope="module")
def report() -> dict:
    return bench_controller.run()


def test_standard_motion_is_accurate(report):
    for key in ("step_us_median", "step_us_p99", "max_limit_violation", "final_pos_err_mm", "final_rot_err_deg"):
        assert isinstance(report[key], float)
    assert report["final_pos_err_mm"] <= 0.5 and report["final_rot_err_deg"] <= 0.1
    assert 0.0 < report["step_us_median"] <= report["step_us_p99"]
    assert report["max_limit_violation"] <= 1e-9
    assert report["position_margin_rad"] > 0.1  # the standard motion stays far from the bounds


def test_an_unreachable_target_drives_joints_to_their_speed_bounds_without_crossing_them(report):
    assert report["unreachable_speed_margin_rad_s"] == pytest.approx(0.0, abs=1e-6)
    assert report["unreachable_max_limit_violation"] <= 1e-9 and report["unreachable_refused_steps"] == 0


def test_a_wrist_turn_past_its_range_stops_on_the_position_bound(report):
    assert report["grazing_position_margin_rad"] == pytest.approx(0.0, abs=1e-6)
    assert report["grazing_max_limit_violation"] <= 1e-9 and report["grazing_refused_steps"] == 0


def test_a_long_random_tour_stays_inside_the_limit_margin(report):
    """The posture tour (80 random top-down poses over the table, random yaws, QP on the
    kinematic model at 240 Hz, each target held until within 1.5 mm, the wrist choosing
    each yaw): every target is reached, and no joint comes within 0.1 rad of its limit.
    Driving every yaw as asked, the same tour folds the arm against its limits."""
    assert report["tour_poses"] == 80
    assert report["tour_targets_missed"] == 0 and report["tour_max_yaw_error_rad"] < 0.02
    assert report["tour_min_limit_margin_rad"] >= 0.1
    assert report["tour_unturned_min_limit_margin_rad"] < 0.1 and report["tour_unturned_targets_missed"] > 0

"""`arbrain bench franka --robot-ip ADDR`: the Franka path's figures against an arm or a
Franka-protocol simulator (franky-sim: start it with `franky-sim`, then pass the address
it prints).

- static_error_mm: how far the grasp point settles from a held joint target's (the
  arm's own servo: the floor under any tracking figure);
- line_*: a 20 cm Cartesian line at 0.15 m/s driven by the brain's controller: the
  largest distance from the line and the final distance from the goal (mm);
- stream_*: every command streamed during >= `periods` periods of motion back and forth
  (lines, a preempted line, a joint-space jump): periods, missed periods, and the largest
  fraction of the FR3's velocity, acceleration and jerk bounds used (<= 1 holds).
"""
from __future__ import annotations

from typing import Any

import numpy as np

from bt_arbrain.hardware.contract import drive_line, hold, static_error
from bt_arbrain.hardware.franka import FrankaRobot

#: franky-sim's arm at power-on (rad): elbow bent 90 degrees, hand down; the bench (and the
#: tests against franky-sim) start from here.
FRANKY_SIM_START = np.array([0.0, 0.0, 0.0, -1.57, 0.0, 1.57, 0.785])


def run(address: str, periods: int = 10_000) -> dict[str, Any]:
    with FrankaRobot(address) as arm:
        arm.go_to(FRANKY_SIM_START)
        base = static_error(arm)
        line = drive_line(arm, (0.0, 0.20, 0.0))
        moves = [(0.0, -0.20, 0.0), (0.10, 0.0, -0.10), (-0.10, 0.0, 0.10)]
        k = 0
        while arm.monitor.stats().periods < periods:
            drive_line(arm, moves[k % len(moves)], v_max=0.25, stop_after=0.4 if k % 4 == 3 else None)
            if k % 5 == 4:
                hold(arm, FRANKY_SIM_START + np.array([0.2, 0.0, 0.0, 0.0, 0.0, 0.0, -0.2]), 1.0)
                hold(arm, FRANKY_SIM_START, 1.5)
            k += 1
        stats = arm.monitor.stats()
    return {
        "address": address,
        "static_error_mm": round(base * 1000.0, 3),
        "line_cross_track_mm": round(line.cross_track * 1000.0, 3),
        "line_final_error_mm": round(line.final_error * 1000.0, 3),
        "line_reached": line.reached,
        "line_within_static_plus_1mm": bool(max(line.cross_track, line.final_error) <= base + 0.001),
        "stream_periods": stats.periods,
        "stream_missed_periods": stats.missed,
        "stream_velocity_of_bound": round(stats.velocity, 6),
        "stream_acceleration_of_bound": round(stats.acceleration, 6),
        "stream_jerk_of_bound": round(stats.jerk, 6),
        "stream_outside_position_bounds_rad": stats.outside,
    }

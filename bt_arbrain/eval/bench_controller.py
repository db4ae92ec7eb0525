"""Controller benchmark: the standard motion on the kinematic model at 1 kHz.

Standard motion: a 20 cm straight line along base y with a 30 deg yaw, grasp frame pointing
down at z = 0.25 m (LinearTrajectory, 0.25 m/s, 1 rad/s), then up to 0.5 s of settling at the
goal. Kinematic model: q <- q_next, no physics. Timed: `CartesianQPController.step` alone
(kinematics + QP + checks), with the garbage collector paused so that its pauses do not
land in the percentiles.

    python -m bt_arbrain.eval.bench_controller        # prints the JSON of run(compare=True)
"""
from __future__ import annotations

import contextlib
import gc
import json
import math
import os
import sys
import time
import warnings
from typing import Iterator

import numpy as np
import pybullet_data

from bt_arbrain.control import CartesianQPController, ControlError, LinearTrajectory, PandaKinematics
from bt_arbrain.control.solvers import BoxQPSolver, make_solver
from bt_arbrain.geometry import pose_from_xyzyaw, rotation_angle

DT = 1e-3
START = (0.4, -0.1, 0.25, 0.0)
GOAL = (0.4, 0.1, 0.25, math.radians(30.0))
SETTLE_S = 0.5
#: Out of reach (1.2 m away, wrist twisted): drives joints into position and speed bounds.
UNREACHABLE = (1.2, 0.3, 0.4, 3.0)
#: Backends compared by `run(compare=True)`; the first is the controller's default.
SOLVERS = ("daqp", "osqp", "qpsolvers+daqp", "qpsolvers+osqp")
URDF = os.path.join(pybullet_data.getDataPath(), "franka_panda", "panda.urdf")


@contextlib.contextmanager
def _quiet_stdout() -> Iterator[None]:
    """Silence C-level stdout (OSQP 1.x prints a polishing note on every solve)."""
    sys.stdout.flush()
    saved = os.dup(1)
    with open(os.devnull, "w") as null:
        os.dup2(null.fileno(), 1)
        try:
            yield
        finally:
            os.dup2(saved, 1)
            os.close(saved)


def _standard_run(kin: PandaKinematics, solver: str) -> dict:
    ctrl = CartesianQPController(kin, DT, solver=solver)
    T_start, T_goal = pose_from_xyzyaw(START), pose_from_xyzyaw(GOAL)
    q = kin.ik(T_start, kin.nominal, tol_pos=1e-6, tol_rot=1e-6)
    traj = LinearTrajectory(T_start, T_goal, v_max=0.25, w_max=1.0)
    lim = kin.limits
    n = int(round((traj.duration + SETTLE_S) / DT))
    times = np.empty(n)
    violation = 0.0
    gc_was_enabled = gc.isenabled()
    gc.disable()
    try:
        for k in range(n):
            T, twist = traj.sample(k * DT)
            t0 = time.perf_counter_ns()
            q_next = ctrl.step(q, T, twist)
            times[k] = time.perf_counter_ns() - t0
            step_over = float(np.max(np.abs(q_next - q) - lim.velocity * DT))
            violation = max(violation, lim.violation(q_next), step_over)
            q = q_next
    finally:
        if gc_was_enabled:
            gc.enable()
    T_end = kin.fk(q)
    return {
        "solver": ctrl.solver.name,
        "steps": n,
        "step_us_median": float(np.median(times) / 1e3),
        "step_us_p99": float(np.percentile(times, 99) / 1e3),
        "max_limit_violation": violation,
        "final_pos_err_mm": float(np.linalg.norm(T_end[:3, 3] - T_goal[:3, 3]) * 1e3),
        "final_rot_err_deg": math.degrees(rotation_angle(T_end[:3, :3], T_goal[:3, :3])),
    }


class _RecordingSolver:
    """Wraps a backend and records how far its raw answers leave their box (rad/s)."""

    def __init__(self, inner: BoxQPSolver) -> None:
        self.inner = inner
        self.name = inner.name
        self.worst = 0.0

    def solve(self, H: np.ndarray, f: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray | None:
        x = self.inner.solve(H, f, lo, hi)
        if x is not None:
            self.worst = max(self.worst, float(np.max(lo - x)), float(np.max(x - hi)))
        return x


def _unreachable_run(kin: PandaKinematics, solver: str, steps: int = 2000) -> dict:
    """Drive at an unreachable target (position and velocity bounds active): the backend's
    raw box violation (rad per step) and whether the controller had to refuse a step."""
    rec = _RecordingSolver(make_solver(solver))
    ctrl = CartesianQPController(kin, DT, solver=rec)
    q, T = kin.nominal.copy(), pose_from_xyzyaw(UNREACHABLE)
    refused = 0
    for _ in range(steps):
        try:
            q = ctrl.step(q, T)
        except ControlError:
            refused += 1  # hold q, as a caller would, and try again next period
    return {"unreachable_raw_violation": rec.worst * DT, "unreachable_refused_steps": refused}


def run(solver: str = "daqp", compare: bool = False) -> dict:
    """Benchmark the controller with `solver`: {"step_us_median", "step_us_p99",
    "max_limit_violation" (rad), "final_pos_err_mm", "final_rot_err_deg", "solver", "steps"};
    with compare=True also {"comparison": {solver name: the same dict plus the unreachable-
    target run}} over SOLVERS ("qpsolvers+osqp" is OSQP with its default tolerances)."""
    kin = PandaKinematics(URDF)
    _standard_run(kin, solver)  # warm-up: imports, first-call allocations
    result = _standard_run(kin, solver)
    if compare:
        result["comparison"] = {}
        for name in SOLVERS:
            with _quiet_stdout(), warnings.catch_warnings():
                warnings.simplefilter("ignore")  # qpsolvers' dense-to-sparse note for OSQP
                r = _standard_run(kin, name) | _unreachable_run(kin, name)
            result["comparison"][r["solver"]] = {k: v for k, v in r.items() if k != "solver"}
    return result


if __name__ == "__main__":
    print(json.dumps(run(compare=True)))

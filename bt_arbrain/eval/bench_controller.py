"""Controller benchmark on the kinematic model at 1 kHz: speed on the standard motion, and
the limits held where they bind.

- Standard motion: a 20 cm straight line along base y with a 30 deg yaw, grasp frame
  pointing down at z = 0.25 m (LinearTrajectory, 0.25 m/s, 1 rad/s), then up to 0.5 s of
  settling at the goal. Timed: `CartesianQPController.step` alone (kinematics + QP +
  checks), with the garbage collector paused so that its pauses do not land in the
  percentiles. Its joints stay far from every bound, so its limit figure proves little.
- Limit cases, where the bounds are active: an unreachable target (1.2 m away, wrist
  twisted) that drives joints into their position and speed bounds, and a wrist turn that
  runs joint 7 into its position bound. Each reports the largest violation beside the
  closest approach to each kind of bound: position margin (rad, min over joints and steps
  of the distance to the nearer bound; about 0 where a bound was reached) and speed margin
  (rad/s, min of bound - |speed|; about 0 where the speed bound bound).
- Posture: a tour of TOUR_POSES random top-down poses with random yaws over the table,
  each reached along a straight line at the simulator's 240 Hz and held (at most 3 s)
  until within 1.5 mm, the wrist choosing each yaw (control.wrist): the smallest
  joint-limit margin over the tour (rad) and the targets missed, beside the same tour
  with every yaw driven as asked ("tour_unturned_*").
Kinematic model throughout: q <- q_next, no physics.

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
from dataclasses import dataclass
from typing import Iterator

import numpy as np
import pybullet_data

from bt_arbrain.control import CartesianQPController, ControlError, LinearTrajectory, PandaKinematics
from bt_arbrain.control.margin import limit_margin
from bt_arbrain.control.solvers import BoxQPSolver, make_solver
from bt_arbrain.control.wrist import choose_wrist_turns
from bt_arbrain.geometry import pose_from_xyzyaw, rotation_angle, yaw_of
from bt_arbrain.verification.arm import grasp_yaw_error

DT = 1e-3
START = (0.4, -0.1, 0.25, 0.0)
GOAL = (0.4, 0.1, 0.25, math.radians(30.0))
SETTLE_S = 0.5
#: Out of reach (1.2 m away, wrist twisted): drives joints into position and speed bounds.
UNREACHABLE = (1.2, 0.3, 0.4, 3.0)
#: A wrist turn past joint 7's range at a reachable position: the yaw keeps asking for more
#: than the joint has (the controller may only approach its bound).
GRAZE_START = (0.45, 0.0, 0.3, 0.0)
GRAZE_YAW_RATE = 1.0  # rad/s of commanded yaw, held for GRAZE_S
GRAZE_S = 6.0
#: The posture tour: poses, the table box they are drawn from (x, y, z ranges, m), the
#: control period (s), the hold before a target counts as missed (s) and its tolerance (m).
TOUR_POSES = 80
TOUR_BOX = ((0.35, 0.65), (-0.25, 0.25), (0.05, 0.35))
TOUR_DT = 1.0 / 240.0
TOUR_HOLD_S = 3.0
TOUR_TOL = 1.5e-3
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


class _Bounds:
    """Running limit figures of a joint trajectory: the largest violation (rad, of a
    position bound or of speed x DT) and the closest approach to each kind of bound."""

    def __init__(self, kin: PandaKinematics) -> None:
        self.lim = kin.limits
        self.violation = 0.0
        self.position_margin = math.inf
        self.speed_margin = math.inf

    def add(self, q: np.ndarray, q_next: np.ndarray) -> None:
        lim = self.lim
        speed = np.abs(q_next - q) / DT
        self.violation = max(self.violation, lim.violation(q_next), float(np.max(speed - lim.velocity)) * DT)
        self.position_margin = min(self.position_margin, float(np.min(np.minimum(q_next - lim.lower,
                                                                                    lim.upper - q_next))))
        self.speed_margin = min(self.speed_margin, float(np.min(lim.velocity - speed)))

    def figures(self, prefix: str = "") -> dict:
        return {f"{prefix}max_limit_violation": self.violation, f"{prefix}position_margin_rad": self.position_margin,
                f"{prefix}speed_margin_rad_s": self.speed_margin}


def _standard_run(kin: PandaKinematics, solver: str) -> dict:
    ctrl = CartesianQPController(kin, DT, solver=solver)
    T_start, T_goal = pose_from_xyzyaw(START), pose_from_xyzyaw(GOAL)
    q = kin.ik(T_start, kin.nominal, tol_pos=1e-6, tol_rot=1e-6)
    traj = LinearTrajectory(T_start, T_goal, v_max=0.25, w_max=1.0)
    n = int(round((traj.duration + SETTLE_S) / DT))
    times = np.empty(n)
    bounds = _Bounds(kin)
    gc_was_enabled = gc.isenabled()
    gc.disable()
    try:
        for k in range(n):
            T, twist = traj.sample(k * DT)
            t0 = time.perf_counter_ns()
            q_next = ctrl.step(q, T, twist)
            times[k] = time.perf_counter_ns() - t0
            bounds.add(q, q_next)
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
        **bounds.figures(),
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
    """Drive at an unreachable target (position and velocity bounds active): the limit
    figures, the backend's raw box violation (rad per step) and the steps the controller
    had to refuse."""
    rec = _RecordingSolver(make_solver(solver))
    ctrl = CartesianQPController(kin, DT, solver=rec)
    q, T = kin.nominal.copy(), pose_from_xyzyaw(UNREACHABLE)
    bounds, refused = _Bounds(kin), 0
    for _ in range(steps):
        try:
            q_next = ctrl.step(q, T)
        except ControlError:
            refused += 1  # hold q, as a caller would, and try again next period
            continue
        bounds.add(q, q_next)
        q = q_next
    return {**bounds.figures("unreachable_"), "unreachable_raw_violation": rec.worst * DT,
            "unreachable_refused_steps": refused}


def _grazing_run(kin: PandaKinematics, solver: str) -> dict:
    """Turn the wrist at GRAZE_YAW_RATE for GRAZE_S from GRAZE_START: joint 7 reaches its
    bound and must stay on it while the target yaw runs on."""
    ctrl = CartesianQPController(kin, DT, solver=solver)
    x, y, z, yaw = GRAZE_START
    q = kin.ik(pose_from_xyzyaw(GRAZE_START), kin.nominal, tol_pos=1e-6, tol_rot=1e-6)
    bounds, refused = _Bounds(kin), 0
    for k in range(int(round(GRAZE_S / DT))):
        T = pose_from_xyzyaw((x, y, z, yaw + GRAZE_YAW_RATE * k * DT))
        try:
            q_next = ctrl.step(q, T)
        except ControlError:
            refused += 1
            continue
        bounds.add(q, q_next)
        q = q_next
    return {**bounds.figures("grazing_"), "grazing_refused_steps": refused}


@dataclass(frozen=True)
class TourResult:
    """A posture tour: the smallest joint-limit margin (rad) and its joint (1-based), the
    targets not reached within TOUR_TOL after TOUR_HOLD_S, and the largest yaw error at
    the targets modulo the grasp's half-turn symmetry (rad)."""

    min_margin_rad: float
    joint: int
    missed: int
    max_yaw_error_rad: float


def random_tour(kin: PandaKinematics, seed: int = 4, poses: int = TOUR_POSES, wrist: bool = True,
                solver: str = "daqp") -> TourResult:
    """Drive the tour of `poses` random targets (seeded) from the nominal posture; `wrist`:
    let `choose_wrist_turns` pick each yaw's half-turn twin where the planned one would
    run a joint into its limit."""
    rng = np.random.default_rng(seed)
    ctrl = CartesianQPController(kin, TOUR_DT, solver=solver)
    q = kin.nominal.copy()
    worst = limit_margin(q, kin.limits)
    missed, yaw_err = 0, 0.0

    def track(q_next: np.ndarray) -> np.ndarray:
        nonlocal worst
        m = limit_margin(q_next, kin.limits)
        worst = m if m.margin < worst.margin else worst
        return q_next

    for _ in range(poses):
        target = tuple(float(rng.uniform(*r)) for r in TOUR_BOX) + (float(rng.uniform(-math.pi, math.pi)),)
        chosen = choose_wrist_turns(kin, q, [target]).waypoints[0] if wrist else target
        T_goal = pose_from_xyzyaw(chosen)
        traj = LinearTrajectory(kin.fk(q), T_goal, v_max=0.5, w_max=2.0)
        for k in range(int(math.ceil(traj.duration / TOUR_DT))):
            T, twist = traj.sample(k * TOUR_DT)
            q = track(ctrl.step(q, T, twist))
        for _ in range(int(TOUR_HOLD_S / TOUR_DT)):
            if np.linalg.norm(kin.fk(q)[:3, 3] - T_goal[:3, 3]) < TOUR_TOL:
                break
            q = track(ctrl.step(q, T_goal))
        reached = kin.fk(q)
        missed += int(np.linalg.norm(reached[:3, 3] - T_goal[:3, 3]) >= TOUR_TOL)
        yaw_err = max(yaw_err, grasp_yaw_error(target[3], yaw_of(reached)))
    return TourResult(worst.margin, worst.joint + 1, missed, yaw_err)


def _tour_run(kin: PandaKinematics, solver: str) -> dict:
    out = {}
    for prefix, wrist in (("tour_", True), ("tour_unturned_", False)):
        t = random_tour(kin, wrist=wrist, solver=solver)
        out |= {f"{prefix}min_limit_margin_rad": t.min_margin_rad, f"{prefix}margin_joint": t.joint,
                f"{prefix}targets_missed": t.missed, f"{prefix}max_yaw_error_rad": t.max_yaw_error_rad}
    return out | {"tour_poses": TOUR_POSES}


def run(solver: str = "daqp", compare: bool = False) -> dict:
    """Benchmark the controller with `solver`: the standard motion {"step_us_median",
    "step_us_p99", "max_limit_violation" (rad), "position_margin_rad", "speed_margin_rad_s",
    "final_pos_err_mm", "final_rot_err_deg", "solver", "steps"}, the limit cases
    ("unreachable_*", "grazing_*": the same limit figures, refused steps), the posture
    tour ("tour_*", "tour_unturned_*": smallest limit margin, its joint, targets missed); with
    compare=True also {"comparison": {solver name: the standard and unreachable runs}} over
    SOLVERS ("qpsolvers+osqp" is OSQP with its default tolerances)."""
    kin = PandaKinematics(URDF)
    _standard_run(kin, solver)  # warm-up: imports, first-call allocations
    result = (_standard_run(kin, solver) | _unreachable_run(kin, solver) | _grazing_run(kin, solver)
              | _tour_run(kin, solver))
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

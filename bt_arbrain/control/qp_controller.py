"""Differential inverse kinematics as a box-constrained QP, one control period per step.

Decision variable: joint velocity qd (rad/s) held for one period dt, q_next = q + qd dt.

    min_qd  ||J qd - v||^2_W  +  lambda ||qd||^2  +  mu ||qd - k_post (q_nom - q)||^2
                              +  nu ||N (qd - k_null (q_nom - q))||^2
    s.t.    lo(q) <= qd dt <= hi(q)     (position limits on q + qd dt, |qd| <= v_max)

with J the 6x7 LOCAL_WORLD_ALIGNED Jacobian of the grasp frame, W = diag(1,1,1, w_rot x3)
and the desired twist v = v_ff + K [p* - p; log3(R* R^T)] (m/s, rad/s, base-frame axes),
each half capped in norm. lambda damps the step near singularities; the posture terms pull
the one redundant degree of freedom towards q_nom so the elbow does not drift. The small
full-space one (mu) leaves a steady-state pose bias of about mu k_post |q - q_nom| / K
(~2e-5 m per rad with the defaults), far below tolerance; the strong one (nu) acts only in
the task's null space, N = I - J+ J with a damped pseudo-inverse, so it never pulls the
hand off its path. The full-space term alone is too weak where the shoulder and upper-arm
axes line up (joint 2 near 0): there joints 1 and 3 spin against each other freely, and a
long tour of the table folds the arm against its limits (tests/control/test_wrist.py).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .errors import ControlError
from .kinematics import PandaKinematics, pose_error
from .solvers import BoxQPSolver, make_solver

#: Largest distance (rad) a QP answer may lie outside its box before the step is refused
#: (active-set DAQP lands on bounds exactly; tight-tolerance OSQP within ~1e-9).
LIMIT_TOLERANCE = 1e-7


@dataclass(frozen=True)
class QPGains:
    """Tuning of the differential IK QP (units in brackets).

    kp_pos, kp_rot: pose-error feedback gains K [1/s]; w_rot: weight of the angular rows
    relative to the linear ones [m^2/rad^2]; damping: lambda [-]; posture_weight: mu [-];
    nullspace_weight: nu, the posture pull in the task's null space [-]; nullspace_gain:
    its rate k_null [1/s] (the elbow's self-motion is k_null (q_nom - q), gentle enough not
    to jolt a hand pressing on a surface); nullspace_damping: the pseudo-inverse's damping
    [m^2]; posture_gain: k_post [1/s]; max_lin_speed [m/s] and max_ang_speed [rad/s] cap the
    desired twist so that a far target is approached along a straight line, not a
    limit-saturated curve.
    """

    kp_pos: float = 40.0
    kp_rot: float = 40.0
    w_rot: float = 0.3
    damping: float = 1e-5
    posture_weight: float = 1e-4
    nullspace_weight: float = 1.0
    nullspace_gain: float = 0.5
    nullspace_damping: float = 1e-4
    posture_gain: float = 1.0
    max_lin_speed: float = 0.5
    max_ang_speed: float = 2.0


def _cap(v: np.ndarray, limit: float) -> None:
    """Scale v in place down to norm `limit` when longer."""
    n2 = float(v @ v)
    if n2 > limit * limit:
        v *= limit / math.sqrt(n2)


class CartesianQPController:
    """Tracks a grasp-frame pose target with one QP per control period `dt` (s).

    `step` never returns a q outside the controller's joint limits or faster than their
    velocity limits; anything unsafe raises ControlError instead (nothing to command).
    """

    def __init__(
        self,
        kin: PandaKinematics,
        dt: float,
        gains: QPGains = QPGains(),
        solver: str | BoxQPSolver = "daqp",
        q_nominal: np.ndarray | None = None,
    ) -> None:
        if dt <= 0.0:
            raise ValueError("dt must be positive")
        self.kin = kin
        self.dt = float(dt)
        self.gains = gains
        self.solver = make_solver(solver) if isinstance(solver, str) else solver
        self.q_nominal = kin.nominal if q_nominal is None else np.asarray(q_nominal, dtype=float)
        lim = kin.limits
        self._rate_rows = np.stack([lim.lower / self.dt, lim.upper / self.dt])
        self._hard_lower, self._hard_upper = lim.hard_lower, lim.hard_upper
        zero = np.zeros(kin.nq)
        self._rate_floor, self._rate_ceiling = np.stack([-lim.velocity, zero]), np.stack([zero, lim.velocity])
        self._W = np.diag([1.0, 1.0, 1.0, gains.w_rot, gains.w_rot, gains.w_rot])
        self._K = np.array([gains.kp_pos] * 3 + [gains.kp_rot] * 3)
        self._reg = (gains.damping + gains.posture_weight) * np.eye(kin.nq)
        self._posture = gains.posture_weight * gains.posture_gain
        self._eye = np.eye(kin.nq)
        self._nullspace_weight = gains.nullspace_weight
        self._nullspace_damping = gains.nullspace_damping
        self._nullspace_gain = gains.nullspace_gain
        #: Pose error [p* - p; log3(R* R^T)] (m, rad) at the q of the last step.
        self.last_error = np.zeros(6)

    def desired_twist(self, T: np.ndarray, T_target: np.ndarray, v_ff: np.ndarray | None) -> np.ndarray:
        """v = v_ff + K e (m/s, rad/s, base axes), linear and angular halves each capped."""
        self.last_error = pose_error(T_target, T)
        v = self._K * self.last_error
        if v_ff is not None:
            v += v_ff
        _cap(v[:3], self.gains.max_lin_speed)
        _cap(v[3:], self.gains.max_ang_speed)
        return v

    def qd_bounds(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Joint-speed box (rad/s) for one period: |qd| <= v_max and q + qd dt within the
        limits. A joint already beyond a limit may hold or move back, never further out,
        so the box always contains 0 (the QP stays feasible and nothing jumps)."""
        # Both rows at once: [lower / dt - q / dt; upper / dt - q / dt] clipped to
        # [qd_min, 0] and [0, qd_max] (four numpy calls instead of seven).
        rate = self._rate_rows - q / self.dt
        lo, hi = np.minimum(np.maximum(rate, self._rate_floor), self._rate_ceiling)
        return lo, hi

    def step(self, q: np.ndarray, T_target: np.ndarray, v_ff: np.ndarray | None = None) -> np.ndarray:
        """Next joint position (rad) one period after q, moving the grasp frame towards
        T_target (4x4, base frame) with feed-forward twist v_ff (6,) [m/s, rad/s]."""
        q = np.asarray(q, dtype=float)
        # The comparisons are False for NaN, so this also rejects non-finite joints.
        if not ((q >= self._hard_lower) & (q <= self._hard_upper)).all():
            raise ControlError(f"joint positions beyond the robot's limits or not finite: {q.tolist()}")
        T, J = self.kin.fk_jacobian(q)
        v = self.desired_twist(T, T_target, v_ff)
        # This runs every control period: each numpy call on these 6x7 arrays costs about a
        # microsecond of overhead whatever its arithmetic, so the QP is assembled in few,
        # in-place calls.
        JtW = J.T @ self._W
        H = JtW @ J
        H += self._reg
        dq = q - self.q_nominal
        f = self._posture * dq - JtW @ v
        if self._nullspace_weight > 0.0:
            # N = I - J+ J with the damped pseudo-inverse J+ = J^T (J J^T + d I)^-1.
            A = J @ J.T
            A.flat[::7] += self._nullspace_damping
            N = self._eye - np.linalg.solve(A, J).T @ J
            P = N.T @ N
            P *= self._nullspace_weight
            H += P
            f += P @ (self._nullspace_gain * dq)
        lo, hi = self.qd_bounds(q)
        qd = self.solver.solve(H, f, lo, hi)
        if qd is None:
            raise ControlError(f"QP not solved ({self.solver.name})")
        # Project onto the box and refuse a solution that was outside it by more than the
        # tolerance (or NaN): an ADMM / interior-point answer may end slightly outside, and
        # what is commanded must never pass a limit.
        boxed = np.minimum(np.maximum(qd, lo), hi)
        off = float(np.abs(boxed - qd).max()) * self.dt
        if not off <= LIMIT_TOLERANCE:
            raise ControlError(f"QP answer leaves its joint bounds by {off:.2e} rad ({self.solver.name})")
        boxed *= self.dt
        boxed += q
        return boxed

"""Time-parameterised Cartesian paths for the grasp frame (base frame, m, rad, s).

A `LinearTrajectory` moves the position along a straight line and the orientation along
the shortest rotation (slerp), both driven by one path parameter s(t) in [0, 1] with a
trapezoidal speed profile, so translation and rotation start and finish together and each
respects its own speed and acceleration bound. `sample(t)` returns the pose and the
feed-forward twist [v; w] (m/s, rad/s, base-frame axes, i.e. LOCAL_WORLD_ALIGNED).
"""
from __future__ import annotations

import bisect
import math
from dataclasses import dataclass
from functools import cached_property
from typing import Sequence

import numpy as np
import pinocchio as pin


@dataclass(frozen=True)
class TrapezoidProfile:
    """s(t) from 0 to 1 with |s'| <= rate and |s''| <= accel (1/s, 1/s^2); triangular when
    the peak rate cannot be reached."""

    rate: float
    accel: float

    # Cached: the controller samples a profile every control step (240 Hz).
    @cached_property
    def t_accel(self) -> float:
        """Duration (s) of the acceleration (and of the deceleration) phase."""
        return min(self.rate / self.accel, math.sqrt(1.0 / self.accel))

    @cached_property
    def peak(self) -> float:
        return self.accel * self.t_accel

    @cached_property
    def duration(self) -> float:
        ta, peak = self.t_accel, self.peak
        return 2.0 * ta + (1.0 - peak * ta) / peak

    def sample(self, t: float) -> tuple[float, float]:
        """(s, s') at time t (s), clamped to the ends outside [0, duration]."""
        ta, peak, T = self.t_accel, self.peak, self.duration
        if t <= 0.0:
            return 0.0, 0.0
        if t >= T:
            return 1.0, 0.0
        if t < ta:
            return 0.5 * self.accel * t * t, self.accel * t
        if t <= T - ta:
            return 0.5 * peak * ta + peak * (t - ta), peak
        r = T - t
        return 1.0 - 0.5 * self.accel * r * r, self.accel * r


class LinearTrajectory:
    """Straight line from T_start to T_goal (4x4) with slerped orientation.

    Bounds: v_max (m/s), w_max (rad/s), a_max (m/s^2), alpha_max (rad/s^2). The slower of
    translation and rotation sets the common profile, so both finish together.
    """

    def __init__(
        self,
        T_start: np.ndarray,
        T_goal: np.ndarray,
        v_max: float = 0.25,
        w_max: float = 1.0,
        a_max: float = 1.0,
        alpha_max: float = 4.0,
    ) -> None:
        if min(v_max, w_max, a_max, alpha_max) <= 0.0:
            raise ValueError("speed and acceleration bounds must be positive")
        self.T_start = np.array(T_start, dtype=float)
        self.T_goal = np.array(T_goal, dtype=float)
        self._dp = self.T_goal[:3, 3] - self.T_start[:3, 3]
        # Rotation vector in base axes: R(s) = exp(s phi) R_start reaches R_goal at s = 1.
        self._phi = pin.log3(self.T_goal[:3, :3] @ self.T_start[:3, :3].T)
        self._dp_phi = np.concatenate((self._dp, self._phi))  # d(pose)/ds: the twist per unit s'
        self._R_start, self._p_start = self.T_start[:3, :3].copy(), self.T_start[:3, 3].copy()
        length, angle = float(np.linalg.norm(self._dp)), float(np.linalg.norm(self._phi))
        if length == 0.0 and angle == 0.0:
            self._profile: TrapezoidProfile | None = None
        else:
            # Per unit of s the line covers `length` m and `angle` rad: the tighter bound wins.
            rate = min(v_max / length if length else math.inf, w_max / angle if angle else math.inf)
            accel = min(a_max / length if length else math.inf, alpha_max / angle if angle else math.inf)
            self._profile = TrapezoidProfile(rate, accel)

    @property
    def duration(self) -> float:
        """Time (s) from start to goal; 0 when they coincide."""
        return 0.0 if self._profile is None else self._profile.duration

    def sample(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """Pose (4x4) and twist [v; w] (6,) at time t; exactly T_start / T_goal at the ends."""
        if self._profile is None or t >= self.duration:
            return self.T_goal.copy(), np.zeros(6)
        if t <= 0.0:
            return self.T_start.copy(), np.zeros(6)
        s, ds = self._profile.sample(t)
        # Sampled every control period: one SE3 built by pinocchio is fewer numpy calls
        # than filling a 4x4 piece by piece.
        T = pin.SE3(pin.exp3(s * self._phi) @ self._R_start, self._p_start + s * self._dp).homogeneous
        return T, ds * self._dp_phi

class PathTrajectory:
    """Piecewise-linear path through waypoints (4x4 poses), stopping at each one: every
    segment is a LinearTrajectory with its own trapezoidal profile (pushes, wiping strokes)."""

    def __init__(self, waypoints: Sequence[np.ndarray], **bounds: float) -> None:
        if len(waypoints) < 2:
            raise ValueError("a path needs at least two waypoints")
        self.segments = [LinearTrajectory(a, b, **bounds) for a, b in zip(waypoints[:-1], waypoints[1:])]
        self._ends = list(np.cumsum([seg.duration for seg in self.segments]))
        self.T_start = self.segments[0].T_start
        self.T_goal = self.segments[-1].T_goal

    @property
    def duration(self) -> float:
        return float(self._ends[-1])

    def sample(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """Pose and twist at time t (s) from the path's start."""
        k = min(bisect.bisect_right(self._ends, t), len(self.segments) - 1)
        t0 = self._ends[k - 1] if k > 0 else 0.0
        return self.segments[k].sample(t - t0)

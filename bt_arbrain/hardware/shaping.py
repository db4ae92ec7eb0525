"""Joint targets made continuous in velocity, acceleration and jerk for a 1 kHz stream.

The brain's controller sends a new joint target once per its control period (a few ms);
the arm wants one every millisecond, and libfranka aborts the motion ("discontinuity")
when the commanded positions' finite differences exceed the arm's velocity, acceleration
or jerk limits. `JerkLimitedFollower` sits between the two: each millisecond it moves its
own (q, v, a) one step towards the latest target, a cascade of a position loop (with a
braking curve, so it stops at the target) and a velocity loop, through a clamped jerk.
Because the state is integrated exactly as libfranka differentiates it
(v = Δq/dt, a = Δv/dt, j = Δa/dt), the bounds hold for the streamed sequence itself.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class StreamBounds:
    """Per-joint bounds of a streamed command: position (rad), |velocity| (rad/s),
    |acceleration| (rad/s^2), |jerk| (rad/s^3); arrays of shape (7,)."""

    lower: np.ndarray
    upper: np.ndarray
    velocity: np.ndarray
    acceleration: np.ndarray
    jerk: np.ndarray

    def scaled(self, fraction: float) -> "StreamBounds":
        """The same position bounds with velocity, acceleration and jerk scaled by `fraction`."""
        if not 0.0 < fraction <= 1.0:
            raise ValueError(f"fraction must be in (0, 1], got {fraction}")
        return StreamBounds(self.lower, self.upper, self.velocity * fraction, self.acceleration * fraction,
                            self.jerk * fraction)


@dataclass(frozen=True)
class FollowerGains:
    """position: 1/s, how fast a position error becomes a velocity; velocity: 1/s, how fast a
    velocity error becomes an acceleration. Their ratio (5) keeps the cascade from ringing."""

    position: float = 40.0
    velocity: float = 200.0


class JerkLimitedFollower:
    """Streams joint positions towards a moving reference within `StreamBounds`.

    `step(reference, reference_velocity)` returns the next command, dt (s) after the last.
    The reference is clipped into the position bounds; the braking curve
    v = sqrt(2 a |e|), with a at half the acceleration bound (room for the jerk-limited
    ramp), makes the follower stop at the reference instead of overshooting it.
    """

    def __init__(self, bounds: StreamBounds, dt: float, q0: np.ndarray, gains: FollowerGains = FollowerGains()) -> None:
        if dt <= 0.0:
            raise ValueError(f"dt must be > 0, got {dt}")
        self.bounds, self.dt, self.gains = bounds, float(dt), gains
        self.q = np.asarray(q0, float).copy()
        self.v = np.zeros_like(self.q)
        self.a = np.zeros_like(self.q)

    def reset(self, q: np.ndarray) -> None:
        """Start again at rest at q (rad), e.g. after the arm was moved by something else."""
        self.q = np.asarray(q, float).copy()
        self.v[:] = 0.0
        self.a[:] = 0.0

    @property
    def at_rest(self) -> bool:
        """Whether velocity and acceleration are (numerically) zero."""
        return bool(np.all(np.abs(self.v) < 1e-9) and np.all(np.abs(self.a) < 1e-9))

    def step(self, reference: np.ndarray, reference_velocity: np.ndarray | None = None) -> np.ndarray:
        """Next command (rad, (7,)) towards `reference` (rad) moving at `reference_velocity`
        (rad/s, feed-forward; None = still)."""
        b, dt = self.bounds, self.dt
        raw = np.asarray(reference, float)
        r = np.clip(raw, b.lower, b.upper)
        rv = np.zeros_like(r) if reference_velocity is None else np.asarray(reference_velocity, float)
        rv = np.where(r != raw, 0.0, rv)  # a reference held at a bound does not move on
        e = r - self.q
        brake = np.sqrt(2.0 * 0.5 * b.acceleration * np.abs(e))
        v_ref = np.clip(rv + np.sign(e) * np.minimum(self.gains.position * np.abs(e), brake), -b.velocity, b.velocity)
        # Never faster towards a position bound than the arm can stop before it, whatever
        # the reference's feed-forward says (it may stop short of a bound all at once).
        v_ref = np.minimum(v_ref, np.sqrt(2.0 * 0.5 * b.acceleration * np.maximum(b.upper - self.q, 0.0)))
        v_ref = np.maximum(v_ref, -np.sqrt(2.0 * 0.5 * b.acceleration * np.maximum(self.q - b.lower, 0.0)))
        # The acceleration must be rampable to zero (at the jerk bound) before the velocity
        # bound is reached: |a| <= sqrt(2 j (v_max - |v|)) on the side moving outwards.
        head_up = np.sqrt(2.0 * b.jerk * np.maximum(b.velocity - self.v, 0.0))
        head_down = np.sqrt(2.0 * b.jerk * np.maximum(b.velocity + self.v, 0.0))
        a_ref = np.clip(self.gains.velocity * (v_ref - self.v), -np.minimum(b.acceleration, head_down),
                        np.minimum(b.acceleration, head_up))
        jerk = np.clip((a_ref - self.a) / dt, -b.jerk, b.jerk)
        self.a = self.a + jerk * dt
        self.v = self.v + self.a * dt
        self.q = self.q + self.v * dt
        return self.q.copy()


def hold_reference(previous: np.ndarray, latest: np.ndarray, since: float,
                   period: float) -> tuple[np.ndarray, np.ndarray]:
    """(reference rad, its velocity rad/s) `since` s after `latest` arrived, one brain
    `period` after `previous`: a first-order hold, one period behind, so the stream moves
    on a line between targets instead of jumping to each."""
    frac = min(1.0, max(0.0, since / period))
    step = np.asarray(latest, float) - np.asarray(previous, float)
    velocity = step / period if frac < 1.0 else np.zeros_like(step)
    return np.asarray(previous, float) + frac * step, velocity



@dataclass(frozen=True)
class StreamStats:
    """A stream's record: `periods` streamed, `missed` (periods the arm counted beyond one
    per command: a late command), the largest fraction of each bound a streamed command's
    finite differences used (<= 1 means the bound held), and the farthest (rad) a command
    lay outside the position bounds (0 = never)."""

    periods: int
    missed: int
    velocity: float
    acceleration: float
    jerk: float
    outside: float


class StreamMonitor:
    """Checks every streamed command against `StreamBounds` the way libfranka does: by
    finite differences of the positions, dt apart."""

    def __init__(self, bounds: StreamBounds, dt: float, q0: np.ndarray) -> None:
        self.bounds, self.dt = bounds, float(dt)
        self._q = np.asarray(q0, float).copy()
        self._v = np.zeros_like(self._q)
        self._a = np.zeros_like(self._q)
        self.periods = self.missed = 0
        self._worst = np.zeros(4)

    def add(self, q: np.ndarray, periods: int = 1) -> None:
        """One command q (rad) sent `periods` periods after the last (1 = on time; 0 = the
        first, answering the state read when the motion started). A late command is still
        checked against the last one as dt apart: the arm executes them one per period."""
        self.periods += periods
        self.missed += max(0, periods - 1)
        if periods == 0:
            return
        b, dt = self.bounds, self.dt
        v = (q - self._q) / dt
        a = (v - self._v) / dt
        j = (a - self._a) / dt
        outside = np.maximum(b.lower - q, q - b.upper)
        self._worst = np.maximum(self._worst, [np.max(np.abs(v) / b.velocity), np.max(np.abs(a) / b.acceleration),
                                               np.max(np.abs(j) / b.jerk), max(0.0, float(np.max(outside)))])
        self._q, self._v, self._a = np.array(q, float), v, a

    def stats(self) -> StreamStats:
        v, a, j, outside = (float(x) for x in self._worst)
        return StreamStats(self.periods, self.missed, v, a, j, outside)

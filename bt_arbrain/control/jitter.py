"""How much the arm's own measurements fluctuate, estimated online, and the tolerances that
follow from it.

A real arm never holds a commanded pose exactly: joint-level servo error, encoder noise and
(in simulation) injected actuation noise make the measured grasp frame wander about its
command, and the measured contact force wander about its mean. Fixed tolerances tuned on
a noiseless arm then turn a reached pose into a failure. The estimators here measure the
spread from the arm's measurements while it holds still (the settle phase of every motion)
and while it presses (contact mode), and `adapted_tolerances` widens the executor's bounds
to a multiple of it, never below the noiseless values and never above a fixed cap, so a
genuinely missed target still fails.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .kinematics import pose_error

#: Bounds are this many standard deviations of the measured spread (a 3-sigma band lets
#: fewer than 0.3 % of Gaussian samples out, so a settle of 5 periods almost never resets).
JITTER_SIGMAS = 3.0
#: Largest position (m) and rotation (rad) tolerance a measured spread may widen to.
MAX_POS_TOL = 0.005
MAX_ROT_TOL = math.radians(1.5)
#: Samples before an estimate is trusted (at 240 Hz: 0.1 s of holding still).
MIN_SAMPLES = 24


class Spread:
    """Exponentially weighted mean and RMS deviation of a scalar or vector signal.

    tau (s): the averaging time constant; dt (s): the sampling period. `sigma` is the root
    of the weighted mean squared distance from the running mean (for a vector: summed over
    its components, so it measures the norm of the fluctuation).
    """

    def __init__(self, dt: float, tau: float) -> None:
        if dt <= 0.0 or tau <= 0.0:
            raise ValueError("dt and tau must be positive")
        self.alpha = dt / (tau + dt)
        self.mean: np.ndarray | None = None
        self._var = 0.0
        self.n = 0

    def add(self, x: np.ndarray | float) -> None:
        """One sample."""
        x = np.atleast_1d(np.asarray(x, dtype=float))
        if self.mean is None:
            self.mean = x.copy()
        else:
            d = x - self.mean
            self.mean = self.mean + self.alpha * d
            # West's incremental form of the exponentially weighted variance.
            self._var = (1.0 - self.alpha) * (self._var + self.alpha * float(d @ d))
        self.n += 1

    @property
    def sigma(self) -> float:
        """RMS deviation from the running mean (signal units); 0 until MIN_SAMPLES samples."""
        return math.sqrt(self._var) if self.n >= MIN_SAMPLES else 0.0


class TrackingJitter:
    """Spread of the measured grasp frame about the commanded one while the command holds
    still: `pos_sigma` (m) and `rot_sigma` (rad). One per arm and run, fed by every motion's
    settle phase, so the estimate follows the arm as its load and posture change."""

    def __init__(self, dt: float, tau: float = 0.5) -> None:
        self.pos = Spread(dt, tau)
        self.rot = Spread(dt, tau)

    def add(self, T_measured: np.ndarray, T_commanded: np.ndarray) -> None:
        """One period's measured and commanded grasp-frame poses (4x4, base frame)."""
        e = pose_error(T_commanded, T_measured)
        self.pos.add(e[:3])
        self.rot.add(e[3:])

    @property
    def pos_sigma(self) -> float:
        return self.pos.sigma

    @property
    def rot_sigma(self) -> float:
        return self.rot.sigma


@dataclass(frozen=True)
class AdaptedBound:
    """A bound and where it came from: `value` (bound units), the noiseless `base` and the
    measured `sigma` it was widened for (0: not widened)."""

    value: float
    base: float
    sigma: float


def widened(base: float, sigma: float, cap: float, sigmas: float = JITTER_SIGMAS) -> AdaptedBound:
    """max(base, sigmas x sigma), at most max(base, cap)."""
    value = min(max(base, sigmas * sigma), max(base, cap))
    return AdaptedBound(value, base, sigma if value > base else 0.0)



#: Longest averaging (s) a safety bound may be judged over, however noisy the force.
MAX_SAFETY_TAU = 0.1
#: Force noise is bursty and heavy-tailed, not Gaussian: a wider band than JITTER_SIGMAS.
FORCE_SIGMAS = 4.0


class ForceWatch:
    """Judges a force bound on a low-pass whose time constant follows the measured noise.

    Position-controlled contact is stiff (about 60 N per mm in simulation, MEASURED.md), so
    joint noise of a couple of milliradians shows up as tens of newtons of force noise
    around a well-regulated mean: bursty, heavy-tailed, the hand leaving the surface and
    striking it again. A bound judged on a 10 ms average then trips on noise alone. Here
    the spread of the force averaged over `tau_min` is measured, and the averaging time
    grows until FORCE_SIGMAS x the averaged spread fits in the margin between the
    regulated force and the bound (averaging k times longer divides the spread of
    uncorrelated noise by sqrt(k)), up to MAX_SAFETY_TAU, so a sustained push past the
    bound still stops the arm within a tenth of a second.

    Until the noise is known (MIN_SAMPLES samples) the averaging is the longest. Pass the
    same `noise` Spread to the watches of successive contact motions of one run, so each
    starts from what the earlier ones measured.

    dt (s): sampling period; tau_min (s): the averaging without noise; margin (N): bound
    minus the force the controller regulates to.
    """

    def __init__(self, dt: float, tau_min: float, margin: float, noise: Spread | None = None,
                 pressing_at: float = 0.0) -> None:
        if margin <= 0.0 or tau_min < 0.0:
            raise ValueError("margin must be positive and tau_min >= 0")
        self.dt, self.tau_min, self.margin = float(dt), float(tau_min), float(margin)
        #: Spread (N) of the force averaged over tau_min, while pressing.
        self.noise = noise if noise is not None else Spread(dt, 0.25)
        #: Pressing (N): once the fast average first reaches it, samples measure the noise
        #: (before, in free air, the force is just 0).
        self.pressing_at = float(pressing_at)
        self.pressing = False
        #: The force averaged over tau_min (N): what a controller regulates on. Both averages
        #: start from rest.
        self.fast = 0.0
        #: The low-passed force the bound is judged on (N).
        self.value = 0.0

    @property
    def tau(self) -> float:
        """Averaging time (s) for the noise measured so far."""
        if self.noise.n < MIN_SAMPLES:
            return MAX_SAFETY_TAU
        # Without a minimum averaging the spread measured is the raw force's: as if averaged
        # over one period.
        need = max(self.tau_min, self.dt) * (FORCE_SIGMAS * self.noise.sigma / self.margin) ** 2
        return min(max(self.tau_min, need), MAX_SAFETY_TAU)

    def add(self, force: float) -> float:
        """One force sample (N); the averaged force (N) to judge the bound on."""
        force = float(force)
        self.fast += self.dt / (self.tau_min + self.dt) * (force - self.fast)
        self.pressing = self.pressing or self.fast >= self.pressing_at
        if self.pressing:
            self.noise.add(self.fast)
        self.value += self.dt / (self.tau + self.dt) * (force - self.value)
        return self.value

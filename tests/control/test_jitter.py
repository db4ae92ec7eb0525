"""Tolerances that follow the measured jitter, and force bounds judged over the noise."""
from __future__ import annotations

import math

import numpy as np
import pytest

from bt_arbrain.control.executor import Tolerances
from bt_arbrain.control.jitter import (
    MAX_POS_TOL,
    MAX_SAFETY_TAU,
    MIN_SAMPLES,
    ForceWatch,
    Spread,
    TrackingJitter,
    widened,
)
from bt_arbrain.control.limits import JointLimits
from bt_arbrain.control.margin import MarginWatch, limit_margin

DT = 1.0 / 240.0


def test_spread_measures_the_deviation_of_synthetic_jitter():
    rng = np.random.default_rng(0)
    s = Spread(DT, 0.5)
    for x in rng.normal([0.3, -0.1, 0.2], 0.001, (2400, 3)):
        s.add(x)
    # A 3-vector of per-axis sigma 1 mm: the norm's RMS deviation is sqrt(3) mm.
    assert s.sigma == pytest.approx(math.sqrt(3) * 1e-3, rel=0.15)
    np.testing.assert_allclose(s.mean, [0.3, -0.1, 0.2], atol=5e-4)
    assert Spread(DT, 0.5).sigma == 0.0


def test_tolerances_widen_with_jitter_but_never_below_nor_past_their_caps():
    base = Tolerances(pos=1e-3, rot=math.radians(0.5))
    jitter = TrackingJitter(DT)
    assert base.widened_for(jitter) == base  # nothing measured yet
    rng = np.random.default_rng(1)
    T = np.eye(4)
    for _ in range(2 * MIN_SAMPLES + 200):
        M = np.eye(4)
        M[:3, 3] = rng.normal(0, 0.0007, 3)
        jitter.add(M, T)
    wide = base.widened_for(jitter)
    assert wide.pos == pytest.approx(3 * jitter.pos_sigma) and base.pos < wide.pos < MAX_POS_TOL
    assert wide.rot == base.rot  # no rotation jitter: the bound stays
    assert widened(1e-3, 1.0, MAX_POS_TOL).value == MAX_POS_TOL  # a huge spread hits the cap
    assert widened(1e-3, 1e-5, MAX_POS_TOL).value == 1e-3


def test_force_watch_rides_out_noise_but_stops_a_sustained_push():
    rng = np.random.default_rng(2)
    noisy = ForceWatch(DT, 0.01, margin=20.0)
    judged = [noisy.add(10.0 + f) for f in rng.normal(0.0, 25.0, 2400)]
    assert max(judged[480:]) < 30.0 < 10.0 + 25.0 * 2  # the raw force passes 30 N often
    assert noisy.tau > 0.01
    # The same watch stops a push to 40 N within MAX_SAFETY_TAU x a few.
    steps = next(k for k in range(1, 480) if noisy.add(40.0) > 30.0)
    assert steps * DT < 3 * MAX_SAFETY_TAU
    quiet = ForceWatch(DT, 0.01, margin=20.0)
    for _ in range(MIN_SAMPLES):
        quiet.add(10.0)
    assert quiet.tau == pytest.approx(0.01)
    with pytest.raises(ValueError):
        ForceWatch(DT, 0.01, margin=0.0)


def test_limit_margin_names_the_nearest_joint():
    lim = JointLimits.fer()
    q = np.array([0.0, 0.0, 0.0, -1.5, 0.0, 1.5, 2.8])
    m = limit_margin(q, lim)
    assert m.joint == 6 and m.margin == pytest.approx(2.8973 - 2.8)
    watch = MarginWatch(lim)
    watch.add(np.array([0.0, 0.0, 0.0, -1.5, 0.0, 1.5, 0.0]))
    watch.add(q)
    watch.add(np.zeros(7) + [0, 0, 0, -1.5, 0, 1.5, 0])
    assert watch.worst == m

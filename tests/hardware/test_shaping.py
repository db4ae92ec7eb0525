"""The 1 kHz stream's shaping (no arm needed): whatever targets arrive, the streamed
positions keep the FR3's velocity, acceleration and jerk bounds and settle on the target;
and the FR3's model."""
from __future__ import annotations

import numpy as np
import pytest

from bt_arbrain.control import PandaKinematics
from bt_arbrain.control.limits import FR3_LOWER, FR3_UPPER, JointLimits
from bt_arbrain.hardware import fr3
from bt_arbrain.hardware.shaping import JerkLimitedFollower, StreamMonitor, hold_reference

Q0 = np.array([0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785])
AT_BOUND = 1.0 + 1e-6


def _stream(targets, steps_per_target: int, period: float = 0.004):
    bounds = fr3.stream_bounds(0.5)
    follower = JerkLimitedFollower(bounds, fr3.PERIOD, Q0)
    monitor = StreamMonitor(bounds, fr3.PERIOD, Q0)
    previous = latest = Q0.copy()
    for target in targets:
        previous, latest = hold_reference(previous, latest, steps_per_target * fr3.PERIOD, period)[0], target
        for k in range(steps_per_target):
            ref, ref_v = hold_reference(previous, latest, (k + 1) * fr3.PERIOD, period)
            monitor.add(follower.step(ref, ref_v))
    return follower, monitor.stats()


def test_a_jump_is_streamed_within_every_bound_and_settles_without_overshoot():
    target = Q0 + np.array([0.5, -0.3, 0.4, 0.3, -0.6, 0.2, 0.5])
    follower, stats = _stream([target] * 600, 4)
    assert stats.velocity <= AT_BOUND and stats.acceleration <= AT_BOUND and stats.jerk <= AT_BOUND
    assert np.max(np.abs(follower.q - target)) < 1e-6 and follower.at_rest


def test_a_moving_target_is_followed_closely_within_the_bounds():
    t = np.arange(1, 1001) * 0.004
    targets = [Q0 + 0.2 * np.sin(np.pi * s) * np.ones(7) for s in t]
    follower, stats = _stream(targets, 4)
    assert stats.velocity <= AT_BOUND and stats.acceleration <= AT_BOUND and stats.jerk <= AT_BOUND
    assert stats.missed == 0 and stats.periods == 4000


def test_targets_beyond_the_position_limits_are_held_inside_them():
    beyond = FR3_UPPER + 0.5
    follower, stats = _stream([beyond] * 1500, 4)
    assert stats.outside == 0.0
    np.testing.assert_allclose(follower.q, fr3.stream_bounds().upper, atol=1e-6)


def test_a_late_packet_is_counted_as_missed():
    monitor = StreamMonitor(fr3.stream_bounds(), fr3.PERIOD, Q0)
    monitor.add(Q0, 0)
    monitor.add(Q0, 1)
    monitor.add(Q0, 3)
    assert monitor.stats().periods == 4 and monitor.stats().missed == 2


def test_the_fr3_model_is_the_published_arm():
    kin = PandaKinematics(fr3.urdf_path(), ee_frame=fr3.EE_FRAME, arm_joints=fr3.JOINT_NAMES,
                          limits=JointLimits.fr3())
    T = kin.fk(np.zeros(7))
    # All joints at zero: the flange 0.088 m out and 0.926 m up, the hand 0.1034 m below it, pointing down.
    np.testing.assert_allclose(T[:3, 3], [0.088, 0.0, 0.926 - 0.1034], atol=1e-8)
    assert T[2, 2] == pytest.approx(-1.0)
    assert np.all(kin.limits.hard_lower == FR3_LOWER) and np.all(kin.limits.hard_upper == FR3_UPPER)
    assert JointLimits.of("fer").hard_upper[5] != JointLimits.of("fr3").hard_upper[5]
    with pytest.raises(ValueError, match="unknown arm model"):
        JointLimits.of("ur5")


def test_a_reference_driven_into_a_bound_at_speed_stops_at_it():
    """The feed-forward says 0.5 rad/s to the end: the stream brakes to the bound, not past it."""
    bounds = fr3.stream_bounds(0.5)
    follower = JerkLimitedFollower(bounds, fr3.PERIOD, Q0)
    monitor = StreamMonitor(bounds, fr3.PERIOD, Q0)
    step = np.array([0.5, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0])
    for k in range(1, 12001):
        monitor.add(follower.step(Q0 + step * k * fr3.PERIOD, step))
    stats = monitor.stats()
    assert stats.outside == 0.0 and stats.acceleration <= AT_BOUND and stats.jerk <= AT_BOUND
    assert follower.q[0] == pytest.approx(bounds.upper[0], abs=1e-4)

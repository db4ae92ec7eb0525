"""LinearTrajectory / PathTrajectory: profile bounds, synchronisation, exact endpoints."""
from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest

from bt_arbrain.control import LinearTrajectory, PathTrajectory
from bt_arbrain.geometry import pose_from_xyzyaw, rotation_angle

START = pose_from_xyzyaw((0.4, 0.0, 0.3, 0.0))


def samples(traj, dt=1e-3):
    ts = np.arange(0.0, traj.duration + 2 * dt, dt)
    return ts, [traj.sample(t) for t in ts]


@pytest.mark.parametrize(
    "goal, expected",
    [
        # 0.2 m at 0.25 m/s, 1 m/s^2: 0.25 s ramps + 0.55 s cruise; 30 deg at 1 rad/s is faster.
        ((0.6, 0.0, 0.3, math.radians(30)), 0.25 + 0.2 / 0.25),
        # 0.01 m: never reaches 0.25 m/s, triangular profile 2 sqrt(d / a).
        ((0.41, 0.0, 0.3, 0.0), 2 * math.sqrt(0.01)),
        # pure 90 deg yaw at 1 rad/s, 4 rad/s^2: 0.25 s ramps + (pi/2 - 0.25) s cruise.
        ((0.4, 0.0, 0.3, math.pi / 2), 0.25 + math.pi / 2),
    ],
)
def test_duration_speed_and_endpoints(goal, expected):
    T_goal = pose_from_xyzyaw(goal)
    traj = LinearTrajectory(START, T_goal, v_max=0.25, w_max=1.0, a_max=1.0, alpha_max=4.0)
    assert traj.duration == pytest.approx(expected, rel=1e-9)
    ts, out = samples(traj)
    speeds = np.array([np.linalg.norm(tw[:3]) for _, tw in out])
    rates = np.array([np.linalg.norm(tw[3:]) for _, tw in out])
    assert speeds.max() <= 0.25 + 1e-9 and rates.max() <= 1.0 + 1e-9
    np.testing.assert_array_equal(traj.sample(0.0)[0], START)
    np.testing.assert_array_equal(traj.sample(traj.duration)[0], T_goal)
    np.testing.assert_array_equal(traj.sample(traj.duration + 1.0)[1], np.zeros(6))


def test_twist_is_the_derivative_of_the_pose():
    traj = LinearTrajectory(START, pose_from_xyzyaw((0.55, -0.1, 0.2, 1.0)))
    h = 1e-6
    for t in np.linspace(0.01, traj.duration - 0.01, 13):
        (T0, tw), (T1, _) = traj.sample(t), traj.sample(t + h)
        np.testing.assert_allclose((T1[:3, 3] - T0[:3, 3]) / h, tw[:3], atol=1e-4)
        np.testing.assert_allclose(pin.log3(T1[:3, :3] @ T0[:3, :3].T) / h, tw[3:], atol=1e-4)


def test_straight_line_and_synchronised_rotation():
    """Every sample lies on the segment, and the rotated fraction equals the travelled fraction."""
    T_goal = pose_from_xyzyaw((0.6, 0.1, 0.25, 0.8))
    traj = LinearTrajectory(START, T_goal)
    d = T_goal[:3, 3] - START[:3, 3]
    total = rotation_angle(START[:3, :3], T_goal[:3, :3])
    for _, (T, _) in zip(*samples(traj, dt=0.05)):
        s = float(np.dot(T[:3, 3] - START[:3, 3], d) / np.dot(d, d))
        np.testing.assert_allclose(T[:3, 3], START[:3, 3] + s * d, atol=1e-12)
        assert rotation_angle(START[:3, :3], T[:3, :3]) == pytest.approx(s * total, abs=1e-9)


def test_zero_length_motion():
    traj = LinearTrajectory(START, START)
    assert traj.duration == 0.0
    np.testing.assert_array_equal(traj.sample(0.0)[0], START)


def test_path_visits_every_waypoint_and_stops_there():
    corners = [(0.4, 0.0, 0.1, 0.0), (0.5, 0.0, 0.1, 0.0), (0.5, 0.1, 0.1, 0.0), (0.4, 0.1, 0.1, 0.3)]
    wps = [pose_from_xyzyaw(p) for p in corners]
    path = PathTrajectory(wps, v_max=0.1)
    assert path.duration == pytest.approx(sum(seg.duration for seg in path.segments))
    t = 0.0
    for k, seg in enumerate(path.segments):
        T, tw = path.sample(t)
        np.testing.assert_allclose(T, wps[k], atol=1e-12)
        assert np.allclose(tw, 0.0)
        t += seg.duration
    np.testing.assert_array_equal(path.sample(path.duration)[0], wps[-1])
    speeds = [np.linalg.norm(tw[:3]) for _, tw in samples(path)[1]]
    assert max(speeds) <= 0.1 + 1e-9


def test_bad_bounds_rejected():
    with pytest.raises(ValueError):
        LinearTrajectory(START, START, v_max=0.0)
    with pytest.raises(ValueError):
        PathTrajectory([START])

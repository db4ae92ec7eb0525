"""The wrist's half-turn choice: turns that would run a joint into its limit take the twin
yaw, turns with room are driven as planned. (The long random tour that stays inside the
limit margin with it is the controller bench's, tests/control/test_bench_controller.py.)"""
from __future__ import annotations

import math

from bt_arbrain.control.margin import limit_margin
from bt_arbrain.control.wrist import WRIST_MARGIN, choose_wrist_turns
from bt_arbrain.geometry import pose_from_xyzyaw, wrap_angle, yaw_of
from bt_arbrain.verification.arm import grasp_yaw_error


def posture_at(kin, xyz, q7):
    """A top-down posture with the hand at `xyz` and joint 7 at about `q7`: the yaw that
    joint 7 gives with the shoulder turned to the target (PandaKinematics.seed's relation)."""
    q1 = math.atan2(xyz[1], xyz[0])
    seed = kin.nominal.copy()
    seed[0], seed[6] = q1, q7
    q = kin.ik_local(pose_from_xyzyaw((*xyz, wrap_angle(q1 - (q7 - kin.nominal[6])))), seed)
    assert q is not None
    return q


def into_the_limit(kin, q, turn=0.8):
    """A target 5 cm aside whose yaw, turned the short way, asks joint 7 for `turn` rad
    more towards its near limit (whichever way the hand's yaw and joint 7 are coupled)."""
    yaw_now = yaw_of(kin.fk(q))
    for sign in (1.0, -1.0):
        target = (0.5, 0.05, 0.3, wrap_angle(yaw_now + sign * turn))
        straight = kin.ik_local(pose_from_xyzyaw(target), q)
        if straight is None or limit_margin(straight, kin.limits).margin < WRIST_MARGIN:
            return target
    raise AssertionError("neither direction runs joint 7 into its limit")


def test_a_turn_into_the_limit_takes_the_twin_yaw(kin):
    q = posture_at(kin, (0.5, 0.0, 0.3), 2.5)  # joint 7 0.4 rad from its upper limit
    assert limit_margin(q, kin.limits).margin < 0.5
    target = into_the_limit(kin, q)
    choice = choose_wrist_turns(kin, q, [target])
    assert choice.turned == 1
    assert math.isclose(abs(wrap_angle(choice.waypoints[0][3] - target[3])), math.pi, abs_tol=1e-9)
    assert choice.margin >= WRIST_MARGIN
    assert grasp_yaw_error(target[3], choice.waypoints[0][3]) < 1e-9  # the same grasp


def test_turns_with_room_are_left_alone(kin):
    q = kin.nominal.copy()
    path = [(0.45, 0.1, 0.25, 0.3), (0.45, 0.1, 0.15, 0.3), (0.55, -0.1, 0.25, -0.4)]
    choice = choose_wrist_turns(kin, q, path)
    assert choice.turned == 0 and choice.waypoints == path
    assert choice.margin >= WRIST_MARGIN


def test_a_turned_motion_is_followed_without_turning_back(kin):
    """After a half-turn, the next waypoint at the planned yaw is reached by the twin too
    (no half turn back while descending)."""
    q = posture_at(kin, (0.5, 0.0, 0.3), 2.5)
    yaw = into_the_limit(kin, q)[3]
    choice = choose_wrist_turns(kin, q, [(0.5, 0.05, 0.3, yaw), (0.5, 0.05, 0.2, yaw)])
    assert choice.turned == 2
    assert abs(wrap_angle(choice.waypoints[1][3] - choice.waypoints[0][3])) < 1e-9


def test_grasp_yaw_error_is_modulo_half_a_turn():
    assert grasp_yaw_error(0.1, 0.1 + math.pi) < 1e-12
    assert math.isclose(grasp_yaw_error(0.0, 0.3), 0.3)
    assert math.isclose(grasp_yaw_error(0.0, math.pi - 0.3), 0.3)
    assert grasp_yaw_error(1.0, -2.0) <= math.pi / 2

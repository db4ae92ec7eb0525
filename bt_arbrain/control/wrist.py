"""Which way to turn the wrist: a parallel-jaw grasp turned by half a turn is the same grasp.

The Cartesian controller turns the hand the short way to each target yaw. The last joint
(panda_joint7, ±2.90 rad) carries most of a top-down hand's yaw, so a run of turns the
same way walks it to its limit; there the QP can only reach the yaw with the shoulder and
elbow, the arm folds into a posture far from nominal and later motions stall ("did not
reach the target"). A parallel-jaw hand, though, holds a box the same way at yaw and at
yaw + π (the fingers swap), and every object of the catalogue rests the same turned by π.
So before a motion starts, each waypoint's yaw may be replaced by its half-turn twin, when
the planned yaw would bring a joint within `WRIST_MARGIN` of its limit and the twin leaves
more room. (A motion after a turned one stays turned, instead of turning back half a
turn; the pose guards compare yaws modulo the symmetry.) Where nothing is near a limit,
every yaw is driven as planned.
Which posture a yaw leads to is read off the inverse kinematics started from where the
arm is (the same local, shortest-way convergence the QP follows), not guessed from the
joint layout.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

import numpy as np

from bt_arbrain.catalog import GRASP_YAW_PERIOD
from bt_arbrain.geometry import pose_from_xyzyaw, wrap_angle, yaw_of

from .kinematics import PandaKinematics
from .margin import limit_margin

#: A waypoint whose posture would leave a joint closer than this to its limit (rad) is
#: reached with the twin yaw instead, when that leaves more room.
WRIST_MARGIN = 0.25

Waypoint = tuple[float, float, float, float]


@dataclass(frozen=True)
class WristChoice:
    """The waypoints to drive (yaws possibly turned by GRASP_YAW_PERIOD), how many were
    turned, and the smallest joint-limit margin (rad) the chosen postures leave."""

    waypoints: list[Waypoint]
    turned: int
    margin: float


def _preferred_order(yaw: float, yaw_prev: float, period: float) -> list[float]:
    """The yaw and its twins in the order they are tried: the planned yaw first, unless a
    twin turns the hand at least a quarter turn less (the hand is on the twin's branch
    after a turned motion: continue there rather than turn back half a turn)."""
    twins = [wrap_angle(yaw + period), wrap_angle(yaw - period)]
    turn = abs(wrap_angle(yaw - yaw_prev))
    closer = [t for t in twins if abs(wrap_angle(t - yaw_prev)) <= turn - math.pi / 2]
    return closer + [yaw] + [t for t in twins if t not in closer]


def choose_wrist_turns(kin: PandaKinematics, q_start: np.ndarray, waypoints: Sequence[Sequence[float]],
                       period: float = GRASP_YAW_PERIOD, min_margin: float = WRIST_MARGIN) -> WristChoice:
    """For each waypoint [x, y, z, yaw] (m, rad, base frame) in order, the first yaw of
    `_preferred_order` (the planned one, or its twin when the hand already is on the
    twin's branch) whose posture (IK from the previous posture) keeps every joint at least
    `min_margin` from its limit; when none does, the one leaving the largest margin. A
    waypoint no posture is found for is left as it is (the motion itself will report it)."""
    q = np.asarray(q_start, dtype=float)
    yaw_prev = yaw_of(kin.fk(q))
    out: list[Waypoint] = []
    turned, worst = 0, math.inf
    for wp in waypoints:
        x, y, z, yaw = (float(v) for v in wp)
        twins = _preferred_order(yaw, yaw_prev, period)
        tried = []
        for candidate in twins:
            q_c = kin.ik_local(pose_from_xyzyaw((x, y, z, candidate)), q)
            margin = limit_margin(q_c, kin.limits).margin if q_c is not None else -math.inf
            tried.append((margin, candidate, q_c))
            if margin >= min_margin:
                break
        margin, chosen, q_c = tried[-1] if tried[-1][0] >= min_margin else max(tried, key=lambda t: t[0])
        if q_c is None:
            chosen, margin = yaw, -math.inf
        else:
            q = q_c
        turned += int(abs(wrap_angle(chosen - yaw)) > 1e-9)
        worst = min(worst, margin)
        yaw_prev = chosen
        out.append((x, y, z, chosen))
    return WristChoice(out, turned, worst)

"""Joint-space homing: bring the arm back to a posture far from its joint limits, keeping
the hand where it is (or, as the recovery's fallback, moving it to a given pose).

A 7-joint arm tracking Cartesian targets is redundant: over many motions its elbow can
wander along the null space of the task until a joint nears a limit and a later motion
stalls there. The QP controller's posture term slows that wander; homing undoes it. It
runs where the hand is clear of everything (the observe pose, and only if the hand stays
high all along the path), finds the inverse
kinematics solution of the current hand pose started from the nominal posture, and moves
there along a minimum-jerk path in joint space, at half the joints' speed limits.

With a `target` pose it is the recovery's way out when a Cartesian move to the observe
pose stalls (an arm folded against its limits cannot always get there in Cartesian space):
the same path, to the posture nearest nominal that puts the hand at the target.
"""
from __future__ import annotations

import math
from typing import Sequence

import numpy as np
import py_trees
from py_trees.common import Status

from bt_arbrain.control.margin import limit_margin
from bt_arbrain.geometry import pose_from_xyzyaw

from .context import SkillContext

#: Home when a joint is closer than this to its limit (rad).
HOMING_MARGIN = 0.3
#: Peak joint speed of the homing path, as a share of each joint's (controller) limit.
SPEED_SHARE = 0.5
#: Hold this long (s) at the end of the path before reporting success.
SETTLE_S = 0.2
#: The grasp frame must stay this high (m above the table) all along the path, checked at
#: PATH_SAMPLES points: two postures of one hand pose can lie far apart in joint space,
#: and the hand swings between them.
MIN_HAND_HEIGHT = 0.25
PATH_SAMPLES = 24
#: A hand that starts lower than MIN_HAND_HEIGHT (after the recovery's rise) may not
#: sink more than this below where it starts (m).
HEIGHT_SLACK = 0.02


def min_jerk(s: float) -> float:
    """Minimum-jerk progress 10 s^3 - 15 s^4 + 6 s^5 of s in [0, 1] (zero speed and
    acceleration at both ends; peak speed 1.875 x the mean)."""
    s = min(max(s, 0.0), 1.0)
    return s * s * s * (10.0 + s * (-15.0 + 6.0 * s))


class JointHoming(py_trees.behaviour.Behaviour):
    """Home the arm in joint space when its limit margin is below `min_margin` (rad);
    SUCCESS at once when it is not (or no better posture exists), RUNNING while moving.
    With `target` ([x, y, z, yaw], m, rad, base frame) it always moves, the hand to that
    pose, and FAILS when no posture reaches it or the path would bring the hand down."""

    def __init__(self, name: str, ctx: SkillContext, min_margin: float = HOMING_MARGIN,
                 target: Sequence[float] | None = None) -> None:
        super().__init__(name)
        self.ctx = ctx
        self.min_margin = float(min_margin)
        self.target = None if target is None else tuple(float(v) for v in target)
        self._refused = False
        self._q0 = np.zeros(7)
        self._q1: np.ndarray | None = None
        self._duration = 0.0
        self._t = 0.0

    def initialise(self) -> None:
        """Decide whether to home and plan the path: the posture of the current hand pose
        nearest the nominal one, reached at SPEED_SHARE of the speed limits."""
        ctx = self.ctx
        kin = ctx.kinematics
        self._q0 = np.array(ctx.hold_command(), dtype=float)
        self._q1, self._t, self._refused = None, 0.0, False
        margin = limit_margin(self._q0, kin.limits)
        if self.target is None and margin.margin >= self.min_margin:
            self.feedback_message = f"joint margin {margin.margin:.2f} rad: no homing"
            return
        T_start = kin.fk(self._q0)
        q1 = kin.ik(T_start if self.target is None else pose_from_xyzyaw(self.target), q0=kin.nominal)
        if self.target is not None and q1 is None:
            self._refuse(f"no posture puts the hand at {list(self.target)}")
            return
        if q1 is None or (self.target is None and limit_margin(q1, kin.limits).margin <= margin.margin):
            self.feedback_message = (f"joint {margin.joint + 1} {margin.margin:.2f} rad from its limit: "
                                     "no better posture")
            return
        floor = min(MIN_HAND_HEIGHT, float(T_start[2, 3]) - HEIGHT_SLACK)
        lowest = min(float(kin.fk(self._q0 + min_jerk(k / PATH_SAMPLES) * (q1 - self._q0))[2, 3])
                     for k in range(PATH_SAMPLES + 1))
        if lowest < floor:
            why = f"homing would bring the hand down to {lowest:.2f} m"
            if self.target is not None:
                self._refuse(why)
            else:
                self.feedback_message = f"joint {margin.joint + 1} {margin.margin:.2f} rad from its limit: {why}"
            return
        # Mean speed = distance / T; the min-jerk peak is 1.875 x that.
        peak = SPEED_SHARE * kin.limits.velocity
        self._duration = max(float(np.max(1.875 * np.abs(q1 - self._q0) / peak)), 4 * ctx.robot.control_period)
        self._q1 = q1
        self.feedback_message = (f"homing: joint {margin.joint + 1} was {margin.margin:.2f} rad from its limit "
                                 f"({self._duration:.1f} s)")

    def _refuse(self, why: str) -> None:
        self._refused = True
        self.feedback_message = f"joint-space move refused: {why}"

    def update(self) -> Status:
        """Advance `steps_per_tick` control periods along the path."""
        if self._refused:
            return Status.FAILURE
        if self._q1 is None:
            return Status.SUCCESS
        ctx, dt = self.ctx, self.ctx.robot.control_period
        for _ in range(ctx.steps_per_tick):
            self._t += dt
            q = self._q0 + min_jerk(self._t / self._duration) * (self._q1 - self._q0)
            ctx.robot.command(q)
            ctx.q_command = q
            if self._t >= self._duration + SETTLE_S:
                after = limit_margin(q, ctx.kinematics.limits)
                self.feedback_message = f"homed: joint margin {after.margin:.2f} rad"
                return Status.SUCCESS
        return Status.RUNNING

    def terminate(self, new_status: Status) -> None:
        """Preempted mid-path: the arm holds its last command (ctx.q_command)."""
        if new_status == Status.INVALID and self._q1 is not None and math.isfinite(self._t):
            self.ctx.robot.command(self.ctx.q_command if self.ctx.q_command is not None else self._q0)

"""How close the arm is to its joint limits: the smallest distance of any joint to its
robot limit, and which joint it is (the number a posture term and homing keep large)."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .limits import JointLimits


@dataclass(frozen=True)
class LimitMargin:
    """margin (rad): min over joints of the distance to the nearer hard limit (negative
    beyond it); joint: its index (0-based, panda_joint1 = 0)."""

    margin: float
    joint: int


def limit_margin(q: np.ndarray, limits: JointLimits) -> LimitMargin:
    """The LimitMargin of joint positions q (rad) against the robot's own (hard) limits."""
    q = np.asarray(q, dtype=float)
    room = np.minimum(q - limits.hard_lower, limits.hard_upper - q)
    j = int(np.argmin(room))
    return LimitMargin(float(room[j]), j)


class MarginWatch:
    """The smallest LimitMargin seen over a run (feed it q every so often)."""

    def __init__(self, limits: JointLimits) -> None:
        self.limits = limits
        self.worst: LimitMargin | None = None

    def add(self, q: np.ndarray) -> LimitMargin:
        m = limit_margin(q, self.limits)
        if self.worst is None or m.margin < self.worst.margin:
            self.worst = m
        return m

"""Joint limits of the Franka Emika Panda (FER) as the controller enforces them.

The pybullet/URDF limits are wider than the real robot's (MEASURED.md), so the brain uses
the datasheet limits of the real FER, shrunk by a margin, and scaled velocity limits.
Units: rad and rad/s, in the order panda_joint1 .. panda_joint7.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: Real FER position limits (rad), joints 1..7 (Franka datasheet).
FER_LOWER = np.array([-2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973])
FER_UPPER = np.array([2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973])
#: Real FER velocity limits (rad/s), joints 1..7.
FER_VELOCITY = np.array([2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61])
#: The Franka "ready" posture: elbow up, hand pointing down, away from every limit.
FER_READY = np.array([0.0, -0.785398, 0.0, -2.356194, 0.0, 1.570796, 0.785398])


@dataclass(frozen=True)
class JointLimits:
    """Position bounds `lower`/`upper` (rad) and symmetric speed bounds `velocity` (rad/s).

    `hard_lower`/`hard_upper` are the robot's own limits: a measured q outside them is a fault,
    while the (tighter) `lower`/`upper` are what the controller keeps every command within.
    """

    lower: np.ndarray
    upper: np.ndarray
    velocity: np.ndarray
    hard_lower: np.ndarray
    hard_upper: np.ndarray

    @classmethod
    def fer(cls, margin: float = 0.02, velocity_scale: float = 0.5) -> "JointLimits":
        """Real FER limits shrunk by `margin` (rad) each side; speeds scaled by `velocity_scale`."""
        if margin < 0.0 or not 0.0 < velocity_scale <= 1.0:
            raise ValueError("margin must be >= 0 and velocity_scale in (0, 1]")
        return cls(
            lower=FER_LOWER + margin,
            upper=FER_UPPER - margin,
            velocity=FER_VELOCITY * velocity_scale,
            hard_lower=FER_LOWER.copy(),
            hard_upper=FER_UPPER.copy(),
        )

    def violation(self, q: np.ndarray) -> float:
        """How far (rad) q lies outside [lower, upper]; 0 inside."""
        return float(max(0.0, np.max(self.lower - q), np.max(q - self.upper)))

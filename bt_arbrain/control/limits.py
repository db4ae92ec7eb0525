"""Joint limits of the Franka arms (FER, the Panda; FR3) as the controller enforces them.

The pybullet/URDF limits are wider than the real robot's (MEASURED.md), so the brain uses
the datasheet limits of the real arm, shrunk by a margin, and scaled velocity limits.
Units: rad and rad/s, in the order joint1 .. joint7.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: Real FER position limits (rad), joints 1..7 (Franka datasheet).
FER_LOWER = np.array([-2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973])
FER_UPPER = np.array([2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973])
#: Real FER velocity limits (rad/s), joints 1..7.
FER_VELOCITY = np.array([2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61])
#: Real FR3 position and velocity limits (rad, rad/s), joints 1..7 (Franka's "Robot and
#: interface specifications", FR3).
FR3_LOWER = np.array([-2.7437, -1.7837, -2.9007, -3.0421, -2.8065, 0.5445, -3.0159])
FR3_UPPER = np.array([2.7437, 1.7837, 2.9007, -0.1518, 2.8065, 4.5169, 3.0159])
FR3_VELOCITY = np.array([2.62, 2.62, 2.62, 2.62, 5.26, 4.18, 5.26])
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
        return cls._datasheet(FER_LOWER, FER_UPPER, FER_VELOCITY, margin, velocity_scale)

    @classmethod
    def fr3(cls, margin: float = 0.02, velocity_scale: float = 0.5) -> "JointLimits":
        """Real FR3 limits shrunk by `margin` (rad) each side; speeds scaled by `velocity_scale`."""
        return cls._datasheet(FR3_LOWER, FR3_UPPER, FR3_VELOCITY, margin, velocity_scale)

    @classmethod
    def of(cls, arm_model: str) -> "JointLimits":
        """The controller's limits for a `Robot.arm_model` ("fer" or "fr3")."""
        if arm_model not in ARM_MODELS:
            raise ValueError(f"unknown arm model {arm_model!r} (known: {', '.join(ARM_MODELS)})")
        return getattr(cls, arm_model)()

    @classmethod
    def _datasheet(cls, lower: np.ndarray, upper: np.ndarray, velocity: np.ndarray, margin: float,
                   velocity_scale: float) -> "JointLimits":
        if margin < 0.0 or not 0.0 < velocity_scale <= 1.0:
            raise ValueError("margin must be >= 0 and velocity_scale in (0, 1]")
        return cls(lower=lower + margin, upper=upper - margin, velocity=velocity * velocity_scale,
                   hard_lower=lower.copy(), hard_upper=upper.copy())

    def violation(self, q: np.ndarray) -> float:
        """How far (rad) q lies outside [lower, upper]; 0 inside."""
        return float(max(0.0, np.max(self.lower - q), np.max(q - self.upper)))


#: The arms `Robot.arm_model` may name.
ARM_MODELS = ("fer", "fr3")

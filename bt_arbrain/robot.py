"""The two protocols through which the brain sees and moves the world.

The brain never imports a simulator: a pybullet world (`sim/`) and a real Franka with a
real RGB-D camera both implement these. Units: metres, radians, seconds, newtons; frames:
the robot base frame (z up, origin on the table surface below the base).
"""
from __future__ import annotations

from typing import Protocol, runtime_checkable

import numpy as np

from .types import RGBD


@runtime_checkable
class Robot(Protocol):
    """A position-controlled 7-DoF arm with a parallel gripper."""

    #: Arm joint names, in the order of every q vector (matches the URDF).
    joint_names: tuple[str, ...]
    #: Name of the grasp frame in the URDF (the point between the fingertips).
    ee_frame: str
    #: Control period (s): one `command` call advances time by this much.
    control_period: float
    #: Which arm, for its datasheet limits: "fer" (Franka Emika Panda) or "fr3".
    arm_model: str

    def urdf_path(self) -> str:
        """Path of the URDF describing this arm (kinematics for the controller and IK)."""
        ...

    def joint_positions(self) -> np.ndarray:
        """Measured arm joint positions q (rad), shape (7,)."""
        ...

    def joint_velocities(self) -> np.ndarray:
        """Measured arm joint velocities (rad/s), shape (7,)."""
        ...

    def command(self, q_target: np.ndarray) -> None:
        """Send a joint position target and return once one control period has elapsed.

        On the simulator this steps the physics; on hardware it waits for the next cycle.
        """
        ...

    def gripper_open(self, width: float = 0.08, speed: float = 0.1) -> None:
        """Start opening the gripper to `width` (m between the fingers) at `speed` (m/s)."""
        ...

    def gripper_grasp(self, width: float = 0.0, force: float = 40.0) -> None:
        """Start closing the gripper towards `width` (m) with at most `force` (N)."""
        ...

    def gripper_width(self) -> float:
        """Measured opening between the fingers (m)."""
        ...

    def gripper_busy(self) -> bool:
        """Whether a gripper command was sent that the hand has not yet finished carrying
        out (a real hand starts moving some time after the call; the width alone cannot
        tell "not started" from "done")."""
        ...

    def contact_force(self) -> np.ndarray:
        """Measured external force on the end effector (N, base frame), e.g. from a
        wrist force/torque sensor; positive z pushes the hand up."""
        ...

    def time(self) -> float:
        """Robot clock (s): simulated time in simulation, wall time on hardware."""
        ...


@runtime_checkable
class Camera(Protocol):
    """A calibrated RGB-D camera fixed in the base frame."""

    def capture(self) -> RGBD:
        """One registered colour + metric depth frame with intrinsics and pose."""
        ...

"""Fault and disturbance injection: what a human or the hardware may do to a trial.

All randomness comes from the scene's seeded generators (camera and actuation noise), so a
trial with the same seed and the same fault calls is repeatable.
"""
from __future__ import annotations

from typing import Callable, Sequence

from .camera import SimCamera
from .robot import SimRobot
from .world import SimWorld

#: How long a teleported object is left to come to rest (s).
SETTLE_SECONDS = 0.5


class Faults:
    """Hooks on one scene. Units: m, rad, s."""

    def __init__(self, world: SimWorld, robot: SimRobot, camera: SimCamera) -> None:
        self.world = world
        self.robot = robot
        self.camera = camera
        self._pending: list[tuple[float, Callable[[], None]]] = []
        world.add_hook(self._fire_due)

    def move_object(self, obj_id: str, xyzyaw: Sequence[float], settle_s: float = SETTLE_SECONDS) -> None:
        """Human disturbance: teleport an object to centre (x, y, z) and yaw (keeping how it
        rests), then let the world run `settle_s` (the arm holds its last command)."""
        self.world.set_xyzyaw(obj_id, xyzyaw)
        self.world.settle(settle_s)

    def slip(self) -> None:
        """Grasp failure: open the gripper now (whatever it holds falls)."""
        self.robot.gripper_open()

    def set_camera_noise(self, depth_sigma: float, color_sigma: float) -> None:
        """Per-pixel Gaussian noise on later frames: depth (m), colour (0-255 units)."""
        self.camera.set_noise(depth_sigma, color_sigma)

    @property
    def actuation_noise(self) -> float:
        """Gaussian noise (rad, standard deviation) added to every joint command."""
        return self.robot.actuation_noise

    @actuation_noise.setter
    def actuation_noise(self, sigma: float) -> None:
        if sigma < 0:
            raise ValueError("actuation noise must be >= 0")
        self.robot.actuation_noise = float(sigma)

    @property
    def actuation_noise_tau(self) -> float:
        """Correlation time (s) of the joint noise; 0: white, redrawn every step."""
        return self.robot.actuation_noise_tau

    @actuation_noise_tau.setter
    def actuation_noise_tau(self, tau: float) -> None:
        if tau < 0:
            raise ValueError("actuation noise correlation time must be >= 0")
        self.robot.actuation_noise_tau = float(tau)

    def schedule(self, at_time: float, action: Callable[[], None]) -> None:
        """Run `action()` once, at the first physics step at or after sim time `at_time` (s),
        e.g. `faults.schedule(3.0, faults.slip)` to drop an object mid-transport."""
        self._pending.append((float(at_time), action))
        self._pending.sort(key=lambda item: item[0])

    def _fire_due(self) -> None:
        while self._pending and self._pending[0][0] <= self.world.time:
            _, action = self._pending.pop(0)
            action()

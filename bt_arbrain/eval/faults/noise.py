"""Sensor and actuator noise from the start of a trial."""
from __future__ import annotations

from typing import Any

from .base import Fault

DEPTH_SIGMA = 0.002  # m
COLOR_SIGMA = 4.0  # 0-255 units
JOINT_SIGMA = 0.002  # rad


class PerceptionNoise(Fault):
    name = "perception-noise"
    summary = (f"depth noise sigma = {DEPTH_SIGMA * 1000:.0f} mm and colour noise sigma = {COLOR_SIGMA:.0f} "
               "from the start")

    def start(self) -> list[dict[str, Any]]:
        self.scene.faults.set_camera_noise(DEPTH_SIGMA, COLOR_SIGMA)
        self.done = True
        return [{"fault": self.name, "depth_sigma_m": DEPTH_SIGMA, "color_sigma": COLOR_SIGMA}]


class ActuationNoise(Fault):
    name = "actuation-noise"
    summary = f"joint command noise sigma = {JOINT_SIGMA * 1000:.0f} mrad"

    def start(self) -> list[dict[str, Any]]:
        self.scene.faults.actuation_noise = JOINT_SIGMA
        self.done = True
        return [{"fault": self.name, "sigma_rad": JOINT_SIGMA}]

"""Sensor and actuator noise from the start of a trial."""
from __future__ import annotations

from typing import Any

from .base import Fault

DEPTH_SIGMA = 0.002  # m
COLOR_SIGMA = 4.0  # 0-255 units
JOINT_SIGMA = 0.002  # rad
JOINT_NOISE_TAU = 0.1  # s


class PerceptionNoise(Fault):
    name = "perception-noise"
    summary = (f"depth noise sigma = {DEPTH_SIGMA * 1000:.0f} mm and colour noise sigma = {COLOR_SIGMA:.0f} "
               "from the start")

    def start(self) -> list[dict[str, Any]]:
        self.scene.faults.set_camera_noise(DEPTH_SIGMA, COLOR_SIGMA)
        self.done = True
        return [{"fault": self.name, "depth_sigma_m": DEPTH_SIGMA, "color_sigma": COLOR_SIGMA}]


class ActuationNoise(Fault):
    """A joint error of deviation JOINT_SIGMA that wanders with correlation time
    JOINT_NOISE_TAU: a real servo's tracking error, within the arm's acceleration limits."""

    name = "actuation-noise"
    summary = (f"joint error sigma = {JOINT_SIGMA * 1000:.0f} mrad, correlated over "
               f"{JOINT_NOISE_TAU * 1000:.0f} ms")
    tau = JOINT_NOISE_TAU

    def start(self) -> list[dict[str, Any]]:
        self.scene.faults.actuation_noise = JOINT_SIGMA
        self.scene.faults.actuation_noise_tau = self.tau
        self.done = True
        return [{"fault": self.name, "sigma_rad": JOINT_SIGMA, "tau_s": self.tau}]


class WhiteActuationNoise(ActuationNoise):
    """The harsher stress test: the error redrawn every physics step. Through a stiff
    position servo it shakes the hand far past any real arm's acceleration limit, so it
    measures how the brain fails more than how a real arm behaves."""

    name = "actuation-noise-white"
    summary = f"joint command noise sigma = {JOINT_SIGMA * 1000:.0f} mrad, redrawn every physics step"
    tau = 0.0

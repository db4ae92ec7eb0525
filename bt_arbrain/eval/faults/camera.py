"""What a real camera does wrong: a calibration that is slightly off, lights that differ
from the ones the colour models were tuned in (and change mid-run), frames that arrive
late or not at all. Each is set on the simulated camera (sim.camera.SimCamera); the brain
only sees the frames."""
from __future__ import annotations

import math
from typing import Any

import numpy as np

from bt_arbrain.sim.lighting import random_lighting

from .base import Fault

#: Calibration error bounds, per axis: translation (m) and rotation (rad), about what a
#: careful hand-eye calibration leaves.
CALIBRATION_OFFSET = 0.003
CALIBRATION_ANGLE = math.radians(0.5)
#: The light changes once, at a time drawn from this window (s of robot time).
LIGHT_CHANGE_WINDOW = (5.0, 40.0)
#: Frame age (s) and the share of captures that return the previous frame again.
FRAME_AGE = 0.15
DROP_RATE = 1.0 / 20.0


def rotation_xyz(angles: np.ndarray) -> np.ndarray:
    """R = Rx(a) Ry(b) Rz(c) (3x3) of three angles (rad)."""
    a, b, c = (float(v) for v in angles)
    rx = np.array([[1, 0, 0], [0, math.cos(a), -math.sin(a)], [0, math.sin(a), math.cos(a)]])
    ry = np.array([[math.cos(b), 0, math.sin(b)], [0, 1, 0], [-math.sin(b), 0, math.cos(b)]])
    rz = np.array([[math.cos(c), -math.sin(c), 0], [math.sin(c), math.cos(c), 0], [0, 0, 1]])
    return rx @ ry @ rz


class CameraMiscalibration(Fault):
    """The camera pose the frames report differs from the true one by a seeded error:
    uniform within CALIBRATION_OFFSET per axis and CALIBRATION_ANGLE per axis (camera frame)."""

    name = "camera-miscalibration"
    summary = (f"the reported camera pose is off by up to {CALIBRATION_OFFSET * 1e3:.0f} mm and "
               f"{math.degrees(CALIBRATION_ANGLE):.1f} deg per axis")

    def start(self) -> list[dict[str, Any]]:
        offset = self.rng.uniform(-CALIBRATION_OFFSET, CALIBRATION_OFFSET, 3)
        angles = self.rng.uniform(-CALIBRATION_ANGLE, CALIBRATION_ANGLE, 3)
        error = np.eye(4)
        error[:3, :3] = rotation_xyz(angles)
        error[:3, 3] = offset
        self.scene.camera.calibration_error = error
        self.done = True
        return [{"fault": self.name, "offset_mm": [round(float(v) * 1e3, 3) for v in offset],
                 "angles_deg": [round(math.degrees(float(v)), 4) for v in angles]}]


class LightingChange(Fault):
    """A seeded light from the start (direction, intensity +-40 %, colour temperature,
    shadows), replaced by another once, at a seeded time within LIGHT_CHANGE_WINDOW."""

    name = "lighting"
    summary = ("seeded light direction, intensity (+-40 %), colour temperature and shadows, "
               "changed once mid-run")

    def __init__(self, scene: Any, rng: np.random.Generator) -> None:
        super().__init__(scene, rng)
        self.change_at = float(rng.uniform(*LIGHT_CHANGE_WINDOW))

    def start(self) -> list[dict[str, Any]]:
        self.scene.camera.lighting = random_lighting(self.rng)
        return [{"fault": self.name, "t": 0.0, "lighting": self.scene.camera.lighting.to_dict()}]

    def tick(self) -> list[dict[str, Any]]:
        if self.now() < self.change_at:
            return []
        self.scene.camera.lighting = random_lighting(self.rng)
        self.done = True
        return [{"fault": self.name, "t": round(self.now(), 3), "lighting": self.scene.camera.lighting.to_dict()}]


class Latency(Fault):
    """Every frame shows the world FRAME_AGE s before it is delivered (its stamp says so), and
    one capture in 1 / DROP_RATE returns the previous frame again."""

    name = "latency"
    summary = f"frames {FRAME_AGE * 1e3:.0f} ms old, one in {round(1 / DROP_RATE)} dropped (the previous frame again)"

    def start(self) -> list[dict[str, Any]]:
        self.scene.camera.set_latency(FRAME_AGE, DROP_RATE, self.rng)
        self.done = True
        return [{"fault": self.name, "age_s": FRAME_AGE, "drop_rate": DROP_RATE}]

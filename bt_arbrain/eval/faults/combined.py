"""Several faults at once: what a real cell has on a bad day."""
from __future__ import annotations

from typing import Any, ClassVar

import numpy as np

from .base import Fault
from .camera import CameraMiscalibration, LightingChange
from .noise import ActuationNoise, PerceptionNoise


class Combined(Fault):
    """Actuation noise, camera miscalibration, lighting (with its mid-run change) and
    perception noise together, each drawing from the trial's generator in that order."""

    name = "combined"
    parts: ClassVar[tuple[type[Fault], ...]] = (ActuationNoise, CameraMiscalibration, LightingChange, PerceptionNoise)
    summary = "actuation noise + camera miscalibration + lighting + perception noise"

    def __init__(self, scene: Any, rng: np.random.Generator) -> None:
        super().__init__(scene, rng)
        self.faults = [kind(scene, rng) for kind in self.parts]

    def start(self) -> list[dict[str, Any]]:
        return [record for f in self.faults for record in f.start()]

    def tick(self) -> list[dict[str, Any]]:
        records = [record for f in self.faults if not f.done for record in f.tick()]
        self.done = all(f.done for f in self.faults)
        return records

"""The faults of one trial: the one its spec names, started before the run and ticked after
every tree tick (the trial runner observes the tree with `FaultSchedule.tick`)."""
from __future__ import annotations

from typing import Any

import numpy as np

from .base import Fault
from .camera import CameraMiscalibration, Latency, LightingChange
from .combined import Combined
from .noise import ActuationNoise, PerceptionNoise, WhiteActuationNoise
from .person import KnockUpperLevel, MoveUnhandled, TakeBack, TakeEraser
from .slip import DoubleSlip, GraspSlip

#: Every fault by name (eval.protocol.FAULTS lists the same names, with "none").
FAULT_KINDS: dict[str, type[Fault]] = {f.name: f for f in (
    MoveUnhandled, TakeBack, KnockUpperLevel, TakeEraser, GraspSlip, DoubleSlip, PerceptionNoise, ActuationNoise,
    WhiteActuationNoise, CameraMiscalibration, LightingChange, Latency, Combined)}
#: Trials' fault generators are seeded apart from the scene's: seed + this.
SEED_OFFSET = 10_000


class FaultSchedule:
    """The named fault of one trial (`spec.fault`, "none" for none) on its scene; what it
    did is in `injected` (the trial's record)."""

    def __init__(self, spec: Any, scene: Any) -> None:
        self.spec = spec
        self.scene = scene
        self.rng = np.random.default_rng(SEED_OFFSET + spec.seed)
        self.injected: list[dict[str, Any]] = []
        kind = FAULT_KINDS.get(spec.fault)
        if kind is None and spec.fault != "none":
            raise ValueError(f"unknown fault {spec.fault!r}; expected one of none, {', '.join(FAULT_KINDS)}")
        self.fault = kind(scene, self.rng) if kind is not None else None
        if self.fault is not None:
            self.injected += self.fault.start()

    def tick(self) -> None:
        """Let the fault watch the simulator after a tree tick (and act when its trigger holds)."""
        if self.fault is not None and not self.fault.done:
            self.injected += self.fault.tick()

"""What every injected fault is: a small object with a start and a tick, on one trial's scene."""
from __future__ import annotations

from typing import Any, ClassVar

import numpy as np


class Fault:
    """One kind of fault on one trial's scene (sim.Scene), drawing from the trial's seeded
    generator. The schedule calls:

    - `start()` once, before the run: what it injects from the start (noise), as records;
    - `tick()` after every tree tick until `done`: watches the simulator's ground truth and
      acts once its trigger holds, returning what it did as records (empty: nothing yet).

    Records are dicts with at least "fault" (the name) and go to the trial's record
    ("faults_injected"). The brain is never told.
    """

    #: The fault's name on the command line (eval.protocol.FAULTS).
    name: ClassVar[str] = ""
    #: What it does, one line, for docs and `--help`.
    summary: ClassVar[str] = ""

    def __init__(self, scene: Any, rng: np.random.Generator) -> None:
        self.scene = scene
        self.rng = rng
        self.done = False

    def start(self) -> list[dict[str, Any]]:
        """Inject what acts from the start; the records of it."""
        return []

    def tick(self) -> list[dict[str, Any]]:
        """Act if the trigger holds now; the records of what was done."""
        return []

    def held(self) -> str | None:
        """Id of the object between the fingers (ground truth), or None."""
        uid = self.scene.robot.held_body()
        if uid is None:
            return None
        return next((k for k, o in self.scene.world.objects.items() if o.uid == uid), None)

    def now(self) -> float:
        """Simulated time (s)."""
        return float(self.scene.robot.time())

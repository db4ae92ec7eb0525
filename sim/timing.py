"""Wall time spent inside the physics engine's own calls, for `arbrain bench trial`.

Only `stepSimulation` and `getCameraImage` are timed (pybullet's work: integrating the
world, rendering a frame); everything around them (controller, skills, tree, perception,
planning, logging, the step hooks) is the brain's and the harness's share. Timing a call
costs about a microsecond (two `perf_counter` reads), negligible beside a physics step.
"""
from __future__ import annotations

import time
from dataclasses import dataclass


@dataclass
class EngineTime:
    """Seconds (wall) inside stepSimulation (`physics_s`, `steps` calls) and
    getCameraImage (`render_s`, `renders` calls) since the last `reset`."""

    physics_s: float = 0.0
    steps: int = 0
    render_s: float = 0.0
    renders: int = 0

    def reset(self) -> None:
        self.physics_s, self.steps, self.render_s, self.renders = 0.0, 0, 0.0, 0

    @property
    def total_s(self) -> float:
        return self.physics_s + self.render_s


#: The process's engine time (one simulator client per trial process).
ENGINE = EngineTime()
clock = time.perf_counter

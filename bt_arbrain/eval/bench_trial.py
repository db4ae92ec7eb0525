"""`arbrain bench trial`: wall time and real-time factor of one seeded trial per scene."""
from __future__ import annotations

from typing import Any

from .protocol import PAPER_SCENES
from .trial import TrialSpec, run_trial


def run(seed: int = 0) -> dict[str, Any]:
    """{"scenes": [{"scene", "wall_s", "sim_s", "rtf", "success", "task_progress"}]}; rtf is
    simulated seconds per wall second (above 1: faster than real time)."""
    rows = []
    for scene in PAPER_SCENES:
        rec = run_trial(TrialSpec(scene=scene, seed=seed))
        wall, sim_s = rec["wall_time_s"], rec["sim_time_s"]
        rows.append({"scene": scene, "wall_s": wall, "sim_s": sim_s, "rtf": round(sim_s / wall, 2) if wall else None,
                     "success": rec["success"], "task_progress": rec["task_progress"]})
    return {"scenes": rows}

"""`arbrain bench trial`: where one seeded trial per scene spends its wall time.

Per scene, in the same run: the trial's wall time (scene build to the referee's verdict),
split into the simulator's own share -- time inside pybullet's `stepSimulation` and
`getCameraImage` only (`sim.timing`) -- and the brain's share, everything else (control,
skills, ticking, perception, planning, logging, the harness); the real-time factor
(simulated seconds per wall second); and how many physics steps and frames it took.
Every scene is timed warm, after one untimed trial in the same process: the first trial
of a process also pays one-time costs (modules imported on first use, the kept parser
loaded, the concept files read), which would otherwise land on whichever scene ran first;
they are reported apart as `first_trial_extra_s`, the first trial's wall time minus the
same trial's again. Process start-up is measured apart too: a fresh interpreter importing
what `arbrain run` needs; and so is the time to first motion, from starting a fresh `arbrain run` to the arm's first
command, per scene (`first_motion`, issue 16's 1.0 s target).
"""
from __future__ import annotations

import subprocess
import sys
import time
from typing import Any

from bt_arbrain.sim.timing import ENGINE

from . import first_motion
from .protocol import PAPER_SCENES
from .trial import TrialSpec, run_trial

#: What a fresh `arbrain run` imports before it builds a scene.
STARTUP_CODE = "import bt_arbrain.cli, bt_arbrain.eval.trial"


def startup_s(repeats: int = 3) -> float:
    """Best-of-`repeats` wall seconds of a fresh interpreter importing STARTUP_CODE."""
    best = float("inf")
    for _ in range(repeats):
        t0 = time.perf_counter()
        subprocess.run([sys.executable, "-c", STARTUP_CODE], check=True, capture_output=True)
        best = min(best, time.perf_counter() - t0)
    return best


def run(seed: int = 0, scene_opts: tuple[tuple[str, str], ...] = ()) -> dict[str, Any]:
    """{"startup_s", "first_trial_extra_s", "first_motion" (`first_motion.run`), "scenes":
    [{"scene", "wall_s", "sim_share_s" (physics_s + render_s), "physics_s", "render_s",
    "brain_share_s", "brain_over_sim", "sim_s", "rtf", "steps", "renders", "success",
    "task_progress"}], "scene_opts"}; rtf: simulated seconds per wall second. `scene_opts`
    (KEY, VALUE) pairs apply to every timed trial (not to the first-motion runs)."""
    first = run_trial(TrialSpec(scene=PAPER_SCENES[0], seed=seed, scene_opts=scene_opts))["wall_time_s"]
    rows = []
    for scene in PAPER_SCENES:
        ENGINE.reset()
        rec = run_trial(TrialSpec(scene=scene, seed=seed, scene_opts=scene_opts))
        wall, sim_s = rec["wall_time_s"], rec["sim_time_s"]
        engine = ENGINE.total_s
        brain = max(0.0, wall - engine)
        rows.append({"scene": scene, "wall_s": wall, "sim_share_s": round(engine, 3),
                     "physics_s": round(ENGINE.physics_s, 3), "render_s": round(ENGINE.render_s, 3),
                     "brain_share_s": round(brain, 3), "brain_over_sim": round(brain / engine, 2) if engine else None,
                     "sim_s": sim_s, "rtf": round(sim_s / wall, 2) if wall else None, "steps": ENGINE.steps,
                     "renders": ENGINE.renders, "success": rec["success"], "task_progress": rec["task_progress"]})
    extra = max(0.0, first - rows[0]["wall_s"])
    return {"startup_s": round(startup_s(), 3), "first_trial_extra_s": round(extra, 3),
            "first_motion": first_motion.run(), "scenes": rows, "scene_opts": dict(scene_opts)}

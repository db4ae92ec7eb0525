"""Synthetic, deterministic trial functions for the campaign tests (module-level, so that
spawned worker processes can unpickle them)."""
from __future__ import annotations

import os
import random
from typing import Any

#: The coefficients the synthetic action durations are generated with (s/m, s/rad, s).
TRUE_ALPHA = {"alpha_d": 20.0, "alpha_theta": 3.0, "alpha_g": 1.5}
NOISE_SD_S = 0.05


def synthetic_actions(rng: random.Random, n: int) -> list[dict[str, Any]]:
    """Actions whose durations follow the cost model with TRUE_ALPHA plus Gaussian noise."""
    actions = []
    for _ in range(n):
        d, theta, g = rng.uniform(0.0, 0.5), rng.uniform(0.0, 1.5), float(rng.random() < 0.3)
        t = TRUE_ALPHA["alpha_d"] * d + TRUE_ALPHA["alpha_theta"] * theta + TRUE_ALPHA["alpha_g"] * g
        actions.append({"kind": "move", "status": "SUCCESS", "sim_time_s": t + rng.gauss(0.0, NOISE_SD_S),
                        "terms": {"d": d, "theta": theta, "g": g}})
    return actions


def fake_trial(spec: Any) -> dict[str, Any]:
    """A trial record determined by the spec alone: odd seeds fail (TP 50 %), even ones succeed."""
    rng = random.Random(f"{spec.scene}|{spec.variant}|{spec.planner}|{spec.fault}|{spec.seed}")
    success = spec.seed % 2 == 0
    actions = synthetic_actions(rng, 6)
    sim_time = sum(a["sim_time_s"] for a in actions)
    return {"command": "synthetic", "scene": spec.scene, "seed": spec.seed, "planner": spec.planner,
            "variant": spec.variant, "fault": spec.fault, "cost": spec.cost, "success": success,
            "task_progress": 100.0 if success else 50.0, "sim_time_s": sim_time, "wall_time_s": 0.01,
            "replans": spec.seed % 3, "actions_executed": len(actions), "plan_cost_s": sim_time / 1.25,
            "failure_reason": "" if success else "synthetic failure", "sticky_grasp": False, "actions": actions}


def crashing_trial(spec: Any) -> dict[str, Any]:
    """Raises for seed 1, kills its own process for seed 2 (a simulator segfault), else fake_trial."""
    if spec.seed == 1:
        raise RuntimeError("synthetic crash")
    if spec.seed == 2:
        os._exit(3)
    return fake_trial(spec)


class InterruptAfter:
    """A trial function that runs `k` fake trials, then raises KeyboardInterrupt (Ctrl-C)."""

    def __init__(self, k: int):
        self.k = k
        self.calls = 0

    def __call__(self, spec: Any) -> dict[str, Any]:
        if self.calls >= self.k:
            raise KeyboardInterrupt
        self.calls += 1
        return fake_trial(spec)

"""Perception of a pyramid under construction: bricks end to end, partly covered bottom
bricks, the fully hidden middle brick, and ids that follow each brick into its slot."""
from __future__ import annotations

import numpy as np
import pytest

from bt_arbrain.eval.bench_perception import place_in_slots, score_scene
from bt_arbrain.perception import perceive

sim = pytest.importorskip("sim")

POS_TOL = 0.005  # m
YAW_TOL = np.radians(3.0)
#: A support-respecting order other than the slot order (the middle brick first).
ORDER = ["L0_1", "L0_0", "L1_0", "L0_2", "L1_1", "L2_0"]


def test_stages_found_with_stable_ids():
    with sim.make_scene("pyramid-flat", 16) as scene:
        previous, ids = None, {}
        for n in (2, 3, 4, 5, 6):
            place_in_slots(scene, ORDER[:n])
            state = perceive(scene.camera.capture(), None, ["brick", "pyramid_area"], previous=previous)
            truth = scene.ground_truth()
            r = score_scene(state, truth, scene.regions())
            assert r["matched"] == r["gt"] == r["det"], (n, r)
            assert max(r["pos"]) < POS_TOL and max(r["yaw"]) < YAW_TOL and all(r["states"]), (n, r)
            for gt_id, g in truth.items():
                if g["concept"] == "brick":
                    seen = min(state.of_concept("brick"), key=lambda o: np.linalg.norm(o.position - g["pose"][:3, 3]))
                    assert ids.setdefault(gt_id, seen.id) == seen.id, (n, gt_id)
            previous = state
        inferred = [o for o in state.of_concept("brick") if o.attrs.get("inferred")]
        assert len(inferred) == 1 and inferred[0].state == "flat"  # L0_1 under both level-1 bricks

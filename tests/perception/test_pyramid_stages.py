"""Perception of a pyramid under construction: bricks end to end, partly covered bottom
bricks, the fully hidden middle brick, and ids that follow each brick into its slot."""
from __future__ import annotations

import numpy as np

from bt_arbrain import sim
from bt_arbrain.eval.bench_perception import place_in_slots, score_scene
from bt_arbrain.geometry import object_pose
from bt_arbrain.perception import perceive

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


def test_partly_covered_brick_kept_apart_from_a_close_neighbour():
    """The exposed end of a bottom brick covered by a level-1 brick, and the next bottom
    brick 4 mm from it (the 8 mm gap narrowed by placement error, as in real runs): the
    side faces seen down the gap must not join them into one segment."""
    with sim.make_scene("pyramid-flat", 16) as scene:
        place_in_slots(scene, ["L0_0", "L0_1", "L1_0", "L0_2"])
        x, y, z, yaw = scene.regions()["pyramid_area"]["slots"]["L0_2"]
        last = sorted(k for k, v in scene.ground_truth().items() if v["concept"] == "brick")[3]
        shift = 0.004  # m towards L0_1
        scene.world.set_pose(last, object_pose((x - shift * np.cos(yaw), y - shift * np.sin(yaw), z + 0.001),
                                               yaw + np.radians(1.7)))
        scene.world.settle(0.3)
        state = perceive(scene.camera.capture(), None, ["brick", "pyramid_area"])
        r = score_scene(state, scene.ground_truth(), scene.regions())
        assert r["matched"] == r["gt"] == r["det"] == 6, r
        assert max(r["pos"]) < POS_TOL, r

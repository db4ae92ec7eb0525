"""Perception on rendered frames of seeded scenes, against the simulator's ground truth
(tolerances looser than `arbrain bench perception`), plus bad input."""
from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from bt_arbrain import sim
from bt_arbrain.eval.bench_perception import _blocks_in_bowl, _touching_bricks, _wipe_board, score_scene
from bt_arbrain.geometry import object_pose
from bt_arbrain.perception import GroundTruthSegmenter, PerceptionError, perceive
from bt_arbrain.types import RGBD

POS_TOL = 0.005  # m
YAW_TOL = np.radians(6.0)  # max over objects; a hidden stack base is the worst case


def check(state, scene) -> dict:
    """Every scored ground-truth object found once, within tolerance, in its state."""
    r = score_scene(state, scene.ground_truth(), scene.regions())
    assert r["matched"] == r["gt"] == r["det"], r
    assert max(r["pos"]) < POS_TOL and max(r["yaw"], default=0.0) < YAW_TOL
    assert all(r["states"])
    return r


@pytest.fixture(scope="module")
def irregular():
    """A pyramid-irregular scene with bricks in all four states."""
    scene = sim.make_scene("pyramid-irregular", 5, {"irregular": "4"})
    yield scene
    scene.close()


def test_every_brick_state_recognised(irregular):
    state = perceive(irregular.camera.capture(), None, ["brick", "pyramid_area"])
    check(state, irregular)
    truth = {v["state"] for v in irregular.ground_truth().values()}
    assert truth == {"flat", "side", "vertical", "stacked"}  # the seed covers every state
    area = irregular.regions()["pyramid_area"]["pose"]
    assert np.linalg.norm(state.regions["pyramid_area"]["pose"][:3, 3] - area[:3, 3]) < POS_TOL
    stacked = [o for o in state.objects.values() if o.state == "stacked"]
    assert all(state.related("on", subject=o.id) for o in stacked)
    assert all(state.related("supports", obj=o.id) for o in stacked)


def test_depth_noise_2mm_within_tolerance(irregular):
    irregular.camera.set_noise(depth_sigma=0.002)
    try:
        check(perceive(irregular.camera.capture(), None, ["brick"]), irregular)
    finally:
        irregular.camera.set_noise(0.0)


def test_touching_bricks_separated_and_ids_follow_a_moved_brick():
    with sim.make_scene("pyramid-flat", 1) as scene:
        _touching_bricks(scene, np.random.default_rng(1))
        first = perceive(scene.camera.capture(), None, ["brick"])
        check(first, scene)
        # Move one brick 12 cm: its id must follow it, the others must keep theirs.
        moved = min(first.of_concept("brick"), key=lambda o: o.position[1])
        target = moved.position + np.array([0.0, -0.12 if moved.position[1] > -0.1 else 0.12, 0.0])
        scene.world.set_pose(next(k for k, v in scene.ground_truth().items()
                                  if np.linalg.norm(v["pose"][:3, 3] - moved.position) < POS_TOL),
                             object_pose(target, 0.3))
        second = perceive(scene.camera.capture(), None, ["brick"], previous=first)
        assert set(second.objects) == set(first.objects)
        assert np.linalg.norm(second.objects[moved.id].position[:2] - target[:2]) < POS_TOL
        for o in first.of_concept("brick"):
            if o.id != moved.id:
                assert np.linalg.norm(second.objects[o.id].position - o.position) < 0.002


def test_blocks_in_the_bowl_found():
    with sim.make_scene("pick-place", 2, {"blocks": "4", "distractors": "2"}) as scene:
        _blocks_in_bowl(scene, np.random.default_rng(5))
        state = perceive(scene.camera.capture(), None, ["block", "bowl"])
        check(state, scene)
        inside = {k for k, v in scene.ground_truth().items() if v["state"] == "in_bowl"}
        assert inside and {r.subject for r in state.related("in", obj="bowl")} == inside
        bowl = scene.regions()["bowl"]
        assert np.linalg.norm(np.subtract(state.regions["bowl"]["center"], bowl["center"])) < POS_TOL


def test_the_bowls_white_floor_is_no_board():
    """All concepts at once, as the brain perceives: the bowl's floor is white like the
    board but not board-sized."""
    with sim.make_scene("pick-place", 0) as scene:
        state = perceive(scene.camera.capture())
    assert "board" not in state.objects and "board" not in state.regions
    assert "bowl" in state.objects


def test_residual_region_shrinks_as_ink_is_wiped():
    with sim.make_scene("clean-board", 4, {"strokes": "5"}) as scene:
        before = perceive(scene.camera.capture(), None, ["board", "ink", "eraser"])
        check(before, scene)
        _wipe_board(scene, np.random.default_rng(0))
        after = perceive(scene.camera.capture(), None, ["board", "ink", "eraser"], previous=before)
        check(after, scene)
        truth = scene.regions()["board"]
        got = after.regions["board"]
        assert got["residual"].shape == truth["residual"].shape
        assert after.regions["board"]["residual_area"] < before.regions["board"]["residual_area"]
        assert abs(got["residual_area"] - truth["residual_area"]) < 0.03
        assert np.mean(got["residual"] == truth["residual"]) > 0.97


def test_ground_truth_segmenter_is_an_injectable_alternative():
    with sim.make_scene("pick-place", 0) as scene:
        frame, masks = scene.camera.capture_with_masks()
        seg = GroundTruthSegmenter()
        # The segmenter takes a body-id buffer; build one from the per-object masks.
        ids = {k: i + 1 for i, k in enumerate(sorted(masks))}
        buf = np.zeros(frame.depth.shape, int)
        for k, m in masks.items():
            buf[m] = ids[k]
        truth = scene.ground_truth()
        seg.set_frame(buf, {ids[k]: (truth[k]["concept"], {"color": truth[k]["color"]})
                            for k in masks if k in truth and truth[k]["concept"] in ("block", "bowl")})
        check(perceive(frame, None, ["block", "bowl"], segmenter=seg), scene)


# -- bad input ---------------------------------------------------------------------------

@pytest.fixture(scope="module")
def frame():
    with sim.make_scene("pick-place", 0) as scene:
        yield scene.camera.capture()


def test_empty_table_gives_no_objects(frame):
    table = np.full_like(frame.depth, frame.T_base_cam[2, 3])  # camera looks straight down at z = 0
    rgb = np.full_like(frame.rgb, 128)
    state = perceive(dataclasses.replace(frame, rgb=rgb, depth=table))
    assert state.objects == {} and state.relations == []


@pytest.mark.parametrize("change, message", [
    (dict(depth=None), "no depth"),
    (dict(depth=np.zeros((10, 10), np.float32)), "sizes differ"),
    (dict(depth=np.full((480, 640), np.nan, np.float32)), "no valid pixel"),
    (dict(rgb=np.zeros((480, 640), np.uint8)), "rgb must be"),
    (dict(K=np.eye(2)), "K must be"),
])
def test_bad_frames_raise(frame, change, message):
    with pytest.raises(PerceptionError, match=message):
        perceive(dataclasses.replace(frame, **change))


def test_wrong_calibration_raises(frame):
    T = frame.T_base_cam.copy()
    T[2, 3] += 0.05  # the table would float 5 cm below z = 0
    with pytest.raises(PerceptionError, match="table plane"):
        perceive(dataclasses.replace(frame, T_base_cam=T))


def test_unknown_concept_raises(frame):
    with pytest.raises(PerceptionError, match="unknown concept"):
        perceive(frame, None, ["unicorn"])


def test_nan_pixels_are_ignored(frame):
    depth = frame.depth.copy()
    depth[::7, :] = np.nan
    state = perceive(RGBD(frame.rgb, depth, frame.K, frame.T_base_cam))
    assert {"red_block", "green_block", "blue_block", "bowl"} <= set(state.objects)
    assert isinstance(state.objects["red_block"].state, str)

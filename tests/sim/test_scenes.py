"""Scene construction: seeding, ids, options, initial states at rest."""
from __future__ import annotations

import numpy as np
import pytest

from bt_arbrain.catalog import BRICK
from bt_arbrain.sim import SCENES, SceneOptionError, make_scene, scene_options
from bt_arbrain.sim.scenes import layout


def _poses(scene) -> dict[str, np.ndarray]:
    return {k: v["pose"] for k, v in scene.ground_truth().items()}


@pytest.mark.parametrize("name", sorted(SCENES))
def test_same_seed_same_scene_bit_for_bit(scene_factory, name):
    a, b, c = scene_factory(name, 7), scene_factory(name, 7), scene_factory(name, 8)
    pa, pb, pc = _poses(a), _poses(b), _poses(c)
    assert pa.keys() == pb.keys()
    assert all(np.array_equal(pa[k], pb[k]) for k in pa)
    assert any(not np.allclose(pa[k], pc[k]) for k in pa)
    ra, rb = a.regions(), b.regions()
    for region in ra:
        for key in ("pose", "center", "residual"):
            if key in ra[region]:
                assert np.array_equal(ra[region][key], rb[region][key])


def test_pick_place_ids_and_defaults(scene_factory):
    s = scene_factory("pick-place", 0)
    gt = s.ground_truth()
    assert sorted(gt) == ["blue_block", "bowl", "green_block", "red_block"]
    assert s.family == "pick-place" and s.referee.required == ["blue_block", "green_block", "red_block"]
    assert all(gt[b]["state"] == "on_table" and gt[b]["concept"] == "block" for b in s.referee.required)
    assert s.regions()["bowl"]["radius"] == pytest.approx(0.085)


def test_pick_place_options(scene_factory):
    s = scene_factory("pick-place", 3, colors="red,red,blue,yellow", distractors=2, bowl="0.45,-0.15")
    gt = s.ground_truth()
    assert {"red_block", "red_block_2", "blue_block", "yellow_block", "yellow_cylinder", "purple_sphere"} <= set(gt)
    assert np.allclose(s.regions()["bowl"]["center"][:2], (0.45, -0.15), atol=2e-3)
    assert gt["yellow_cylinder"]["concept"] == "cylinder" and gt["purple_sphere"]["concept"] == "sphere"


def test_objects_keep_clearance_and_stay_in_workspace(scene_factory):
    for seed in range(4):
        s = scene_factory("pick-place", seed, blocks=6, distractors=4)
        feet = []
        for k, v in s.ground_truth().items():
            T, e = v["pose"], v["extent"]
            feet.append(layout.Footprint(T[0, 3], T[1, 3], float(np.arctan2(T[1, 0], T[0, 0])), e[0], e[1]))
        assert all(f.inside((0.34, 0.71), (-0.29, 0.29)) for f in feet)
        # Physics may nudge objects by a hair after settling; 2 cm must remain.
        assert all(layout.clear(a, b, 0.02) for i, a in enumerate(feet) for b in feet[i + 1:])


@pytest.mark.parametrize("seed", [0, 1, 2, 3])
def test_irregular_bricks_at_rest_in_their_states(scene_factory, seed):
    s = scene_factory("pyramid-irregular", seed, irregular=4)
    gt = s.ground_truth()
    bricks = [k for k in gt if gt[k]["concept"] == "brick"]
    assert sorted(bricks) == [f"brick_{k}" for k in range(6)]
    states = {k: gt[k]["state"] for k in bricks}
    assert sum(st != "flat" for st in states.values()) >= 2
    for k in bricks:
        assert states[k] == s.world.objects[k].attrs["initial_state"]
        assert s.world.is_resting(k)
        np.testing.assert_array_equal(gt[k]["extent"], BRICK.extent)
    before = {k: gt[k]["pose"][:3, 3] for k in bricks}
    s.world.settle(1.0)  # nothing topples on its own
    assert all(np.linalg.norm(s.world.pose(k)[:3, 3] - before[k]) < 2e-3 for k in bricks)


def test_pyramid_area_and_slots(scene_factory):
    s = scene_factory("pyramid-flat", 5)
    region = s.regions()["pyramid_area"]
    assert region["size"] == [0.32, 0.10] and len(region["slots"]) == 6
    assert all(s.ground_truth()[f"brick_{k}"]["state"] == "flat" for k in range(6))
    xs = [slot[0] for slot in region["slots"].values()]
    assert max(xs) < 0.72 and min(xs) > 0.35


def test_clean_board_has_ink_and_eraser(scene_factory):
    s = scene_factory("clean-board", 2, strokes=5)
    board = s.regions()["board"]
    assert board["residual"].shape == (60, 40) and 0.03 < board["residual_area"] < 0.6
    assert {"board", "eraser"} == set(s.ground_truth())
    assert board["pose"][2, 3] == pytest.approx(0.008, abs=1e-4)


@pytest.mark.parametrize("name, options", [
    ("pick-place", {"blocks": "0"}), ("pick-place", {"blocks": "7"}), ("pick-place", {"blocks": "two"}),
    ("pick-place", {"colors": "red,pink"}), ("pick-place", {"colors": ""}),
    ("pick-place", {"blocks": "2", "colors": "red,green,blue"}), ("pick-place", {"distractors": "5"}),
    ("pick-place", {"bowl": "0.5"}), ("pick-place", {"bowl": "1.5,0"}), ("pick-place", {"bowl": "a,b"}),
    ("pick-place", {"irregular": "2"}), ("pyramid-flat", {"irregular": "2"}),
    ("pyramid-irregular", {"irregular": "0"}), ("pyramid-irregular", {"irregular": "7"}),
    ("clean-board", {"strokes": "0"}), ("clean-board", {"strokes": "9"}), ("clean-board", {"blocks": "3"}),
    ("pick-place", {"sticky_grasp": "maybe"}), ("pick-place", {"camera": "640"}),
    ("pick-place", {"camera": "10x10"}), ("pick-place", {"renderer": "raytrace"}),
    ("pick-place", {"depth_noise": "-1"}), ("pick-place", {"color_noise": "nan"}),
    ("pick-place", {"actuation_noise": "1"}), ("pick-place", {"colour": "red"}), ("stack-cups", {}),
])
def test_bad_options_raise_one_line(name, options):
    with pytest.raises(SceneOptionError) as err:
        scene_options(name, options)
    assert "\n" not in str(err.value) and str(err.value)
    with pytest.raises(ValueError):  # also a ValueError; make_scene fails before building
        make_scene(name, 0, options)


def test_good_options_are_typed():
    opts = scene_options("pick-place", {"blocks": "2", "sticky_grasp": "on", "camera": "320x240",
                                        "depth_noise": "0.002", "bowl": "0.5,0.1"})
    assert opts["colors"] == ["red", "green"] and opts["sticky_grasp"] is True
    assert opts["camera"] == (320, 240) and opts["depth_noise"] == 0.002 and opts["bowl"] == (0.5, 0.1)
    assert scene_options("pyramid-irregular", {})["irregular"] == 2


def test_scene_clock_starts_at_zero(scene_factory):
    s = scene_factory("pick-place", 0)
    assert s.robot.time() == 0.0
    s.robot.hold(24)
    assert s.robot.time() == pytest.approx(0.1)

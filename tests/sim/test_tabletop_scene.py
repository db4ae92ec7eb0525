"""The tabletop scene: options, ids, determinism, spacing, towers and blocks in bowls at rest."""
from __future__ import annotations

import itertools

import numpy as np
import pytest

from bt_arbrain.catalog import BRICK
from bt_arbrain.sim import SceneOptionError, make_scene, places, scene_options, truth
from bt_arbrain.sim.goal_referee import GoalReferee
from bt_arbrain.sim.scenes import layout, tabletop

FULL = {"blocks": "red,green,blue,yellow", "bowls": "red,cyan", "bricks": "2", "distractors": "1",
        "stacks": "red/green", "inbowl": "blue/cyan"}


def test_defaults_ids_and_referee(scene_factory):
    s = scene_factory("tabletop", 0)
    gt = s.ground_truth()
    assert sorted(gt) == ["blue_block", "green_block", "red_block"] and s.family == "tabletop"
    assert isinstance(s.referee, GoalReferee) and s.referee.expected is None
    assert s.referee.progress() == 0.0 and not s.referee.success()
    assert "nothing to judge" in s.referee.subgoals()["note"]
    assert scene_options("tabletop", {})["bowls"] == [] and scene_options("tabletop", {"bowls": "none"})["bowls"] == []


def test_options_make_the_objects_asked_for(scene_factory):
    s = scene_factory("tabletop", 3, blocks="red,red,gray", bowls="yellow,yellow", bricks=3, distractors=2,
                      brick_states="side")
    gt = s.ground_truth()
    assert sorted(gt) == sorted(["red_block", "red_block_2", "gray_block", "yellow_bowl", "yellow_bowl_2",
                                 "brick_0", "brick_1", "brick_2", "yellow_cylinder", "purple_sphere"])
    assert sorted(gt) == sorted(tabletop.object_ids(s.options))
    assert all(gt[f"brick_{k}"]["state"] == "side" == s.world.objects[f"brick_{k}"].attrs["initial_state"]
               for k in range(3))
    assert gt["yellow_bowl_2"]["concept"] == "bowl" and gt["gray_block"]["color"] == "gray"
    regions = s.regions()
    assert set(regions) == {"yellow_bowl", "yellow_bowl_2"}
    assert regions["yellow_bowl"]["radius"] == pytest.approx(0.085)
    report = s.referee.report()
    assert set(report["regions"]) == {"yellow_bowl", "yellow_bowl_2"}
    assert report["workspace"] == {"x": [0.35, 0.7], "y": [-0.28, 0.28]} and len(report["places"]) == 9


def test_same_seed_same_world_with_every_option(scene_factory):
    a, b, c = (scene_factory("tabletop", seed, **FULL) for seed in (5, 5, 6))
    for k in a.world.objects:
        assert np.array_equal(a.world.pose(k), b.world.pose(k))
    assert any(not np.allclose(a.world.pose(k), c.world.pose(k)) for k in a.world.objects)


def _units(s) -> list[tuple[str, np.ndarray]]:
    """The table-standing things (a tower counts once, by its bottom; blocks in bowls not)."""
    out = []
    for k, v in s.ground_truth().items():
        if v["support"] == "table":
            out.append((k, v["pose"][:2, 3]))
    return out


@pytest.mark.parametrize("seed", range(4))
def test_spacing_and_workspace(scene_factory, seed):
    s = scene_factory("tabletop", seed, blocks="red,green,blue,yellow,pink", bowls="red,yellow,blue", bricks=1,
                      distractors=1, inbowl="pink/red")
    units = _units(s)
    assert len(units) == 4 + 3 + 1 + 1  # 4 loose blocks, 3 bowls, a brick, a distractor
    for (i, a), (j, b) in itertools.combinations(units, 2):
        assert np.linalg.norm(a - b) >= 0.12 - 0.003, (i, j)  # physics may nudge a few mm while settling
    gt = s.ground_truth()
    for k, v in gt.items():
        T, e = v["pose"], v["extent"]
        if v["concept"] == "bowl":  # centres in the place rectangle, rims may overhang W
            assert places.PLACE_X[0] - 1e-3 <= T[0, 3] <= places.PLACE_X[1] + 1e-3
            assert places.PLACE_Y[0] - 1e-3 <= T[1, 3] <= places.PLACE_Y[1] + 1e-3
        else:
            f = layout.Footprint(T[0, 3], T[1, 3], float(np.arctan2(T[1, 0], T[0, 0])), e[0], e[1])
            if v["concept"] == "block":
                assert f.inside((0.345, 0.705), (-0.285, 0.285)), k
        assert s.world.is_resting(k), k


def test_stacks_and_blocks_in_bowls_start_as_asked(scene_factory):
    s = scene_factory("tabletop", 2, blocks="red,green,blue,yellow,orange,pink", bowls="yellow,gray",
                      stacks="red/green/blue+orange/pink", inbowl="yellow/gray+pink/yellow")
    gt = s.ground_truth()
    assert gt["red_block"]["support"] == "green_block" and gt["green_block"]["support"] == "blue_block"
    assert gt["blue_block"]["support"] == "table" and gt["red_block"]["state"] == "stacked"
    # The orange-on-pink tower stands in the yellow bowl; the yellow block in the gray one.
    assert gt["orange_block"]["support"] == "pink_block" and gt["pink_block"]["support"] == "yellow_bowl"
    assert gt["pink_block"]["state"] == "in_bowl" and truth.container_of(s.world, "yellow_block") == "gray_bowl"
    assert truth.container_of(s.world, "orange_block") == "yellow_bowl"  # in it, on the pink block
    assert all(s.world.is_resting(k) for k in gt)
    stacked = np.array([gt[k]["pose"][:2, 3] for k in ("red_block", "green_block", "blue_block")])
    assert np.ptp(stacked, axis=0).max() < 2e-3  # a tower shares its xy


def test_a_four_block_tower_stands(scene_factory):
    s = scene_factory("tabletop", 1, blocks="red,green,blue,yellow", stacks="red/green/blue/yellow")
    before = {k: s.world.pose(k)[:3, 3] for k in s.world.objects}
    s.world.settle(2.0)
    assert all(np.linalg.norm(s.world.pose(k)[:3, 3] - before[k]) < 2e-3 for k in before)
    assert s.ground_truth()["red_block"]["pose"][2, 3] == pytest.approx(0.14, abs=2e-3)


def test_free_points_start_free(scene_factory):
    corner = places.named_point("top left corner")
    for seed in range(3):
        s = scene_factory("tabletop", seed, blocks="red,green,blue,yellow,pink", free=f"{corner[0]},{corner[1]}")
        assert all(np.linalg.norm(s.world.pose(k)[:2, 3] - corner) >= 0.12 - 0.003 for k in s.world.objects)


def test_pinned_blocks_start_at_their_points_and_the_rest_keeps_away(scene_factory):
    for seed in range(3):
        s = scene_factory("tabletop", seed, blocks="red,green,blue,yellow", bowls="red", stacks="blue/yellow",
                          at="red:0.45,0.1+yellow:0.62,-0.15")
        assert s.world.pose("red_block")[:2, 3] == pytest.approx((0.45, 0.1), abs=2e-3)
        assert s.world.pose("yellow_block")[:2, 3] == pytest.approx((0.62, -0.15), abs=2e-3)  # a tower's bottom
        assert s.world.pose("blue_block")[:2, 3] == pytest.approx((0.62, -0.15), abs=3e-3)
        for k in ("green_block", "red_bowl"):
            for pinned in ((0.45, 0.1), (0.62, -0.15)):
                assert np.linalg.norm(s.world.pose(k)[:2, 3] - pinned) >= 0.12 - 0.003


@pytest.mark.parametrize("value, reason", [
    ("blue:0.45,0.1", "stands on another block"), ("red:0.45,0.1+red:0.6,0.1", "used twice"),
    ("red:0.351,0.0", "stick out of the workspace"), ("red:0.45,0.1+green:0.47,0.1", "closer than spacing"),
    ("red0.45,0.1", "expected NAME:x,y"), ("purple:0.45,0.1", "no block 'purple'")])
def test_pinned_blocks_that_cannot_stand_there_are_refused(value, reason):
    with pytest.raises(SceneOptionError, match=reason):
        make_scene("tabletop", 0, {"blocks": "red,green,blue,yellow", "stacks": "blue/yellow", "at": value}).close()


def test_brick_states_are_pyramid_irregulars(scene_factory):
    s = scene_factory("tabletop", 4, blocks="red", bricks=4)
    gt = s.ground_truth()
    for k in range(4):
        v = gt[f"brick_{k}"]
        assert v["state"] == s.world.objects[f"brick_{k}"].attrs["initial_state"] in ("flat", "side", "vertical")
        np.testing.assert_array_equal(v["extent"], BRICK.extent)


@pytest.mark.parametrize("options", [
    {"blocks": ""}, {"blocks": "red,green,blue,red,green,blue,red"}, {"blocks": "white"},
    {"bowls": "red,red,red,red,red"}, {"bowls": "black"}, {"bricks": "5"}, {"bricks": "-1"}, {"distractors": "5"},
    {"brick_states": "upright"},
    {"stacks": "red"}, {"stacks": "red/green/blue/yellow/orange", "blocks": "red,green,blue,yellow,orange"},
    {"stacks": "red/pink"}, {"stacks": "red/green+green/blue"}, {"stacks": "red/red"}, {"stacks": "red//green"},
    {"inbowl": "red/yellow"}, {"inbowl": "red", "bowls": "red"}, {"inbowl": "red/red+red/red", "bowls": "red"},
    {"stacks": "red/green", "inbowl": "red/red", "bowls": "red"},
    {"blocks": "red,green,blue,yellow", "bowls": "red", "inbowl": "red/red+green/red+blue/red+yellow/red"},
    {"spacing": "0.5"}, {"free": "0.9,0"}, {"free": "0.5"}, {"colors": "red"},
])
def test_bad_options_raise_one_line(options):
    with pytest.raises(SceneOptionError) as err:
        scene_options("tabletop", options)
    assert "\n" not in str(err.value) and str(err.value)


def test_a_table_too_full_is_a_one_line_error():
    with pytest.raises(SceneOptionError, match="cannot lay out") as err:
        make_scene("tabletop", 0, {"blocks": "red,green,blue,yellow,orange,pink", "bowls": "red,green,blue,yellow",
                                   "bricks": "4", "distractors": "4"})
    assert "\n" not in str(err.value)


def test_four_bowls_and_six_blocks_fit():
    """The densest scene the issue names: 4 bowls (rims may overhang W) and 6 blocks, 12 cm apart."""
    sizes = [(0.04, 0.04)] * 6
    for seed in range(10):
        bowls, feet = tabletop.lay_out(np.random.default_rng(seed), 4, sizes, 0.12)
        assert len(bowls) == 4 and len(feet) == 6

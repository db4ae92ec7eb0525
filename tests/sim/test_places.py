"""Named, relative and line places by docs/goal-language.md's numbers (sim/places.py)."""
from __future__ import annotations

import numpy as np
import pytest

from bt_arbrain.goal_language import PLACE_NAMES, LinePlace, NamedPlace, PointPlace, RelativePlace
from bt_arbrain.sim import places
from bt_arbrain.sim.scenes import layout

DOC_TABLE = {  # docs/goal-language.md, "Places"
    "top left corner": (0.65, 0.23), "top side": (0.65, 0.00), "top right corner": (0.65, -0.23),
    "left side": (0.525, 0.23), "middle": (0.525, 0.00), "right side": (0.525, -0.23),
    "bottom left corner": (0.40, 0.23), "bottom side": (0.40, 0.00), "bottom right corner": (0.40, -0.23),
}


def test_the_nine_named_places_match_the_doc():
    assert set(places.NAMED_POINTS) == set(PLACE_NAMES) == set(DOC_TABLE)
    for name, xy in DOC_TABLE.items():
        np.testing.assert_allclose(places.named_point(name), xy, atol=1e-12)
    assert places.workspace_json() == {"x": [0.35, 0.70], "y": [-0.28, 0.28]}
    assert (places.WORKSPACE_X, places.WORKSPACE_Y) == (layout.WORKSPACE_X, layout.WORKSPACE_Y)  # one W
    assert places.places_json()["top left corner"] == pytest.approx([0.65, 0.23])
    with pytest.raises(KeyError, match="unknown place"):
        places.named_point("upper corner")


def test_distances_of_relative_places():
    assert places.distance_m(None, 0) == 0.08 and places.distance_m("a bit", 1) == 0.05
    assert places.distance_m("a lot", 0) == pytest.approx(0.35 / 3) == pytest.approx(0.1167, abs=1e-4)
    assert places.distance_m("a lot", 1) == pytest.approx(0.56 / 3) == pytest.approx(0.1867, abs=1e-4)
    assert places.distance_m(0.03, 0) == 0.03


@pytest.mark.parametrize("direction, distance, expected", [
    ("left", 0.05, (0.50, 0.10 + 0.093 + 0.05)),      # a bowl: its outer radius + the distance, +y
    ("right", None, (0.50, 0.10 - 0.093 - 0.08)),     # default 8 cm, -y
    ("above", "a bit", (0.50 + 0.093 + 0.05, 0.10)),  # behind: +x
    ("below", "a lot", (0.50 - 0.093 - 0.35 / 3, 0.10)),  # in front: -x, a third of W's depth
])
def test_relative_point_beyond_the_edge(direction, distance, expected):
    np.testing.assert_allclose(places.relative_point(np.array([0.50, 0.10]), lambda axis: 0.093, direction, distance),
                               expected, atol=1e-12)


@pytest.mark.parametrize("side, n, expected", [
    ("right side", 4, [(0.40 + (k + 0.5) * 0.25 / 4, -0.23) for k in range(4)]),  # from the bottom right corner up
    ("left side", 3, [(0.40 + (k + 0.5) * 0.25 / 3, 0.23) for k in range(3)]),
    ("top side", 4, [(0.65, -0.23 + (k + 0.5) * 0.46 / 4) for k in range(4)]),   # from the right end leftwards
    ("bottom side", 3, [(0.40, -0.23 + (k + 0.5) * 0.46 / 3) for k in range(3)]),
])
def test_line_points(side, n, expected):
    got = [places.line_point(side, k, n) for k in range(n)]
    np.testing.assert_allclose(got, expected, atol=1e-12)
    with pytest.raises(ValueError):
        places.line_point(side, n, n)
    with pytest.raises(ValueError):
        places.line_point("middle", 0, n)


def test_point_of_every_place_form():
    def geometry(obj_id):
        assert obj_id == "red_block"
        return np.array([0.6, -0.1]), lambda axis: 0.02

    assert places.point(NamedPlace("middle"), geometry) == pytest.approx([0.525, 0.0])
    assert places.point(PointPlace(0.5, 0.2), geometry) == pytest.approx([0.5, 0.2])
    assert places.point(RelativePlace("red_block", "left", 0.05), geometry) == pytest.approx([0.6, -0.1 + 0.07])
    assert places.point(LinePlace("right side", 0, 1), geometry) == pytest.approx([0.525, -0.23])


def test_half_extent_from_ground_truth(scene_factory):
    """A bowl reaches its outer radius along x and y; a block its half side, more when turned."""
    from bt_arbrain.geometry import object_pose
    from bt_arbrain.sim import truth

    s = scene_factory("tabletop", 0, bowls="red")
    assert truth.half_extent(s.world, "red_bowl", 0) == pytest.approx(0.093, abs=1e-6)
    assert truth.half_extent(s.world, "red_bowl", 1) == pytest.approx(0.093, abs=1e-6)
    s.world.set_pose("red_block", object_pose((0.5, 0.0, 0.02), 0.0))
    assert truth.half_extent(s.world, "red_block", 1) == pytest.approx(0.02)
    s.world.set_pose("red_block", object_pose((0.5, 0.0, 0.02), np.pi / 4))
    assert truth.half_extent(s.world, "red_block", 1) == pytest.approx(0.02 * np.sqrt(2))


def test_the_brain_and_the_referee_agree_on_the_convention():
    """Two implementations of docs/goal-language.md, written apart: the brain's
    (bt_arbrain.places, against perception) and the referee's (sim.places, against ground
    truth). They must give the same points."""
    from bt_arbrain import places as brain
    from bt_arbrain.goal_language import LINE_SIDES, LinePlace, RelativePlace

    assert {k: tuple(round(v, 6) for v in xy) for k, xy in brain.WORKSPACE.named().items()} == \
        {k: tuple(round(float(v), 6) for v in xy) for k, xy in places.places_json().items()}
    assert places.workspace_json() == {"x": list(brain.WORKSPACE.x_range), "y": list(brain.WORKSPACE.y_range)}
    for along in LINE_SIDES:
        for count in (1, 3, 4):
            for index in range(count):
                ours = brain.WORKSPACE.line_point(LinePlace(along, index, count))
                theirs = places.line_point(along, index, count)
                assert ours == pytest.approx(tuple(theirs), abs=1e-9), (along, index, count)
    for direction in ("left", "right", "above", "below"):
        for distance in (None, "a bit", "a lot", 0.05):
            half = 0.093  # a bowl's outer radius, any axis
            ours = brain.relative_point((0.5, 0.1), half, RelativePlace("bowl", direction, distance))
            theirs = places.relative_point(np.array([0.5, 0.1]), lambda axis: half, direction, distance)
            assert ours == pytest.approx(tuple(theirs), abs=1e-9), (direction, distance)

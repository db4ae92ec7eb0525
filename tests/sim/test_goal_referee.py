"""The goal referee on staged poses: each relation met and not met, open terms, progress,
the rule for objects outside the command, rest and grasp, and every scene."""
from __future__ import annotations

import json

import numpy as np
import pybullet as p
import pytest

from bt_arbrain.catalog import BLOCK, BOWL, BRICK
from bt_arbrain.geometry import object_pose
from bt_arbrain.goal_language import parse_task
from bt_arbrain.sim import move_hand, places
from bt_arbrain.sim.goal_referee import GoalReferee, default_goals, goal_referee
from bt_arbrain.sim.referee import CleanBoardReferee, PickPlaceReferee, PyramidReferee

H = BLOCK.size[2]
IN_BOWL_Z = BOWL.floor_thickness + H / 2 + 1e-3  # a block's centre resting on a bowl's floor


def _put(s, obj: str, x: float, y: float, z: float = H / 2 + 1e-3, yaw: float = 0.0) -> None:
    s.world.set_pose(obj, object_pose((x, y, z), yaw))


def _goals(*goals: dict) -> dict:
    return {"goals": list(goals)}


def _verdicts(s) -> list[tuple[bool, str]]:
    return [(g["met"], g["why"]) for g in s.referee.subgoals()["goals"]]


@pytest.fixture
def bowls(scene_factory):
    """Blocks red, green, blue, yellow and bowls red, cyan, staged apart: the bowls at
    (0.45, 0.15) and (0.62, -0.15), the blocks on a row at x = 0.40 (the bottom side)."""
    s = scene_factory("tabletop", 0, blocks="red,green,blue,yellow", bowls="red,cyan")
    _put(s, "red_bowl", 0.45, 0.15, BOWL.wall_height / 2)
    _put(s, "cyan_bowl", 0.62, -0.15, BOWL.wall_height / 2)
    for k, b in enumerate(("red_block", "green_block", "blue_block", "yellow_block")):
        _put(s, b, 0.40, -0.24 + 0.1 * k)
    s.world.settle(0.3)
    return s


def test_in_met_and_not(bowls):
    s = bowls
    s.expect(_goals({"relation": "in", "object": "red_block", "container": "red_bowl"}))
    assert s.referee.progress() == 0.0
    (met, why), = _verdicts(s)
    assert not met and "cm (xy) from red_bowl's centre" in why
    _put(s, "red_block", 0.45 + 0.05, 0.15 - 0.02, IN_BOWL_Z, 0.4)  # off-centre, still inside
    s.world.settle(0.5)
    assert s.referee.progress() == 100.0 and s.referee.success()
    _put(s, "red_block", 0.45 + 0.12, 0.15, H / 2 + 1e-3)  # just outside the rim, on the table
    s.world.settle(0.5)
    assert s.referee.progress() == 0.0


def test_on_met_and_not_directly(bowls):
    s = bowls
    _put(s, "green_block", 0.55, 0.05)
    _put(s, "red_block", 0.55 + 0.01, 0.05, 1.5 * H + 1e-3, 0.3)
    s.world.settle(0.5)
    s.expect(_goals({"relation": "on", "object": "red_block", "support": "green_block"}))
    assert s.referee.progress() == 100.0
    # On something that is on the support is not on the support.
    _put(s, "blue_block", 0.55 + 0.01, 0.05, 2.5 * H + 2e-3)
    s.world.settle(0.5)
    s.expect(_goals({"relation": "on", "object": "blue_block", "support": "green_block"}))
    (met, why), = _verdicts(s)
    assert not met and "not directly on it" in why
    s.expect(_goals({"relation": "on", "object": "blue_block", "support": "red_block"},
                    {"relation": "on", "object": "green_block", "support": "red_block"}))
    assert s.referee.progress() == 50.0
    (_, _), (met, why) = _verdicts(s)
    assert "below red_block's top" in why
    # Beside, not on: 5 cm apart on the table.
    s.expect(_goals({"relation": "on", "object": "yellow_block", "support": "green_block"}))
    _put(s, "yellow_block", 0.55, 0.05 - 0.10)
    s.world.settle(0.3)
    (met, why), = _verdicts(s)
    assert not met and "10.0 cm (xy) from green_block's centre" in why


def test_on_a_bowl_is_on_its_floor_near_the_centre(bowls):
    s = bowls
    s.expect(_goals({"relation": "on", "object": "blue_block", "support": "cyan_bowl"},
                    {"relation": "in", "object": "blue_block", "container": "cyan_bowl"}))
    _put(s, "blue_block", 0.62 + 0.02, -0.15, IN_BOWL_Z)
    s.world.settle(0.5)
    assert s.referee.progress() == 100.0
    _put(s, "blue_block", 0.62 + 0.055, -0.15, IN_BOWL_Z)  # in the bowl, but 5.5 cm off its centre
    s.world.settle(0.5)
    assert s.referee.progress() == 50.0 and [m for m, _ in _verdicts(s)] == [False, True]


def test_at_named_relative_and_line_places(bowls):
    s = bowls
    corner = places.named_point("top left corner")
    _put(s, "red_block", corner[0] - 0.04, corner[1] - 0.03)  # 5 cm off
    beside = (0.45, 0.15 - 0.093 - 0.05)  # 5 cm right of the red bowl's rim
    _put(s, "green_block", beside[0] + 0.01, beside[1])
    _put(s, "blue_block", 0.40 + 0.5 * 0.25 / 4, -0.23 + 0.02)  # the first of four points along the right side
    s.world.settle(0.5)
    s.expect(_goals({"relation": "at", "object": "red_block", "place": "top left corner"},
                    {"relation": "at", "object": "green_block",
                     "place": {"of": "red_bowl", "direction": "right", "distance": "a bit"}},
                    {"relation": "at", "object": "blue_block",
                     "place": {"along": "right side", "index": 0, "count": 4}},
                    {"relation": "at", "object": "yellow_block", "place": "middle"}))
    assert [m for m, _ in _verdicts(s)] == [True, True, True, False]
    assert s.referee.progress() == 75.0
    assert "from middle [0.525, 0.000]" in _verdicts(s)[3][1]
    _put(s, "red_block", corner[0] - 0.05, corner[1] - 0.045)  # 6.7 cm off
    s.world.settle(0.3)
    assert not _verdicts(s)[0][0]
    # At the place but on top of another block: not on the table.
    _put(s, "yellow_block", 0.525, 0.0)
    _put(s, "red_block", 0.525, 0.0, 1.5 * H + 1e-3)
    s.world.settle(0.5)
    s.expect(_goals({"relation": "at", "object": "red_block", "place": "middle"}))
    (met, why), = _verdicts(s)
    assert not met and "not on the table (it stands on yellow_block)" in why
    # In a bowl at the place is not on the table either.
    _put(s, "red_bowl", 0.525, 0.0, BOWL.wall_height / 2)
    _put(s, "yellow_block", 0.40, 0.24)
    _put(s, "red_block", 0.525, 0.0, IN_BOWL_Z)
    s.world.settle(0.5)
    (met, why), = _verdicts(s)
    assert not met and "stands on red_bowl" in why


def test_relative_place_follows_its_object(bowls):
    s = bowls
    s.expect(_goals({"relation": "at", "object": "green_block", "place": {"of": "cyan_bowl", "direction": "above"}}))
    x = 0.62 + 0.093 + 0.08  # behind the bowl, default gap: beyond W, but a point all the same
    _put(s, "green_block", x, -0.15)
    s.world.settle(0.3)
    assert s.referee.progress() == 100.0
    _put(s, "cyan_bowl", 0.52, -0.15, BOWL.wall_height / 2)  # the bowl moves 10 cm towards the robot
    s.world.settle(0.3)
    assert s.referee.progress() == 0.0


def test_moving_object_is_not_met_until_it_rests(bowls):
    s = bowls
    s.expect(_goals({"relation": "at", "object": "red_block", "place": "middle"}))
    _put(s, "red_block", 0.525, 0.0, 0.10)
    s.world.step(20)  # falling onto the place
    assert not _verdicts(s)[0][0]
    s.world.settle(0.5)
    assert s.referee.progress() == 100.0
    # On the table at the place, but sliding: not yet.
    p.resetBaseVelocity(s.world.uid("red_block"), [0.1, 0.0, 0.0], [0.0, 0.0, 0.0], physicsClientId=s.world.cid)
    (met, why), = _verdicts(s)
    assert not met and "still moving (10.0 cm/s" in why
    s.world.settle(0.3)
    assert s.referee.progress() == 100.0


def test_open_terms_distinct_and_var(bowls):
    s = bowls
    _put(s, "red_block", 0.45, 0.15, IN_BOWL_Z)  # only red is in the red bowl
    s.world.settle(0.5)
    any_two = {"one_of": ["red_block", "green_block", "blue_block"], "distinct": "two"}
    s.expect(_goals({"relation": "in", "object": any_two, "container": "red_bowl"},
                    {"relation": "in", "object": any_two, "container": "red_bowl"}))
    assert s.referee.progress() == 50.0  # one block cannot count twice
    s.expect(_goals(*[{"relation": "in", "object": {"one_of": ["red_block", "green_block"]},
                       "container": "red_bowl"}] * 2))
    assert s.referee.progress() == 100.0  # without the group it may
    # A var: the same block must be on the table at the corner and under blue.
    corner = places.named_point("top left corner")
    _put(s, "red_block", *corner)
    _put(s, "green_block", 0.55, -0.02)
    _put(s, "blue_block", 0.55, -0.02, 1.5 * H + 1e-3)
    s.world.settle(0.5)
    x = {"one_of": ["red_block", "green_block"], "var": "x"}
    s.expect(_goals({"relation": "on", "object": "blue_block", "support": x},
                    {"relation": "at", "object": x, "place": "top left corner"}))
    assert s.referee.progress() == 50.0
    s.expect(_goals({"relation": "on", "object": "blue_block", "support": {"one_of": ["red_block", "green_block"]}},
                    {"relation": "at", "object": {"one_of": ["red_block", "green_block"]}, "place": "top left corner"}))
    assert s.referee.progress() == 100.0


def test_only_one_assignment_works_and_is_reported(bowls):
    s = bowls
    _put(s, "yellow_block", 0.55, 0.05)
    _put(s, "green_block", 0.55, 0.05, 1.5 * H + 1e-3)
    _put(s, "blue_block", 0.55, 0.05, 2.5 * H + 2e-3)
    s.world.settle(0.5)
    levels = {"one_of": ["green_block", "yellow_block", "red_block"], "distinct": "t"}
    s.expect(_goals({"relation": "on", "object": "blue_block", "support": {**levels, "var": "a"}},
                    {"relation": "on", "object": {**levels, "var": "a"}, "support": {**levels, "var": "b"}}))
    assert s.referee.progress() == 100.0 and s.referee.success()
    sub = s.referee.subgoals()
    assert sub["assignment"] == {"a": "green_block", "b": "yellow_block"}
    assert sub["goals"][1]["values"] == {"object": "green_block", "support": "yellow_block"}


def test_corners_open_and_distinct(bowls):
    s = bowls
    corners = {"one_of": ["top left corner", "top right corner", "bottom left corner", "bottom right corner"],
               "distinct": "c"}
    for b, c in (("red_block", "top right corner"), ("green_block", "bottom left corner"),
                 ("blue_block", "top left corner")):
        _put(s, b, *places.named_point(c))
    _put(s, "cyan_bowl", 0.60, 0.0, BOWL.wall_height / 2)
    s.world.settle(0.5)
    s.expect(_goals(*[{"relation": "at", "object": b, "place": corners}
                      for b in ("red_block", "green_block", "blue_block", "yellow_block")]))
    assert s.referee.progress() == 75.0
    assert s.referee.subgoals()["assignment"]["$.goals[0].place"] == {
        "place": "top right corner", "point": [0.65, -0.23]}
    _put(s, "yellow_block", *places.named_point("bottom right corner"))
    s.world.settle(0.5)
    assert s.referee.progress() == 100.0


def test_outside_the_command(scene_factory):
    s = scene_factory("tabletop", 1, blocks="red,green,blue", bowls="red,yellow", bricks=1, brick_states="flat",
                      inbowl="blue/yellow")
    s.expect(_goals({"relation": "in", "object": "red_block", "container": "red_bowl"}))
    c = s.world.pose("red_bowl")[:2, 3]
    _put(s, "red_block", c[0], c[1], IN_BOWL_Z)
    s.world.settle(0.5)
    # The blue block started in the yellow bowl and is still there: nothing happened to it.
    assert s.referee.progress() == 100.0 and s.referee.success()
    # A block the command does not mention, knocked into the bowl: 100 % but no success.
    _put(s, "green_block", c[0] + 0.05, c[1] + 0.03, IN_BOWL_Z)
    s.world.settle(0.5)
    assert s.referee.progress() == 100.0 and not s.referee.success()
    assert s.referee.subgoals()["outside"] == {"green_block": "ended in red_bowl"}
    # Moved elsewhere on the table (a clearing move) is fine; onto another object is not.
    _put(s, "green_block", 0.40, 0.0)
    s.world.settle(0.5)
    assert s.referee.success()
    T = s.world.pose("brick_0")
    _put(s, "green_block", T[0, 3], T[1, 3], BRICK.size[2] + H / 2 + 1e-3)
    s.world.settle(0.5)
    assert s.referee.subgoals()["outside"] == {"green_block": "ended on brick_0"}
    _put(s, "green_block", 0.40, 0.0)
    # A brick that lay flat, now on its side: knocked over.
    T[:3, :3] = T[:3, :3] @ np.array([[1.0, 0, 0], [0, 0, -1.0], [0, 1.0, 0]])
    T[2, 3] = 0.02 + 1e-3
    s.world.set_pose("brick_0", T)
    s.world.settle(0.5)
    assert s.referee.subgoals()["outside"] == {"brick_0": "knocked over"} and not s.referee.success()


def test_held_objects_do_not_count(scene_factory):
    s = scene_factory("tabletop", 2, blocks="red,green", bowls="yellow", sticky_grasp="1")
    r, w = s.robot, s.world
    s.expect(_goals({"relation": "in", "object": "red_block", "container": "yellow_bowl"}))
    c = w.pose("yellow_bowl")[:2, 3]
    T = w.pose("red_block")
    move_hand(r, [T[0, 3], T[1, 3], 0.12, 0.0], seconds=0.8)
    move_hand(r, [T[0, 3], T[1, 3], 0.02, 0.0], seconds=0.5)
    r.gripper_grasp(0.04)
    r.hold(60)
    move_hand(r, [c[0], c[1], 0.12, 0.0], seconds=1.0)
    move_hand(r, [c[0], c[1], 0.035, 0.0], seconds=0.5)  # inside the bowl, still held
    (met, why), = _verdicts(s)
    assert not met and "held" in why
    r.gripper_open()
    r.hold(60)
    move_hand(r, [c[0], c[1], 0.15, 0.0], seconds=0.5)
    assert s.referee.progress() == 100.0


def test_bad_expectations_are_one_line_value_errors(bowls):
    s = bowls
    bad = [
        (_goals({"relation": "on", "object": "pink_block", "support": "red_block"}), "pink_block"),
        (_goals({"relation": "in", "object": "red_block", "container": "green_block"}), "not a bowl"),
        (_goals({"relation": "at_slot", "slot": "L0_0"}), "pyramid"),
        (_goals({"relation": "clean", "object": "red_block"}), "board"),
        (_goals({"relation": "at", "object": "red_block", "place": {"of": "ghost", "direction": "left"}}), "ghost"),
        (_goals(*[{"relation": "at", "object": b, "place": {"one_of": ["top left corner", "middle"], "distinct": "p"}}
                  for b in ("red_block", "green_block", "blue_block")]), "only 2 candidates"),
        ({"goals": []}, "non-empty"),
    ]
    for expected, words in bad:
        with pytest.raises(ValueError, match=words) as err:
            s.expect(expected)
        assert "\n" not in str(err.value)


def test_report_is_json_with_places_workspace_and_bowls(bowls):
    s = bowls
    s.expect(_goals({"relation": "in", "object": "red_block", "container": "red_bowl"}))
    report = json.loads(json.dumps(s.referee.report()))
    assert report["family"] == "tabletop" and report["expected"]["goals"][0]["container"] == "red_bowl"
    assert set(report["regions"]) == {"red_bowl", "cyan_bowl"}
    assert report["regions"]["red_bowl"]["center"][:2] == pytest.approx([0.45, 0.15], abs=2e-3)
    assert report["places"]["middle"] == [0.525, 0.0] and report["workspace"]["y"] == [-0.28, 0.28]
    assert report["subgoals"]["goals"][0]["met"] is False and report["objects"]["red_block"]["state"] == "on_table"


# -- every scene -------------------------------------------------------------------------------
def test_pick_place_default_goals_agree_with_its_referee(scene_factory):
    s = scene_factory("pick-place", 2)
    legacy = s.referee
    assert isinstance(legacy, PickPlaceReferee)
    c = s.regions()["bowl"]["center"]
    _put(s, "red_block", c[0] + 0.02, c[1], IN_BOWL_Z, 0.3)
    s.world.settle(0.5)
    ref = goal_referee(s, default_goals(s))
    assert ref.progress() == pytest.approx(legacy.progress()) == pytest.approx(100 / 3)
    for b in ("green_block", "blue_block"):
        _put(s, b, c[0] + (0.04 if b == "green_block" else -0.04), c[1] - 0.02, IN_BOWL_Z)
    s.world.settle(0.5)
    assert ref.progress() == legacy.progress() == 100.0 and ref.success() and legacy.success()
    assert "bowl" in ref.report()["regions"] and "places" in legacy.report()


def test_pyramid_goals_and_scene_expect(scene_factory):
    s = scene_factory("pyramid-flat", 1)
    legacy = s.referee
    assert isinstance(legacy, PyramidReferee)
    ref = s.expect(default_goals(s))
    assert s.referee is ref and isinstance(ref, GoalReferee) and ref.area is legacy.area
    for k, (slot, T) in enumerate(legacy.area.slots().items()):
        s.world.set_pose(f"brick_{k}", T)
    s.world.settle(0.5)
    assert ref.progress() == legacy.progress() == 100.0 and ref.success() and legacy.success()
    s.expect(_goals({"relation": "at_slot", "object": "brick_0", "slot": "L0_1"}))
    (met, why), = _verdicts(s)
    assert not met and "slot L0_1" in why
    assert "pyramid_area" in s.regions()


def test_clean_goal_agrees_with_the_board_referee(scene_factory):
    s = scene_factory("clean-board", 0)
    legacy = s.referee
    assert isinstance(legacy, CleanBoardReferee)
    ref = goal_referee(s, parse_task(_goals({"relation": "clean", "object": "board"})))
    ink = legacy.ink
    ink.set(np.ones((60, 40), bool))
    assert not ref.success() and ref.progress() == 0.0
    few = np.zeros((60, 40), bool)
    few[:4] = True
    ink.set(few, initial=False)
    assert ref.progress() == 100.0 and ref.success() == legacy.success() is True


def test_a_clean_board_succeeds_with_the_eraser_still_in_the_hand(scene_factory):
    """The clean plan keeps the eraser in the hand by design: success's stability check
    covers what the task arranges, not the board and its tool."""
    s = scene_factory("clean-board", 0, sticky_grasp="1")
    r = s.robot
    ref = goal_referee(s, parse_task(_goals({"relation": "clean", "object": "board"})))
    T = s.world.pose("eraser")
    move_hand(r, [T[0, 3], T[1, 3], 0.12, 0.0], seconds=0.8)
    move_hand(r, [T[0, 3], T[1, 3], 0.015, 0.0], seconds=0.5)
    r.gripper_grasp(0.04)
    r.hold(60)
    move_hand(r, [T[0, 3], T[1, 3], 0.15, 0.0], seconds=0.6)
    assert r.held_body() == s.world.uid("eraser")
    s.referee.ink.set(np.zeros((60, 40), bool), initial=False)
    assert ref.progress() == 100.0 and ref.success()

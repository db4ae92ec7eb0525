"""TASK_SCHEMA (the goal language plus a refusal), its validator, reading replies into
grounded goals and writing them back, and scene validation of grounded tasks."""
import copy
import json

import pytest
import reasoning_scenes as scenes

from bt_arbrain.grounding import TASK_SCHEMA, GroundingError, RulesGrounder, task_from_json, task_to_json, validate_task
from bt_arbrain.grounding.schema import Refusal, schema_errors
from bt_arbrain.types import SceneState

PICK = {"goals": [{"relation": "in", "object": "red_block", "container": "bowl"}]}
CORNERS = ["top left corner", "top right corner", "bottom left corner", "bottom right corner"]


def tabletop() -> SceneState:
    """Red, green, blue and yellow blocks, red and blue bowls."""
    blocks = [scenes.block("red", 0.45, -0.12), scenes.block("green", 0.55, 0.06), scenes.block("blue", 0.63, -0.08),
              scenes.block("yellow", 0.40, 0.05)]
    return scenes.tabletop(blocks, [("red", 0.62, 0.19), ("blue", 0.42, 0.20)])


def test_schema_accepts_what_the_rules_grounder_produces():
    for scene, command in ((scenes.pick_place(), "put all blocks in the bowl"),
                           (scenes.pyramid(), "build a pyramid"), (scenes.clean_board(), "wipe the board")):
        task = RulesGrounder().ground(command, scene)
        data = task_to_json(task)
        assert schema_errors(data, TASK_SCHEMA) == []
        again = task_from_json(data, command, scene)
        assert [(g.id, g.params, g.tolerance, g.verify) for g in again.goals] == \
            [(g.id, g.params, g.tolerance, g.verify) for g in task.goals]


def _open(options, var="", distinct=""):
    term = {"one_of": options}
    term.update({k: v for k, v in (("var", var), ("distinct", distinct)) if v})
    return term


ROUND_TRIPS = {
    "tower with an open middle": [
        {"relation": "on", "object": "blue_block", "support": _open(["red_block", "green_block"], "x", "t")},
        {"relation": "on", "object": _open(["red_block", "green_block"], "x", "t"),
         "support": _open(["red_block", "green_block"], "y", "t")}],
    "different corners": [{"relation": "at", "object": c, "place": _open(CORNERS, distinct="corners")}
                          for c in ("red_block", "green_block", "blue_block")],
    "relative places": [
        {"relation": "at", "object": "red_block", "place": {"of": "red_bowl", "direction": "left"}},
        {"relation": "at", "object": "green_block",
         "place": {"of": "red_bowl", "direction": "below", "distance": "a bit"}},
        {"relation": "at", "object": "blue_block",
         "place": {"of": "blue_bowl", "direction": "right", "distance": "a lot"}},
        {"relation": "at", "object": "yellow_block",
         "place": {"of": "red_block", "direction": "above", "distance": 0.1}}],
    "a line, open": [{"relation": "at", "object": c,
                      "place": _open([{"along": "right side", "index": k, "count": 3} for k in range(3)],
                                     distinct="line")}
                     for c in ("red_block", "green_block", "blue_block")],
    "line points and explicit points, fixed": [
        {"relation": "at", "object": "red_block", "place": {"along": "top side", "index": 1, "count": 4}},
        {"relation": "at", "object": "green_block", "place": [0.5, 0.1], "tolerance": {"pos": 0.01}}],
    "open objects and containers": [
        {"relation": "in", "object": _open(["red_block", "green_block", "blue_block"], distinct="b"),
         "container": "red_bowl"},
        {"relation": "in", "object": _open(["red_block", "green_block", "blue_block"], distinct="b"),
         "container": _open(["red_bowl", "blue_bowl"], var="bowl")},
        {"relation": "on", "object": "yellow_block", "support": _open(["red_bowl", "blue_bowl"], var="bowl")}],
}


@pytest.mark.parametrize("goals", ROUND_TRIPS.values(), ids=ROUND_TRIPS.keys())
def test_grounded_tasks_round_trip_through_the_goal_language(goals):
    """Writing grounded goals and grounding them again gives the same goals (ids, params,
    choices, tolerances, verification); the written document is the one grounded, and fits
    the schema the model is given."""
    scene = tabletop()
    doc = {"goals": goals}
    task = task_from_json(copy.deepcopy(doc), "cmd", scene)
    validate_task(task, scene)
    written = task_to_json(task)
    assert written == doc
    assert schema_errors(written, TASK_SCHEMA) == []
    assert task_from_json(written, "cmd", scene).goals == task.goals


def _goal(**goal):
    """A mutation that replaces the reply's goals with this one."""
    return lambda d: d.update(goals=[goal])


_TOWER_X = {"one_of": ["red_block", "green_block"], "var": "x"}

#: Malformed replies: (mutation of PICK, the reader's error, whether TASK_SCHEMA rejects it too).
#: Some rules no JSON Schema here states (a var's candidates agree everywhere, a line index
#: below its count, no candidate twice).
VIOLATIONS = {
    "no goals": (lambda d: d.pop("goals"), r"\$\.goals: expected a non-empty list", True),
    "old format": (lambda d: d.update(family="pick-place"), r"\$: unexpected property 'family'", True),
    "unknown relation": (lambda d: d["goals"][0].update(relation="inside"),
                         r"\$\.goals\[0\]\.relation: 'inside' is not one of", True),
    "unknown role": (lambda d: d["goals"][0].update(extra=1), r"\$\.goals\[0\]: unexpected property 'extra'", True),
    "missing role": (lambda d: d["goals"][0].pop("container"), r"\$\.goals\[0\]: in needs its 'container'", True),
    "id not a string": (lambda d: d["goals"][0].update(container=3),
                        r"\$\.goals\[0\]\.container: expected an object id, got 3", True),
    "no candidates": (lambda d: d["goals"][0].update(object={"one_of": []}),
                      r"\$\.goals\[0\]\.object\.one_of: expected a non-empty", True),
    "open term key": (lambda d: d["goals"][0].update(object={"one_of": ["red_block"], "group": "b"}),
                      r"\$\.goals\[0\]\.object: unexpected property 'group'", True),
    "short point": (_goal(relation="at", object="red_block", place=[0.5]),
                    r"\$\.goals\[0\]\.place: a point is \[x, y\]", True),
    "unknown place": (_goal(relation="at", object="red_block", place="upper left"),
                      r"\$\.goals\[0\]\.place: unknown place 'upper left'", True),
    "long line": (_goal(relation="at", object="red_block", place={"along": "top side", "index": 0, "count": 9}),
                  r"\$\.goals\[0\]\.place\.count: expected 1 to 6 points", True),
    "negative tolerance": (lambda d: d["goals"][0].update(tolerance={"margin": -0.01}),
                           r"\$\.goals\[0\]\.tolerance\.margin: a tolerance is a positive number", True),
    "index past count": (_goal(relation="at", object="red_block", place={"along": "top side", "index": 2, "count": 2}),
                         r"\$\.goals\[0\]\.place\.index: expected 0 to 1", False),
    "candidate twice": (lambda d: d["goals"][0].update(object={"one_of": ["red_block", "red_block"]}),
                        r"\$\.goals\[0\]\.object\.one_of: a candidate is listed twice", False),
    "var disagrees": (lambda d: d.update(goals=[{"relation": "on", "object": "blue_block", "support": _TOWER_X},
                                                {"relation": "on", "object": {**_TOWER_X, "one_of": ["red_block"]},
                                                 "support": "green_block"}]),
                      r"\$\.goals\[1\]\.object: var 'x' has other candidates or group than at \$\.goals\[0\]\.support",
                      False),
}


@pytest.mark.parametrize("name", VIOLATIONS)
def test_reply_violations_are_reported_with_their_path(name):
    """The reader's path and reason are what the model is shown."""
    mutate, message, _ = VIOLATIONS[name]
    data = copy.deepcopy(PICK)
    mutate(data)
    with pytest.raises(GroundingError, match="reply does not follow the goal language: " + message):
        task_from_json(data, "cmd", scenes.pick_place())


@pytest.mark.parametrize("name", [name for name, (_, _, in_schema) in VIOLATIONS.items() if in_schema])
def test_the_schema_given_to_the_model_rejects_them_too(name):
    """A model constrained by the schema (structured outputs, tool input validation) is
    kept from these replies before the reader sees them."""
    mutate, _, _ = VIOLATIONS[name]
    data = copy.deepcopy(PICK)
    mutate(data)
    assert schema_errors(data, TASK_SCHEMA)


def test_schema_validator_reports_anyof_and_integer_errors():
    half_index = {"along": "top side", "index": 0.5, "count": 2}
    assert schema_errors({"goals": [{"relation": "at", "object": "red_block", "place": half_index}]}, TASK_SCHEMA)
    errors = schema_errors({"goals": [{"relation": "in", "object": "", "container": "bowl"}]}, TASK_SCHEMA)
    assert errors == ["$.goals[0]: fits none of 5 allowed forms (closest: $.goals[0].object: fits none of 2 allowed "
                      "forms (closest: $.goals[0].object: '' is shorter than 1 characters))"]


def test_schema_is_plain_json():
    assert json.loads(json.dumps(TASK_SCHEMA)) == TASK_SCHEMA


def test_refusal_is_raised_and_an_empty_one_ignored():
    with pytest.raises(Refusal, match="refused: there is no purple block"):
        task_from_json({"goals": [], "refusal": "there is no purple block"}, "cmd", scenes.pick_place())
    task = task_from_json({**PICK, "refusal": ""}, "cmd", scenes.pick_place())
    assert [g.id for g in task.goals] == ["in:red_block:bowl"]


@pytest.mark.parametrize("goals, message", [
    ([{"relation": "in", "object": "purple_block", "container": "bowl"}],
     r"\$\.goals\[0\]\.object: there is no 'purple_block' in the scene"),
    ([{"relation": "in", "object": "red_block", "container": "box"}], r"\$\.goals\[0\]\.container: there is no 'box'"),
    ([{"relation": "in", "object": "red_block", "container": "green_block"}],
     "green_block is a block, not a container"),
    ([{"relation": "in", "object": "bowl", "container": "bowl"}], "bowl is a bowl, which cannot be moved"),
    ([{"relation": "on", "object": "red_block", "support": "red_block"}], "red_block cannot be on itself"),
    ([{"relation": "at", "object": "red_block", "place": [0.9, 0.0]}], "outside the workspace"),
    ([{"relation": "at", "object": "red_block", "place": {"of": "tray", "direction": "left"}}], "there is no 'tray'"),
    ([{"relation": "at_slot", "slot": "L0_0"}], "no 'pyramid_area' region in the scene"),
    ([PICK["goals"][0], PICK["goals"][0]], "red_block cannot meet both in:red_block:bowl and in:red_block:bowl#2"),
])
def test_scene_validation_pick_place(goals, message):
    scene = scenes.pick_place()
    with pytest.raises(GroundingError, match=message):
        validate_task(task_from_json({"goals": goals}, "cmd", scene), scene)


def test_scene_validation_pyramid():
    scene = scenes.pyramid()
    good = task_from_json({"goals": [{"relation": "at_slot", "object": "brick_0", "slot": "L0_0"}]}, "cmd", scene)
    validate_task(good, scene)
    assert good.goals[0].target == "brick_0" and good.goals[0].params["supports"] == []
    # Slot poses and supports are derived, never read from a reply: a grounded goal that
    # disagrees with the pyramid area can only come from a bug, and validation catches it.
    bad_pose = copy.deepcopy(good)
    bad_pose.goals[0].params["pose"] = [0.1, 0.1, 0.0, 0.0]
    with pytest.raises(GroundingError, match="disagrees with the pyramid area"):
        validate_task(bad_pose, scene)
    upper = task_from_json({"goals": [{"relation": "at_slot", "slot": "L1_0"}]}, "cmd", scene)
    upper.goals[0].params["supports"] = ["L0_0"]
    with pytest.raises(GroundingError, match="supports must be"):
        validate_task(upper, scene)
    twice = {"goals": [{"relation": "at_slot", "object": "brick_0", "slot": s} for s in ("L0_0", "L0_1")]}
    with pytest.raises(GroundingError, match="two pyramid slots"):
        validate_task(task_from_json(twice, "cmd", scene), scene)
    with pytest.raises(GroundingError, match="unknown pyramid slot 'L3_0'"):
        task_from_json({"goals": [{"relation": "at_slot", "slot": "L3_0"}]}, "cmd", scene)


def test_scene_validation_clean_board():
    scene = scenes.clean_board()
    with pytest.raises(GroundingError, match=r"\$\.goals\[0\]\.tool: there is no sponge in the scene"):
        task_from_json({"goals": [{"relation": "clean", "object": "board", "tool": "sponge"}]}, "cmd", scene)
    task = task_from_json({"goals": [{"relation": "clean", "object": "board"}]}, "cmd", scene)
    validate_task(task, scene)
    assert task.goals[0].params["tool"] == "eraser"


def test_tolerances_must_be_positive():
    scene = scenes.pick_place()
    task = task_from_json(PICK, "cmd", scene)
    task.goals[0].tolerance["margin"] = 0.0
    with pytest.raises(GroundingError, match="positive"):
        validate_task(task, scene)

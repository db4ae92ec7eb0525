"""TASK_SCHEMA, its validator, and scene validation of grounded tasks."""
import copy

import pytest
import reasoning_scenes as scenes

from bt_arbrain.grounding import TASK_SCHEMA, GroundingError, RulesGrounder, task_from_json, task_to_json, validate_task
from bt_arbrain.grounding.schema import schema_errors

PICK = {"family": "pick-place", "goals": [{"target": "red_block", "relation": "in", "params": {"region": "bowl"}}]}


def test_schema_accepts_what_the_rules_grounder_produces():
    for scene, command in ((scenes.pick_place(), "put all blocks in the bowl"),
                           (scenes.pyramid(), "build a pyramid"), (scenes.clean_board(), "wipe the board")):
        task = RulesGrounder().ground(command, scene)
        data = task_to_json(task)
        assert schema_errors(data, TASK_SCHEMA) == []
        again = task_from_json(data, command, scene)
        assert [(g.id, g.params, g.tolerance, g.verify) for g in again.goals] == \
            [(g.id, g.params, g.tolerance, g.verify) for g in task.goals]


@pytest.mark.parametrize("mutate, message", [
    (lambda d: d.pop("family"), "missing 'family'"),
    (lambda d: d.update(family="stacking"), "not one of"),
    (lambda d: d["goals"][0].update(relation="inside"), "not one of"),
    (lambda d: d["goals"][0].update(extra=1), "unexpected property 'extra'"),
    (lambda d: d["goals"][0]["params"].update(pose=[0.1, 0.2]), "2 items"),
    (lambda d: d["goals"][0].update(tolerance={"pos": -0.01}), "must be > 0"),
    (lambda d: d["goals"][0].update(target=3), "expected string"),
])
def test_schema_violations_are_reported_with_their_path(mutate, message):
    data = copy.deepcopy(PICK)
    mutate(data)
    errors = schema_errors(data, TASK_SCHEMA)
    assert errors and any(message in e for e in errors), errors
    with pytest.raises(GroundingError, match="task schema"):
        task_from_json(data, "cmd", scenes.pick_place())


def test_schema_is_plain_json():
    import json
    assert json.loads(json.dumps(TASK_SCHEMA)) == TASK_SCHEMA


@pytest.mark.parametrize("data, message", [
    ({"family": "pick-place", "goals": [{"target": "purple_block", "relation": "in", "params": {"region": "bowl"}}]},
     "'purple_block' is not in the scene"),
    ({"family": "pick-place", "goals": [{"target": "red_block", "relation": "in", "params": {"region": "box"}}]},
     "region 'box'"),
    ({"family": "pick-place", "goals": [{"target": "red_block", "relation": "at_slot", "params": {"slot": "L0_0"}}]},
     "pyramid_area|does not belong"),
    ({"family": "pick-place", "goals": [PICK["goals"][0], PICK["goals"][0]]}, "appears twice"),
    ({"family": "pick-place", "goals": []}, "no goals"),
])
def test_scene_validation_pick_place(data, message):
    scene = scenes.pick_place()
    with pytest.raises(GroundingError, match=message):
        validate_task(task_from_json(data, "cmd", scene), scene)


def test_scene_validation_pyramid():
    scene = scenes.pyramid()
    good = task_from_json({"family": "pyramid", "goals": [
        {"target": "brick_0", "relation": "at_slot", "params": {"slot": "L0_0"}}]}, "cmd", scene)
    validate_task(good, scene)
    bad_pose = {"family": "pyramid", "goals": [
        {"target": "", "relation": "at_slot", "params": {"slot": "L0_0", "pose": [0.1, 0.1, 0.0, 0.0]}}]}
    with pytest.raises(GroundingError, match="disagrees with the pyramid area"):
        validate_task(task_from_json(bad_pose, "cmd", scene), scene)
    bad_supports = {"family": "pyramid", "goals": [
        {"target": "", "relation": "at_slot", "params": {"slot": "L1_0", "supports": ["L0_0"]}}]}
    with pytest.raises(GroundingError, match="supports must be"):
        validate_task(task_from_json(bad_supports, "cmd", scene), scene)
    twice = {"family": "pyramid", "goals": [
        {"target": "brick_0", "relation": "at_slot", "params": {"slot": s}} for s in ("L0_0", "L0_1")]}
    with pytest.raises(GroundingError, match="two pyramid slots"):
        validate_task(task_from_json(twice, "cmd", scene), scene)
    with pytest.raises(GroundingError, match="unknown pyramid slot"):
        task_from_json({"family": "pyramid", "goals": [
            {"target": "", "relation": "at_slot", "params": {"slot": "L3_0"}}]}, "cmd", scene)


def test_scene_validation_clean_board():
    scene = scenes.clean_board()
    data = {"family": "clean-board", "goals": [
        {"target": "board", "relation": "clean", "params": {"tool": "sponge", "min_progress": 0.8}}]}
    with pytest.raises(GroundingError, match="cleaning tool 'sponge'"):
        validate_task(task_from_json(data, "cmd", scene), scene)


def test_tolerances_must_be_positive():
    scene = scenes.pick_place()
    task = task_from_json(PICK, "cmd", scene)
    task.goals[0].tolerance["margin"] = 0.0
    with pytest.raises(GroundingError, match="positive"):
        validate_task(task, scene)

"""The interactive session: the script reader, and (slow) commands in turn on one
simulated world with each command's verdict, through the library and the CLI."""
from __future__ import annotations

import io
import json
import subprocess
import sys

import pytest

from bt_arbrain.eval.session import Line, read_lines, run_session
from bt_arbrain.eval.trial import BadInput


def test_script_lines_comments_and_expectations():
    lines = read_lines(["# a comment", "", "  put the red block on the blue block  ",
                        '{"command": "put it in the middle", "expect": {"goals": [{"relation": "at", '
                        '"object": "red_block", "place": "middle"}]}}'])
    first, second = list(lines)
    assert first == Line("put the red block on the blue block")
    assert second.command == "put it in the middle" and second.expect["goals"][0]["place"] == "middle"
    with pytest.raises(BadInput, match="script line 1"):
        list(read_lines(['{"command": "x", "expect": {"goals": [{"relation": "inside"}]}}']))


SCRIPT = [
    "put the red block on the blue block",
    "how many blocks are there?",
    "put the purple block in the bowl",
    '{"command": "now put it in the top right corner", "expect": {"goals": [{"relation": "at", '
    '"object": "red_block", "place": "top right corner"}]}}',
]


@pytest.mark.slow
def test_a_session_carries_out_commands_in_turn_on_one_world():
    out = io.StringIO()
    records = run_session("tabletop", 2, [("blocks", "red,green,blue")], SCRIPT, as_json=True, out=out)
    assert [json.loads(line) for line in out.getvalue().splitlines()] == records
    stack, question, refusal, corner = records
    assert stack["grounded"] == {"goals": [{"relation": "on", "object": "red_block", "support": "blue_block"}]}
    assert stack["success"] and stack["judged_against"] == "grounding" and stack["sim_time_s"] > 0
    assert question["answer"].startswith("there are 3 blocks") and question["grounded"] is None
    assert refusal["refused"] == "there is no purple block in the scene" and refusal["actions_executed"] == 0
    # "it" is the red block of the first command; the world was not reset: red moves off blue
    assert corner["grounded"]["goals"][0]["object"] == "red_block"
    assert corner["success"] and corner["judged_against"] == "expectation"


@pytest.mark.slow
def test_the_session_command_reads_stdin_and_prints_verdicts():
    run = subprocess.run([sys.executable, "-m", "bt_arbrain.cli", "session", "--scene", "tabletop", "--seed", "1",
                          "--scene-opt", "blocks=red,green"],
                         input="put the red block on the green block\nput the pink block on it\n",
                         capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr
    assert "[1] put the red block on the green block" in run.stdout and "SUCCESS (referee" in run.stdout
    assert "refused: there is no pink block in the scene (nothing moved)" in run.stdout


def _expect_in(obj: str, bowl: str) -> str:
    return json.dumps({"goals": [{"relation": "in", "object": obj, "container": bowl}]})


@pytest.mark.slow
def test_a_follow_up_without_a_verb_repeats_the_step_before_on_another_object():
    """"now the green one" and "do the same with the blue block" repeat the last command
    that named a destination; the referee judges each against its own expectation (not the
    brain's grounding), on the one world."""
    script = ["put the red block in the pink bowl",
              f'{{"command": "now the green one", "expect": {_expect_in("green_block", "pink_bowl")}}}',
              f'{{"command": "do the same with the blue block", "expect": {_expect_in("blue_block", "pink_bowl")}}}']
    records = run_session("tabletop", 4, [("blocks", "red,green,blue"), ("bowls", "pink")], script, out=io.StringIO())
    first, now, same = records
    assert first["success"]
    for record, block in ((now, "green_block"), (same, "blue_block")):
        assert record["grounded"] == {"goals": [{"relation": "in", "object": block, "container": "pink_bowl"}]}
        assert record["success"] and record["judged_against"] == "expectation"


@pytest.mark.slow
def test_put_it_back_and_undo_return_objects_where_they_were():
    """"put it back" returns the object the command before moved to where it was then (its
    perceived place); "undo that" returns what that command moved. The referee's
    expectations are the true start positions, read from the simulator, not the brain."""
    from bt_arbrain.eval.session import Session

    with Session("tabletop", 5, [("blocks", "red,green,blue"), ("bowls", "pink")]) as session:
        start = {k: session.scene.world.pose(k)[:2, 3].round(4).tolist() for k in ("red_block", "green_block")}

        def at(obj: str) -> dict:
            return {"goals": [{"relation": "at", "object": obj, "place": start[obj]}]}

        records = [session.run(Line("put the red block in the pink bowl")),
                   session.run(Line("put it back", expect=at("red_block"))),
                   session.run(Line("put the green block on the blue block")),
                   session.run(Line("undo that", expect=at("green_block")))]
    for record in records:
        assert record["success"], record
    back, undo = records[1], records[3]
    assert back["judged_against"] == undo["judged_against"] == "expectation"
    assert [g["relation"] for g in back["grounded"]["goals"]] == ["at"]
    assert undo["grounded"]["goals"][0]["object"] == "green_block"

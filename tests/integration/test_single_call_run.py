"""The single-call ablation end to end: one (fake-transport) Claude reply holds the whole
action sequence; it is validated, compiled with its skills' guards and run in the
simulator, and the referee judges."""
from __future__ import annotations

import json

import anthropic
import httpx2
import pytest

from bt_arbrain import sim
from bt_arbrain.bt.brain import Brain, BrainConfig
from bt_arbrain.bt.runner import Runner

pytestmark = pytest.mark.slow


def reply_for(request: httpx2.Request) -> httpx2.Response:
    """What a competent model would answer: the 7-action pick-and-place for the block the
    request's scene describes (poses from the request, so the fake stays honest)."""
    scene = json.loads(json.loads(request.content)["messages"][0]["content"])["scene"]
    block = next(o for o in scene["objects"] if o["id"] == "red_block")
    bowl = scene["regions"]["bowl"]
    (x, y, _), (bx, by, _), yaw = block["position"], bowl["center"], block["yaw"]
    actions = [
        {"kind": "move", "target": "red_block", "xi": {"pose": [x, y, 0.15, yaw]}, "kappa": {}},
        {"kind": "descend", "target": "red_block", "xi": {"z": 0.02}, "kappa": {"stop_on_contact": False}},
        {"kind": "close", "target": "red_block", "xi": {}, "kappa": {"width": 0.04}},
        {"kind": "lift", "target": "red_block", "xi": {"z": 0.15}, "kappa": {"width": 0.04}},
        {"kind": "move", "target": "red_block", "xi": {"pose": [bx, by, 0.15, yaw]}, "kappa": {}},
        {"kind": "descend", "target": "red_block", "xi": {"z": 0.04}, "kappa": {}},
        {"kind": "release", "target": "red_block", "xi": {"region": "bowl"}, "kappa": {}},
    ]
    message = {"id": "msg_test", "type": "message", "role": "assistant", "model": "claude-sonnet-4-5",
               "content": [{"type": "tool_use", "id": "toolu_test", "name": "submit_action_sequence",
                            "input": {"actions": actions}}],
               "stop_reason": "tool_use", "stop_sequence": None, "usage": {"input_tokens": 1, "output_tokens": 1}}
    return httpx2.Response(200, json=message)


def test_single_call_sequence_runs_with_guards_and_is_judged_by_the_referee():
    scene = sim.make_scene("pick-place", seed=0, options={"blocks": "1"})
    try:
        http_client = httpx2.Client(transport=httpx2.MockTransport(reply_for))
        client = anthropic.Anthropic(api_key="test", http_client=http_client)
        config = BrainConfig(planner="anthropic", ablation="single-call", llm_options={"client": client})
        brain = Brain(scene.robot, scene.camera, "put the red block in the bowl", config, grounder=None)
        brain.perceive_scene()
        first = brain.make_plan()
        assert [a.kind for a in first.sequence.actions] == ["move", "descend", "close", "lift", "move", "descend",
                                                              "release"]
        assert first.sequence.cost > 0 and not first.task.goals
        runner = Runner(brain, first)
        types = [n.type for n in runner.plan_spec.walk()]
        assert "Guard" in types and "VerifyGoal" not in types  # no grounded goals to verify
        outcome = runner.run()
        assert not outcome.success  # the brain verified no goal: it cannot claim success
        scene.world.settle(1.0)
        assert scene.referee.success()  # the referee judges the world
    finally:
        scene.close()

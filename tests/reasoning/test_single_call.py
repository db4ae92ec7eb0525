"""The single-call ablation planner through the real client code paths (anthropic SDK on
httpx2, the OpenAI-compatible backend on httpx), on recorded replies served by a fake
transport, as in test_reasoning_llm."""
import json
from typing import ClassVar

import anthropic
import httpx
import httpx2
import pytest
import reasoning_scenes as scenes
from test_reasoning_llm import Server, assert_scene_described, sent_message

from bt_arbrain import skills
from bt_arbrain.grounding import GroundingError
from bt_arbrain.grounding.sequence_schema import sequence_from_json, sequence_schema
from bt_arbrain.grounding.single_call import SingleCallPlanner, make_single_call_planner
from bt_arbrain.types import AtomicAction

COMMAND = "put the red block in the bowl"
KINDS = ["move", "descend", "close", "lift", "move", "descend", "release"]


def one_block():
    return scenes.pick_place([scenes.block("red", 0.45, -0.05, 0.3)])


def claude(*replies, **kw) -> tuple[SingleCallPlanner, Server]:
    server = Server(httpx2, *replies)
    client = anthropic.Anthropic(api_key="test-key", http_client=httpx2.Client(transport=httpx2.MockTransport(server)))
    return make_single_call_planner("anthropic", client=client, model="claude-sonnet-4-5", **kw), server


def qwen(*replies, **kw) -> tuple[SingleCallPlanner, Server]:
    server = Server(httpx, *replies)
    return make_single_call_planner("openai", base_url="http://localhost:8000/v1", model="Qwen/Qwen3-8B",
                                    client=httpx.Client(transport=httpx.MockTransport(server)), **kw), server


def test_anthropic_valid_reply_is_a_validated_sequence_with_verification():
    planner, server = claude("anthropic_single_call_valid.json")
    sequence = planner.plan(COMMAND, one_block())
    assert [a.kind for a in sequence.actions] == KINDS
    assert all(a.target == "red_block" for a in sequence.actions)
    for action in sequence.actions:
        assert action.verify and action.verify == skills.get(action.kind).verification(
            AtomicAction(action.kind, action.target, action.xi, action.kappa))
    assert sequence.actions[2].verify[0].args == {"width": 0.04, "object": "red_block"}
    assert sequence.label == "single-call-anthropic claude-sonnet-4-5"
    (request,) = server.requests
    assert request["tools"][0]["input_schema"] == sequence_schema()
    assert request["tool_choice"] == {"type": "tool", "name": "submit_action_sequence"}
    assert "table top is z = 0" in request["system"] and skills.describe() in request["system"]
    user = json.loads(request["messages"][0]["content"])
    red = next(o for o in user["scene"]["objects"] if o["id"] == "red_block")
    assert user["command"] == COMMAND and red["size"] == [0.04, 0.04, 0.04]
    assert user["scene"]["hand"] == {"pose": [0.4, 0.0, 0.35, 0.0], "gripper": "open", "holding": ""}


def test_tabletop_request_has_bowls_by_id_places_and_stacks():
    """On a tabletop (coloured bowls, a stack), the model sees each bowl as a region by id
    with centre and radius, the named places and workspace, and the stack as a relation,
    and the prompt says how to read them; a reply that releases into a bowl by its id passes."""
    green = scenes.block("green", 0.58, 0.05)
    scene = scenes.tabletop([scenes.block("red", 0.45, -0.08, 0.3), green, scenes.stacked("blue", green)],
                            [("red", 0.45, 0.18)])
    planner, server = claude("anthropic_single_call_tabletop.json")
    sequence = planner.plan("put the red block in the red bowl", scene)
    assert [a.kind for a in sequence.actions] == KINDS
    assert sequence.actions[-1].verify[-1].args == {"object": "red_block", "region": "red_bowl"}
    (request,) = server.requests
    assert all(word in request["system"] for word in ('"regions"', '"relations"', '"places"', '"workspace"'))
    described = sent_message(request)["scene"]
    assert described["regions"]["red_bowl"] == {"center": [0.45, 0.18, 0.045], "radius": 0.085}
    assert described["relations"] == [["on", "blue_block", "green_block"]]
    assert_scene_described(described, scene)
    assert {o["id"]: o["size"] for o in described["objects"]}["blue_block"] == [0.04, 0.04, 0.04]


def test_openai_not_json_is_fed_back_then_a_fenced_reply_with_think_passes():
    planner, server = qwen("openai_single_call_not_json.json", "openai_single_call_valid.json")
    sequence = planner.plan(COMMAND, one_block())
    assert [a.kind for a in sequence.actions] == KINDS
    assert sequence.actions[-1].verify[-1].args == {"object": "red_block", "region": "bowl"}
    first, retry = server.requests
    assert first["response_format"]["json_schema"]["schema"] == sequence_schema()
    assert retry["messages"][-2]["role"] == "assistant" and "not JSON" in retry["messages"][-1]["content"]


def test_unknown_skill_is_fed_back_then_fixed():
    planner, server = claude("anthropic_single_call_unknown_skill.json", "anthropic_single_call_valid.json")
    assert len(planner.plan(COMMAND, one_block()).actions) == 7
    result = server.requests[1]["messages"][2]["content"][0]
    assert result["type"] == "tool_result" and result["is_error"]
    assert "'grasp' is not one of" in result["content"]


def test_bad_parameter_until_attempts_run_out():
    planner, server = claude(*["anthropic_single_call_missing_z.json"] * 2, max_attempts=2)
    with pytest.raises(GroundingError,
                       match=r"after 2 attempts \(action 1 \(descend\): descend: missing parameter xi\.z"):
        planner.plan(COMMAND, one_block())
    assert len(server.requests) == 2


def test_hallucinated_object_id():
    planner, _ = claude("anthropic_single_call_hallucinated.json", max_attempts=1)
    with pytest.raises(GroundingError, match=r"action 0 \(move\): unknown object id 'red_block_1'"):
        planner.plan(COMMAND, one_block())


def test_timeouts_are_one_clean_error():
    planner, server = claude(httpx2.ReadTimeout("slow"))
    with pytest.raises(GroundingError, match="anthropic: request timed out"):
        planner.plan(COMMAND, one_block())
    assert len(server.requests) == 1
    with pytest.raises(GroundingError, match="openai: request to .* timed out after 180 s"):
        qwen(httpx.ConnectTimeout("no route"))[0].plan(COMMAND, one_block())


def test_make_single_call_planner_config(monkeypatch):
    with pytest.raises(GroundingError, match="unknown single-call backend 'gpt'"):
        make_single_call_planner("gpt")
    monkeypatch.delenv("ANTHROPIC_API_KEY", raising=False)
    with pytest.raises(GroundingError, match="ANTHROPIC_API_KEY"):
        make_single_call_planner("anthropic")
    monkeypatch.setenv("ANTHROPIC_API_KEY", "k")
    monkeypatch.setenv("ARBRAIN_ANTHROPIC_MODEL", "claude-opus-4-1")
    assert make_single_call_planner("anthropic").backend.model == "claude-opus-4-1"


class Wave(skills.Skill):
    name: ClassVar[str] = "wave"
    summary: ClassVar[str] = "a test skill"
    params: ClassVar[tuple[skills.Param, ...]] = (skills.Param("yaw", "float", "xi", "rad"),)

    @classmethod
    def predict(cls, start, action):
        return start

    @classmethod
    def behaviour(cls, action, ctx, name=""):
        raise NotImplementedError


def test_a_registered_skill_joins_the_schema(monkeypatch):
    monkeypatch.setitem(skills.registry._SKILLS, "wave", Wave)
    assert "wave" in sequence_schema()["properties"]["actions"]["items"]["properties"]["kind"]["enum"]
    data = {"actions": [{"kind": "wave", "target": "", "xi": {"yaw": 0.5}, "kappa": {}}]}
    assert sequence_from_json(data, one_block()).actions[0].xi == {"yaw": 0.5}


def test_region_parameter_must_be_a_scene_region():
    with pytest.raises(GroundingError, match="unknown region 'tray'"):
        sequence_from_json({"actions": [{"kind": "release", "target": "red_block", "xi": {"region": "tray"},
                                         "kappa": {}}]}, one_block())

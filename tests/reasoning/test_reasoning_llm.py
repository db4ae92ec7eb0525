"""Both LLM grounders through their real client code paths, on recorded replies served by
a fake HTTP transport (MockTransport). The anthropic SDK (2.x) runs on httpx2, the
OpenAI-compatible grounder on httpx: each gets its own library's transport."""
import json
import pathlib

import anthropic
import httpx
import httpx2
import pytest
import reasoning_scenes as scenes

from bt_arbrain.grounding import GroundingError, make_grounder
from bt_arbrain.grounding.anthropic_grounder import AnthropicGrounder
from bt_arbrain.grounding.openai_grounder import OpenAIGrounder
from bt_arbrain.grounding.schema import TASK_SCHEMA

RECORDED = pathlib.Path(__file__).parent / "recorded"


def recorded(name: str) -> dict:
    return json.loads((RECORDED / name).read_text())


class Server:
    """Serves recorded replies in order (a file name, an HTTP status or an exception to
    raise) and keeps the request bodies it saw."""

    def __init__(self, lib, *replies):
        self.lib = lib
        self.replies = list(replies)
        self.requests: list[dict] = []

    def __call__(self, request):
        self.requests.append(json.loads(request.content))
        reply = self.replies.pop(0)
        if isinstance(reply, Exception):
            raise reply
        if isinstance(reply, int):
            return self.lib.Response(reply, json={"type": "error", "error": {"type": "overloaded_error",
                                                                              "message": "Overloaded"}})
        return self.lib.Response(200, json=recorded(reply))


def claude(*replies, **kw) -> tuple[AnthropicGrounder, Server]:
    server = Server(httpx2, *replies)
    client = anthropic.Anthropic(api_key="test-key",
                                 http_client=httpx2.Client(transport=httpx2.MockTransport(server)))
    return AnthropicGrounder(client=client, model="claude-sonnet-4-5", **kw), server


def qwen(*replies, **kw) -> tuple[OpenAIGrounder, Server]:
    server = Server(httpx, *replies)
    return OpenAIGrounder(base_url="http://localhost:8000/v1", model="Qwen/Qwen3-8B",
                          client=httpx.Client(transport=httpx.MockTransport(server)), **kw), server


COMMAND = "move every block except the green one into the bowl"


def test_anthropic_valid_reply_uses_tool_with_the_schema():
    grounder, server = claude("anthropic_pick_place_valid.json")
    task = grounder.ground(COMMAND, scenes.pick_place())
    assert [g.id for g in task.goals] == ["in:red_block:bowl", "in:blue_block:bowl"]
    (request,) = server.requests
    assert request["tools"][0]["input_schema"] == TASK_SCHEMA
    assert request["tool_choice"] == {"type": "tool", "name": "submit_grounded_task"}
    user = json.loads(request["messages"][0]["content"])
    assert user["command"] == COMMAND and {o["id"] for o in user["scene"]["objects"]} >= {"red_block", "bowl"}


def test_anthropic_hallucinated_object_is_fed_back_then_fixed():
    grounder, server = claude("anthropic_pick_place_hallucinated.json", "anthropic_pick_place_valid.json")
    task = grounder.ground(COMMAND, scenes.pick_place())
    assert len(task.goals) == 2
    retry = server.requests[1]["messages"]
    assert retry[1]["role"] == "assistant" and retry[1]["content"][0]["type"] == "tool_use"
    result = retry[2]["content"][0]
    assert result["type"] == "tool_result" and result["is_error"] and "block_blue_1" in result["content"]


def test_anthropic_schema_violation_until_attempts_run_out():
    grounder, server = claude(*["anthropic_schema_violation.json"] * 2, max_attempts=2)
    with pytest.raises(GroundingError, match="no valid grounding after 2 attempts.*not one of"):
        grounder.ground(COMMAND, scenes.pick_place())
    assert len(server.requests) == 2


def test_anthropic_refusal_is_not_retried():
    grounder, server = claude("anthropic_refusal.json")
    with pytest.raises(GroundingError, match="refused: there is no purple block"):
        grounder.ground("put the purple block in the bowl", scenes.pick_place())
    assert len(server.requests) == 1


def test_anthropic_timeout_and_http_errors_are_clean():
    with pytest.raises(GroundingError, match="timed out"):
        claude(httpx2.ReadTimeout("slow"))[0].ground(COMMAND, scenes.pick_place())
    with pytest.raises(GroundingError, match="HTTP 529"):
        claude(529)[0].ground(COMMAND, scenes.pick_place())


def test_openai_valid_reply_with_think_block():
    grounder, server = qwen("openai_pyramid_valid.json")
    task = grounder.ground("build a pyramid", scenes.pyramid("irregular"))
    assert task.family == "pyramid" and len(task.goals) == 6
    assert task.goals[3].params["supports"] == ["L0_0", "L0_1"]
    request = server.requests[0]
    assert request["response_format"]["json_schema"]["schema"] == TASK_SCHEMA
    assert request["model"] == "Qwen/Qwen3-8B"


def test_openai_fenced_json_and_not_json_retry():
    grounder, server = qwen("openai_not_json.json", "openai_clean_fenced.json")
    task = grounder.ground("wipe the board", scenes.clean_board())
    assert task.goals[0].id == "clean:board"
    assert "not JSON" in server.requests[1]["messages"][-1]["content"]


def test_openai_timeout_is_clean():
    with pytest.raises(GroundingError, match="timed out"):
        qwen(httpx.ConnectTimeout("no route"))[0].ground("wipe the board", scenes.clean_board())


def test_make_grounder(monkeypatch):
    assert make_grounder("rules").name == "rules"
    with pytest.raises(GroundingError, match="unknown grounder 'gpt'"):
        make_grounder("gpt")
    monkeypatch.delenv("ANTHROPIC_API_KEY", raising=False)
    with pytest.raises(GroundingError, match="ANTHROPIC_API_KEY"):
        make_grounder("anthropic")
    for var in ("ARBRAIN_OPENAI_BASE_URL", "OPENAI_BASE_URL", "ARBRAIN_OPENAI_MODEL"):
        monkeypatch.delenv(var, raising=False)
    with pytest.raises(GroundingError, match="ARBRAIN_OPENAI_BASE_URL"):
        make_grounder("openai")
    monkeypatch.setenv("OPENAI_BASE_URL", "http://localhost:8000/v1")
    with pytest.raises(GroundingError, match="ARBRAIN_OPENAI_MODEL"):
        make_grounder("openai")
    monkeypatch.setenv("ARBRAIN_OPENAI_MODEL", "qwen3")
    monkeypatch.setenv("ANTHROPIC_API_KEY", "k")
    monkeypatch.setenv("ARBRAIN_ANTHROPIC_MODEL", "claude-opus-4-1")
    assert make_grounder("openai").model == "qwen3"
    assert make_grounder("anthropic").model == "claude-opus-4-1"

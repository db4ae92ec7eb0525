"""Both LLM grounders through their real client code paths, on recorded replies served by
a fake HTTP transport (MockTransport). The anthropic SDK (2.x) runs on httpx2, the
OpenAI-compatible grounder on httpx: each gets its own library's transport.

Replies are in the goal language (docs/goal-language.md). Besides the transport and retry
policy, the tabletop commands of issue 13 are covered on hand-built scenes: stacking (one
block on another, a tower with an open middle), matching colours and different corners,
each with a bad variant that is fed back with its reason or refused."""
import json
import pathlib

import anthropic
import httpx
import httpx2
import pytest
import reasoning_scenes as scenes

from bt_arbrain.catalog import BOWL
from bt_arbrain.goal_language import PLACE_NAMES, parse_task
from bt_arbrain.grounding import GroundingError, bind_goal, make_grounder, validate_task
from bt_arbrain.grounding.anthropic_grounder import AnthropicGrounder
from bt_arbrain.grounding.llm import EXAMPLES, SYSTEM_PROMPT, LLMGrounder
from bt_arbrain.grounding.openai_grounder import OpenAIGrounder
from bt_arbrain.grounding.schema import TASK_SCHEMA, schema_errors, task_from_json
from bt_arbrain.types import Choice, Condition, SceneState

RECORDED = pathlib.Path(__file__).parent / "recorded"

#: The named places as docs/goal-language.md tabulates them (x, y in m): an expectation
#: written apart from the code that computes them.
DOC_PLACES = {"top left corner": [0.65, 0.23], "top side": [0.65, 0.0], "top right corner": [0.65, -0.23],
              "left side": [0.525, 0.23], "middle": [0.525, 0.0], "right side": [0.525, -0.23],
              "bottom left corner": [0.4, 0.23], "bottom side": [0.4, 0.0], "bottom right corner": [0.4, -0.23]}
CORNERS = ("top left corner", "top right corner", "bottom left corner", "bottom right corner")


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


#: Backend name -> grounder on recorded replies; recorded files are named "<backend>_...".
BACKENDS = {"anthropic": claude, "openai": qwen}


def grounder_on(backend: str, *replies: str, **kw) -> tuple[LLMGrounder, Server]:
    """The backend's grounder serving its own recordings of `replies` ("stack_valid" ->
    "anthropic_stack_valid.json")."""
    return BACKENDS[backend](*(f"{backend}_{r}.json" for r in replies), **kw)


def sent_message(request: dict) -> dict:
    """The command and scene a request carried: its first user turn (both APIs)."""
    first = next(m for m in request["messages"] if m["role"] == "user")
    return json.loads(first["content"])


def rejection(request: dict) -> str:
    """What a retry request told the model about its rejected reply: the last user turn,
    a tool_result with is_error (anthropic) or plain text (openai)."""
    content = request["messages"][-1]["content"]
    if isinstance(content, list):
        (result,) = content
        assert result["type"] == "tool_result" and result["is_error"]
        return result["content"]
    return content


def assert_scene_described(described: dict, scene: SceneState) -> None:
    """The scene a model receives carries what the goal language refers to: every bowl as
    a region by its id (centre, inner radius) and as a coloured object, the nine named
    places and the workspace as documented, and every perceived relation (stacks)."""
    for bowl in scene.of_concept("bowl"):
        region = described["regions"][bowl.id]
        assert region["center"][:2] == pytest.approx(bowl.position[:2], abs=1e-3)
        assert region["radius"] == pytest.approx(BOWL.inner_radius)
        (listed,) = (o for o in described["objects"] if o["id"] == bowl.id)
        assert listed["concept"] == "bowl" and listed["color"] == bowl.attrs["color"]
    assert described["places"] == DOC_PLACES and set(DOC_PLACES) == set(PLACE_NAMES)  # mm-rounded, as documented
    assert described["workspace"] == {"x": [0.35, 0.7], "y": [-0.28, 0.28]}
    assert described.get("relations", []) == [[r.kind, r.subject, r.object] for r in scene.relations]


# ---- hand-built tabletop scenes ------------------------------------------------------------
def stack_scene() -> SceneState:
    """Yellow and blue blocks on the table, red stacked on green, a blue bowl."""
    green = scenes.block("green", 0.58, -0.10)
    return scenes.tabletop([scenes.block("yellow", 0.42, 0.12), green, scenes.stacked("red", green),
                            scenes.block("blue", 0.45, -0.20)], [("blue", 0.62, 0.18)])


def three_blocks(*extra) -> SceneState:
    """Red, green and blue blocks (plus `extra`) on the table, a yellow bowl."""
    return scenes.tabletop([scenes.block("red", 0.45, -0.12), scenes.block("green", 0.55, 0.08),
                            scenes.block("blue", 0.63, -0.05), *extra], [("yellow", 0.45, 0.19)])


def four_blocks() -> SceneState:
    return three_blocks(scenes.block("yellow", 0.64, 0.20))


def matching_scene() -> SceneState:
    """Red, green and blue blocks, each away from the bowl of its colour."""
    blocks = [scenes.block("red", 0.42, -0.05), scenes.block("green", 0.53, 0.03), scenes.block("blue", 0.66, -0.02)]
    return scenes.tabletop(blocks, [("red", 0.64, 0.19), ("green", 0.60, -0.19), ("blue", 0.42, 0.19)])


# ---- the transport and the retry policy (pick-place, pyramid, board) ------------------------
COMMAND = "move every block except the green one into the bowl"


def test_anthropic_valid_reply_uses_tool_with_the_schema():
    grounder, server = claude("anthropic_pick_place_valid.json")
    task = grounder.ground(COMMAND, scenes.pick_place())
    assert [g.id for g in task.goals] == ["in:red_block:bowl", "in:blue_block:bowl"]
    assert task.goals[0].verify == Condition("in_region", {"object": "red_block", "region": "bowl", "margin": 0.01})
    (request,) = server.requests
    assert request["tools"][0]["input_schema"] == TASK_SCHEMA
    assert request["tool_choice"] == {"type": "tool", "name": "submit_grounded_task"}
    assert request["system"] == SYSTEM_PROMPT
    user = sent_message(request)
    assert user["command"] == COMMAND and {o["id"] for o in user["scene"]["objects"]} >= {"red_block", "bowl"}
    assert user["scene"]["regions"]["bowl"] == {"center": [0.45, 0.32, 0.045], "radius": 0.085}


def test_anthropic_hallucinated_object_is_fed_back_then_fixed():
    grounder, server = claude("anthropic_pick_place_hallucinated.json", "anthropic_pick_place_valid.json")
    task = grounder.ground(COMMAND, scenes.pick_place())
    assert len(task.goals) == 2
    retry = server.requests[1]["messages"]
    assert retry[1]["role"] == "assistant" and retry[1]["content"][0]["type"] == "tool_use"
    assert "$.goals[1].object: there is no 'block_blue_1' in the scene" in rejection(server.requests[1])


def test_anthropic_schema_violation_until_attempts_run_out():
    grounder, server = claude(*["anthropic_schema_violation.json"] * 2, max_attempts=2)
    with pytest.raises(GroundingError, match=r"no valid grounding after 2 attempts \(reply does not follow the goal "
                                             r"language: \$\.goals\[0\]\.relation: 'inside' is not one of"):
        grounder.ground(COMMAND, scenes.pick_place())
    assert len(server.requests) == 2
    assert "'inside' is not one of in, on, at, at_slot, clean" in rejection(server.requests[1])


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
    assert task.family == "pyramid" and [g.id for g in task.goals] == [
        f"at_slot:{s}" for s in ("L0_0", "L0_1", "L0_2", "L1_0", "L1_1", "L2_0")]
    assert task.goals[3].params["supports"] == ["L0_0", "L0_1"] and task.goals[3].target == ""
    request = server.requests[0]
    assert request["response_format"]["json_schema"]["schema"] == TASK_SCHEMA
    assert request["model"] == "Qwen/Qwen3-8B"
    system = SYSTEM_PROMPT + "\nAnswer with the JSON object only."
    assert request["messages"][0] == {"role": "system", "content": system}


def test_openai_fenced_json_and_not_json_retry():
    grounder, server = qwen("openai_not_json.json", "openai_clean_fenced.json")
    task = grounder.ground("wipe the board", scenes.clean_board())
    assert task.goals[0].id == "clean:board" and task.goals[0].params["tool"] == "eraser"
    assert "not JSON" in rejection(server.requests[1])


def test_openai_timeout_and_http_errors_are_clean():
    with pytest.raises(GroundingError, match="timed out"):
        qwen(httpx.ConnectTimeout("no route"))[0].ground("wipe the board", scenes.clean_board())
    grounder, server = qwen(503)
    with pytest.raises(GroundingError, match="openai: HTTP 503 from http://localhost:8000/v1/chat/completions"):
        grounder.ground("wipe the board", scenes.clean_board())
    assert len(server.requests) == 1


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


def test_prompt_examples_follow_the_goal_language_and_ground():
    """The worked examples a model copies from must themselves be valid replies: in the
    schema, in the language, and groundable in the scene they describe."""
    scene = scenes.tabletop([scenes.block("red", 0.45, -0.12), scenes.block("green", 0.55, 0.08),
                             scenes.block("blue", 0.63, -0.05)], [("red", 0.45, 0.19)])
    for command, reply in EXAMPLES:
        assert json.dumps(reply, separators=(",", ":")) in SYSTEM_PROMPT
        assert schema_errors(reply, TASK_SCHEMA) == []
        parse_task(reply)
        validate_task(task_from_json(reply, command, scene), scene)


# ---- stacking ---------------------------------------------------------------------------------
@pytest.mark.parametrize("backend", BACKENDS)
def test_stacking_one_block_on_another(backend):
    scene = stack_scene()
    grounder, server = grounder_on(backend, "stack_valid")
    task = grounder.ground("put the yellow block on the green block", scene)
    validate_task(task, scene)
    (goal,) = task.goals
    assert (goal.id, goal.target, goal.relation, goal.params, goal.choices) == \
        ("on:yellow_block:green_block", "yellow_block", "on", {"support": "green_block"}, {})
    assert goal.verify == Condition("on_support", {"object": "yellow_block", "support": "green_block",
                                                   "xy_tol": 0.02, "z_tol": 0.015})
    described = sent_message(server.requests[0])["scene"]
    assert ["on", "red_block", "green_block"] in described["relations"]  # the stack the planner must clear
    assert_scene_described(described, scene)


def test_block_on_itself_is_fed_back_with_the_reason():
    scene = scenes.tabletop([scenes.block("green", 0.45, -0.10), scenes.block("green", 0.60, 0.05, suffix="_2"),
                             scenes.block("red", 0.50, 0.18)])
    grounder, server = grounder_on("anthropic", "stack_on_itself", "stack_on_other_green")
    task = grounder.ground("put one green block on the other", scene)
    assert [g.id for g in task.goals] == ["on:green_block:green_block_2"]
    assert "$.goals[0]: green_block cannot be on itself" in rejection(server.requests[1])


@pytest.mark.parametrize("backend", BACKENDS)
def test_tower_with_an_open_middle(backend):
    """Blue on top; which of red and green is the middle is the planner's choice: one var
    shared by both goals, another for the bottom, both in one distinct group."""
    scene = three_blocks()
    grounder, _ = grounder_on(backend, "tower_valid")
    task = grounder.ground("stack all the blocks with the blue one on top", scene)
    validate_task(task, scene)
    top, lower = task.goals
    middle = Choice(("red_block", "green_block"), "x", "tower")
    bottom = Choice(("red_block", "green_block"), "y", "tower")
    assert (top.relation, top.target, top.choices, top.verify) == ("on", "blue_block", {"support": middle}, None)
    assert (lower.relation, lower.target, lower.choices, lower.verify) == \
        ("on", "", {"object": middle, "support": bottom}, None)
    # Binding the vars gives a concrete tower: blue on red on green.
    values = {"x": "red_block", "y": "green_block"}
    bound = [bind_goal(g, {role: values[c.var] for role, c in g.choices.items()}) for g in task.goals]
    assert [(g.verify.args["object"], g.verify.args["support"]) for g in bound] == \
        [("blue_block", "red_block"), ("red_block", "green_block")]


def test_tower_missing_a_candidate_is_fed_back_with_the_reason():
    """Four blocks: three levels below blue need three different blocks; a reply that lists
    only two candidates is impossible and said so, and the corrected reply passes."""
    scene = four_blocks()
    grounder, server = grounder_on("openai", "tower_missing_candidate", "tower_four_valid")
    task = grounder.ground("stack all the blocks with the blue one on top", scene)
    assert len(server.requests) == 2
    assert ("3 choices must all differ (group 'tower') but only 2 values are possible: green_block, red_block"
            in rejection(server.requests[1]))
    assert [g.target for g in task.goals] == ["blue_block", "", ""]
    assert {c.options for g in task.goals for c in g.choices.values()} == {("red_block", "green_block", "yellow_block")}
    assert {c.var for g in task.goals for c in g.choices.values()} == {"x", "y", "z"}


# ---- matching colours -----------------------------------------------------------------------
@pytest.mark.parametrize("backend", BACKENDS)
def test_each_block_in_the_bowl_of_its_colour(backend):
    scene = matching_scene()
    grounder, server = grounder_on(backend, "matching_colours_valid")
    task = grounder.ground("put each block in the bowl of its colour", scene)
    validate_task(task, scene)
    assert [(g.target, g.relation, g.params, g.choices) for g in task.goals] == [
        (f"{c}_block", "in", {"region": f"{c}_bowl"}, {}) for c in ("red", "green", "blue")]
    assert task.goals[1].verify == Condition("in_region", {"object": "green_block", "region": "green_bowl",
                                                           "margin": 0.01})
    described = sent_message(server.requests[0])["scene"]
    assert described["regions"]["red_bowl"] == {"center": [0.64, 0.19, 0.045], "radius": 0.085}
    assert_scene_described(described, scene)


def test_container_that_is_not_a_bowl_is_fed_back_with_the_reason():
    grounder, server = grounder_on("anthropic", "matching_colours_block_as_container", "matching_colours_valid")
    task = grounder.ground("put each block in the bowl of its colour", matching_scene())
    assert [g.id for g in task.goals] == [f"in:{c}_block:{c}_bowl" for c in ("red", "green", "blue")]
    assert "$.goals[1].container: green_block is a block, not a container" in rejection(server.requests[1])


# ---- different corners ----------------------------------------------------------------------
@pytest.mark.parametrize("backend", BACKENDS)
def test_blocks_in_different_corners(backend):
    scene = three_blocks()
    grounder, server = grounder_on(backend, "corners_valid")
    task = grounder.ground("put the blocks in different corners", scene)
    validate_task(task, scene)
    corners = Choice(CORNERS, "", "corners")
    assert [(g.target, g.relation, g.choices) for g in task.goals] == [
        (f"{c}_block", "at", {"place": corners}) for c in ("red", "green", "blue")]
    for goal in task.goals:
        assert set(goal.params["points"]) == set(CORNERS)
        for name, point in goal.params["points"].items():
            assert point["place"] == name and point["point"] == pytest.approx(DOC_PLACES[name])
    chosen = bind_goal(task.goals[0], {"place": "bottom right corner"}).verify
    assert chosen.name == "at_place" and chosen.args["point"] == pytest.approx([0.40, -0.23])
    assert_scene_described(sent_message(server.requests[0])["scene"], scene)


def test_more_blocks_than_corners_is_fed_back_then_refused():
    """Four blocks in the two left corners cannot all differ: the reason goes back to the
    model, whose refusal then ends the exchange (not retried)."""
    grounder, server = grounder_on("openai", "corners_four_in_two", "corners_refusal")
    with pytest.raises(GroundingError, match="refused: only two corners are on the left"):
        grounder.ground("put the four blocks in different corners on the left", four_blocks())
    assert len(server.requests) == 2
    assert ("4 choices must all differ (group 'corners') but only 2 values are possible: bottom left corner, "
            "top left corner" in rejection(server.requests[1]))

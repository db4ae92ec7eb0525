"""The "Single LLM" ablation of the paper: ONE model call from the command straight to the
whole action sequence, without the staged grounding -> composition -> selection.

    from bt_arbrain.grounding.single_call import make_single_call_planner
    sequence = make_single_call_planner("anthropic").plan("put the red block in the bowl", scene)

The prompt states the conventions (base frame, m, rad, top-down grasp poses [x, y, z, yaw]
of the grasp frame, table at z = 0; how to read bowls, stacks and places), the action
library (`skills.describe()`) and the compact scene (`describe_scene`: bowls by id, named
places, the workspace, relations such as stacks; plus object sizes and the hand state).
The reply is data, checked by `sequence_from_json` against schema, skills and scene; an invalid reply is fed
back with the error, at most `max_attempts` calls in all (the grounders' policy). Timeouts,
HTTP errors and replies cut off at the token limit are one clean GroundingError at once.

Backends reuse the grounders' set-up (keys, models, endpoints and clients from the same
constructor options and environment variables, SDK retries off); see
`bt_arbrain.grounding.anthropic_grounder` / `openai_grounder`.
"""
from __future__ import annotations

import json
from abc import ABC, abstractmethod
from typing import Any

from bt_arbrain import skills
from bt_arbrain.hand import hand_state_of
from bt_arbrain.types import ActionSequence, ExecutionRecord, SceneState

from .anthropic_grounder import AnthropicGrounder
from .base import GroundingError
from .describe import describe_scene, rounded
from .llm import ask_until_valid
from .openai_grounder import OpenAIGrounder
from .sequence_schema import sequence_from_json, sequence_schema

TOOL_NAME = "submit_action_sequence"
#: Defaults that differ from the grounders': a whole sequence is a long reply.
SEQUENCE_DEFAULTS: dict[str, dict[str, Any]] = {"anthropic": {"timeout_s": 120.0, "max_tokens": 8192},
                                                "openai": {"timeout_s": 180.0}}

PROMPT_HEAD = """You plan the motions of a Franka Panda arm for a table-top command in one step:
reply only with {"actions": [...]}: the complete sequence of atomic actions, in execution order,
that carries out the whole command from the current scene and hand state.
Frames and units: the robot base frame (x forward, y left, z up; origin on the table surface below
the robot base, so the table top is z = 0), metres, radians. Poses are [x, y, z, yaw] of the grasp
frame (between the fingertips); the hand only works top-down, yaw is about the base z axis.
Scene object positions are centres; sizes are full side lengths along the object's own axes.
The scene: "objects" lists every object (id, concept, color, state, position, yaw, size); "regions" lists every
bowl by its id with "center" [x, y, z of its rim] and inner "radius": release with
xi.region = that id to leave an object in the bowl; "relations" lists what holds now, e.g.
["on", "red_block", "green_block"]: red rests on green, so green cannot be grasped before red is moved.
"places" names nine points [x, y] 5 cm inside the "workspace" rectangle: top = away from the robot (+x),
left = the robot's left (+y), as in an overhead image with the robot at the bottom ("the top left corner").
Each action is {"kind": <skill>, "target": <scene object id acted on, or "">, "xi": {...}, "kappa": {...}}
with only the parameters its skill lists below, in the units given. Never invent object ids or regions.
If the command is already achieved in the scene, reply with "actions": []."""


def system_prompt() -> str:
    """Conventions plus the action library of the skills registered now."""
    return PROMPT_HEAD + "\n\n" + skills.describe()


def planning_scene(scene: SceneState) -> dict[str, Any]:
    """`describe_scene` with each object's size (m) and the hand: pose [x, y, z, yaw] of the
    grasp frame (m, rad), gripper "open" / "closed" and the id it holds ("" for none)."""
    described = describe_scene(scene)
    for obj in described["objects"]:
        obj["size"] = rounded(scene.objects[obj["id"]].extent)
    hand = hand_state_of(scene)
    described["hand"] = {"pose": rounded(hand.pose), "gripper": hand.gripper, "holding": hand.holding}
    return described


def user_message(command: str, scene: SceneState, record: ExecutionRecord | None = None) -> str:
    """The command, the planning scene and, when replanning, what the record has verified
    and why execution last failed."""
    message: dict[str, Any] = {"command": command, "scene": planning_scene(scene)}
    if record is not None and record.verified_goals:
        message["verified_goals"] = list(record.verified_goals)
    if record is not None and record.failure_reason:
        message["last_failure"] = record.failure_reason
    return json.dumps(message, separators=(",", ":"))


class Backend(ABC):
    """One model endpoint on a grounder's set-up (key, model, client, timeout, max_attempts)
    and reply handling; a subclass sends the single-call request."""

    name: str

    def __init__(self, config: AnthropicGrounder | OpenAIGrounder) -> None:
        self._config = config
        self.model: str = config.model
        self.max_attempts = config.max_attempts

    @abstractmethod
    def ask(self, system: str, conversation: list[dict[str, Any]]) -> tuple[Any, Any]:
        """Send the conversation; return the reply data (raw) and the assistant turn to echo
        back on a retry. GroundingError on transport errors."""

    def parse(self, raw: Any) -> Any:
        """The sequence data in a raw reply (GroundingError if unreadable)."""
        return self._config.parse_reply(raw)

    def feedback(self, turn: Any, error: str) -> list[dict[str, Any]]:
        """Messages that show the model its reply and why it was rejected."""
        return self._config.feedback(turn, error)


class SingleCallPlanner:
    """Command -> ActionSequence in one model call (plus bounded retries of invalid replies)."""

    def __init__(self, backend: Backend) -> None:
        self.backend = backend
        self.name = f"single-call-{backend.name}"

    def plan(self, command: str, scene: SceneState, record: ExecutionRecord | None = None) -> ActionSequence:
        """The validated sequence, every action's `verify` filled by its skill; GroundingError
        when no reply passes within `max_attempts` or the transport fails."""
        def accept(raw: Any) -> ActionSequence:
            sequence = sequence_from_json(self.backend.parse(raw), scene)
            sequence.label = f"{self.name} {self.backend.model}"
            return sequence

        system = system_prompt()
        conversation: list[dict[str, Any]] = [{"role": "user", "content": user_message(command, scene, record)}]
        return ask_until_valid(conversation, lambda turns: self.backend.ask(system, turns), accept,
                               self.backend.feedback, self.backend.max_attempts,
                               f"{self.name}: no valid action sequence")


class AnthropicBackend(Backend):
    """Claude with forced tool use, `input_schema = sequence_schema()`. Options are
    AnthropicGrounder's (client, model, api_key, timeout_s, max_attempts, max_tokens).
    Forced tool use always yields the tool call, so a reply without it (or cut off at
    max_tokens) is a failed request, not a reply to correct."""

    name = "anthropic"

    def __init__(self, **options: Any) -> None:
        super().__init__(AnthropicGrounder(**{**SEQUENCE_DEFAULTS["anthropic"], **options}))

    def ask(self, system: str, conversation: list[dict[str, Any]]) -> tuple[Any, Any]:
        cfg = self._config
        tool = {"name": TOOL_NAME, "description": "Submit the action sequence for the command.",
                "input_schema": sequence_schema()}
        call, content, stop = cfg.request(system, tool, conversation)
        if stop == "max_tokens":
            raise GroundingError(f"anthropic: reply cut off at max_tokens={cfg.max_tokens}")
        if call is None:
            raise GroundingError(f"anthropic: reply has no {TOOL_NAME} call (stop reason {stop})")
        return call.get("input"), content


class OpenAIBackend(Backend):
    """An OpenAI-compatible chat endpoint over httpx, `response_format: json_schema` with
    `sequence_schema()`. Options are OpenAIGrounder's (base_url, model, api_key, client,
    timeout_s, max_attempts); `<think>` blocks and code fences are stripped as there."""

    name = "openai"

    def __init__(self, **options: Any) -> None:
        super().__init__(OpenAIGrounder(**{**SEQUENCE_DEFAULTS["openai"], **options}))

    def ask(self, system: str, conversation: list[dict[str, Any]]) -> tuple[Any, Any]:
        text, finish = self._config.request(system, "action_sequence", sequence_schema(), conversation)
        if finish == "length":
            raise GroundingError(f"openai: reply cut off at the token limit (model {self.model})")
        return text, text


BACKENDS: dict[str, type[Backend]] = {"anthropic": AnthropicBackend, "openai": OpenAIBackend}


def make_single_call_planner(name: str, **options: Any) -> SingleCallPlanner:
    """The single-call planner on backend `name` ("anthropic" | "openai"); options go to the
    backend (the grounder's constructor options). GroundingError for an unknown name or a
    missing key / endpoint / model."""
    backend = BACKENDS.get(name)
    if backend is None:
        raise GroundingError(f"unknown single-call backend {name!r} (known: {', '.join(BACKENDS)})")
    return SingleCallPlanner(backend(**options))

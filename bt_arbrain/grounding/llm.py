"""The shared part of the LLM grounders: prompt, bounded retry with the validation error
fed back, and the conversion of the reply into a validated GroundedTask.

A backend implements `_ask(conversation) -> (raw reply, assistant turn)`, `parse_reply(raw)`
(the task data, GroundingError if unreadable) and `feedback(turn, error) -> messages`
for its API's message format. Transport failures (timeouts, HTTP errors) become
GroundingError at once; only a reply that breaks the schema or the scene is retried
(`ask_until_valid`, shared with the single-call planner).
"""
from __future__ import annotations

import json
from abc import ABC, abstractmethod
from typing import Any, Callable, TypeVar

from bt_arbrain.types import ExecutionRecord, GroundedTask, SceneState

from .base import GroundingError, drop_verified
from .describe import describe_scene
from .schema import Refusal, task_from_json
from .validate import validate_task

TOOL_NAME = "submit_grounded_task"

T = TypeVar("T")
Ask = Callable[[list[dict[str, Any]]], tuple[Any, Any]]


def ask_until_valid(conversation: list[dict[str, Any]], ask: Ask, accept: Callable[[Any], T],
                    feedback: Callable[[Any, str], list[dict[str, Any]]], max_attempts: int, failure: str) -> T:
    """Ask, and feed each rejected reply back with its error, until `accept(raw)` returns
    (at most max_attempts asks). accept raises GroundingError to reject a reply; a Refusal
    and transport errors from `ask` end the exchange at once. `failure` begins the error
    raised when no reply passes ("anthropic: no valid grounding")."""
    error = ""
    for _ in range(max_attempts):
        raw, turn = ask(conversation)
        try:
            return accept(raw)
        except Refusal:
            raise
        except GroundingError as exc:
            error = str(exc)
            conversation += feedback(turn, error)
    raise GroundingError(f"{failure} after {max_attempts} attempts ({error})")

SYSTEM_PROMPT = """You ground robot commands in a perceived table-top scene for a Franka Panda arm.
Reply only by calling the tool with the grounded task (family + goals); never invent object ids.
Conventions (units m, rad, robot base frame, table at z = 0):
- pick-place: one goal per object to move: {"target": <object id>, "relation": "in", "params": {"region": "bowl"}}.
  "all/every block" means every block; "except X" removes X; "two blocks" means the two nearest the hand.
- pyramid: one goal per slot of the 3-2-1 pyramid listed under regions.pyramid_area.slots:
  {"target": "", "relation": "at_slot", "params": {"slot": "L0_0"}} (target "" lets the planner pick the brick;
  copy pose and supports from the slot if you give them). It needs 6 bricks.
- clean-board: {"target": "board", "relation": "clean", "params": {"tool": "eraser", "min_progress": 0.8}}.
- Ground the whole command, also what may already be done: the planner removes verified goals.
If the command cannot be grounded in this scene (unknown objects, wrong task, not enough bricks),
call the tool with "family" set to the closest family, "goals": [] and "refusal": a one-line reason."""


class LLMGrounder(ABC):
    """Γ by a language model; the reply is data, validated against schema and scene."""

    name = "llm"

    def __init__(self, max_attempts: int = 3) -> None:
        if max_attempts < 1:
            raise ValueError("max_attempts must be at least 1")
        self.max_attempts = max_attempts

    @staticmethod
    def user_message(command: str, scene: SceneState) -> str:
        return json.dumps({"command": command, "scene": describe_scene(scene)}, separators=(",", ":"))

    def ground(self, command: str, scene: SceneState, record: ExecutionRecord | None = None) -> GroundedTask:
        def accept(raw: Any) -> GroundedTask:
            task = task_from_json(self.parse_reply(raw), command, scene)
            validate_task(task, scene)
            return drop_verified(task, record)

        conversation: list[dict[str, Any]] = [{"role": "user", "content": self.user_message(command, scene)}]
        return ask_until_valid(conversation, self._ask, accept, self.feedback, self.max_attempts,
                               f"{self.name}: no valid grounding")

    @abstractmethod
    def _ask(self, conversation: list[dict[str, Any]]) -> tuple[Any, Any]:
        """Send the conversation; return the raw reply and the assistant turn to echo back
        on a retry. Raise GroundingError on transport errors."""

    def parse_reply(self, raw: Any) -> Any:
        """The task data in a raw reply (the schema check rejects anything malformed)."""
        return raw

    @abstractmethod
    def feedback(self, turn: Any, error: str) -> list[dict[str, Any]]:
        """Messages that show the model its reply and why it was rejected."""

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

_CORNERS = ["top left corner", "top right corner", "bottom left corner", "bottom right corner"]
_TOWER = ["green_block", "blue_block"]
_LINE = [{"along": "top side", "index": k, "count": 2} for k in range(2)]

#: Worked examples in the prompt, (command, reply), for the conventions a model misses
#: most: a tower whose middle is unnamed (vars shared between goals, one distinct group),
#: places that must differ, a line, a point beside an object. Their scene has red, green
#: and blue blocks and a red bowl; tests check each reply follows the goal language.
EXAMPLES: tuple[tuple[str, dict[str, Any]], ...] = (
    ("stack the three blocks with the red one at the bottom", {"goals": [
        {"relation": "on", "object": {"one_of": _TOWER, "var": "top", "distinct": "tower"},
         "support": {"one_of": _TOWER, "var": "mid", "distinct": "tower"}},
        {"relation": "on", "object": {"one_of": _TOWER, "var": "mid", "distinct": "tower"}, "support": "red_block"}]}),
    ("put the red and the green block in different corners", {"goals": [
        {"relation": "at", "object": obj, "place": {"one_of": _CORNERS, "distinct": "corners"}}
        for obj in ("red_block", "green_block")]}),
    ("line up the red and blue blocks along the top", {"goals": [
        {"relation": "at", "object": obj, "place": {"one_of": _LINE, "distinct": "line"}}
        for obj in ("red_block", "blue_block")]}),
    ("put any block a bit to the left of the red bowl", {"goals": [
        {"relation": "at", "object": {"one_of": ["red_block", "green_block", "blue_block"]},
         "place": {"of": "red_bowl", "direction": "left", "distance": "a bit"}}]}),
)

SYSTEM_PROMPT = """You ground robot commands in a perceived table-top scene for a Franka Panda arm.
Reply only with the command's goals in the goal language, {"goals": [...]} (through the tool when one is offered).
Use only ids from the scene: "objects" lists every object (id, concept, color, state, position [x, y, z] m, yaw rad);
"regions" lists every bowl by its id with "center" and inner "radius" (the containers), the pyramid area's slots
and the board; "relations" lists what holds now, e.g. ["on", "red_block", "green_block"] (red rests on green)
or ["in", "red_block", "red_bowl"]. A task is a conjunction of goals, each a relation with roles:
- {"relation": "in", "object": <id>, "container": <bowl id>}: the object inside the bowl;
- {"relation": "on", "object": <id>, "support": <block, brick or bowl id>}: resting on top. A tower is a chain of
  on, one goal per level: top on middle, middle on bottom; never an object on itself;
- {"relation": "at", "object": <id>, "place": <place>}: on the table at a place. A place is one of the names
  listed under "places" (9 points: corners, sides, middle), [x, y] in metres inside "workspace",
  {"of": <id>, "direction": "left"|"right"|"above"|"below", "distance": metres | "a bit" | "a lot"} beside an
  object (distance beyond its edge; left out: the default gap), or {"along": <side>, "index": k, "count": n},
  point k of n evenly spaced along "top side", "bottom side", "left side" or "right side" (a line of n objects);
- {"relation": "at_slot", "slot": "L0_0"}: a brick in a slot of the 3-2-1 pyramid (regions.pyramid_area.slots;
  leave out "object" to let the planner pick the brick); the pyramid needs all six slots and 6 bricks;
- {"relation": "clean", "object": "board", "tool": "eraser"}: the board wiped clean.
Directions are those of the overhead image with the robot at the bottom: top/above = away from the robot (+x),
bottom/below = towards it (-x), left = the robot's left (+y), right = its right (-y).
Any role may be left open for the planner to choose by cost: {"one_of": [candidates], "var": <name>,
"distinct": <group>}. Roles with the same var take the same value (a tower's unnamed middle block is the object
of one goal and the support of the next: repeat the same term); roles in one distinct group take pairwise
different values ("different corners", "any two blocks", the levels of a tower). Name an object when the command
does; leave it open only when the command leaves the choice ("any", "a", "one of").
Colours: "the bowl of its colour" pairs a block with the bowl of the same "color". "all/every block" means every
block; "except X" removes X. Ground the whole command, also what may already hold: the planner skips verified
goals. If the command cannot be grounded in this scene (unknown objects, more objects than places or supports,
impossible), reply {"goals": [], "refusal": "<one-line reason>"}.
Examples (a scene with red, green and blue blocks and a red bowl):
""" + "\n".join(f"{command!r} -> {json.dumps(reply, separators=(',', ':'))}" for command, reply in EXAMPLES)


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

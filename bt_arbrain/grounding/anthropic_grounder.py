"""Γ by Claude through the anthropic SDK: tool use with TASK_SCHEMA as the input schema.

Model and key come from the constructor or the environment (ANTHROPIC_API_KEY,
ARBRAIN_ANTHROPIC_MODEL). The SDK's own retries are off: a timeout or HTTP error is one
clean GroundingError, and only invalid replies are retried (with the error fed back).
"""
from __future__ import annotations

import os
from types import ModuleType
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:  # pragma: no cover
    import anthropic

from .base import GroundingError
from .llm import SYSTEM_PROMPT, TOOL_NAME, LLMGrounder
from .schema import TASK_SCHEMA

DEFAULT_MODEL = "claude-sonnet-4-5"
TOOL = {"name": TOOL_NAME, "description": "Submit the grounded task for the command.", "input_schema": TASK_SCHEMA}


def sdk() -> ModuleType:
    """The anthropic SDK, imported on first use: importing it takes 1-3 s, and the offline
    planner (every campaign trial) never needs it."""
    import anthropic

    return anthropic


class AnthropicGrounder(LLMGrounder):
    """Claude grounder; pass `client` (e.g. one with a custom httpx transport) or a key."""

    name = "anthropic"

    def __init__(self, client: "anthropic.Anthropic | None" = None, model: str | None = None,
                 api_key: str | None = None, timeout_s: float = 30.0, max_attempts: int = 3,
                 max_tokens: int = 2048) -> None:
        super().__init__(max_attempts)
        if client is None:
            api_key = api_key or os.environ.get("ANTHROPIC_API_KEY")
            if not api_key:
                raise GroundingError("anthropic grounder: set ANTHROPIC_API_KEY (or pass api_key)")
            client = sdk().Anthropic(api_key=api_key)
        self.client = client.with_options(timeout=timeout_s, max_retries=0)
        self.model = model or os.environ.get("ARBRAIN_ANTHROPIC_MODEL", DEFAULT_MODEL)
        self.max_tokens = max_tokens

    def request(self, system: str, tool: dict[str, Any],
                conversation: list[dict[str, Any]]) -> tuple[dict[str, Any] | None, list[dict[str, Any]], str]:
        """One forced-tool-use call: (the tool call's block or None, the reply's content
        blocks, stop reason). API failures become GroundingError."""
        errors = sdk()
        try:
            reply = self.client.messages.create(
                model=self.model, max_tokens=self.max_tokens, system=system,
                tools=[tool], tool_choice={"type": "tool", "name": tool["name"]}, messages=conversation)
        except errors.APITimeoutError:
            raise GroundingError(f"anthropic: request timed out (model {self.model})") from None
        except errors.APIStatusError as exc:
            raise GroundingError(f"anthropic: HTTP {exc.status_code} from the API: {exc.message}") from None
        except errors.APIError as exc:
            raise GroundingError(f"anthropic: request failed: {exc.message}") from None
        content = [block.model_dump(exclude_none=True) for block in reply.content]
        call = next((b for b in content if b.get("type") == "tool_use" and b.get("name") == tool["name"]), None)
        return call, content, str(reply.stop_reason)

    def _ask(self, conversation: list[dict[str, Any]]) -> tuple[Any, Any]:
        call, content, _ = self.request(SYSTEM_PROMPT, TOOL, conversation)
        return (call or {}).get("input"), content

    def feedback(self, turn: Any, error: str) -> list[dict[str, Any]]:
        call = next((b for b in turn if b.get("type") == "tool_use"), None)
        if call is None:
            return [{"role": "assistant", "content": turn or [{"type": "text", "text": "(no reply)"}]},
                    {"role": "user", "content": f"Call the tool {TOOL_NAME}. Previous reply rejected: {error}"}]
        return [{"role": "assistant", "content": turn},
                {"role": "user", "content": [{"type": "tool_result", "tool_use_id": call["id"], "is_error": True,
                                              "content": f"Rejected: {error}. Fix it and call the tool again."}]}]

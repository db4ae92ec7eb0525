"""Γ by any OpenAI-compatible chat endpoint (vLLM, llama.cpp server, ... e.g. a local Qwen3)
over httpx, with TASK_SCHEMA as a json_schema response format.

Endpoint and model from the constructor or the environment: ARBRAIN_OPENAI_BASE_URL (or
OPENAI_BASE_URL), ARBRAIN_OPENAI_MODEL, optional OPENAI_API_KEY. Reasoning models may
wrap their answer in <think>...</think> or a ```json fence: both are stripped.
"""
from __future__ import annotations

import json
import os
import re
from types import ModuleType
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:  # pragma: no cover
    import httpx

from .base import GroundingError
from .llm import SYSTEM_PROMPT, LLMGrounder
from .schema import TASK_SCHEMA

_THINK = re.compile(r"<think>.*?</think>", re.S)
_FENCE = re.compile(r"^```(?:json)?\s*|\s*```$")


def http() -> ModuleType:
    """httpx, imported on first use (the offline planner never needs an HTTP client)."""
    import httpx

    return httpx


class OpenAIGrounder(LLMGrounder):
    """Chat-completions grounder; pass `client` (an httpx.Client, e.g. with a mock transport)."""

    name = "openai"

    def __init__(self, base_url: str | None = None, model: str | None = None, api_key: str | None = None,
                 client: "httpx.Client | None" = None, timeout_s: float = 60.0, max_attempts: int = 3) -> None:
        super().__init__(max_attempts)
        base_url = base_url or os.environ.get("ARBRAIN_OPENAI_BASE_URL") or os.environ.get("OPENAI_BASE_URL")
        if not base_url:
            raise GroundingError("openai grounder: set ARBRAIN_OPENAI_BASE_URL (e.g. http://localhost:8000/v1)")
        self.model = model or os.environ.get("ARBRAIN_OPENAI_MODEL", "")
        if not self.model:
            raise GroundingError("openai grounder: set ARBRAIN_OPENAI_MODEL (the served model's name)")
        self.url = base_url.rstrip("/") + "/chat/completions"
        api_key = api_key or os.environ.get("OPENAI_API_KEY")
        self.headers = {"Authorization": f"Bearer {api_key}"} if api_key else {}
        self.client = client or http().Client()
        self.timeout_s = timeout_s

    def request(self, system: str, schema_name: str, schema: dict[str, Any],
                conversation: list[dict[str, Any]]) -> tuple[str, str]:
        """One chat completion constrained to `schema`: (reply text, finish reason).
        Transport and HTTP failures become GroundingError."""
        body = {
            "model": self.model, "temperature": 0.0,
            "messages": [{"role": "system", "content": system + "\nAnswer with the JSON object only."}, *conversation],
            "response_format": {"type": "json_schema",
                                "json_schema": {"name": schema_name, "schema": schema, "strict": False}},
        }
        httpx_ = http()
        try:
            response = self.client.post(self.url, json=body, headers=self.headers, timeout=self.timeout_s)
            response.raise_for_status()
            choice = response.json()["choices"][0]
            text = choice["message"]["content"] or ""
        except httpx_.TimeoutException:
            raise GroundingError(f"openai: request to {self.url} timed out after {self.timeout_s:.0f} s") from None
        except httpx_.HTTPStatusError as exc:
            raise GroundingError(f"openai: HTTP {exc.response.status_code} from {self.url}") from None
        except (httpx_.HTTPError, ValueError, KeyError, IndexError, TypeError) as exc:
            raise GroundingError(f"openai: bad response from {self.url}: {exc}") from None
        return text, str(choice.get("finish_reason"))

    def _ask(self, conversation: list[dict[str, Any]]) -> tuple[Any, Any]:
        text, _ = self.request(SYSTEM_PROMPT, "grounded_task", TASK_SCHEMA, conversation)
        return text, text

    def parse_reply(self, raw: Any) -> Any:
        cleaned = _FENCE.sub("", _THINK.sub("", raw).strip())
        try:
            return json.loads(cleaned)
        except json.JSONDecodeError as exc:
            raise GroundingError(f"reply is not JSON ({exc.msg} at char {exc.pos})") from None

    def feedback(self, turn: Any, error: str) -> list[dict[str, Any]]:
        return [{"role": "assistant", "content": turn},
                {"role": "user", "content": f"Rejected: {error}. Reply with a corrected JSON object only."}]

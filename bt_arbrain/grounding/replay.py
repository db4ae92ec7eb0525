"""The LLM grounders answering from recorded replies: an offline regression of the real
client code (the anthropic SDK's reply types, the OpenAI-compatible grounder's httpx
calls) over the language corpus, with no key and no network.

A recording is the API's JSON reply as the service sent it (tests/reasoning/recorded/);
several files are served in order, one per request (a rejected reply, then its fix).
"""
from __future__ import annotations

import json
from pathlib import Path
from typing import Any, Sequence

from .anthropic_grounder import AnthropicGrounder
from .base import GroundingError
from .llm import LLMGrounder
from .openai_grounder import OpenAIGrounder


class _Replies:
    """Serves recorded replies in order; running out is a clear error, not a hang."""

    def __init__(self, files: Sequence[Path]) -> None:
        self.replies = [json.loads(Path(f).read_text()) for f in files]
        self.requests: list[Any] = []

    def next(self, request: Any) -> dict[str, Any]:
        self.requests.append(request)
        if not self.replies:
            raise GroundingError("replay: the recording has no reply for this request")
        return self.replies.pop(0)


class _AnthropicMessages:
    def __init__(self, replies: _Replies) -> None:
        self.replies = replies

    def create(self, **request: Any) -> Any:
        import anthropic  # the SDK's own reply type parses the recording

        return anthropic.types.Message.model_validate(self.replies.next(request))


class _AnthropicClient:
    """What AnthropicGrounder uses of an `anthropic.Anthropic` client, answering from a recording."""

    def __init__(self, replies: _Replies) -> None:
        self.messages = _AnthropicMessages(replies)

    def with_options(self, **_: Any) -> "_AnthropicClient":
        return self


def replay_grounder(backend: str, files: Sequence[Path]) -> LLMGrounder:
    """The `backend` grounder ("anthropic" | "openai") answering from `files`."""
    replies = _Replies(files)
    if backend == "anthropic":
        import anthropic  # noqa: F401 - imported here once (1-3 s), not inside the first request
        return AnthropicGrounder(client=_AnthropicClient(replies), model="recorded")  # type: ignore[arg-type]
    if backend == "openai":
        import httpx  # the grounder's own HTTP client, on a mock transport

        def handle(request: Any) -> Any:
            return httpx.Response(200, json=replies.next(json.loads(request.content)))
        client = httpx.Client(transport=httpx.MockTransport(handle))
        return OpenAIGrounder(base_url="http://recorded/v1", model="recorded", client=client)
    raise GroundingError(f"no recorded replies for planner {backend!r} (anthropic, openai)")

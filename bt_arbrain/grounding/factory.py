"""make_grounder(name): the grounder behind the CLI's --planner option."""
from __future__ import annotations

from typing import Any

from .anthropic_grounder import AnthropicGrounder
from .base import Grounder, GroundingError
from .openai_grounder import OpenAIGrounder
from .rules import RulesGrounder

GROUNDERS = ("rules", "anthropic", "openai")


def make_grounder(name: str = "rules", **options: Any) -> Grounder:
    """A grounder by name; options go to its constructor (model, client, timeout_s, ...).
    GroundingError for an unknown name or a missing key / endpoint."""
    if name == "rules":
        return RulesGrounder()
    if name == "anthropic":
        return AnthropicGrounder(**options)
    if name == "openai":
        return OpenAIGrounder(**options)
    raise GroundingError(f"unknown grounder {name!r} (known: {', '.join(GROUNDERS)})")

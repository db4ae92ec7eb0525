"""Safe YAML reading through libyaml where PyYAML was built with it.

The pure-Python SafeLoader scans a character at a time: the concept file alone took
about 80 ms of the first perception. libyaml's CSafeLoader builds the same data and the
same node graph (marks with line numbers included) about ten times faster; it is used
whenever PyYAML has it and the Python loader otherwise, with identical results.
"""
from __future__ import annotations

from typing import Any

import yaml

#: The safe loader: libyaml's when PyYAML was built with it.
LOADER: type = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


def load(text: str) -> Any:
    """The data of a YAML document (plain types only: the safe constructor)."""
    return yaml.load(text, Loader=LOADER)  # noqa: S506 - LOADER is a safe loader


def compose(text: str) -> yaml.Node | None:
    """The document's node graph, every node with its start mark (line, column)."""
    return yaml.compose(text, Loader=LOADER)

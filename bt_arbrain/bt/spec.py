"""NodeSpec: the data form of a behaviour tree, shared by the compiler, the YAML reader and
writer, the validator and the builder. A spec is plain data (no py_trees objects), so a
compiled plan saved to YAML and loaded back compares equal.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Iterator

from bt_arbrain.errors import ArbrainError


class TreeError(ArbrainError, ValueError):
    """A tree file or spec is invalid; the message is "file:line: key: reason"."""


@dataclass
class NodeSpec:
    """One node: its registered type, display name, parameters and children.

    `source` is "file:line" where it was read from (empty for compiled nodes); `ports` are
    the input ports a tree file declares at its top (key -> description; only on a file's
    root): the keys its includer provides through a SubTree's remap. Neither takes part in
    equality.
    """

    type: str
    name: str = ""
    params: dict[str, Any] = field(default_factory=dict)
    children: list["NodeSpec"] = field(default_factory=list)
    source: str = field(default="", compare=False)
    ports: dict[str, str] = field(default_factory=dict, compare=False)

    def walk(self) -> Iterator["NodeSpec"]:
        """This node and all descendants, depth first."""
        yield self
        for child in self.children:
            yield from child.walk()

    @property
    def where(self) -> str:
        """Where the node was written ("<compiled>" for nodes the compiler made)."""
        return self.source or "<compiled>"


def fail(spec: NodeSpec, key: str, reason: str) -> TreeError:
    """The error for `key` of the node `spec`, located where it was written."""
    return TreeError(f"{spec.where}: {key}: {reason}")

"""NodeSpec: the data form of a behaviour tree, shared by the compiler, the YAML loader and
the YAML writer. A spec is plain data (no py_trees objects), so a compiled plan saved to
YAML and loaded back compares equal.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any


@dataclass
class NodeSpec:
    """One node: its registered type, display name, parameters and children.

    `source` is "file:line" where it was read from (empty for compiled nodes); it takes no
    part in equality.
    """

    type: str
    name: str = ""
    params: dict[str, Any] = field(default_factory=dict)
    children: list["NodeSpec"] = field(default_factory=list)
    source: str = field(default="", compare=False)

    def walk(self):
        """This node and all descendants, depth first."""
        yield self
        for child in self.children:
            yield from child.walk()

    def to_data(self) -> dict[str, Any]:
        """The YAML mapping of this node (see docs/trees.md)."""
        data: dict[str, Any] = {"type": self.type}
        if self.name:
            data["name"] = self.name
        data.update(self.params)
        if self.children:
            key = "child" if _is_decorator(self.type) else "children"
            data[key] = self.children[0].to_data() if key == "child" else [c.to_data() for c in self.children]
        return data


def _is_decorator(type_name: str) -> bool:
    from .registry import NODE_TYPES  # late import: registry imports this module

    return NODE_TYPES[type_name].arity == "one" if type_name in NODE_TYPES else False

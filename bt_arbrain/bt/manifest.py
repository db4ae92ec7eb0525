"""Node manifests and the registry of node types (BehaviorTree.CPP's factory idea).

Every node type a tree file may name is a class (a `TreeNode` mixed into its py_trees
class) carrying its own `manifest`: its kind
(composite, decorator or leaf), what it does, its parameters and its output ports, each
a typed `Param`. The registry maps type names to these classes; the validator, the YAML
builder and `arbrain tree nodes` all read the manifests, so a node type is declared once.
Nothing is ever imported by a name read from a file.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar, Iterator, Mapping

import py_trees

from bt_arbrain.params import Param

from .context import BuildContext
from .spec import NodeSpec

#: Arity of a node type: a composite takes children, a decorator one child, a leaf none.
ARITIES = ("composite", "decorator", "leaf")


@dataclass(frozen=True)
class NodeManifest:
    """What a node type is: its name in tree files, arity (ARITIES), a one-line summary,
    its parameters (inputs: a literal value or a "{key}" read from the blackboard) and its
    output ports (written to the "{key}" a file connects them to). Only the parameters in
    `ports_allowed` may read the blackboard; the others (a sequence's memory, a skill's
    kind) shape the tree and must be literal."""

    name: str
    arity: str
    doc: str
    params: tuple[Param, ...] = ()
    outputs: tuple[Param, ...] = ()
    ports_allowed: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        if self.arity not in ARITIES:  # a programming error in a declaration
            raise TypeError(f"node type {self.name}: arity {self.arity!r} is not one of {ARITIES}")

    def param(self, name: str) -> Param | None:
        return next((p for p in (*self.params, *self.outputs) if p.name == name), None)

    def describe(self) -> str:
        """A card for `arbrain tree nodes`: name, arity, summary, parameters and outputs."""
        lines = [f"{self.name} ({self.arity}): {self.doc}"]
        lines += [f"    in  {p.describe()}" + (" [may read {key}]" if p.name in self.ports_allowed else "")
                  for p in self.params]
        lines += [f"    out {p.describe()}" for p in self.outputs]
        return "\n".join(lines)


class TreeNode:
    """The class side of a node type (mixed into its py_trees class): the manifest, static
    checks beyond the declared types, the typed entries of its mapping parameters, and
    how to build it. Subclasses override what they need."""

    manifest: ClassVar[NodeManifest]

    @classmethod
    def check(cls, spec: NodeSpec) -> None:
        """Raise TreeError (via `spec.fail`) for a problem the manifest's types cannot
        express (e.g. an unknown skill name). Runs before the first tick."""

    @classmethod
    def nested_params(cls, spec: NodeSpec, key: str) -> Mapping[str, Param]:
        """The typed entries of the mapping parameter `key` (a skill's xi, a guard's args),
        used to check values that reach them through the blackboard; {} when untyped."""
        return {}

    @classmethod
    def build(cls, spec: NodeSpec, children: list[py_trees.behaviour.Behaviour],
              ctx: BuildContext) -> py_trees.behaviour.Behaviour:
        """The live behaviour of a validated spec, its children already built."""
        raise NotImplementedError(f"{cls.manifest.name} cannot be built")


_TYPES: dict[str, type[TreeNode]] = {}


def register_node(cls: type[TreeNode]) -> type[TreeNode]:
    """Add a node class to the registry under its manifest's name (a class decorator)."""
    manifest = getattr(cls, "manifest", None)
    if not isinstance(manifest, NodeManifest):
        raise TypeError(f"register_node() needs a class with a NodeManifest, got {cls!r}")
    existing = _TYPES.get(manifest.name)
    if existing is not None and existing is not cls:
        raise ValueError(f"a node type named {manifest.name!r} is already registered ({existing.__module__})")
    _TYPES[manifest.name] = cls
    return cls


def node_type(name: str) -> type[TreeNode] | None:
    """The class registered under `name`, or None."""
    return _TYPES.get(name)


def node_types() -> Iterator[type[TreeNode]]:
    """Every registered node class, in registration order."""
    return iter(list(_TYPES.values()))


def names() -> list[str]:
    return sorted(_TYPES)

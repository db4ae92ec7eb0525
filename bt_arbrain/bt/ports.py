"""Ports: how tree nodes pass data through the blackboard, as BehaviorTree.CPP has it.

- An **input** is any parameter value written "{key}" (anywhere inside a node's
  parameters, e.g. `args: {width: "{w}"}`): the node reads the key when it starts.
- An **output** is a node's declared output port connected to a key in the file, e.g.
  `held: "{held_object}"` on a Skill; the node writes it when it finishes.
- A **SubTree** has a scope of its own: a key inside it is private to that instance
  unless its `remap: {inner: outer}` maps it to a key of the including scope.

At run time every node with ports reads and writes through its own py_trees blackboard
client, each key registered (READ or WRITE) and remapped to its absolute name in the
node's scope. Before the first tick `check_flow` proves that every key read is written
somewhere in the tree (or declared as the tree's input) and that literal values fit the
parameter reading them (`validation.py`); a missing writer is a `TreeError` with
file:line, never a KeyError at run time.
"""
from __future__ import annotations

import re
from dataclasses import dataclass, field
from itertools import count
from typing import Any, Iterator, Mapping

import py_trees
from py_trees.common import Access

from bt_arbrain.errors import ArbrainError
from bt_arbrain.params import Param

from .spec import NodeSpec

#: A string "{key}" is a port (BehaviorTree.CPP style).
PORT = re.compile(r"^\{([A-Za-z_][A-Za-z0-9_]*)\}$")


def port_key(value: Any) -> str | None:
    """The key of a "{key}" value, else None."""
    if isinstance(value, str):
        m = PORT.match(value)
        if m:
            return m.group(1)
    return None


def is_port(value: Any) -> bool:
    return port_key(value) is not None


def reads_in(value: Any, path: str = "") -> Iterator[tuple[str, str]]:
    """(parameter path, key) of every "{key}" inside a (nested) parameter value, e.g.
    ("args.width", "w")."""
    key = port_key(value)
    if key is not None:
        yield path, key
    elif isinstance(value, dict):
        for k, v in value.items():
            yield from reads_in(v, f"{path}.{k}" if path else str(k))
    elif isinstance(value, list):
        for i, v in enumerate(value):
            yield from reads_in(v, f"{path}[{i}]")


class PortNotSet(ArbrainError, LookupError):
    """A node read a key nothing has written yet (the writer has not run)."""


@dataclass(frozen=True)
class Scope:
    """Where a tree's keys live: `namespace` (absolute blackboard path), the SubTree's
    `remap` (inner key -> key of the including scope) and that scope."""

    namespace: str
    remap: Mapping[str, str] = field(default_factory=dict)
    parent: "Scope | None" = None
    where: str = ""  # the SubTree that opened this scope (file:line), for messages

    def key(self, local: str) -> str:
        """The absolute blackboard key a local key names in this scope."""
        if local in self.remap and self.parent is not None:
            return self.parent.key(self.remap[local])
        return f"{self.namespace}/{local}"

    def remapped(self, local: str) -> list[str]:
        """How a local key is remapped on its way out: ["{w} -> {block_width} (at file:line)", ...]."""
        out, scope = [], self
        while local in scope.remap and scope.parent is not None:
            out.append(f"{{{local}}} -> {{{scope.remap[local]}}} by the SubTree at {scope.where}")
            local, scope = scope.remap[local], scope.parent
        return out

    def enter(self, name: str, remap: Mapping[str, str], where: str = "") -> "Scope":
        """The scope of a SubTree instance included from this one."""
        return Scope(f"{self.namespace}/{name}", dict(remap), self, where)


_RUN_IDS = count(1)


def run_scope() -> Scope:
    """A fresh root scope: one run's keys never meet another's on py_trees' process-wide
    blackboard (tests and sessions build many trees in one process)."""
    return Scope(f"/arbrain/run{next(_RUN_IDS)}")


class Ports:
    """One node's blackboard access through its own py_trees client.

    reads: the local keys its parameters read; writes: output port name -> local key.
    """

    def __init__(self, node: py_trees.behaviour.Behaviour, scope: Scope, reads: set[str],
                 writes: Mapping[str, str]) -> None:
        self.client = node.attach_blackboard_client(name=node.name)
        self.writes = dict(writes)
        self._open = True
        for key in sorted(reads):
            self.client.register_key(key=key, access=Access.READ, remap_to=scope.key(key))
        for key in sorted(set(self.writes.values())):
            self.client.register_key(key=key, access=Access.WRITE, remap_to=scope.key(key))

    @classmethod
    def of(cls, node: py_trees.behaviour.Behaviour, spec: NodeSpec, outputs: tuple[Param, ...],
           scope: Scope) -> "Ports | None":
        """The ports of a node built from `spec` (None when it has none)."""
        out_names = {p.name for p in outputs}
        reads = {key for name, value in spec.params.items() if name not in out_names for _, key in reads_in(value)}
        writes = {name: k for name, value in spec.params.items() if name in out_names and (k := port_key(value))}
        return cls(node, scope, reads, writes) if reads or writes else None

    def resolve(self, value: Any) -> Any:
        """`value` with every "{key}" replaced by the key's value (PortNotSet when unset)."""
        key = port_key(value)
        if key is not None:
            if not self.client.exists(key):
                raise PortNotSet(f"blackboard key {key!r} has not been written yet")
            return self.client.get(key)
        if isinstance(value, dict):
            return {k: self.resolve(v) for k, v in value.items()}
        if isinstance(value, list):
            return [self.resolve(v) for v in value]
        return value

    def write(self, port: str, value: Any) -> None:
        """Write an output port, if the file connected it to a key."""
        key = self.writes.get(port)
        if key is not None:
            self.client.set(key, value)

    def close(self) -> None:
        """Unregister the client (idempotent; a composite's children may share one)."""
        if self._open:
            self.client.unregister(clear=False)
            self._open = False


def resolve_in(ports: Ports | None, value: Any) -> Any:
    """`value` with its ports resolved (unchanged for a node without ports)."""
    return ports.resolve(value) if ports is not None else value

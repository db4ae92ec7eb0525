"""Static checks of a tree before its first tick: every node against its type's manifest,
and the data flow through the blackboard (docs/trees.md, "Validation").

Errors are `TreeError("file:line: key: reason")` for the first problem found.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from itertools import count
from typing import Any

from bt_arbrain.params import Param

from .manifest import names, node_type
from .ports import Scope, is_port, port_key, reads_in
from .spec import NodeSpec, fail


def validate(spec: NodeSpec) -> None:
    """Raise TreeError for the first node of `spec` (or its descendants) that does not fit
    its type: unknown type, unknown / missing / mistyped parameter, an output port not
    connected to a "{key}", the wrong number of children, or a type's own check."""
    for node in spec.walk():
        _validate_node(node)


def _validate_node(node: NodeSpec) -> None:
    cls = node_type(node.type)
    if cls is None:
        raise fail(node, "type", f"unknown node type {node.type!r} (known: {', '.join(names())})")
    m = cls.manifest
    for key in node.params:
        if m.param(key) is None:
            known = ", ".join(p.name for p in (*m.params, *m.outputs)) or "none"
            raise fail(node, key, f"unknown parameter for {m.name} (known: {known})")
    for p in m.outputs:
        if p.name in node.params and not is_port(node.params[p.name]):
            raise fail(node, p.name, f"an output port is connected to a blackboard key, \"{{key}}\"; "
                                     f"got {node.params[p.name]!r}")
    for key, value in node.params.items():
        if key not in m.ports_allowed and m.param(key) not in m.outputs and any(True for _ in reads_in(value)):
            raise fail(node, key, f"takes a literal value, not a blackboard key (ports: "
                                  f"{', '.join(m.ports_allowed) or 'none'})")
    for p in m.params:
        if p.name not in node.params:
            if p.required:
                raise fail(node, p.name, f"missing required parameter of {m.name} ({p.kind}: {p.doc})")
            continue
        value = node.params[p.name]
        why = "" if is_port(value) else p.problem(value)
        if why:
            raise fail(node, p.name, why)
    n = len(node.children)
    if m.arity == "composite" and n == 0:
        raise fail(node, "children", f"{m.name} needs at least one child")
    if m.arity == "decorator" and n != 1:
        raise fail(node, "child", f"{m.name} needs exactly one child")
    if m.arity == "leaf" and n:
        raise fail(node, "children", f"{m.name} is a leaf and takes no children")
    cls.check(node)


# ---- the data flow ---------------------------------------------------------------------
@dataclass
class _Read:
    spec: NodeSpec
    path: str
    key: str  # as written, in the node's scope
    param: Param | None  # the typed parameter that reads it, when known
    scope: Scope


@dataclass
class _Flow:
    """Reads and writes of a tree, by absolute key."""

    reads: dict[str, list[_Read]] = field(default_factory=dict)
    literals: dict[str, list[tuple[NodeSpec, Any]]] = field(default_factory=dict)
    outputs: dict[str, list[tuple[NodeSpec, Param]]] = field(default_factory=dict)


def check_flow(spec: NodeSpec, provided: frozenset[str] = frozenset()) -> None:
    """Raise TreeError unless every key the tree reads is written somewhere in it (a
    connected output port, a SetBlackboard) or `provided` (keys of the root scope given
    from outside, e.g. a subtree file's declared input ports when it is checked alone),
    every SubTree remaps the input ports its file declares, and every literal written to
    a key fits each typed parameter that reads it."""
    root = Scope("")
    flow = _Flow()
    _collect(spec, root, flow, count(1))
    available = {root.key(k) for k in provided}
    for key, reads in flow.reads.items():
        if key not in flow.outputs and key not in flow.literals and key not in available:
            r = reads[0]
            via = "".join(f", remapped {step}" for step in r.scope.remapped(r.key))
            raise fail(r.spec, r.path, f"reads {{{r.key}}}{via}, which nothing in the tree writes "
                                       f"(write it with SetBlackboard or an output port, or remap it from a SubTree)")
        for r in reads:
            if r.param is None:
                continue
            for writer, value in flow.literals.get(key, []):
                why = r.param.problem(value)
                if why:
                    raise fail(r.spec, r.path, f"reads {{{r.key}}}, but {writer.where} writes {value!r}: {why}")
            for writer, out in flow.outputs.get(key, []):
                if not compatible(out.kind, r.param.kind):
                    raise fail(r.spec, r.path, f"reads {{{r.key}}} as {r.param.kind}, but {writer.where} writes "
                                               f"it as {out.kind} (output {out.name})")


def _collect(node: NodeSpec, scope: Scope, flow: _Flow, subtrees: count) -> None:
    cls = node_type(node.type)
    m = cls.manifest
    outputs = {p.name: p for p in m.outputs}
    for name, value in node.params.items():
        if name in outputs:
            flow.outputs.setdefault(scope.key(port_key(value)), []).append((node, outputs[name]))  # type: ignore[arg-type]
            continue
        nested = cls.nested_params(node, name)
        for path, key in reads_in(value, name):
            param = nested.get(path.split(".", 1)[1]) if "." in path else m.param(name)
            flow.reads.setdefault(scope.key(key), []).append(_Read(node, path, key, param, scope))
    literal = getattr(cls, "literal_write", None)
    if literal is not None and (written := literal(node)) is not None:
        flow.literals.setdefault(scope.key(written[0]), []).append((node, written[1]))
    inner = scope
    if node.type == "SubTree":
        remap = dict(node.params.get("remap") or {})
        for port in (node.children[0].ports if node.children else {}):
            if port not in remap:
                raise fail(node, "remap", f"{node.params.get('include')} declares input port {port!r}: "
                                          f"remap it to a key of this tree ({port}: <key>)")
        inner = scope.enter(f"sub{next(subtrees)}", remap, node.where)
    for child in node.children:
        _collect(child, inner, flow, subtrees)


#: Kinds a value of one kind may be read as.
_READ_AS = {"int": {"float"}, "pose": {"numbers", "list"}, "point": {"numbers", "list"}, "numbers": {"list"},
            "path": {"list"}}


def compatible(written: str, read: str) -> bool:
    """Whether a value declared `written` may be read by a parameter of kind `read`."""
    return "any" in (written, read) or written == read or read in _READ_AS.get(written, set())

"""The registry of tree node types (the BehaviorTree.CPP "ID registry" idea).

Every type a tree file may name is declared here with its parameters; nothing is ever
imported by a name read from a file. Validation is static: it runs before the first tick.
"""
from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from typing import Any

from .spec import NodeSpec

#: A string "{key}" is a port: read from the blackboard at tick time (BehaviorTree.CPP style).
PORT = re.compile(r"^\{([A-Za-z_][A-Za-z0-9_]*)\}$")


class TreeError(ValueError):
    """A tree file or spec is invalid; the message is "file:line: key: reason"."""


@dataclass(frozen=True)
class ParamSpec:
    """A node parameter: kind is bool | int | float | str | dict | list | pose."""

    kind: str
    required: bool = False
    default: Any = None
    doc: str = ""
    choices: tuple[str, ...] = ()


@dataclass(frozen=True)
class NodeType:
    """arity: "many" (composite), "one" (decorator) or "none" (leaf)."""

    name: str
    arity: str
    doc: str
    params: dict[str, ParamSpec] = field(default_factory=dict)


def _types(*types: NodeType) -> dict[str, NodeType]:
    return {t.name: t for t in types}


MEMORY = ParamSpec("bool", required=True, doc="true: resume the running child; false: re-tick from the first child")

NODE_TYPES: dict[str, NodeType] = _types(
    NodeType("Sequence", "many", "Tick children in order; fail on the first failure.", {"memory": MEMORY}),
    NodeType("Selector", "many", "Tick children in order; succeed on the first success.", {"memory": MEMORY}),
    NodeType(
        "Parallel",
        "many",
        "Tick all children every tick.",
        {"policy": ParamSpec("str", default="all", choices=("all", "one"), doc="succeed when all / one child succeeds")},
    ),
    NodeType("Timeout", "one", "Fail the child after `seconds` of robot-clock time.",
             {"seconds": ParamSpec("float", required=True, doc="s, robot clock")}),
    NodeType("Retry", "one", "Re-run a failed child up to `attempts` times.",
             {"attempts": ParamSpec("int", required=True, doc="number of tries")}),
    NodeType("Inverter", "one", "Swap the child's success and failure."),
    NodeType(
        "Skill",
        "none",
        "An atomic action node (see `arbrain skills`).",
        {
            "kind": ParamSpec("str", required=True, doc="skill name, e.g. move"),
            "target": ParamSpec("str", default="", doc="object or region acted on"),
            "xi": ParamSpec("dict", default=None, doc="geometric parameters"),
            "kappa": ParamSpec("dict", default=None, doc="gripper / contact parameters"),
            "goal": ParamSpec("str", default="", doc="grounded goal served"),
        },
    ),
    NodeType(
        "Guard",
        "none",
        "A verification condition: SUCCESS when it holds.",
        {
            "condition": ParamSpec("str", required=True, doc="predicate name"),
            "args": ParamSpec("dict", default=None, doc="predicate arguments"),
        },
    ),
    NodeType("Observe", "none", "Move the arm out of view, capture and perceive afresh.",
             {"pose": ParamSpec("pose", default=None, doc="[x, y, z, yaw] observe pose (m, rad)")}),
    NodeType("VerifyGoal", "none", "Check a grounded goal on the refreshed scene; record it.",
             {"goal": ParamSpec("str", required=True, doc="goal id")}),
    NodeType("TaskComplete", "none", "SUCCESS when every grounded goal is verified."),
    NodeType("Replan", "none", "Perceive, ground, compose, select and swap in a new plan.",
             {"max_replans": ParamSpec("int", default=8, doc="replans allowed in one run")}),
    NodeType("PlanSlot", "none", "Where the compiled plan is inserted."),
    NodeType("GoalActions", "none", "In a family template: where one goal's guarded actions go."),
    NodeType(
        "SubTree",
        "none",
        "Include another tree file.",
        {
            "include": ParamSpec("str", required=True, doc="path relative to this file"),
            "remap": ParamSpec("dict", default=None, doc="inner port key -> outer key"),
        },
    ),
)


def is_port(value: Any) -> bool:
    return isinstance(value, str) and PORT.match(value) is not None


def _kind_ok(kind: str, value: Any) -> bool:
    if is_port(value):
        return True
    if kind == "bool":
        return isinstance(value, bool)
    if kind == "int":
        return isinstance(value, int) and not isinstance(value, bool)
    if kind == "float":
        return isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)
    if kind == "str":
        return isinstance(value, str)
    if kind == "dict":
        return isinstance(value, dict)
    if kind == "list":
        return isinstance(value, list)
    if kind == "pose":
        return isinstance(value, list) and len(value) == 4 and all(_kind_ok("float", v) for v in value)
    raise TypeError(kind)  # pragma: no cover - a programming error in NODE_TYPES


def fail(spec: NodeSpec, key: str, reason: str) -> TreeError:
    where = spec.source or "<compiled>"
    return TreeError(f"{where}: {key}: {reason}")


def validate(spec: NodeSpec) -> None:
    """Raise TreeError for the first problem in `spec` or its descendants."""
    for node in spec.walk():
        _validate_node(node)


def _validate_node(node: NodeSpec) -> None:
    if node.type not in NODE_TYPES:
        raise fail(node, "type", f"unknown node type {node.type!r} (known: {', '.join(sorted(NODE_TYPES))})")
    nt = NODE_TYPES[node.type]
    for key in node.params:
        if key not in nt.params:
            raise fail(node, key, f"unknown parameter for {nt.name} (known: {', '.join(nt.params) or 'none'})")
    for key, ps in nt.params.items():
        if key not in node.params:
            if ps.required:
                raise fail(node, key, f"missing required parameter of {nt.name} ({ps.kind}: {ps.doc})")
            continue
        value = node.params[key]
        if not _kind_ok(ps.kind, value):
            raise fail(node, key, f"expected {ps.kind}, got {value!r}")
        if ps.choices and value not in ps.choices:
            raise fail(node, key, f"{value!r} is not one of {', '.join(ps.choices)}")
    n = len(node.children)
    if nt.arity == "many" and n == 0:
        raise fail(node, "children", f"{nt.name} needs at least one child")
    if nt.arity == "one" and n != 1:
        raise fail(node, "child", f"{nt.name} needs exactly one child")
    if nt.arity == "none" and n:
        raise fail(node, "children", f"{nt.name} is a leaf and takes no children")
    if node.type == "Skill":
        _validate_skill(node)
    elif node.type == "Guard":
        _validate_guard(node)


def _validate_skill(node: NodeSpec) -> None:
    from bt_arbrain import skills
    from bt_arbrain.types import AtomicAction

    kind = node.params["kind"]
    try:
        skill = skills.get(kind)
    except KeyError as exc:
        raise fail(node, "kind", str(exc).strip("'\"")) from None
    xi = node.params.get("xi") or {}
    kappa = node.params.get("kappa") or {}
    if any(is_port(v) for v in (*xi.values(), *kappa.values())):
        return  # values bound at tick time are checked when the node starts
    try:
        skill.validate(AtomicAction(kind, node.params.get("target", ""), dict(xi), dict(kappa)))
    except ValueError as exc:
        raise fail(node, "xi/kappa", str(exc)) from None


def _validate_guard(node: NodeSpec) -> None:
    from bt_arbrain.skills import conditions

    from .conditions import BRAIN_CONDITIONS

    name = node.params["condition"]
    if name in BRAIN_CONDITIONS:
        return
    try:
        conditions.get(name)
    except KeyError as exc:
        raise fail(node, "condition", str(exc).strip("'\"")) from None

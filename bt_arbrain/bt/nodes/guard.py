"""The condition node of a verification condition nu."""
from __future__ import annotations

from typing import Any, Mapping

import py_trees
from py_trees.common import Status

from bt_arbrain import verification
from bt_arbrain.params import Param

from ..brain import Brain
from ..context import BuildContext
from ..manifest import NodeManifest, TreeNode, register_node
from ..ports import PortNotSet, Ports, is_port, resolve_in
from ..spec import NodeSpec, fail

Children = list[py_trees.behaviour.Behaviour]


@register_node
class Guard(TreeNode, py_trees.behaviour.Behaviour):
    """A verification condition (a predicate of `bt_arbrain.verification`) as a condition
    node: SUCCESS when it holds, FAILURE (with the reason) when not; never RUNNING."""

    manifest = NodeManifest(
        "Guard", "leaf", "A verification condition (see `arbrain skills`): SUCCESS when it holds.",
        (Param("condition", "str", doc="predicate name"),
         Param("args", "dict", required=False, doc="the predicate's arguments")),
        ports_allowed=("args",))

    def __init__(self, name: str, brain: Brain, condition: str, args: dict[str, Any]) -> None:
        super().__init__(name)
        self.brain = brain
        self.condition = condition
        self.args = args  # as written: values may be "{key}" ports
        self.ports: Ports | None = None

    @classmethod
    def check(cls, spec: NodeSpec) -> None:
        try:
            predicate = verification.get(spec.params["condition"])
        except KeyError as exc:
            raise fail(spec, "condition", str(exc)) from None
        why = predicate.problem(spec.params.get("args") or {}, skip=is_port)
        if why:
            raise fail(spec, "args", why)

    @classmethod
    def nested_params(cls, spec: NodeSpec, key: str) -> Mapping[str, Param]:
        if key != "args":
            return {}
        try:
            return {p.name: p for p in verification.get(spec.params.get("condition", "")).params}
        except KeyError:
            return {}

    @classmethod
    def build(cls, spec: NodeSpec, children: Children, ctx: BuildContext) -> py_trees.behaviour.Behaviour:
        node = cls(spec.name or f"{spec.params['condition']}?", ctx.brain, spec.params["condition"],
                   dict(spec.params.get("args") or {}))
        node.ports = Ports.of(node, spec, cls.manifest.outputs, ctx.scope)
        return node

    def update(self) -> Status:
        """Evaluate the predicate now (its port values read first, and type-checked)."""
        try:
            args = resolve_in(self.ports, self.args)
        except PortNotSet as exc:
            self.feedback_message = str(exc)
            return Status.FAILURE
        why = verification.get(self.condition).problem(args)
        if why:
            self.feedback_message = why
            self.brain.note_failure(f"{self.condition}: {why}")
            return Status.FAILURE
        ok, reason = self.brain.check(self.condition, args)
        self.feedback_message = reason
        return Status.SUCCESS if ok else Status.FAILURE

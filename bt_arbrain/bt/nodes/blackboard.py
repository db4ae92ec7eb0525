"""SetBlackboard: write a value to a key (BehaviorTree.CPP's node of the same name)."""
from __future__ import annotations

from typing import Any

import py_trees
from py_trees.common import Status

from bt_arbrain.params import Param

from ..context import BuildContext
from ..manifest import NodeManifest, TreeNode, register_node
from ..ports import PortNotSet, Ports, is_port, port_key
from ..spec import NodeSpec

Children = list[py_trees.behaviour.Behaviour]


@register_node
class SetBlackboard(TreeNode, py_trees.behaviour.Behaviour):
    """Write `value` (a literal, or "{key}" to copy another key) to the key its
    `output_key` port names; SUCCESS in one tick."""

    manifest = NodeManifest(
        "SetBlackboard", "leaf", "Write a value to a blackboard key (SUCCESS).",
        (Param("value", "any", doc='the value: a literal, or "{key}" to copy another key'),),
        outputs=(Param("output_key", "any", doc="the key written"),), ports_allowed=("value",))

    def __init__(self, name: str, value: Any) -> None:
        super().__init__(name)
        self.value = value
        self.ports: Ports | None = None

    @classmethod
    def build(cls, spec: NodeSpec, children: Children, ctx: BuildContext) -> py_trees.behaviour.Behaviour:
        node = cls(spec.name or "SetBlackboard", spec.params["value"])
        node.ports = Ports.of(node, spec, cls.manifest.outputs, ctx.scope)
        return node

    @classmethod
    def literal_write(cls, spec: NodeSpec) -> tuple[str, Any] | None:
        """(key, value) when the node writes a literal (for the static flow check)."""
        key, value = port_key(spec.params.get("output_key")), spec.params.get("value")
        return (key, value) if key is not None and not is_port(value) else None

    def update(self) -> Status:
        """Write the value; FAILURE when the key to copy from is not set yet."""
        if self.ports is None:  # an output_key is required, so a built node always has ports
            return Status.FAILURE
        try:
            value = self.ports.resolve(self.value)
        except PortNotSet as exc:
            self.feedback_message = str(exc)
            return Status.FAILURE
        self.ports.write("output_key", value)
        self.feedback_message = f"{self.ports.writes['output_key']} = {value!r}"
        return Status.SUCCESS

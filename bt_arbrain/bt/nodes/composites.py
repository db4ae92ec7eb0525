"""The composites of tree files: py_trees' Sequence, Selector and Parallel, declared."""
from __future__ import annotations

import py_trees

from bt_arbrain.params import Param

from ..context import BuildContext
from ..manifest import NodeManifest, TreeNode, register_node
from ..spec import NodeSpec

Children = list[py_trees.behaviour.Behaviour]

MEMORY = Param("memory", "bool", doc="true: resume the running child; false: re-tick from the first child")


@register_node
class Sequence(TreeNode, py_trees.composites.Sequence):
    """py_trees' Sequence: tick children in order, fail on the first failure."""

    manifest = NodeManifest("Sequence", "composite", "Tick children in order; fail on the first failure.", (MEMORY,))

    @classmethod
    def build(cls, spec: NodeSpec, children: Children, ctx: BuildContext) -> py_trees.behaviour.Behaviour:
        return cls(spec.name or "Sequence", memory=spec.params["memory"], children=children)


@register_node
class Selector(TreeNode, py_trees.composites.Selector):
    """py_trees' Selector: tick children in order, succeed on the first success."""

    manifest = NodeManifest("Selector", "composite", "Tick children in order; succeed on the first success.", (MEMORY,))

    @classmethod
    def build(cls, spec: NodeSpec, children: Children, ctx: BuildContext) -> py_trees.behaviour.Behaviour:
        return cls(spec.name or "Selector", memory=spec.params["memory"], children=children)


@register_node
class Parallel(TreeNode, py_trees.composites.Parallel):
    """py_trees' Parallel: tick every child every tick."""

    manifest = NodeManifest(
        "Parallel", "composite", "Tick all children every tick.",
        (Param("policy", "str", required=False, default="all", choices=("all", "one"),
               doc="succeed when all / one child succeeds"),))

    @classmethod
    def build(cls, spec: NodeSpec, children: Children, ctx: BuildContext) -> py_trees.behaviour.Behaviour:
        policy = (py_trees.common.ParallelPolicy.SuccessOnAll() if spec.params.get("policy", "all") == "all"
                  else py_trees.common.ParallelPolicy.SuccessOnOne())
        return cls(spec.name or "Parallel", policy=policy, children=children)

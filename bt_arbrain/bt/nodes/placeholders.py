"""Placeholders: where the compiled plan goes in a root tree (PlanSlot) and where a goal's
actions go in a family template (GoalActions)."""
from __future__ import annotations

import py_trees

from ..context import BuildContext
from ..manifest import NodeManifest, TreeNode, register_node
from ..spec import NodeSpec, fail

Children = list[py_trees.behaviour.Behaviour]


@register_node
class PlanSlot(TreeNode, py_trees.behaviours.Success):
    """Stands where the compiled plan goes; the runner replaces it before the first tick."""

    manifest = NodeManifest("PlanSlot", "leaf", "Where the compiled plan is inserted (root trees).")

    @classmethod
    def build(cls, spec: NodeSpec, children: Children, ctx: BuildContext) -> py_trees.behaviour.Behaviour:
        return cls(spec.name or "PlanSlot")


@register_node
class GoalActions(TreeNode, py_trees.behaviours.Success):
    """In a family template: where one goal's guarded actions go (compile time only)."""

    manifest = NodeManifest("GoalActions", "leaf", "In a family template: where one goal's guarded actions go.")

    @classmethod
    def build(cls, spec: NodeSpec, children: Children, ctx: BuildContext) -> py_trees.behaviour.Behaviour:
        raise fail(spec, "type", "GoalActions belongs in a goal template (trees/*.yaml), not in a tree to run")

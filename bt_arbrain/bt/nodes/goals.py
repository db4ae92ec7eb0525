"""Goal nodes: check one grounded goal on the refreshed scene, and the task's completion."""
from __future__ import annotations

import py_trees
from py_trees.common import Status

from bt_arbrain.params import Param

from ..brain import Brain
from ..context import BuildContext
from ..manifest import NodeManifest, TreeNode, register_node
from ..spec import NodeSpec

Children = list[py_trees.behaviour.Behaviour]


@register_node
class VerifyGoal(TreeNode, py_trees.behaviour.Behaviour):
    """Check one grounded goal's verification condition v on the refreshed scene and add
    it to the verified record M_t."""

    manifest = NodeManifest("VerifyGoal", "leaf", "Check a grounded goal on the refreshed scene; record it.",
                            (Param("goal", "str", doc="goal id"),))

    def __init__(self, name: str, brain: Brain, goal: str) -> None:
        super().__init__(name)
        self.brain = brain
        self.goal = goal

    @classmethod
    def build(cls, spec: NodeSpec, children: Children, ctx: BuildContext) -> py_trees.behaviour.Behaviour:
        return cls(spec.name or f"{spec.params['goal']}?", ctx.brain, spec.params["goal"])

    def update(self) -> Status:
        """SUCCESS (and recorded) when the goal holds in the latest scene."""
        ok, reason = self.brain.verify_goal(self.goal)
        self.feedback_message = reason
        return Status.SUCCESS if ok else Status.FAILURE


@register_node
class TaskComplete(TreeNode, py_trees.behaviour.Behaviour):
    """SUCCESS once every goal of G_t is in the verified record."""

    manifest = NodeManifest("TaskComplete", "leaf", "SUCCESS when every grounded goal is verified.")

    def __init__(self, name: str, brain: Brain) -> None:
        super().__init__(name)
        self.brain = brain

    @classmethod
    def build(cls, spec: NodeSpec, children: Children, ctx: BuildContext) -> py_trees.behaviour.Behaviour:
        return cls(spec.name or "TaskComplete", ctx.brain)

    def update(self) -> Status:
        """Whether the record holds every goal; the count as feedback."""
        done = self.brain.task_complete()
        task = self.brain.task
        self.feedback_message = f"{len(self.brain.record.verified_goals)}/{len(task.goals) if task else 0} goals verified"
        return Status.SUCCESS if done else Status.FAILURE

"""Goal nodes: check one grounded goal on the refreshed scene, re-check the verified ones at
the end of a plan, and the task's completion."""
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
class GoalsStillHold(TreeNode, py_trees.behaviour.Behaviour):
    """Re-check every verified goal on the latest scene (the plan's last Observe) and
    un-verify those it plainly contradicts (Brain.recheck_verified): a goal verified early
    can be undone later, e.g. a person takes a block back out of the bowl while the robot
    fetches the next one. The compiler ends every plan with it, so a plan is finished only
    when everything it verified still holds; otherwise the plan fails into Replan, which
    re-grounds without the undone goals' record."""

    manifest = NodeManifest("GoalsStillHold", "leaf",
                            "Re-check the verified goals on the latest scene; FAILURE when one is undone.")

    def __init__(self, name: str, brain: Brain) -> None:
        super().__init__(name)
        self.brain = brain

    @classmethod
    def build(cls, spec: NodeSpec, children: Children, ctx: BuildContext) -> py_trees.behaviour.Behaviour:
        return cls(spec.name or "goals still hold?", ctx.brain)

    def update(self) -> Status:
        """SUCCESS when no verified goal is contradicted; FAILURE naming those undone."""
        undone = self.brain.recheck_verified()
        if undone:
            self.feedback_message = f"undone since verified: {', '.join(undone)} ({self.brain.last_failure()})"
            return Status.FAILURE
        self.feedback_message = f"{len(self.brain.record.verified_goals)} verified goals hold"
        return Status.SUCCESS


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
        total = len(task.goals) if task else 0
        self.feedback_message = f"{len(self.brain.record.verified_goals)}/{total} goals verified"
        return Status.SUCCESS if done else Status.FAILURE

"""The replanning subtree: when the guarded plan fails, open the hand, rise, move out of
the camera's view, perceive, re-ground from the verified record, compose, select, and
hand the new plan to the runner, which swaps it in after the tick.

Every step is a node of the tree (visible in `--show-tree`, `--log` and the outcome):

    {-} Replan
        --> replans left?          budget check; records why the run is replanning
        -^- recover                a failed recovery motion is noted, not fatal
            {-} recover motion     open, rise, clear view (in joint space if the Cartesian
                                   move stalls), home if a joint is near its limit
                                   (Skill nodes, skills.homing)
        --> replan: perceive
        --> plan again             ground, compose, select; RUNNING until swapped
"""
from __future__ import annotations

import py_trees
from py_trees.common import Status

from bt_arbrain.params import Param
from bt_arbrain.skills.homing import JointHoming
from bt_arbrain.types import AtomicAction

from ..brain import Brain, PlanningFailed
from ..context import BuildContext, Installer
from ..manifest import NodeManifest, TreeNode, register_node
from ..spec import NodeSpec, fail
from .perceive import Perceive, rise
from .skill import SkillNode

Children = list[py_trees.behaviour.Behaviour]

#: Replans one run may make (root.yaml may set another budget).
DEFAULT_MAX_REPLANS = 8
#: Opening (m) of the recovery's release: fully open, whatever the hand held is let go.
RECOVERY_OPENING = 0.08


class ReplansLeft(py_trees.behaviour.Behaviour):
    """SUCCESS while the budget lasts (and counts the replan); FAILURE once it is spent.
    Either way it records the failure that made the run replan."""

    def __init__(self, name: str, brain: Brain, max_replans: int) -> None:
        super().__init__(name)
        self.brain = brain
        self.max_replans = max_replans

    def update(self) -> Status:
        """Record why, then allow the replan or refuse it."""
        record = self.brain.record
        record.failure_reason = self.brain.last_failure() or record.failure_reason
        if record.replans >= self.max_replans:
            why = record.failure_reason or "a verification failed"
            self.feedback_message = f"replanning budget of {self.max_replans} spent; last failure: {why}"
            return Status.FAILURE
        record.replans += 1
        self.feedback_message = f"replan {record.replans} of {self.max_replans}"
        return Status.SUCCESS


class Recover(py_trees.decorators.Decorator):
    """Runs the recovery motion; when it fails, the arm has stopped safely somewhere: the
    failure is noted and replanning goes on from where the arm is measured."""

    def __init__(self, name: str, child: py_trees.behaviour.Behaviour, brain: Brain) -> None:
        super().__init__(name=name, child=child)
        self.brain = brain

    def update(self) -> Status:
        """RUNNING while the motion runs, SUCCESS once it is over (whatever its outcome)."""
        status = self.decorated.status
        if status == Status.RUNNING:
            self.feedback_message = "moving out of view to re-observe"
            return Status.RUNNING
        if status == Status.FAILURE:
            why = next((n.feedback_message for n in self.decorated.iterate()
                        if n.status == Status.FAILURE and n.feedback_message), "")
            self.brain.note_failure(f"recovery motion incomplete: {why}")
            self.feedback_message = f"recovery motion incomplete: {why}"
        return Status.SUCCESS


class PlanAgain(py_trees.behaviour.Behaviour):
    """Ground, compose and select from the fresh scene and the verified record, and hand
    the plan to the runner; RUNNING until the runner has swapped it in."""

    def __init__(self, name: str, brain: Brain, install: Installer) -> None:
        super().__init__(name)
        self.brain = brain
        self.install = install

    def update(self) -> Status:
        """Make the plan (FAILURE with the reason when none can be made)."""
        try:
            result = self.brain.make_plan()
        except (PlanningFailed, ValueError) as exc:
            self.feedback_message = f"replanning failed: {exc}"
            return Status.FAILURE
        self.install(result)
        self.feedback_message = f"replan {self.brain.record.replans}: {len(result.sequence.actions)} actions"
        return Status.RUNNING  # the new plan is swapped in after this tick and takes over


@register_node
class Replan(TreeNode, py_trees.composites.Sequence):
    """The replanning subtree (see the module docstring) as a memory sequence; it reports
    the running or failing step's feedback as its own."""

    manifest = NodeManifest(
        "Replan", "leaf", "Recover the hand, perceive, re-ground from M_t, compose, select and swap in a new plan.",
        (Param("max_replans", "int", required=False, default=DEFAULT_MAX_REPLANS, low=0,
               doc="replans allowed in one run"),))

    def __init__(self, name: str, brain: Brain, max_replans: int, install: Installer) -> None:
        motion = py_trees.composites.Sequence("recover motion", memory=True, children=[
            SkillNode("recover: open", brain, AtomicAction("release", kappa={"width": RECOVERY_OPENING})),
            rise("recover: rise", brain),
            py_trees.composites.Selector("recover: clear view", memory=True, children=[
                SkillNode("recover: clear view", brain,
                          AtomicAction("move", xi={"pose": list(brain.config.observe_pose)})),
                JointHoming("recover: clear view in joint space", brain.skill_ctx, target=brain.config.observe_pose),
            ]),
            JointHoming("recover: home at the observe pose", brain.skill_ctx),
        ])
        super().__init__(name, memory=True, children=[
            ReplansLeft("replans left?", brain, max_replans),
            Recover("recover", motion, brain),
            Perceive("replan: perceive", brain),
            PlanAgain("plan again", brain, install),
        ])
        self.max_replans = max_replans

    @classmethod
    def build(cls, spec: NodeSpec, children: Children, ctx: BuildContext) -> py_trees.behaviour.Behaviour:
        if ctx.install is None:
            raise fail(spec, "type", "Replan needs a runner to install plans")
        return cls(spec.name or "Replan", ctx.brain, int(spec.params.get("max_replans", DEFAULT_MAX_REPLANS)),
                   ctx.install)

    def tick(self):  # type: ignore[override]
        """py_trees' memory sequence, then the current step's feedback as this node's."""
        yield from super().tick()
        if self.current_child is not None:
            self.feedback_message = self.current_child.feedback_message

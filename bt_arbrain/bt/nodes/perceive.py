"""Perception nodes: Perceive (capture a frame, refresh S_t) and Observe (move out of the
camera's view first). Both write the ids they saw on their `objects` port."""
from __future__ import annotations

import py_trees
from py_trees.common import Status

from bt_arbrain.params import Param
from bt_arbrain.skills.homing import JointHoming
from bt_arbrain.types import AtomicAction

from ..brain import Brain
from ..context import BuildContext
from ..manifest import NodeManifest, TreeNode, register_node
from ..ports import Ports
from ..spec import NodeSpec
from .skill import SkillNode

Children = list[py_trees.behaviour.Behaviour]
OBJECTS = Param("objects", "list", required=False, doc="ids of the objects perceived, sorted")

#: Force bound (N) of the rises before observing and replanning: they move away from
#: whatever the hand touches, and may start jammed against it after a failed action.
RISE_MAX_FORCE = 120.0


@register_node
class Perceive(TreeNode, py_trees.behaviour.Behaviour):
    """Capture a frame and refresh S_t (one tick); FAILURE when perception fails."""

    manifest = NodeManifest("Perceive", "leaf", "Capture a frame and refresh the scene (one tick).",
                            outputs=(OBJECTS,))

    def __init__(self, name: str, brain: Brain, ports: Ports | None = None) -> None:
        super().__init__(name)
        self.brain = brain
        self.ports = ports

    @classmethod
    def build(cls, spec: NodeSpec, children: Children, ctx: BuildContext) -> py_trees.behaviour.Behaviour:
        node = cls(spec.name or "Perceive", ctx.brain)
        node.ports = Ports.of(node, spec, cls.manifest.outputs, ctx.scope)
        return node

    def update(self) -> Status:
        """Perceive now; write the ids seen to `objects`."""
        try:
            scene = self.brain.perceive_scene()
        except ValueError as exc:
            self.feedback_message = f"perception failed: {exc}"
            return Status.FAILURE
        self.feedback_message = f"{len(scene.objects)} objects"
        if self.ports is not None:
            self.ports.write("objects", sorted(scene.objects))
        return Status.SUCCESS


def rise_to_clearance(action: AtomicAction, brain: Brain) -> AtomicAction:
    """Lift to the clearance height, or stay at the current height when already above it."""
    z_now = float(brain.kinematics.fk(brain.robot.joint_positions())[2, 3])
    return AtomicAction("lift", action.target, {**action.xi, "z": max(brain.config.clear_height, z_now)},
                        dict(action.kappa), list(action.verify), action.goal)


def rise(name: str, brain: Brain) -> SkillNode:
    """A Lift straight up to the clearance height (from wherever the hand is when it starts)."""
    action = AtomicAction("lift", xi={"z": brain.config.clear_height}, kappa={"max_force": RISE_MAX_FORCE})
    return SkillNode(name, brain, action, adapt=rise_to_clearance)


@register_node
class Observe(TreeNode, py_trees.composites.Sequence):
    """Rise straight up clear of the objects, move out of the camera's view, home the joints
    if one is near its limit (skills.homing), perceive: a memory sequence of those nodes."""

    manifest = NodeManifest(
        "Observe", "leaf", "Rise, move the arm out of the camera's view, then perceive afresh.",
        (Param("pose", "pose", required=False, unit="m, rad",
               doc="[x, y, z, yaw] observe pose (default: configured)"),),
        outputs=(OBJECTS,), ports_allowed=("pose",))

    def __init__(self, name: str, brain: Brain, pose: object = None) -> None:
        target = pose if pose is not None else list(brain.config.observe_pose)
        super().__init__(name, memory=True, children=[
            rise(f"{name}: rise", brain),
            SkillNode(f"{name}: clear view", brain, AtomicAction("move", xi={"pose": target})),
            JointHoming(f"{name}: home", brain.skill_ctx),
            Perceive(f"{name}: perceive", brain)])

    @classmethod
    def build(cls, spec: NodeSpec, children: Children, ctx: BuildContext) -> py_trees.behaviour.Behaviour:
        node = cls(spec.name or "Observe", ctx.brain, spec.params.get("pose"))
        ports = Ports.of(node, spec, cls.manifest.outputs, ctx.scope)
        # The pose is read by the move, the ids written by Perceive.
        for child in (node.children[1], node.children[-1]):
            child.ports = ports  # type: ignore[attr-defined]
        return node

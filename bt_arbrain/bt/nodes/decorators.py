"""The decorators of tree files: a robot-clock Timeout, Retry, Inverter, and SubTree (an
included file, shown as one node with the included tree as its child)."""
from __future__ import annotations

import py_trees
from py_trees.common import Status

from bt_arbrain.params import Param

from ..brain import Brain
from ..context import BuildContext
from ..manifest import NodeManifest, TreeNode, register_node
from ..spec import NodeSpec, fail

Children = list[py_trees.behaviour.Behaviour]


@register_node
class Timeout(TreeNode, py_trees.decorators.Decorator):
    """Fail the child when it has run longer than `seconds` on the robot's clock (py_trees'
    own Timeout uses wall time, which in simulation runs faster or slower than the robot)."""

    manifest = NodeManifest("Timeout", "decorator", "Fail the child after `seconds` of robot-clock time.",
                            (Param("seconds", "float", unit="s", low=0.0, doc="robot clock"),))

    def __init__(self, name: str, child: py_trees.behaviour.Behaviour, brain: Brain, seconds: float) -> None:
        super().__init__(name=name, child=child)
        self.brain = brain
        self.seconds = seconds
        self._start = 0.0

    @classmethod
    def build(cls, spec: NodeSpec, children: Children, ctx: BuildContext) -> py_trees.behaviour.Behaviour:
        return cls(spec.name or "Timeout", children[0], ctx.brain, float(spec.params["seconds"]))

    def initialise(self) -> None:
        """Start the clock."""
        self._start = self.brain.robot.time()

    def update(self) -> Status:
        """The child's status, or FAILURE (stopping it) once the time is up."""
        if self.decorated.status == Status.RUNNING and self.brain.robot.time() - self._start > self.seconds:
            self.feedback_message = f"timed out after {self.seconds:.1f} s"
            self.decorated.stop(Status.INVALID)
            return Status.FAILURE
        self.feedback_message = self.decorated.feedback_message
        return self.decorated.status


@register_node
class Retry(TreeNode, py_trees.decorators.Retry):
    """py_trees' Retry: re-run a failed child."""

    manifest = NodeManifest("Retry", "decorator", "Re-run a failed child up to `attempts` times.",
                            (Param("attempts", "int", low=1, doc="number of tries"),))

    @classmethod
    def build(cls, spec: NodeSpec, children: Children, ctx: BuildContext) -> py_trees.behaviour.Behaviour:
        return cls(spec.name or "Retry", children[0], num_failures=spec.params["attempts"])


@register_node
class Inverter(TreeNode, py_trees.decorators.Inverter):
    """py_trees' Inverter: swap the child's success and failure."""

    manifest = NodeManifest("Inverter", "decorator", "Swap the child's success and failure.")

    @classmethod
    def build(cls, spec: NodeSpec, children: Children, ctx: BuildContext) -> py_trees.behaviour.Behaviour:
        return cls(spec.name or "Inverter", children[0])


@register_node
class SubTree(TreeNode, py_trees.decorators.PassThrough):
    """Another tree file, included: its root is this node's child. Keys inside it live in
    a scope of its own; `remap` maps an inner key to a key of the including tree."""

    manifest = NodeManifest(
        "SubTree", "decorator", "Include another tree file (its root becomes this node's child).",
        (Param("include", "str", doc="path relative to this file"),
         Param("remap", "dict", required=False, doc="inner blackboard key -> key of the including tree")))

    @classmethod
    def check(cls, spec: NodeSpec) -> None:
        for key, value in (spec.params.get("remap") or {}).items():
            if not isinstance(value, str) or not value.isidentifier():
                raise fail(spec, f"remap.{key}", f"expected a key of the including tree, got {value!r}")

    @classmethod
    def build(cls, spec: NodeSpec, children: Children, ctx: BuildContext) -> py_trees.behaviour.Behaviour:
        return cls(spec.name or f"SubTree {spec.params['include']}", children[0])

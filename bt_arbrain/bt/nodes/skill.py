"""The action node of an atomic action: a Skill node runs its skill's behaviour as its
child, so a skill's inner steps (a Push closes the fingers, then sweeps) appear in the
live tree, the transition log and the run's outcome."""
from __future__ import annotations

from typing import Callable, Mapping

import py_trees
from py_trees.common import Status

from bt_arbrain import skills
from bt_arbrain.params import Param
from bt_arbrain.types import ActionResult, AtomicAction

from ..brain import Brain
from ..context import BuildContext
from ..manifest import NodeManifest, TreeNode, register_node
from ..ports import PortNotSet, Ports, is_port, reads_in, resolve_in
from ..spec import NodeSpec, fail

Children = list[py_trees.behaviour.Behaviour]
#: Fills parameters that depend on the state when the node starts (e.g. a rise from
#: wherever the hand is).
Adapt = Callable[[AtomicAction, Brain], AtomicAction]


class CannotStart(py_trees.behaviour.Behaviour):
    """Stands in for a skill behaviour that could not be built: fails with the reason."""

    def __init__(self, reason: str) -> None:
        super().__init__("cannot start")
        self.reason = reason

    def update(self) -> Status:
        """FAILURE, with the reason as feedback."""
        self.feedback_message = self.reason
        return Status.FAILURE


class NotStarted(py_trees.behaviour.Behaviour):
    """The child of a Skill node before it first starts (its parameters may come from the
    blackboard, so the skill's behaviour is built when the node starts)."""

    def __init__(self) -> None:
        super().__init__("not started")

    def update(self) -> Status:
        """Never ticked: the Skill node replaces it when it starts."""
        return Status.FAILURE


@register_node
class SkillNode(TreeNode, py_trees.decorators.Decorator):
    """An atomic action as an action node. When it starts it resolves the action's ports,
    builds the skill's behaviour (a fresh one each start) and runs it as its child; when
    that ends it records the action in M_t. Preemption stops the child through py_trees'
    stop() lifecycle, and the skill holds the arm where it was last commanded."""

    manifest = NodeManifest(
        "Skill", "leaf", "An atomic action (see `arbrain skills`); its behaviour runs as this node's child.",
        (Param("kind", "str", doc="skill name, e.g. move"),
         Param("target", "str", required=False, default="", doc="object or region acted on"),
         Param("xi", "dict", required=False, doc="geometric parameters (the skill's xi)"),
         Param("kappa", "dict", required=False, doc="gripper / contact parameters (the skill's kappa)"),
         Param("goal", "str", required=False, default="", doc="grounded goal served")),
        outputs=(Param("held", "str", required=False,
                       doc="id of the object the hand holds after the action ('' for none)"),),
        ports_allowed=("target", "xi", "kappa"))

    def __init__(self, name: str, brain: Brain, action: AtomicAction, adapt: Adapt | None = None) -> None:
        super().__init__(name=name, child=NotStarted())
        self.brain = brain
        self.action = action  # as written: its values may be "{key}" ports
        self.adapt = adapt
        self.ports: Ports | None = None
        self.started: AtomicAction | None = None  # the action as it was last started
        self._t0 = 0.0
        self._terms: dict[str, float] = {}

    # ---- the node type ---------------------------------------------------------------
    @classmethod
    def check(cls, spec: NodeSpec) -> None:
        try:
            skill = skills.get(spec.params["kind"])
        except KeyError as exc:
            raise fail(spec, "kind", str(exc)) from None
        action = action_of(spec)
        if any(True for key in ("target", "xi", "kappa") for _ in reads_in(spec.params.get(key))):
            for key in ("xi", "kappa"):  # literal entries are checked now, ports when they arrive
                for name, value in (spec.params.get(key) or {}).items():
                    p = cls.nested_params(spec, key).get(name)
                    if p is None:
                        raise fail(spec, "xi/kappa", f"{skill.name}: unknown parameter {key}.{name}")
                    why = "" if is_port(value) else p.problem(value)
                    if why:
                        raise fail(spec, "xi/kappa", f"{skill.name}.{why}")
            return
        try:
            skill.validate(action)
        except ValueError as exc:
            raise fail(spec, "xi/kappa", str(exc)) from None

    @classmethod
    def nested_params(cls, spec: NodeSpec, key: str) -> Mapping[str, Param]:
        if key not in ("xi", "kappa"):
            return {}
        try:
            skill = skills.get(spec.params.get("kind", ""))
        except KeyError:
            return {}
        return {p.name: p for p in skill.params if p.group == key}

    @classmethod
    def build(cls, spec: NodeSpec, children: Children, ctx: BuildContext) -> py_trees.behaviour.Behaviour:
        node = cls(spec.name or spec.params["kind"], ctx.brain, action_of(spec))
        node.ports = Ports.of(node, spec, cls.manifest.outputs, ctx.scope)
        return node

    # ---- py_trees life cycle ---------------------------------------------------------
    def initialise(self) -> None:
        """Resolve the action's ports, adapt it to the state now, and make the skill's
        behaviour this node's child (CannotStart with the reason when that fails)."""
        try:
            action = AtomicAction(self.action.kind, resolve_in(self.ports, self.action.target),
                                  resolve_in(self.ports, self.action.xi), resolve_in(self.ports, self.action.kappa),
                                  list(self.action.verify), self.action.goal)
            if self.adapt is not None:
                action = self.adapt(action, self.brain)
            skill = skills.get(action.kind)
            behaviour = skill.behaviour(action, self.brain.skill_ctx, name=action.kind)
            terms = skill.cost_terms(self.brain.skill_ctx.hand, action)
        except (PortNotSet, ValueError) as exc:
            self._adopt(CannotStart(f"{self.action.kind}: cannot start: {exc}"))
            self.started = None
            return
        self.started = action
        self._terms = {"d": terms.d, "theta": terms.theta, "g": terms.g}
        if action.target:
            self.brain.state.touched.add(action.target)
        self._t0 = self.brain.robot.time()
        self._adopt(behaviour)

    def update(self) -> Status:
        """The skill's status; when it ends, the action's record in M_t, the object now
        held on the `held` port, and on failure the reason (the arm yields where it is)."""
        status = self.decorated.status
        self.feedback_message = self.decorated.feedback_message
        if status == Status.FAILURE:
            self.brain.note_failure(f"{self.name}: {self.feedback_message}")
            self.brain.yield_arm()
        if status in (Status.SUCCESS, Status.FAILURE):
            action = self.started or self.action
            self.brain.record.actions.append(
                ActionResult(action.kind, action.target, status.name, sim_time_s=self.brain.robot.time() - self._t0,
                             terms=self._terms, message=self.feedback_message, xi=dict(action.xi)))
            if status == Status.SUCCESS and self.ports is not None:
                self.ports.write("held", self.brain.skill_ctx.hand.holding)
        return status

    def _adopt(self, child: py_trees.behaviour.Behaviour) -> None:
        child.parent = self
        self.decorated = child
        self.children = [child]


def action_of(spec: NodeSpec) -> AtomicAction:
    """The atomic action a Skill spec writes (its values possibly "{key}" ports)."""
    p = spec.params
    return AtomicAction(p["kind"], p.get("target", ""), dict(p.get("xi") or {}), dict(p.get("kappa") or {}),
                        goal=p.get("goal", ""))

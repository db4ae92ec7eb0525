"""The interface every atomic action implements (paper: a = (rho, omega, xi, kappa, nu)).

A skill is two things:
- a *specification* the planner uses before anything moves: typed parameters, validation,
  the hand state it ends in, its cost terms (d, theta, g) and its verification conditions;
- a *behaviour* factory: a py_trees Behaviour that executes the action on a `Robot`
  through the Cartesian QP controller, non-blocking, one tick = a few control periods.

Poses are [x, y, z, yaw] of the grasp frame in the robot base frame (m, rad), top-down.
"""
from __future__ import annotations

import math
from abc import ABC, abstractmethod
from dataclasses import dataclass
from typing import Any, ClassVar

import py_trees

from bt_arbrain.errors import ArbrainError
from bt_arbrain.geometry import wrap_angle
from bt_arbrain.hand import HandState, Pose
from bt_arbrain.params import Param
from bt_arbrain.types import AtomicAction, Condition

from .context import SkillContext


class SkillParameterError(ArbrainError, ValueError):
    """An atomic action's parameters do not fit its skill (raised before any motion)."""


@dataclass(frozen=True)
class CostTerms:
    """Cost terms of one action: end-effector translation d (m), absolute yaw rotation
    theta (rad) and gripper operations g (count)."""

    d: float = 0.0
    theta: float = 0.0
    g: int = 0

    def __add__(self, other: "CostTerms") -> "CostTerms":
        return CostTerms(self.d + other.d, self.theta + other.theta, self.g + other.g)


def segment_costs(start: Pose, waypoints: list[Pose]) -> tuple[float, float]:
    """Translation (m) and absolute yaw rotation (rad) summed over straight segments
    start -> waypoints[0] -> ... -> waypoints[-1]."""
    d = theta = 0.0
    prev = start
    for wp in waypoints:
        d += math.dist(prev[:3], wp[:3])
        theta += abs(wrap_angle(wp[3] - prev[3]))
        prev = wp
    return d, theta


class Skill(ABC):
    """Base class of an atomic action; subclasses join the library via `skills.register`."""

    name: ClassVar[str]
    summary: ClassVar[str]
    params: ClassVar[tuple[Param, ...]] = ()
    #: Names of the verification predicates (`bt_arbrain.verification`) this skill can emit.
    condition_names: ClassVar[tuple[str, ...]] = ()
    #: How this skill's cost terms arise, for `describe`.
    cost_doc: ClassVar[str] = "d = EE translation (m), theta = |yaw change| (rad), g = 0"

    # ---- specification (pure) -------------------------------------------------------
    @classmethod
    def validate(cls, action: AtomicAction) -> None:
        """Raise SkillParameterError unless the action's xi/kappa fit this skill."""
        if action.kind != cls.name:
            raise SkillParameterError(f"action kind {action.kind!r} given to skill {cls.name!r}")
        known = {p.name: p for p in cls.params}
        for group_name, group in (("xi", action.xi), ("kappa", action.kappa)):
            for key in group:
                if key not in known or known[key].group != group_name:
                    allowed = ", ".join(f"{p.group}.{p.name}" for p in cls.params) or "none"
                    raise SkillParameterError(
                        f"{cls.name}: unknown parameter {group_name}.{key} (allowed: {allowed})"
                    )
        for p in cls.params:
            group = action.xi if p.group == "xi" else action.kappa
            if p.name in group:
                problem = p.problem(group[p.name])
                if problem:
                    raise SkillParameterError(f"{cls.name}.{problem}")
            elif p.required:
                raise SkillParameterError(f"{cls.name}: missing parameter {p.group}.{p.name} ({p.unit})")
        cls.check(action)

    @classmethod
    def check(cls, action: AtomicAction) -> None:
        """Cross-parameter checks beyond the declared types (override when needed)."""

    @classmethod
    def param(cls, action: AtomicAction, name: str) -> Any:
        """A parameter's value, or its declared default."""
        spec = next(p for p in cls.params if p.name == name)
        group = action.xi if spec.group == "xi" else action.kappa
        return group.get(name, spec.default)

    @classmethod
    @abstractmethod
    def predict(cls, start: HandState, action: AtomicAction) -> HandState:
        """The hand state this action ends in, from `start` (used for costs and chaining).
        The action must have passed `validate`."""

    @classmethod
    def waypoints(cls, start: HandState, action: AtomicAction) -> list[Pose]:
        """The poses the hand passes through in straight segments, ending at the predicted
        pose (override for paths)."""
        return [cls.predict(start, action).pose]

    @classmethod
    def gripper_operations(cls, start: HandState, action: AtomicAction) -> int:
        """g: number of gripper opening/closing operations (0 for arm motions)."""
        return 0

    @classmethod
    def fingers_shut(cls, start: HandState, action: AtomicAction) -> bool:
        """Whether the fingers are shut on nothing while this action moves the hand (they
        then fill the space open fingers straddle); by default, when the hand starts closed
        holding nothing."""
        return start.gripper == "closed" and not start.holding

    @classmethod
    def path_length(cls, start: HandState, action: AtomicAction) -> float:
        """d: translational end-effector displacement (m), summed along the waypoints."""
        return segment_costs(start.pose, cls.waypoints(start, action))[0]

    @classmethod
    def cost_terms(cls, start: HandState, action: AtomicAction) -> CostTerms:
        """(d, theta, g) from the hand state the action starts in."""
        d, theta = segment_costs(start.pose, cls.waypoints(start, action))
        return CostTerms(d, theta, cls.gripper_operations(start, action))

    @classmethod
    def default_conditions(cls, action: AtomicAction) -> list[Condition]:
        """The skill's own verification conditions nu for this action (override)."""
        return []

    @classmethod
    def verification(cls, action: AtomicAction) -> list[Condition]:
        """The conditions nu that guard this action's outcome: the skill's defaults, where
        a condition of the same name in `action.verify` replaces the default, then the
        action's other conditions."""
        extra = {c.name: c for c in action.verify}
        merged = [extra.pop(c.name, c) for c in cls.default_conditions(action)]
        return merged + [c for c in action.verify if c.name in extra]

    # ---- execution ----------------------------------------------------------------
    @classmethod
    @abstractmethod
    def behaviour(cls, action: AtomicAction, ctx: SkillContext, name: str = "") -> py_trees.behaviour.Behaviour:
        """A py_trees Behaviour executing `action` on `ctx.robot` (validated first)."""

    @classmethod
    def describe(cls) -> str:
        """A human-readable card: summary, parameters with units, cost terms, conditions."""
        lines = [f"{cls.name}: {cls.summary}"]
        lines += [f"    {p.describe()}" for p in cls.params] or ["    (no parameters)"]
        lines.append(f"    cost: {cls.cost_doc}")
        lines.append(f"    verify: {', '.join(cls.condition_names) or '-'}")
        return "\n".join(lines)


class VerticalSkill(Skill):
    """A skill that moves the grasp frame straight up or down to xi.z (m), keeping x, y
    and yaw (Descend, Lift)."""

    cost_doc: ClassVar[str] = "d = |dz| (m), theta = 0, g = 0"

    @classmethod
    def predict(cls, start: HandState, action: AtomicAction) -> HandState:
        x, y, _, yaw = start.pose
        return start.moved_to((x, y, float(action.xi["z"]), yaw))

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
from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING, Any, ClassVar

import numpy as np

from bt_arbrain.geometry import wrap_angle
from bt_arbrain.types import AtomicAction, Condition

if TYPE_CHECKING:  # pragma: no cover
    import py_trees

    from .context import SkillContext


class SkillParameterError(ValueError):
    """An atomic action's parameters do not fit its skill (raised before any motion)."""


@dataclass(frozen=True)
class HandState:
    """The planner's model of the hand between actions.

    pose: [x, y, z, yaw] of the grasp frame (m, rad, base frame);
    gripper: "open" or "closed"; holding: id of the held object or "".
    """

    pose: tuple[float, float, float, float]
    gripper: str = "open"
    holding: str = ""

    def moved_to(self, pose: Any) -> "HandState":
        return replace(self, pose=tuple(float(v) for v in pose))


@dataclass(frozen=True)
class CostTerms:
    """Cost terms of one action: end-effector translation d (m), absolute yaw rotation
    theta (rad) and gripper operations g (count)."""

    d: float = 0.0
    theta: float = 0.0
    g: int = 0

    def __add__(self, other: "CostTerms") -> "CostTerms":
        return CostTerms(self.d + other.d, self.theta + other.theta, self.g + other.g)


@dataclass(frozen=True)
class Param:
    """One typed parameter of a skill.

    kind: "float" | "pose" (4 floats [x, y, z, yaw]) | "path" (list of poses) | "str" | "bool";
    group: "xi" (geometric) or "kappa" (gripper / contact); unit: for docs and `arbrain skills`.
    """

    name: str
    kind: str
    group: str
    unit: str = ""
    required: bool = True
    default: Any = None
    doc: str = ""
    low: float | None = None
    high: float | None = None


def _check_param(skill: str, p: Param, value: Any) -> None:
    where = f"{skill}.{p.group}.{p.name}"
    if p.kind == "float":
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            raise SkillParameterError(f"{where} must be a finite number ({p.unit}), got {value!r}")
        if p.low is not None and value < p.low or p.high is not None and value > p.high:
            raise SkillParameterError(f"{where}={value} is outside [{p.low}, {p.high}] {p.unit}")
    elif p.kind == "pose":
        arr = np.asarray(value, dtype=float) if _is_seq(value) else None
        if arr is None or arr.shape != (4,) or not np.all(np.isfinite(arr)):
            raise SkillParameterError(f"{where} must be [x, y, z, yaw] (m, rad), got {value!r}")
    elif p.kind == "path":
        if not _is_seq(value) or len(value) < 1:
            raise SkillParameterError(f"{where} must be a non-empty list of [x, y, z, yaw] poses")
        for i, pose in enumerate(value):
            _check_param(skill, replace(p, kind="pose", name=f"{p.name}[{i}]"), pose)
    elif p.kind == "str":
        if not isinstance(value, str):
            raise SkillParameterError(f"{where} must be a string, got {value!r}")
    elif p.kind == "bool":
        if not isinstance(value, bool):
            raise SkillParameterError(f"{where} must be true or false, got {value!r}")
    else:  # pragma: no cover - a programming error in a skill's declaration
        raise TypeError(f"unknown parameter kind {p.kind!r}")


def _is_seq(value: Any) -> bool:
    return isinstance(value, (list, tuple, np.ndarray))


class Skill(ABC):
    """Base class of an atomic action; subclasses are registered in `skills.registry`."""

    name: ClassVar[str]
    summary: ClassVar[str]
    params: ClassVar[tuple[Param, ...]] = ()
    #: Names of the verification predicates (in `skills.conditions`) this skill can emit.
    condition_names: ClassVar[tuple[str, ...]] = ()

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
                    raise SkillParameterError(f"{cls.name}: unknown parameter {group_name}.{key}")
        for p in cls.params:
            group = action.xi if p.group == "xi" else action.kappa
            if p.name in group:
                _check_param(cls.name, p, group[p.name])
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
        """The hand state this action ends in, from `start` (used for costs and chaining)."""

    @classmethod
    def gripper_operations(cls, action: AtomicAction) -> int:
        """g: number of gripper opening/closing operations (0 for arm motions)."""
        return 0

    @classmethod
    def path_length(cls, start: HandState, action: AtomicAction) -> float:
        """d: translational end-effector displacement (m); override for paths."""
        end = cls.predict(start, action)
        return float(np.linalg.norm(np.subtract(end.pose[:3], start.pose[:3])))

    @classmethod
    def cost_terms(cls, start: HandState, action: AtomicAction) -> CostTerms:
        """(d, theta, g) from the hand state the action starts in."""
        end = cls.predict(start, action)
        theta = abs(wrap_angle(end.pose[3] - start.pose[3]))
        return CostTerms(cls.path_length(start, action), theta, cls.gripper_operations(action))

    @classmethod
    def verification(cls, action: AtomicAction) -> list[Condition]:
        """The conditions nu that guard this action's outcome (defaults + action.verify)."""
        return list(action.verify)

    # ---- execution ----------------------------------------------------------------
    @classmethod
    @abstractmethod
    def behaviour(cls, action: AtomicAction, ctx: "SkillContext", name: str = "") -> "py_trees.behaviour.Behaviour":
        """A py_trees Behaviour executing `action` (validated first)."""


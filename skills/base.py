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
from dataclasses import dataclass, replace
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
        # Direct construction: planners call this ~10^4 times per plan, replace() is 5x slower.
        return HandState(tuple(float(v) for v in pose), self.gripper, self.holding)  # type: ignore[arg-type]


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

    kind: "float" | "pose" (4 floats [x, y, z, yaw]) | "point" (3 floats [x, y, z]) |
          "path" (list of poses) | "str" | "bool";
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
    choices: tuple[str, ...] = ()  # allowed values of a "str" parameter (empty: any)

    def describe(self) -> str:
        """One line for `arbrain skills`: name, type, unit, default and meaning."""
        unit = f" [{self.unit}]" if self.unit else ""
        bounds = f" in [{self.low}, {self.high}]" if self.low is not None or self.high is not None else ""
        choice = f" one of {'/'.join(self.choices)}" if self.choices else ""
        default = "required" if self.required else "optional" if self.default is None else f"default {self.default!r}"
        return f"{self.group}.{self.name}: {self.kind}{unit}{bounds}{choice}, {default} - {self.doc}"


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
    elif p.kind == "point":
        arr = np.asarray(value, dtype=float) if _is_seq(value) else None
        if arr is None or arr.shape != (3,) or not np.all(np.isfinite(arr)):
            raise SkillParameterError(f"{where} must be [x, y, z] (m), got {value!r}")
    elif p.kind == "path":
        if not _is_seq(value) or len(value) < 1:
            raise SkillParameterError(f"{where} must be a non-empty list of [x, y, z, yaw] poses")
        for i, pose in enumerate(value):
            _check_param(skill, replace(p, kind="pose", name=f"{p.name}[{i}]"), pose)
    elif p.kind == "str":
        if not isinstance(value, str):
            raise SkillParameterError(f"{where} must be a string, got {value!r}")
        if p.choices and value not in p.choices:
            raise SkillParameterError(f"{where}={value!r} must be one of {', '.join(p.choices)}")
    elif p.kind == "bool":
        if not isinstance(value, bool):
            raise SkillParameterError(f"{where} must be true or false, got {value!r}")
    else:  # pragma: no cover - a programming error in a skill's declaration
        raise TypeError(f"unknown parameter kind {p.kind!r}")


def _is_seq(value: Any) -> bool:
    return isinstance(value, (list, tuple, np.ndarray))


Pose = tuple[float, float, float, float]


def as_pose(value: Any) -> Pose:
    """[x, y, z, yaw] as a tuple of floats."""
    x, y, z, yaw = value
    return (float(x), float(y), float(z), float(yaw))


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
    #: Names of the verification predicates (in `skills.conditions`) this skill can emit.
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
    def behaviour(cls, action: AtomicAction, ctx: "SkillContext", name: str = "") -> "py_trees.behaviour.Behaviour":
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

"""The shared vocabulary of the brain (paper, Methodology).

Frames and units, everywhere unless a docstring says otherwise:
- every pose is a 4x4 homogeneous transform in the robot **base frame** (metres, radians);
- the base frame has z up and its origin on the table surface below the robot base;
- an end-effector pose is the pose of the grasp frame (between the fingertips), and the
  brain only commands top-down grasps: x, y, z and the yaw about the base z axis.

This module depends on numpy only, so every layer may import it.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

#: The colour of an object whose colour perception did not see (a block hidden in a tower):
#: its id is "unknown_block", tracking may match it to a previous object of any colour, and
#: grounding may take it for a colour named that nothing seen has.
UNKNOWN_COLOR = "unknown"
#: Brick states z of the paper (object-state descriptor), plus "unknown".
BRICK_STATES = ("flat", "side", "vertical", "stacked", "unknown")
#: Block states used by pick-and-place and the tabletop ("stacked": on a block or a brick).
BLOCK_STATES = ("on_table", "in_bowl", "stacked", "held", "unknown")
#: Relation kinds in R_t.
RELATION_KINDS = ("on", "in", "near", "supports")
#: Atomic action kinds rho of the shared library (the registry may add more).
CORE_ACTION_KINDS = ("move", "descend", "rotate", "close", "lift", "release")


@dataclass(frozen=True)
class RGBD:
    """One registered RGB-D frame.

    rgb: uint8 (H, W, 3); depth: float32 (H, W) metres along the optical axis (0 or NaN
    where invalid); K: 3x3 pinhole intrinsics (pixels); T_base_cam: 4x4 pose of the camera
    optical frame (x right, y down, z forward) in the base frame; stamp: seconds.
    """

    rgb: np.ndarray
    depth: np.ndarray
    K: np.ndarray
    T_base_cam: np.ndarray
    stamp: float = 0.0


@dataclass(frozen=True)
class RobotState:
    """Proprioception q_t: arm joints (rad), gripper opening (m, between the fingers),
    end-effector pose (4x4, base frame), measured contact force on the end effector
    (N, base frame) and time (s)."""

    q: np.ndarray
    gripper_width: float
    ee_pose: np.ndarray
    force: np.ndarray = field(default_factory=lambda: np.zeros(3))
    stamp: float = 0.0


@dataclass
class ObjectDescriptor:
    """d_j = (omega, M, T, b, z): identity, mask, pose, extent and inferred state.

    id: stable identity across steps (e.g. "red_block", "brick_3");
    concept: what it is ("block", "brick", "bowl", "eraser", "board", ...);
    mask: bool (H, W) in the frame it was seen in, or None for hand-built scenes;
    pose: 4x4 in the base frame, its origin at the object's centre;
    extent: (3,) full side lengths (m) along the pose's x, y, z axes;
    state: one of BRICK_STATES / BLOCK_STATES or task-specific;
    attrs: free attributes (e.g. {"color": "red"}); score: detection confidence in [0, 1].
    """

    id: str
    concept: str
    pose: np.ndarray
    extent: np.ndarray
    state: str = "unknown"
    mask: np.ndarray | None = None
    score: float = 1.0
    attrs: dict[str, Any] = field(default_factory=dict)

    @property
    def position(self) -> np.ndarray:
        """Centre in the base frame (m)."""
        return self.pose[:3, 3]


@dataclass(frozen=True)
class Relation:
    """One spatial relation of R_t, e.g. Relation("on", "brick_2", "brick_0")."""

    kind: str
    subject: str
    object: str


@dataclass
class SceneState:
    """S_t = (D_t, R_t, q_t) plus task regions.

    regions holds named task regions in the base frame, e.g. one per bowl keyed by its id
    ("bowl", "red_bowl", ...): {"center": (3,) rim centre, "radius": inner radius m},
    "pyramid_area": {"pose": 4x4, "size": (2,)},
    "board": {"pose": 4x4, "size": (2,), "residual": bool mask in board coordinates,
    "residual_area": fraction of the board in [0, 1]}.
    """

    objects: dict[str, ObjectDescriptor]
    relations: list[Relation] = field(default_factory=list)
    robot: RobotState | None = None
    regions: dict[str, dict[str, Any]] = field(default_factory=dict)
    stamp: float = 0.0

    def of_concept(self, concept: str) -> list[ObjectDescriptor]:
        """Objects of one concept, sorted by id for determinism."""
        return sorted((o for o in self.objects.values() if o.concept == concept), key=lambda o: o.id)

    def related(self, kind: str, subject: str | None = None, obj: str | None = None) -> list[Relation]:
        """Relations of a kind, optionally filtered by subject and/or object."""
        return [
            r
            for r in self.relations
            if r.kind == kind and (subject is None or r.subject == subject) and (obj is None or r.object == obj)
        ]


@dataclass(frozen=True)
class Condition:
    """A named, parameterised verification predicate nu (a guard in the tree)."""

    name: str
    args: dict[str, Any] = field(default_factory=dict)


@dataclass(frozen=True)
class Choice:
    """An open role of a goal, for selection to decide: one of `options` (object ids, or
    place labels); goals whose roles share a `var` take the same value there; roles in the
    same `distinct` group take pairwise different values."""

    options: tuple[str, ...]
    var: str = ""
    distinct: str = ""


@dataclass
class GroundedGoal:
    """g_k = (omega, tau, epsilon, v).

    target: the object moved or acted on (omega; "" when the choice is open); relation: the
    desired state or relation (tau): "in" (params {"region": container id}), "on" (params
    {"support": id}), "at" (params {"place": label, "point": [x, y]}, or a point relative
    to an object {"ref", "direction", "gap"}), "at_slot" (params {"slot": name, "pose":
    [x, y, z, yaw], "supports": [slot names]}), "clean" (params {"tool": id, "min_progress": f});
    tolerance: epsilon, named tolerances in metres / radians / fractions;
    verify: the verification condition v that decides the goal from a refreshed scene
    (None while a role is open: `grounding.bind_goal` fixes the roles and builds it);
    choices: the open roles (role -> Choice), e.g. {"object": Choice(("red_block",
    "blue_block"))}.
    """

    id: str
    target: str
    relation: str
    params: dict[str, Any] = field(default_factory=dict)
    tolerance: dict[str, float] = field(default_factory=dict)
    verify: Condition | None = None
    choices: dict[str, Choice] = field(default_factory=dict)


@dataclass
class GroundedTask:
    """G_t: the grounded goals of one command, with the task family that composes them."""

    command: str
    family: str  # "pick-place" | "pyramid" | "clean-board"
    goals: list[GroundedGoal]


@dataclass
class AtomicAction:
    """a = (rho, omega, xi, kappa, nu).

    kind: the skill name (rho); target: the object or region acted on (omega) or "";
    xi: geometric parameters (poses as [x, y, z, yaw] in the base frame, paths, distances);
    kappa: gripper / contact parameters (widths m, forces N, contact mode);
    verify: the verification conditions that guard its outcome.
    """

    kind: str
    target: str = ""
    xi: dict[str, Any] = field(default_factory=dict)
    kappa: dict[str, Any] = field(default_factory=dict)
    verify: list[Condition] = field(default_factory=list)
    goal: str = ""  # the grounded goal this action serves ("" when none)


@dataclass
class ActionSequence:
    """One candidate a^(i): its actions and, once costed, J (s) and its terms."""

    actions: list[AtomicAction]
    cost: float = float("nan")
    terms: dict[str, float] = field(default_factory=dict)  # summed d (m), theta (rad), g (count)
    label: str = ""  # how the candidate was built (assignment, ordering, strategy)
    rejected: str = ""  # feasibility rejection reason, "" when feasible
    bindings: dict[str, dict[str, str]] = field(default_factory=dict)  # goal id -> the open roles' chosen values


@dataclass
class ActionResult:
    """One executed action with its verification results chi."""

    kind: str
    target: str
    status: str  # "SUCCESS" | "FAILURE" | "INVALID"
    checks: dict[str, bool] = field(default_factory=dict)
    sim_time_s: float = 0.0  # simulated (robot clock) seconds the action took
    terms: dict[str, float] = field(default_factory=dict)  # its predicted d, theta, g
    message: str = ""
    xi: dict[str, Any] = field(default_factory=dict)  # its geometric parameters as it ran


@dataclass
class ExecutionRecord:
    """M_t: goals verified so far, actions run with their verification, replans."""

    verified_goals: list[str] = field(default_factory=list)
    actions: list[ActionResult] = field(default_factory=list)
    replans: int = 0
    failure_reason: str = ""
    bindings: dict[str, dict[str, str]] = field(default_factory=dict)  # verified goal -> its open roles' values
    #: S_0, the scene the command was first grounded in: what a command defined by where
    #: things were when it was given ("swap the red and blue blocks") is read against on
    #: every replan (grounding/interpreter.py, Interpreter._swap). None until the first plan.
    first_scene: SceneState | None = None

    def is_verified(self, goal_id: str) -> bool:
        return goal_id in self.verified_goals

    def mark_verified(self, goal_id: str) -> None:
        if goal_id not in self.verified_goals:
            self.verified_goals.append(goal_id)

    def unmark_verified(self, goal_id: str) -> None:
        """A verified goal undone since (e.g. a block knocked back out of the bowl)."""
        if goal_id in self.verified_goals:
            self.verified_goals.remove(goal_id)
        self.bindings.pop(goal_id, None)


@dataclass
class RunState:
    """What one run knows of itself, shared by the tree's nodes and read by the run-level
    guards: the latest scene S_t, the task G_t as first grounded (its goals define
    "complete") and as last grounded (unverified goals only), the record M_t, and the
    installed plan's bookkeeping: the scene it was made from, the objects its actions have
    acted on, and whether it failed (latched until a new plan is installed)."""

    record: ExecutionRecord = field(default_factory=ExecutionRecord)
    scene: SceneState | None = None
    task: GroundedTask | None = None
    active_task: GroundedTask | None = None
    planned_scene: SceneState | None = None
    touched: set[str] = field(default_factory=set)
    plan_failed: bool = False
    bindings: dict[str, dict[str, str]] = field(default_factory=dict)  # the installed plan's choices per goal

    def goal(self, goal_id: str) -> GroundedGoal | None:
        """A goal of the latest or the first grounding by id (None when unknown)."""
        for task in (self.active_task, self.task):
            for goal in task.goals if task else []:
                if goal.id == goal_id:
                    return goal
        return None

    def complete(self) -> bool:
        """Every goal of the task as first grounded is verified."""
        return self.task is not None and bool(self.task.goals) and all(
            self.record.is_verified(g.id) for g in self.task.goals)

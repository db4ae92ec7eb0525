"""Feasibility of candidate units: workspace bounds, IK reachability and approach collisions.

- workspace: every pose within a cylinder shell about the base axis (cheap, checked for
  every unit);
- reachability: an injected `reachable([x, y, z, yaw]) -> bool` (default none: workspace
  only; `ik_reachable(PandaKinematics(...))` uses the arm's IK), checked lazily on the plans
  selection is about to return, with results cached;
- collisions: the grasp point, the fingertips, the fingers (open, or shut where the
  skill says so: `Skill.fingers_shut`), the palm's underside and the bottom of what the
  hand holds are swept along each straight segment of a unit and tested against the
  other objects' boxes (shrunk by a few mm, so resting on a support is not a collision).
  Hitting a movable resource only means "after that one has been moved" (e.g. the lower
  brick of a stack); hitting anything else rejects the unit.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Callable, Sequence

import numpy as np

from bt_arbrain import skills
from bt_arbrain.catalog import NOT_GRASPABLE
from bt_arbrain.geometry import pose_from_xyzyaw
from bt_arbrain.hand import HAND_POINTS, SHUT_HAND_POINTS, HandState
from bt_arbrain.skills import CostTerms
from bt_arbrain.types import AtomicAction, ObjectDescriptor

if TYPE_CHECKING:  # pragma: no cover
    from bt_arbrain.control import PandaKinematics

Pose = Sequence[float]
Reachable = Callable[[Pose], bool]

FINGER_DEPTH = 0.01  # m: fingertips below the grasp frame

#: Farthest hand sample from the grasp frame (m), for the broad phase.
HAND_REACH = float(np.linalg.norm(HAND_POINTS, axis=1).max())
SHRINK = 0.003  # m: penetration tolerated before a contact counts as a collision
STEP = 0.01  # m between swept samples


def _fmt(pose: Pose) -> str:
    return "[" + ", ".join(f"{v:.3f}" for v in pose) + "]"


def pose_key(pose: Pose) -> tuple:
    """A pose rounded to 1 mm / 1 mrad, for caching."""
    return tuple(round(float(v), 3) for v in pose)


@dataclass(frozen=True)
class Workspace:
    """Where the grasp frame may go: radius from the base's z axis (m) and height (m)."""

    r_min: float = 0.25
    r_max: float = 0.82
    z_min: float = 0.0
    z_max: float = 0.8

    def violation(self, pose: Pose) -> str:
        """Why `pose` is outside the workspace, or ""."""
        r = math.hypot(pose[0], pose[1])
        if not self.r_min <= r <= self.r_max:
            return f"pose {_fmt(pose)} is {r:.2f} m from the base axis (workspace {self.r_min}-{self.r_max} m)"
        if not self.z_min <= pose[2] <= self.z_max:
            return f"pose {_fmt(pose)} height outside {self.z_min}-{self.z_max} m"
        return ""


def ik_reachable(kin: "PandaKinematics") -> Reachable:
    """A reachability test from the arm's IK (about 0.5 ms a pose before caching)."""
    return lambda pose: kin.ik(pose_from_xyzyaw(pose)) is not None


@dataclass
class Feasibility:
    """The feasibility filter; `reachable` None means workspace bounds only."""

    reachable: Reachable | None = None
    workspace: Workspace = field(default_factory=Workspace)
    _reach_cache: dict[tuple, bool] = field(default_factory=dict, repr=False)

    def outside_workspace(self, poses: Sequence[Pose]) -> str:
        """Why the first pose outside the workspace is, or ""."""
        return next((w for w in (self.workspace.violation(p) for p in poses) if w), "")

    def not_reachable(self, poses: Sequence[Pose]) -> dict[tuple, str]:
        """The poses the IK cannot reach (rounded pose -> reason)."""
        if self.reachable is None:
            return {}
        out = {}
        for pose in poses:
            key = pose_key(pose)
            if key not in self._reach_cache:
                self._reach_cache[key] = bool(self.reachable(pose))
            if not self._reach_cache[key]:
                out[key] = f"pose {_fmt(pose)} is not reachable (IK)"
        return out


@dataclass(frozen=True)
class Segment:
    """A straight hand motion from a to b (xyz, m) holding `holding` ("" for none), the
    hand turned to `yaw` (rad) at b, its fingers shut on nothing when `shut`."""

    a: tuple[float, float, float]
    b: tuple[float, float, float]
    holding: str
    yaw: float = 0.0
    shut: bool = False


@dataclass
class Trace:
    """A sequence walked from a hand state: its summed cost terms, every pose it passes
    through, its straight segments, the hand state it ends in and each action's
    (kind, terms), what a per-skill cost model prices."""

    terms: CostTerms
    poses: list[Pose]
    segments: list[Segment]
    end: HandState
    steps: list[tuple[str, CostTerms]] = field(default_factory=list)


def trace(start: HandState, actions: Sequence[AtomicAction]) -> Trace:
    """One pass over `actions` with Skill.cost_terms, waypoints and predict."""
    poses: list[Pose] = []
    segments: list[Segment] = []
    terms = CostTerms()
    steps: list[tuple[str, CostTerms]] = []
    state = start
    for a in actions:
        skill = skills.get(a.kind)
        step = skill.cost_terms(state, a)
        steps.append((a.kind, step))
        terms = terms + step
        prev = state.pose
        shut = skill.fingers_shut(state, a)
        for wp in skill.waypoints(state, a):
            poses.append(wp)
            if math.dist(prev[:3], wp[:3]) > 1e-6:
                segments.append(Segment(tuple(prev[:3]), tuple(wp[:3]), state.holding, float(wp[3]), shut))  # type: ignore[arg-type]
            prev = wp
        state = skill.predict(state, a)
    return Trace(terms, poses, segments, state, steps)


class Obstacles:
    """Oriented boxes of the objects a unit may hit, vectorised for point tests."""

    def __init__(self, objects: Sequence[ObjectDescriptor]) -> None:
        objs = [o for o in objects if o.concept not in NOT_GRASPABLE]
        self.ids = [o.id for o in objs]
        self.R = np.array([o.pose[:3, :3] for o in objs]).reshape(-1, 3, 3)
        self.c = np.array([o.pose[:3, 3] for o in objs]).reshape(-1, 3)
        self.half = np.array([np.asarray(o.extent) / 2.0 - SHRINK for o in objs]).reshape(-1, 3)
        self.radius = np.linalg.norm(self.half, axis=1)
        # How far below the grasp frame a held object reaches: half its height (centre grasp).
        self.depth = {o.id: float((np.abs(o.pose[:3, :3]) @ np.asarray(o.extent))[2] / 2.0) for o in objects}
        tops = [o.pose[2, 3] + float((np.abs(o.pose[:3, :3]) @ np.asarray(o.extent))[2] / 2.0) for o in objs]
        self.top = max(tops, default=-np.inf)
        self._cache: dict[Segment, frozenset[str]] = {}

    def hits(self, segments: Sequence[Segment]) -> frozenset[str]:
        """Ids of the boxes the swept hand (grasp point, fingertips, fingers, palm, held
        object's bottom) enters along any of the segments (each segment cached)."""
        for seg in segments:
            if seg not in self._cache:
                self._cache[seg] = self._segment_hits(seg)
        return frozenset().union(*(self._cache[seg] for seg in segments))

    def _segment_hits(self, segment: Segment) -> frozenset[str]:
        below = self.depth.get(segment.holding, FINGER_DEPTH) if segment.holding else FINGER_DEPTH
        if not self.ids or min(segment.a[2], segment.b[2]) - below > self.top:
            return frozenset()  # above everything (every transport at the safe height)
        a, b = np.asarray(segment.a), np.asarray(segment.b)
        # Broad phase: only boxes whose bounding sphere comes within the hand's reach of the segment.
        ab = b - a
        t = np.clip((self.c - a) @ ab / max(float(ab @ ab), 1e-12), 0.0, 1.0)
        gap = np.linalg.norm(self.c - (a + t[:, None] * ab), axis=1) - self.radius
        near = np.flatnonzero(gap < HAND_REACH + below)
        if near.size == 0:
            return frozenset()
        n = max(2, int(math.ceil(np.linalg.norm(ab) / STEP)) + 1)
        line = a + np.linspace(0.0, 1.0, n)[:, None] * ab
        c, s_ = math.cos(segment.yaw), math.sin(segment.yaw)
        turn = np.array([[c, s_, 0.0], [-s_, c, 0.0], [0.0, 0.0, 1.0]])
        hand = (SHUT_HAND_POINTS if segment.shut else HAND_POINTS) @ turn
        offsets = np.vstack([[[0.0, 0.0, 0.0], [0.0, 0.0, -min(FINGER_DEPTH, below)], [0.0, 0.0, -below]], hand])
        points = (line[:, None, :] + offsets[None]).reshape(-1, 3)
        points = points[points[:, 2] < self.top]
        local = (points[None] - self.c[near, None, :]) @ self.R[near]  # each near box's frame
        inside = np.all(np.abs(local) < self.half[near, None, :], axis=2).any(axis=1)
        return frozenset(self.ids[m] for m, hit in zip(near, inside) if hit)

"""The referee: ground-truth task progress and success, per the paper's task table.

| task | TP | success |
|---|---|---|
| pick-place | blocks in the bowl / required blocks | TP = 100 % |
| pyramid | bricks correctly placed / target bricks (6) | TP = 100 % and stable |
| clean board | 100 (1 - abs(D_T) / abs(D_0)) on the ink grid | TP > 80 % |

It reads the physics only; the brain never consults it. Units: m, rad, percent. The
goal-language referee (any conjunction of goals, every scene) is `goal_referee.py`.
"""
from __future__ import annotations

import math
from typing import Any, Sequence

import numpy as np
import pybullet as p

from bt_arbrain.geometry import yaw_distance, yaw_of

from . import truth
from .ink import InkBoard
from .places import places_json, workspace_json
from .robot import SimRobot
from .world import SimWorld

#: A brick is on its slot when its centre is within this distance (m) ...
SLOT_TOLERANCE = 0.01
#: ... its yaw within this angle (rad) of the row, modulo 180 deg, and it lies flat
#: (its thin axis within this angle of vertical).
SLOT_YAW_TOLERANCE = math.radians(15.0)
#: Stability: no brick may move more than this (m) over STABLE_SECONDS more of physics.
STABLE_MOTION = 0.005
STABLE_SECONDS = 2.0
#: Clean-board success threshold (percent, strict).
CLEAN_SUCCESS = 80.0


def on_slot(T: np.ndarray, slot: np.ndarray, row_yaw: float) -> bool:
    """Whether a brick at pose T lies correctly on a slot (4x4 pose): centre within
    SLOT_TOLERANCE, flat (thin axis within SLOT_YAW_TOLERANCE of vertical), yaw within
    SLOT_YAW_TOLERANCE of the row modulo 180 deg. Geometry only (not held, at rest apart)."""
    return bool(np.linalg.norm(T[:3, 3] - slot[:3, 3]) <= SLOT_TOLERANCE
                and abs(T[2, 2]) >= math.cos(SLOT_YAW_TOLERANCE)
                and yaw_distance(yaw_of(T), row_yaw, symmetry=2) <= SLOT_YAW_TOLERANCE)


def ink_progress(ink: InkBoard) -> float:
    """Percent of the initial ink gone: 100 (1 - |D_T within D_0| / |D_0|); 100 when the
    board started clean."""
    initial = int(ink.initial.sum())
    if initial == 0:
        return 100.0
    # Only ink that was there at the start counts (D_T within D_0).
    left = int((ink.cells & ink.initial).sum())
    return 100.0 * (1.0 - left / initial)


def arm_clear(world: SimWorld, ids: Sequence[str]) -> bool:
    """No part of the robot touches an object of `ids`: a structure the hand props up does
    not stand by itself."""
    if world.robot_uid is None:
        return True
    return not any(p.getContactPoints(bodyA=world.robot_uid, bodyB=world.uid(k), physicsClientId=world.cid)
                   for k in ids)


def stable(world: SimWorld, ids: Sequence[str]) -> bool:
    """The objects stand by themselves: the arm touches none of them, and none moves more
    than STABLE_MOTION over STABLE_SECONDS of further physics, simulated on a saved state
    (the world is left exactly as it was)."""
    if not arm_clear(world, ids):
        return False
    before = {k: world.pose(k)[:3, 3] for k in ids}
    after = world.positions_after(list(ids), STABLE_SECONDS)
    return all(np.linalg.norm(after[k] - before[k]) <= STABLE_MOTION for k in ids)


class Referee:
    """Common shape: progress() (percent), success(), report() (JSON-able dict)."""

    family = ""

    def __init__(self, world: SimWorld, robot: SimRobot, area: truth.PyramidArea | None = None,
                 ink: InkBoard | None = None) -> None:
        self.world = world
        self.robot = robot
        self.area = area
        self.ink = ink
        #: Where every object was when the scene was handed over (`mark_start`, called by
        #: make_scene); the goal referee compares the end with it.
        self.start: dict[str, truth.Placement] | None = None

    def mark_start(self) -> None:
        """Record the world as it is now as the trial's start."""
        self.start = truth.placements(self.world)

    def progress(self) -> float:
        raise NotImplementedError

    def success(self) -> bool:
        raise NotImplementedError

    def subgoals(self) -> dict[str, Any]:
        """Per-subgoal outcome (which block is in, which slot holds which brick, ...)."""
        return {}

    def _free_and_resting(self, obj_id: str) -> bool:
        # "Verified" placements count only once the object is released and at rest.
        return self.robot.held_body() != self.world.uid(obj_id) and self.world.is_resting(obj_id)

    def report(self) -> dict[str, Any]:
        """progress, success, subgoals, every object's final ground truth, the regions
        (every bowl by id), the named places and the workspace rectangle."""
        objects = {
            k: {"concept": v["concept"], "pose": v["pose"], "state": v["state"]}
            for k, v in truth.describe(self.world, self.robot).items()
        }
        return truth.jsonable({
            "family": self.family,
            "progress": self.progress(),
            "success": self.success(),
            "subgoals": self.subgoals(),
            "sticky_grasp": self.robot.sticky_grasp,
            "sim_time_s": self.world.time,
            "objects": objects,
            "regions": truth.regions(self.world, self.area, self.ink),
            "places": places_json(),
            "workspace": workspace_json(),
        })


class PickPlaceReferee(Referee):
    """TP = required blocks resting inside the bowl, not grasped / required blocks."""

    family = "pick-place"

    def __init__(self, world: SimWorld, robot: SimRobot) -> None:
        super().__init__(world, robot)
        self._required = self.blocks()

    def blocks(self) -> list[str]:
        """Every block id in the scene, sorted."""
        return sorted(o.id for o in self.world.objects.values() if o.concept == "block")

    @property
    def required(self) -> list[str]:
        """The blocks the task asks for (default: all)."""
        return list(self._required)

    @required.setter
    def required(self, ids: Sequence[str]) -> None:
        unknown = sorted(set(ids) - set(self.blocks()))
        if unknown or not ids:
            raise ValueError(f"required blocks must be a non-empty subset of {self.blocks()}, bad: {unknown}")
        self._required = sorted(ids)

    def subgoals(self) -> dict[str, bool]:
        return {b: truth.inside_bowl(self.world, b) and self._free_and_resting(b) for b in self._required}

    def progress(self) -> float:
        done = self.subgoals()
        return 100.0 * sum(done.values()) / len(done)

    def success(self) -> bool:
        return self.progress() == 100.0


class PyramidReferee(Referee):
    """TP = slots holding a correctly placed brick / 6; success adds a 2 s stability check."""

    family = "pyramid"

    def __init__(self, world: SimWorld, robot: SimRobot, area: truth.PyramidArea) -> None:
        super().__init__(world, robot, area=area)

    def bricks(self) -> list[str]:
        return sorted(o.id for o in self.world.objects.values() if o.concept == "brick")

    def subgoals(self) -> dict[str, str | None]:
        """Slot name -> the brick correctly placed on it, or None."""
        assert self.area is not None
        row_yaw = yaw_of(self.area.pose)
        poses = {b: self.world.pose(b) for b in self.bricks()}
        out: dict[str, str | None] = {}
        for slot, S in self.area.slots().items():
            out[slot] = next((b for b, T in poses.items() if on_slot(T, S, row_yaw) and self._free_and_resting(b)),
                             None)
        return out

    def progress(self) -> float:
        done = self.subgoals()
        return 100.0 * sum(v is not None for v in done.values()) / len(done)

    def stable(self) -> bool:
        """No brick moves more than STABLE_MOTION over STABLE_SECONDS of further physics
        (simulated on a saved state, so the world is left exactly as it was)."""
        return stable(self.world, self.bricks())

    def success(self) -> bool:
        return self.progress() == 100.0 and self.stable()


class CleanBoardReferee(Referee):
    """TP = 100 (1 - |D_T| / |D_0|) over the ink grid; success when TP > 80."""

    family = "clean-board"

    def __init__(self, world: SimWorld, robot: SimRobot, ink: InkBoard) -> None:
        super().__init__(world, robot, ink=ink)

    def subgoals(self) -> dict[str, int]:
        assert self.ink is not None
        return {"initial_cells": int(self.ink.initial.sum()), "inked_cells": int(self.ink.cells.sum())}

    def progress(self) -> float:
        assert self.ink is not None
        return ink_progress(self.ink)

    def success(self) -> bool:
        return self.progress() > CLEAN_SUCCESS

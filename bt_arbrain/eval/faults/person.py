"""What a person does to a trial: moves an object not yet handled, takes a placed one out of
its goal, knocks the pyramid's upper level off, takes the eraser away mid-wipe. Each acts
once, with the hand empty unless it takes from the hand, and puts what it moves down on a
free table spot (spots.free_spot)."""
from __future__ import annotations

from typing import Any

import numpy as np

from .base import Fault
from .spots import SPOT_CLEARANCE, free_spot, placed_objects, unplaced_objects

#: The eraser is taken once this many percentage points of ink have been wiped.
WIPED_BEFORE_TAKING = 15.0
#: A person reaches for what is built only with the robot's hand this far away (m, xy):
#: not into the hand's workspace while it is releasing there.
HAND_AWAY = 0.15


class MoveUnhandled(Fault):
    name = "human-disturbance"
    summary = ("once the first object is placed, another not-yet-handled object is moved to a free spot "
               f"(footprint >= {SPOT_CLEARANCE * 100:.0f} cm from everything), as in the paper's figure")

    def __init__(self, scene: Any, rng: Any) -> None:
        super().__init__(scene, rng)
        self._start_progress = scene.referee.progress()

    def tick(self) -> list[dict[str, Any]]:
        if self.scene.referee.progress() <= self._start_progress or self.held() is not None:
            return []
        candidates = unplaced_objects(self.scene)
        if not candidates:
            return []
        obj = candidates[int(self.rng.integers(len(candidates)))]
        xyzyaw = free_spot(self.scene, obj, self.rng)
        if xyzyaw is None:
            return []
        self.scene.faults.move_object(obj, xyzyaw)
        self.done = True
        return [{"fault": self.name, "t": round(self.now(), 3), "object": obj, "to": [round(v, 4) for v in xyzyaw]}]


def _hand_away(fault: Fault, objects: list[str]) -> bool:
    """Whether the robot's hand is at least HAND_AWAY (xy) from every one of the objects."""
    hand = fault.scene.robot.ee_pose()[:2, 3]
    truth = fault.scene.ground_truth()
    return all(float(np.linalg.norm(np.asarray(truth[o]["pose"])[:2, 3] - hand)) >= HAND_AWAY for o in objects)


def _move_to_table(fault: Fault, objects: list[str]) -> list[dict[str, Any]]:
    """Set each object down on a free table spot, one after another (each spot clear of the
    ones before); the records of the moves made."""
    records = []
    for obj in objects:
        xyzyaw = free_spot(fault.scene, obj, fault.rng, on_table=True)
        if xyzyaw is None:
            continue
        fault.scene.faults.move_object(obj, xyzyaw)
        records.append({"fault": fault.name, "t": round(fault.now(), 3), "object": obj,
                        "to": [round(v, 4) for v in xyzyaw]})
    return records


class TakeBack(Fault):
    """When one placement is still to go and the robot's hand has left what is built, take a
    placed object from its top (the highest level; seeded among equals) and set it down on
    the table."""

    name = "human-takes-back"
    summary = ("with one placement still to go, a placed object is taken out of its goal (a block out of the "
               "bowl, the top brick off the pyramid, the top of a stack) and set down on a free table spot")

    def tick(self) -> list[dict[str, Any]]:
        if self.held() is not None:
            return []
        placed, needed = placed_objects(self.scene)
        if needed < 2 or len(placed) != needed - 1:
            return []
        top = max(placed.values())
        candidates = sorted(o for o, level in placed.items() if level == top)
        if not _hand_away(self, candidates):
            return []
        obj = candidates[int(self.rng.integers(len(candidates)))]
        records = _move_to_table(self, [obj])
        self.done = bool(records)
        return records


class KnockUpperLevel(Fault):
    """Pyramid: once its second level is complete (the top still to go) and the robot's hand
    has left it, every brick above the bottom level is knocked off and set down on the table."""

    name = "human-knocks-pyramid"
    summary = ("pyramid: once the second level is complete, every brick above the bottom level is knocked off "
               "and set down on free table spots")

    def tick(self) -> list[dict[str, Any]]:
        if self.scene.family != "pyramid" or self.held() is not None:
            return []
        subgoals = self.scene.referee.subgoals()
        second = [b for slot, b in subgoals.items() if slot.startswith("L1_")]
        if not second or None in second or all(b is not None for b in subgoals.values()):
            return []
        placed, _ = placed_objects(self.scene)
        upper = sorted(o for o, level in placed.items() if level >= 1)
        if not _hand_away(self, upper):
            return []
        records = _move_to_table(self, upper)
        self.done = bool(records)
        return records


class TakeEraser(Fault):
    """Clean board: mid-wipe (WIPED_BEFORE_TAKING points of ink gone, the eraser in the
    hand), a person pulls the eraser from the gripper and puts it down off the board."""

    name = "human-moves-eraser"
    summary = (f"clean board: mid-wipe ({WIPED_BEFORE_TAKING:.0f} points of ink gone), the eraser is taken from the "
               "gripper and set down on a free table spot off the board")

    def __init__(self, scene: Any, rng: Any) -> None:
        super().__init__(scene, rng)
        self._start_progress = scene.referee.progress()

    def tick(self) -> list[dict[str, Any]]:
        if self.scene.family != "clean-board" or self.held() != "eraser":
            return []
        if self.scene.referee.progress() < self._start_progress + WIPED_BEFORE_TAKING:
            return []
        self.scene.faults.slip()  # the fingers let go as it is pulled
        records = _move_to_table(self, ["eraser"])
        self.done = bool(records)
        return records

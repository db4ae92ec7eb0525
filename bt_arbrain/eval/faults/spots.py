"""Where things are, from the simulator's ground truth and referee, for the faults a person
causes: what is still to handle, what is placed (and how high), and a free table spot."""
from __future__ import annotations

from typing import Any

import numpy as np

from ...geometry import footprint, footprint_gap, rot_z, yaw_of

#: Table area (m, base frame) a person puts an object down in: x range, y range.
SPOT_X = (0.38, 0.65)
SPOT_Y = (-0.25, 0.25)
#: Least gap (m) between a moved object's footprint and any other footprint or the task's
#: target area: a person puts it down where it is clear, not against the build.
SPOT_CLEARANCE = 0.04
SPOT_TRIES = 400


def unplaced_objects(scene: Any) -> list[str]:
    """Objects the task still has to handle (ground truth): blocks on the table, bricks not
    in any slot."""
    truth = scene.ground_truth()
    if scene.family == "pick-place":
        return sorted(k for k, v in truth.items() if v["concept"] == "block" and v["state"] == "on_table")
    if scene.family == "pyramid":
        slots = [np.asarray(T)[:3, 3] for T in scene.referee.area.slots().values()]
        return sorted(k for k, v in truth.items() if v["concept"] == "brick"
                      and min(np.linalg.norm(np.asarray(v["pose"])[:3, 3] - p) for p in slots) > 0.03)
    return []


def placed_objects(scene: Any) -> tuple[dict[str, int], int]:
    """({object id: level} of what the referee counts as placed now, how many placements the
    task needs). Level: the pyramid's level (0 at the bottom); elsewhere 1 for an object
    something placed rests on, else 0, so the highest level is what a person can lift off."""
    subgoals = scene.referee.subgoals()
    if scene.family == "pick-place":
        return {b: 0 for b, ok in subgoals.items() if ok}, len(subgoals)
    if scene.family == "pyramid":
        return ({b: int(slot[1:].split("_")[0]) for slot, b in subgoals.items() if b is not None}, len(subgoals))
    if scene.family == "tabletop":
        goals = subgoals.get("goals", [])
        met = [g for g in goals if g["met"] and isinstance(g["values"].get("object"), str)]
        supports = {g["values"].get("support") for g in met if g["relation"] == "on"}
        return {g["values"]["object"]: 0 if g["values"]["object"] in supports else 1 for g in met}, len(goals)
    return {}, 0


def free_spot(scene: Any, obj: str, rng: np.random.Generator, clearance: float = SPOT_CLEARANCE,
              on_table: bool = False) -> list[float] | None:
    """A seeded table spot (x, y, z, yaw) for `obj`, keeping how it rests, whose footprint
    is at least `clearance` (m) from every other object's footprint and from the pyramid
    area; z is the object's height now, or with `on_table` its resting height on the table
    (an object lifted out of a bowl or off a stack). None when SPOT_TRIES tries find none."""
    truth = scene.ground_truth()
    pose = np.asarray(truth[obj]["pose"])
    extent = np.asarray(truth[obj]["extent"])
    keep_out = [footprint(np.asarray(v["pose"]), v["extent"]) for k, v in truth.items()
                if k != obj and v["concept"] != "table"]
    area = scene.regions().get("pyramid_area")
    if area is not None:
        keep_out.append(footprint(np.asarray(area["pose"]), [*area["size"], 0.0]))
    z = float((np.abs(pose[:3, :3]) @ extent)[2] / 2.0) if on_table else float(pose[2, 3])
    for _ in range(SPOT_TRIES):
        x, y, yaw = rng.uniform(SPOT_X[0], SPOT_X[1]), rng.uniform(SPOT_Y[0], SPOT_Y[1]), rng.uniform(-np.pi, np.pi)
        moved = pose.copy()  # as SimWorld.set_xyzyaw will put it
        moved[:3, :3] = rot_z(yaw - yaw_of(pose)) @ pose[:3, :3]
        moved[:2, 3] = (x, y)
        outline = footprint(moved, extent)
        if all(footprint_gap(outline, other) >= clearance for other in keep_out):
            return [float(x), float(y), z, float(yaw)]
    return None

"""Simulator ground truth: object states and task regions, read from the physics.

Shared by the referee (which judges) and `Scene.ground_truth()` (benchmarks). Never
imported by the brain. Frames: base frame; units: m, rad.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from bt_arbrain.catalog import BOWL, BRICK, PYRAMID
from bt_arbrain.geometry import yaw_of

from .ink import InkBoard
from .robot import SimRobot
from .world import SimWorld

#: A flat brick whose centre is higher than this (m) rests on something: "stacked".
STACKED_Z = BRICK.size[2] + 0.005


@dataclass(frozen=True)
class PyramidArea:
    """The marked target area: pose (4x4, centre on the table, x along the row), size (m)."""

    pose: np.ndarray
    size: tuple[float, float]

    def slots(self) -> dict[str, np.ndarray]:
        """Slot centres (4x4 poses, brick long axis along the row): area pose ∘ slot offset."""
        out = {}
        for name, offset in PYRAMID.slot_offsets().items():
            T = self.pose.copy()
            T[:3, 3] = self.pose[:3, :3] @ offset + self.pose[:3, 3]
            out[name] = T
        return out


def brick_state(T: np.ndarray) -> str:
    """flat | side | vertical | stacked from a brick pose: which brick axis is vertical
    (x long: vertical; y width: side; z thickness: flat) and, if flat, its height."""
    axis = int(np.argmax(np.abs(T[2, :3])))
    if axis == 0:
        return "vertical"
    if axis == 1:
        return "side"
    return "stacked" if T[2, 3] > STACKED_Z else "flat"


def bowl_region(world: SimWorld) -> dict[str, Any]:
    """{"center": [x, y, z_rim], "radius": inner radius} of the scene's bowl."""
    T = world.pose("bowl")
    centre = T[:3, 3] + T[:3, 2] * (BOWL.wall_height / 2.0)
    return {"center": centre, "radius": BOWL.inner_radius}


def inside_bowl(world: SimWorld, obj_id: str) -> bool:
    """Geometric containment: centre within the inner radius horizontally and below the rim."""
    region = bowl_region(world)
    c = world.pose(obj_id)[:3, 3]
    return bool(np.hypot(*(c[:2] - region["center"][:2])) <= region["radius"] and c[2] < region["center"][2])


def object_state(world: SimWorld, robot: SimRobot, obj_id: str) -> str:
    """The state descriptor of one object (types.BRICK_STATES / BLOCK_STATES, "unknown" else)."""
    obj = world.objects[obj_id]
    if obj.concept == "brick":
        return brick_state(world.pose(obj_id))
    if obj.concept == "block":
        if robot.held_body() == obj.uid:
            return "held"
        return "in_bowl" if "bowl" in world.objects and inside_bowl(world, obj_id) else "on_table"
    return "unknown"


def describe(world: SimWorld, robot: SimRobot) -> dict[str, dict[str, Any]]:
    """Per object id: concept, pose (4x4), extent (m, own axes), state, color, attrs."""
    return {
        o.id: {"concept": o.concept, "pose": world.pose(o.id), "extent": o.extent.copy(),
               "state": object_state(world, robot, o.id), "color": o.color, **o.attrs}
        for o in world.objects.values()
    }


def regions(world: SimWorld, area: PyramidArea | None = None, ink: InkBoard | None = None) -> dict[str, dict]:
    """Task regions in the SceneState.regions format (docs/contracts.md), slots added."""
    out: dict[str, dict] = {}
    if "bowl" in world.objects:
        out["bowl"] = bowl_region(world)
    if area is not None:
        out["pyramid_area"] = {"pose": area.pose.copy(), "size": list(area.size),
                               "slots": {k: [*T[:3, 3], yaw_of(T)] for k, T in area.slots().items()}}
    if ink is not None:
        out["board"] = {"pose": ink.top_pose(), "size": list(ink.model.size[:2]), "residual": ink.cells.copy(),
                        "residual_area": ink.residual_area}
    return out


def jsonable(value: Any) -> Any:
    """numpy arrays and scalars (nested in dicts/lists) to plain lists and numbers."""
    if isinstance(value, dict):
        return {k: jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [jsonable(v) for v in value]
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    return value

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


#: Concepts with a round cross-section about their own z axis (their half extent along a
#: horizontal axis is their radius when upright).
ROUND = ("bowl", "cylinder")
#: An object "rests on" a surface when its bottom lies within this height (m) of it.
CONTACT_GAP = 0.01


@dataclass(frozen=True)
class BowlGeometry:
    """A bowl from ground truth (m, base frame): rim centre (x, y), the height of its
    floor's top face and of its rim, inner and outer radius."""

    center: np.ndarray
    floor_z: float
    rim_z: float
    inner_radius: float
    outer_radius: float


def bowl_ids(world: SimWorld) -> list[str]:
    """Every bowl of the scene, sorted by id (pick-place's white "bowl", tabletop's
    "red_bowl", "red_bowl_2", ...)."""
    return sorted(o.id for o in world.objects.values() if o.concept == "bowl")


def bowl_geometry(world: SimWorld, bowl_id: str = "bowl") -> BowlGeometry:
    """Where a bowl's floor and rim are now (a bowl's origin is its bounding-box centre)."""
    T = world.pose(bowl_id)
    up = T[:3, 2]
    rim = T[:3, 3] + up * (BOWL.wall_height / 2.0)
    floor = T[:3, 3] + up * (BOWL.floor_thickness - BOWL.wall_height / 2.0)
    return BowlGeometry(rim[:2].copy(), float(floor[2]), float(rim[2]), BOWL.inner_radius,
                        BOWL.inner_radius + BOWL.wall_thickness)


def within_bowl(bowl: BowlGeometry, point: np.ndarray) -> bool:
    """The goal referee's containment: a point (x, y, z) within the inner radius (xy) and
    above the floor (no upper bound: a block on a block in the bowl is in it too)."""
    return bool(np.hypot(*(point[:2] - bowl.center)) <= bowl.inner_radius and point[2] > bowl.floor_z)


def container_of(world: SimWorld, obj_id: str) -> str | None:
    """The bowl whose inside holds the object's centre (`within_bowl`), or None."""
    c = world.pose(obj_id)[:3, 3]
    return next((b for b in bowl_ids(world) if b != obj_id and within_bowl(bowl_geometry(world, b), c)), None)


def bowl_region(world: SimWorld, bowl_id: str = "bowl") -> dict[str, Any]:
    """{"center": [x, y, z_rim], "radius": inner radius} of one bowl."""
    T = world.pose(bowl_id)
    centre = T[:3, 3] + T[:3, 2] * (BOWL.wall_height / 2.0)
    return {"center": centre, "radius": BOWL.inner_radius}


def inside_bowl(world: SimWorld, obj_id: str, bowl_id: str = "bowl") -> bool:
    """Geometric containment (the pick-place criterion): centre within the inner radius
    horizontally and below the rim."""
    region = bowl_region(world, bowl_id)
    c = world.pose(obj_id)[:3, 3]
    return bool(np.hypot(*(c[:2] - region["center"][:2])) <= region["radius"] and c[2] < region["center"][2])


def half_extent(world: SimWorld, obj_id: str, axis: int) -> float:
    """How far (m) the object reaches from its centre along base axis `axis` (0 x, 1 y,
    2 z), from its pose and extent: a box's support function, a sphere's radius, and for
    round bodies (bowls, cylinders) their radius across and half height along their own z
    (an upright bowl reaches its outer radius along x and y)."""
    obj = world.objects[obj_id]
    R = world.pose(obj_id)[:3, :3]
    e = obj.extent / 2.0
    if obj.concept == "sphere":
        return float(e[0])
    if obj.concept in ROUND:
        a = abs(float(R[axis, 2]))
        return float(e[2] * a + e[0] * np.sqrt(max(0.0, 1.0 - a * a)))
    return float(np.abs(R[axis, :]) @ e)


def vertical_span(world: SimWorld, obj_id: str) -> tuple[float, float]:
    """(bottom, top) heights of the object (m)."""
    z = float(world.pose(obj_id)[2, 3])
    h = half_extent(world, obj_id, 2)
    return z - h, z + h


def support_top(world: SimWorld, obj_id: str) -> float:
    """Height (m) of the surface other objects rest on: a bowl's floor, else the top."""
    if world.objects[obj_id].concept == "bowl":
        return bowl_geometry(world, obj_id).floor_z
    return vertical_span(world, obj_id)[1]


def _covers(world: SimWorld, support: str, xy: np.ndarray) -> bool:
    """Whether a point (x, y) lies over the support: inside a bowl's inner radius, inside
    another object's axis-aligned footprint."""
    if world.objects[support].concept == "bowl":
        g = bowl_geometry(world, support)
        return bool(np.hypot(*(xy - g.center)) <= g.inner_radius)
    c = world.pose(support)[:2, 3]
    return all(abs(xy[a] - c[a]) <= half_extent(world, support, a) for a in (0, 1))


def resting_on(world: SimWorld, obj_id: str) -> str | None:
    """What the object stands on: the id of the object right below it (its centre over
    that object and its bottom within CONTACT_GAP of that object's support surface; the
    highest such), "table" (its bottom within CONTACT_GAP of z = 0), or None (in the air,
    held, leaning)."""
    c = world.pose(obj_id)[:3, 3]
    bottom = vertical_span(world, obj_id)[0]
    below = [(support_top(world, s), s) for s in world.objects
             if s != obj_id and abs(bottom - support_top(world, s)) <= CONTACT_GAP and _covers(world, s, c[:2])]
    if below:
        return max(below)[1]
    return "table" if abs(bottom) <= CONTACT_GAP else None


def object_state(world: SimWorld, robot: SimRobot, obj_id: str) -> str:
    """The state descriptor of one object (types.BRICK_STATES / BLOCK_STATES, "unknown" else);
    a block standing on another object (not a bowl) is "stacked"."""
    obj = world.objects[obj_id]
    if obj.concept == "brick":
        return brick_state(world.pose(obj_id))
    if obj.concept == "block":
        if robot.held_body() == obj.uid:
            return "held"
        if any(inside_bowl(world, obj_id, b) for b in bowl_ids(world)):
            return "in_bowl"
        support = resting_on(world, obj_id)
        return "stacked" if support not in (None, "table") else "on_table"
    return "unknown"


@dataclass(frozen=True)
class Placement:
    """Where an object is: its 4x4 pose, what it stands on (`resting_on`) and the bowl it
    is in (`container_of`)."""

    pose: np.ndarray
    support: str | None
    bowl: str | None


def placements(world: SimWorld) -> dict[str, Placement]:
    """Every object's Placement now (a snapshot: the start of a trial)."""
    return {k: Placement(world.pose(k), resting_on(world, k), container_of(world, k)) for k in world.objects}


def describe(world: SimWorld, robot: SimRobot) -> dict[str, dict[str, Any]]:
    """Per object id: concept, pose (4x4), extent (m, own axes), state, color, support
    (what it stands on: an object id, "table" or None; see `resting_on`), attrs."""
    return {
        o.id: {"concept": o.concept, "pose": world.pose(o.id), "extent": o.extent.copy(),
               "state": object_state(world, robot, o.id), "color": o.color,
               "support": resting_on(world, o.id), **o.attrs}
        for o in world.objects.values()
    }


def regions(world: SimWorld, area: PyramidArea | None = None, ink: InkBoard | None = None) -> dict[str, dict]:
    """Task regions in the SceneState.regions format (docs/contracts.md), slots added:
    every bowl by its id."""
    out: dict[str, dict] = {b: bowl_region(world, b) for b in bowl_ids(world)}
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

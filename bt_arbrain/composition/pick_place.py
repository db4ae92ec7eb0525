"""Pick-and-place composition: per block the nominal sequence of the paper,

    Move(above block, safe z) -> Descend(grasp z) -> Close(4 cm) -> Lift(safe z)
    -> Move(above a drop spot in the bowl) -> Descend(release z) -> Release,

where the first Move is the approach that selection adds between units. Options per block
are the 4 grasp yaws of a cube (90 deg symmetry); the k-th block placed goes to drop
spot k, so the order is the only coupling between blocks (Held-Karp in selection).
"""
from __future__ import annotations

import math
from typing import NamedTuple, Sequence

import numpy as np

from bt_arbrain import verification
from bt_arbrain.catalog import BLOCK, BOWL
from bt_arbrain.geometry import yaw_of
from bt_arbrain.hand import HandState, hand_state_of
from bt_arbrain.types import ExecutionRecord, GroundedGoal, GroundedTask, ObjectDescriptor, SceneState
from bt_arbrain.verification import in_region

from .common import (
    CompositionError,
    chain,
    closest_yaw,
    grasp_z,
    pick_body,
    place_body,
    release_opening,
    safe_height,
    symmetric_yaws,
)
from .problem import Option, Pickup, PlanProblem, Slot

DROP_MARGIN = 0.035  # m: drop spots' distance inside the bowl's inner radius
DROP_LIFT = 0.01  # m: a block is released this far above where it comes to rest
SPOTS_PER_LAYER = 5  # a ring of 4 and the centre, then the next layer up
#: m: a drop spot beside an object already lying in the bowl keeps this gap between the
#: two (and between two such spots, filled one after another): released 1 cm above the
#: floor, a block lands within a few mm of its spot.
FACE_GAP = 0.01
#: m: and the released block's corners keep this far inside the bowl's inner wall.
WALL_ROOM = 0.005


class DropSpot(NamedTuple):
    """A release point [x, y, z] (grasp frame, m) in a bowl, and the yaw (rad) the block
    must be released at there (None: any), its faces parallel to a neighbour's."""

    x: float
    y: float
    z: float
    yaw: float | None = None


def drop_spots(region: dict, n: int, occupied: Sequence[ObjectDescriptor]) -> list[DropSpot]:
    """n release points inside a bowl region, nearest to the robot first: a ring of 4 and
    the centre, then the same points a layer up; one block alone goes to the centre. With
    objects already lying in the bowl (`occupied`), the first layer's points are released
    at a set yaw, so that the block's square is known: each keeps FACE_GAP from every lying
    object and from the spots before it (they are filled one after another, separating
    axes) and WALL_ROOM inside the wall. Candidates, farthest from what lies there first:
    a ring of 8 and the centre, the block's faces radial or turned like a lying object, and
    beside each lying object the four points facing its faces, turned like it (two cubes
    face to face fit where two turned at random would meet corner to corner: a neighbour
    at the centre leaves no other room on the floor)."""
    c = np.asarray(region["center"], dtype=float)
    floor = c[2] - BOWL.wall_height + BOWL.floor_thickness
    ring = max(float(region["radius"]) - DROP_MARGIN, 0.0)
    toward_base = math.atan2(-c[1], -c[0])
    z0 = float(floor + BLOCK.size[2] * 0.5 + DROP_LIFT)

    def on_ring(k: int, of: int) -> np.ndarray:
        angle = toward_base + 2.0 * math.pi * k / of
        return c[:2] + ring * np.array([math.cos(angle), math.sin(angle)])

    planar = [on_ring(k, SPOTS_PER_LAYER - 1) for k in range(SPOTS_PER_LAYER - 1)] + [c[:2]]
    spots: list[DropSpot] = []
    if not occupied:
        # A lone block goes to the centre: farthest from the wall, so it can be picked out
        # again at any grasp yaw (off-centre, the open fingers of some yaws reach the wall).
        spots = [DropSpot(float(xy[0]), float(xy[1]), z0) for xy in ([c[:2]] if n == 1 else planar)]
    else:
        lying = [_Footprint(o.position[:2], yaw_of(o.pose), o.extent[:2]) for o in occupied]
        turns = [f.yaw for f in lying]
        points = [on_ring(k, 8) for k in (0, 2, 4, 6, 1, 3, 5, 7)] + [c[:2]]
        candidates = [(xy, yaw) for xy in points
                      for yaw in [math.atan2(*(xy - c[:2])[::-1]), *turns]]
        candidates += [(f.facing(k), f.yaw) for f in lying for k in range(4)]
        room = float(region["radius"]) - WALL_ROOM
        fits = [_Footprint(xy, yaw, BLOCK.size[:2]) for xy, yaw in candidates]
        fits = [f for f in fits if f.reach(c[:2]) <= room]
        # Farthest from what lies there first (to the cm), then nearest the centre (more
        # room for the fingers), then the candidates' order.
        clearance = [min(float(np.linalg.norm(f.xy - g.xy)) for g in lying) for f in fits]
        order = sorted(range(len(fits)), key=lambda i: (-round(clearance[i], 2),
                                                        round(float(np.linalg.norm(fits[i].xy - c[:2])), 2), i))
        placed = list(lying)
        for i in order:
            if all(fits[i].clear_of(f) for f in placed):
                placed.append(fits[i])
                spots.append(DropSpot(float(fits[i].xy[0]), float(fits[i].xy[1]), z0, fits[i].yaw))
    layer = 1
    while len(spots) < n:
        z = floor + BLOCK.size[2] * (layer + 0.5) + DROP_LIFT
        spots += [DropSpot(float(xy[0]), float(xy[1]), float(z)) for xy in planar]
        layer += 1
    return spots[:n]


class _Footprint:
    """A box's rectangle on the bowl floor: centre xy (m), yaw (rad), side lengths (m)."""

    def __init__(self, xy: np.ndarray, yaw: float, size: Sequence[float]) -> None:
        self.xy = np.asarray(xy, dtype=float)
        self.yaw = float(yaw)
        self.half = np.asarray(size[:2], dtype=float) / 2.0

    def facing(self, k: int) -> np.ndarray:
        """The centre of a block beside face k (0..3, counter-clockwise from the box's x
        axis), FACE_GAP between the faces."""
        a = self.yaw + k * math.pi / 2.0
        d = float(self.half[k % 2]) + BLOCK.size[0] / 2.0 + FACE_GAP
        return self.xy + d * np.array([math.cos(a), math.sin(a)])

    def reach(self, centre: np.ndarray) -> float:
        """How far (m) the rectangle reaches from a point (the bowl's axis)."""
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        return max(float(np.hypot(self.xy[0] + c * u - s * v - centre[0], self.xy[1] + s * u + c * v - centre[1]))
                   for u in (-self.half[0], self.half[0]) for v in (-self.half[1], self.half[1]))

    def _radius_along(self, axis: float) -> float:
        """Half the rectangle's extent projected on the direction `axis` (rad)."""
        d = self.yaw - axis
        return float(abs(self.half[0] * math.cos(d)) + abs(self.half[1] * math.sin(d)))

    def clear_of(self, other: "_Footprint") -> bool:
        """FACE_GAP between the two rectangles along one of their edge normals (separating
        axes: for two rectangles, one of these four separates them if anything does)."""
        d = self.xy - other.xy
        for axis in (self.yaw, self.yaw + math.pi / 2.0, other.yaw, other.yaw + math.pi / 2.0):
            apart = abs(d[0] * math.cos(axis) + d[1] * math.sin(axis))
            if apart - self._radius_along(axis) - other._radius_along(axis) >= FACE_GAP - 1e-9:
                return True
        return False


def grasp_axes(obj: ObjectDescriptor) -> tuple[float, float, int]:
    """(hand yaw, width across the fingers (m), symmetry order) of a top-down grasp across
    the narrower horizontal side of an upright object."""
    yaw = yaw_of(obj.pose)
    wx, wy = float(obj.extent[0]), float(obj.extent[1])
    if math.isclose(wx, wy, abs_tol=0.005):
        return yaw, wy, 4
    return (yaw, wy, 2) if wy < wx else (yaw + math.pi / 2, wx, 2)


def compose_pick_place(task: GroundedTask, scene: SceneState,
                       record: ExecutionRecord | None = None) -> list[PlanProblem]:
    """One plan problem: drop spots as a precedence chain, the goal blocks as resources."""
    start = hand_state_of(scene)
    open_goals = [g for g in task.goals if not _satisfied(g, scene)]
    if not open_goals:
        return [PlanProblem("pick-place", "nothing to move", start, [], {}, start.pose[2])]
    region_name = open_goals[0].params["region"]
    region = scene.regions[region_name]
    if any(g.params["region"] != region_name for g in open_goals):
        raise CompositionError("all blocks of one command go to one region")
    inside = [o for o in scene.objects.values() if o.concept != "bowl" and in_region(o.position, region)]
    targets = {g.target for g in open_goals}
    if start.holding and start.holding not in targets:
        raise CompositionError(f"the hand holds {start.holding}, which no goal places")
    held_height = max(float(np.max(scene.objects[g.target].extent)) for g in open_goals)
    safe_z = safe_height(scene.objects.values(), held_height, also=float(region["center"][2]))
    spots = drop_spots(region, len(open_goals), inside)
    slots = [Slot(f"spot_{k}", frozenset({f"spot_{k - 1}"}) if k else frozenset()) for k in range(len(spots))]
    options: dict[tuple[str, str], list[Option]] = {}
    orders = set()
    for goal in open_goals:
        obj = scene.objects[goal.target]
        order, pickups = block_pickups(obj, start, safe_z)
        orders.add(order)
        for k, spot in enumerate(spots):
            if start.holding and (k == 0) != (goal.target == start.holding):
                continue  # a block already in the hand is placed first, in spot 0
            opening = release_opening(grasp_axes(obj)[1])
            options[(slots[k].name, goal.target)] = [
                _option(slots[k].name, goal, obj.id, p, spot, region_name, safe_z, opening) for p in pickups]
    period = 2.0 * math.pi / min(orders)
    return [PlanProblem("pick-place", f"{len(open_goals)} blocks into the {region_name}", start, slots, options,
                        safe_z, period, obstacles=list(scene.objects.values()))]


def block_pickups(obj: ObjectDescriptor, start: HandState, safe_z: float,
                  bowl: dict | None = None) -> tuple[int, list[Pickup]]:
    """Symmetry order and the ways to pick the object up: one per symmetric grasp yaw (only
    those clear of the wall when it lies in `bowl`, see `clear_of_the_wall`), or just rising
    with it when the hand already holds it."""
    yaw, width, order = grasp_axes(obj)
    if obj.id == start.holding:
        entry = HandState((start.pose[0], start.pose[1], safe_z, start.pose[3]), "closed", obj.id)
        return order, [Pickup(f"{obj.id} (held)", entry, (), start.pose[3])]
    x, y, _ = (float(v) for v in obj.position)
    yaws = symmetric_yaws(yaw, order)
    if bowl is not None:
        yaws = clear_of_the_wall(yaws, obj, bowl)
    return order, [Pickup(f"{obj.id} yaw {math.degrees(g):.0f}", HandState((x, y, safe_z, g), "open", ""),
                          tuple(pick_body(obj.id, grasp_z(obj), width, safe_z)), g)
                   for g in yaws]


#: m: an object this close to its bowl's axis can be grasped at any yaw.
BOWL_CENTRED = 0.015


def bowl_around(obj: ObjectDescriptor, regions: dict[str, dict]) -> dict | None:
    """The bowl region the object lies in (None when it lies in none)."""
    return next((r for r in regions.values() if "radius" in r and in_region(obj.position, r)), None)


def clear_of_the_wall(yaws: list[float], obj: ObjectDescriptor, bowl: dict) -> list[float]:
    """Of the grasp yaws, those that close the fingers along the bowl's wall rather than
    towards it, for an object off the bowl's axis. The fingers close along the hand's y
    axis (yaw + 90 deg), so along the wall when the yaw points radially (mod 180 deg);
    pointing at the wall, the pre-shaped opening (object width + PREGRASP_MARGIN) reaches
    8.3 cm from the axis for a cube 5 cm off it, into a wall at 8.5 cm."""
    offset = np.asarray(obj.position[:2], dtype=float) - np.asarray(bowl["center"][:2], dtype=float)
    if float(np.linalg.norm(offset)) < BOWL_CENTRED:
        return yaws
    radial = math.atan2(offset[1], offset[0])
    along = [y for y in yaws if abs(math.remainder(y - radial, math.pi)) <= math.pi / 4 + 1e-9]
    return along or yaws


def _option(slot: str, goal: GroundedGoal, obj: str, pickup: Pickup, spot: DropSpot, region: str,
            safe_z: float, opening: float) -> Option:
    yaw = pickup.yaw if spot.yaw is None else closest_yaw(symmetric_yaws(spot.yaw, 4), pickup.yaw, spot[:2])
    place = place_body(obj, (spot[0], spot[1], safe_z, yaw), spot[2], goal.id, {"region": region},
                       [goal.verify] if goal.verify else [], opening=opening)
    body = pickup.actions + tuple(place)
    return Option(slot, obj, f"{pickup.label} -> {slot}", pickup.entry_state, body,
                  chain(pickup.entry_state, body), goal.id, pickup)


def _satisfied(goal: GroundedGoal, scene: SceneState) -> bool:
    """Already met (and not held): nothing to do for this goal. Judged by the goal's own
    verification condition where it has one (the check that will verify it, margins and
    all), so a block at a bowl's edge that the check would reject is placed again."""
    obj = scene.objects[goal.target]
    if obj.state == "held":
        return False
    if goal.verify is not None and scene.robot is not None:
        ok, _ = verification.evaluate(goal.verify, verification.ConditionContext(robot=scene.robot, scene=scene))
        return ok
    return in_region(obj.position, scene.regions[goal.params["region"]])

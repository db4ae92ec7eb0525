"""The goals' verification conditions v_k, decided on a refreshed scene: an object in a
region (in), on a support (on), at a place (at), a brick at its pyramid slot, the board
clean; and an object's state (tipped flat).
Units: m, rad; frames: the base frame."""
from __future__ import annotations

import math
from typing import Sequence

import numpy as np

from bt_arbrain.catalog import BOWL
from bt_arbrain.geometry import bottom_z, half_extent_along, top_z, yaw_distance, yaw_of
from bt_arbrain.places import DIRECTION_VECTORS, offset_point
from bt_arbrain.types import ObjectDescriptor

from .context import ConditionContext
from .observed import Result, in_region, seen
from .registry import predicate

FLAT_TILT = math.radians(20.0)  # a flat brick's thickness axis is within this of vertical


@predicate("object_tipped_flat", needs_scene=True)
def object_tipped_flat(ctx: ConditionContext, object: str) -> Result:
    """The refreshed scene shows the object lying flat (state "flat"; for state "unknown",
    its thickness axis within 20 deg of vertical)."""
    obj, why = seen(ctx, object)
    if obj is None:
        return False, why
    if obj.state == "flat" or obj.state == "unknown" and abs(float(obj.pose[2, 2])) >= math.cos(FLAT_TILT):
        return True, f"{object} lies flat"
    return False, f"{object} is {obj.state}, not flat"


YAW_SLOT_TOL = math.radians(15.0)


@predicate("in_region", needs_scene=True)
def in_region_goal(ctx: ConditionContext, object: str, region: str, margin: float = 0.0) -> Result:
    """The object rests (not held) with its centre inside the named region, at least
    `margin` (m) inside a disc's rim."""
    obj, why = seen(ctx, object)
    if obj is None:
        return False, why
    if obj.state == "held":
        return False, f"{object} is still held"
    spec = ctx.scene.regions.get(region)
    if spec is None:
        return False, f"region {region!r} not in the scene"
    if "radius" in spec:
        spec = {**spec, "radius": float(spec["radius"]) - margin}
    if not in_region(obj.position, spec):
        return False, f"{object} at {np.round(obj.position, 3).tolist()} is outside {region}"
    return True, f"{object} in {region}"


@predicate("at_slot", needs_scene=True)
def at_slot(
    ctx: ConditionContext, slot: str, pose: Sequence[float], object: str = "", pos_tol: float = 0.01,
    yaw_tol: float = YAW_SLOT_TOL,
) -> Result:
    """A brick (`object`, or any brick when "") lies flat - on the table or on bricks - with
    its centre within pos_tol (m) of the slot's [x, y, z] and its yaw within yaw_tol (rad,
    modulo the brick's 180 deg symmetry)."""
    if ctx.scene is None:
        return False, "no refreshed scene"
    bricks = [ctx.scene.objects[object]] if object in ctx.scene.objects else (
        [] if object else ctx.scene.of_concept("brick"))
    if not bricks:
        return False, f"{object or 'no brick'} not seen in the refreshed scene"
    target = np.asarray(pose[:3], dtype=float)
    best = min(bricks, key=lambda b: float(np.linalg.norm(b.position - target)))
    err = float(np.linalg.norm(best.position - target))
    dyaw = yaw_distance(yaw_of(best.pose), float(pose[3]), symmetry=2)
    if best.state not in ("flat", "stacked"):
        return False, f"{best.id} near {slot} is {best.state}, not lying flat"
    if err > pos_tol or dyaw > yaw_tol:
        return False, f"{best.id} is {err * 1000:.0f} mm / {math.degrees(dyaw):.0f} deg from {slot}"
    return True, f"{best.id} at {slot} ({err * 1000:.1f} mm, {math.degrees(dyaw):.1f} deg)"


@predicate("board_clean", needs_scene=True)
def board_clean(ctx: ConditionContext, region: str, min_progress: float, initial_residual_area: float) -> Result:
    """The refreshed residual ink covers at most (1 - min_progress) of what it covered when
    the task was grounded: progress = 1 - residual_area / initial_residual_area."""
    if ctx.scene is None:
        return False, "no refreshed scene"
    board = ctx.scene.regions.get(region)
    if board is None or "residual_area" not in board:
        return False, f"{region} not seen in the refreshed scene"
    if initial_residual_area <= 0:
        return True, "no ink to remove"
    progress = 1.0 - float(board["residual_area"]) / initial_residual_area
    ok = progress >= min_progress
    return ok, f"{100 * progress:.1f}% of the ink removed (need {100 * min_progress:.0f}%)"


#: A stacked object's bottom within this (m) of its support's top rests on it.
STACK_Z_TOL = 0.015


def _resting(ctx: ConditionContext, object: str) -> tuple[ObjectDescriptor | None, str]:
    """The object in the refreshed scene, not held (None and why not otherwise)."""
    obj, why = seen(ctx, object)
    if obj is not None and obj.state == "held":
        return None, f"{object} is still held"
    return obj, why


@predicate("on_support", needs_scene=True)
def on_support(ctx: ConditionContext, object: str, support: str, xy_tol: float = 0.02,
               z_tol: float = STACK_Z_TOL) -> Result:
    """The object rests on the support: its centre within xy_tol (m) of the support's
    centre and its bottom within z_tol (m) of the support's top (a bowl's floor)."""
    obj, why = _resting(ctx, object)
    if obj is None:
        return False, why
    assert ctx.scene is not None  # seen() found the object in it
    region = ctx.scene.regions.get(support)
    base = ctx.scene.objects.get(support)
    if region is not None and "radius" in region:
        centre = np.asarray(region["center"], dtype=float)
        top = float(centre[2]) - BOWL.wall_height + BOWL.floor_thickness
    elif base is not None:
        centre, top = base.position, top_z(base.pose, base.extent)
    else:
        return False, f"{support} not seen in the refreshed scene"
    off = float(np.linalg.norm(obj.position[:2] - centre[:2]))
    dz = bottom_z(obj.pose, obj.extent) - top
    if off > xy_tol:
        return False, f"{object} is {off * 100:.1f} cm from the centre of {support} (tolerance {xy_tol * 100:.0f} cm)"
    if abs(dz) > z_tol:
        where = "above" if dz > 0 else "below"
        return False, f"{object} is {abs(dz) * 100:.1f} cm {where} the top of {support}"
    return True, f"{object} on {support} ({off * 1000:.0f} mm off centre)"


@predicate("at_place", needs_scene=True)
def at_place(ctx: ConditionContext, object: str, point: Sequence[float] | None = None, ref: str = "",
             direction: str = "", gap: float = 0.0, tol: float = 0.03, place: str = "") -> Result:
    """The object rests on the table with its centre within tol (m, in xy) of `point`
    [x, y], or of the point `gap` (m) beyond `ref`'s edge in `direction` (left / right /
    above / below) where `ref` is now; `place` names it in messages. Resting on another
    object above the point is not being at it (its bottom more than STACK_Z_TOL up)."""
    obj, why = _resting(ctx, object)
    if obj is None:
        return False, why
    assert ctx.scene is not None
    bottom = bottom_z(obj.pose, obj.extent)
    if bottom > STACK_Z_TOL:
        return False, f"{object} is not on the table (its bottom is {bottom * 100:.1f} cm up)"
    if point is None:
        base = ctx.scene.objects.get(ref)
        if base is None or direction not in DIRECTION_VECTORS:
            return False, f"{ref or 'the reference'} not seen in the refreshed scene"
        half = half_extent_along(base.pose, base.extent, DIRECTION_VECTORS[direction])
        point = offset_point(base.position[:2], half, direction, gap)
    off = float(np.linalg.norm(obj.position[:2] - np.asarray(point[:2], dtype=float)))
    name = place or f"({point[0]:.3f}, {point[1]:.3f})"
    if off > tol:
        return False, f"{object} is {off * 100:.1f} cm from {name} (tolerance {tol * 100:.0f} cm)"
    return True, f"{object} at {name} ({off * 1000:.0f} mm)"

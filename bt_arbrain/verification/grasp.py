"""Predicates on the gripper and what it holds: closed on an object of the expected width,
still holding it after a lift, open, let go where it should be. Units: m; frames: base."""
from __future__ import annotations

from typing import Sequence

import numpy as np

from bt_arbrain.catalog import GRIPPER_MAX_WIDTH

from .arm import POS_TOL
from .context import ConditionContext
from .observed import Result, ee_xyz, in_region, seen, width_matches
from .registry import predicate

WIDTH_TOL = 0.008  # m: grasp width vs the object's expected width
FINGER_CLEARANCE = 0.004  # m: opening beyond the object's width that frees it


@predicate("object_held")
def object_held(ctx: ConditionContext, width: float, tol: float = WIDTH_TOL, object: str = "") -> Result:
    """The fingers stopped on an object: opening within tol (m) of its width (m), not fully closed."""
    ok, reason = width_matches(ctx, width, tol)
    return ok, (f"{object or 'object'} held: {reason}" if ok else reason)


@predicate("object_lifted", scene_when=("origin",))
def object_lifted(
    ctx: ConditionContext, z: float, width: float | None = None, tol: float = WIDTH_TOL, z_tol: float = 0.01,
    object: str = "", origin: Sequence[float] | None = None, moved: float = 0.02,
) -> Result:
    """Still held after rising: hand at height z (m, within z_tol), gripper width near width;
    with a refreshed scene and origin [x, y, z], the object is no longer within moved (m) of it."""
    ez = float(ee_xyz(ctx)[2])
    if ez < z - z_tol:
        return False, f"hand at z = {ez:.3f} m, below the lift height {z:.3f} m"
    ok, reason = width_matches(ctx, width, tol)
    if not ok:
        return False, f"object dropped: {reason}"
    if origin is not None and object and ctx.scene is not None:
        obj = ctx.scene.objects.get(object)
        # An unseen object is fine here: the hand occludes what it holds.
        if obj is not None and float(np.linalg.norm(obj.position[:3] - np.asarray(origin[:3]))) < moved:
            return False, f"{object} is still at its old place"
    return True, f"{object or 'object'} lifted to z = {ez:.3f} m ({reason})"


@predicate("gripper_open")
def gripper_open(ctx: ConditionContext, width: float = GRIPPER_MAX_WIDTH, tol: float = POS_TOL) -> Result:
    """The gripper opened to at least width - tol (m)."""
    w = ctx.robot.gripper_width
    if w < width - tol:
        return False, f"gripper at {w * 1000:.1f} mm, expected {width * 1000:.1f} mm"
    return True, f"gripper open ({w * 1000:.1f} mm)"


@predicate("object_released", scene_when=("region", "place"))
def object_released(
    ctx: ConditionContext, object: str = "", width: float | None = None, region: str = "",
    place: Sequence[float] | None = None, pos_tol: float = 0.02,
) -> Result:
    """The object is no longer held: fingers clear of its width (m) when given; with a
    refreshed scene, it is not "held" and lies in region (a SceneState region name) and/or
    within pos_tol (m) of place [x, y, z]."""
    if width is not None and ctx.robot.gripper_width < width + FINGER_CLEARANCE:
        return False, f"fingers at {ctx.robot.gripper_width * 1000:.1f} mm still grip the {width * 1000:.0f} mm object"
    if not (region or place is not None):
        return True, f"{object or 'object'} released (gripper checked)"
    obj, why = seen(ctx, object)
    if obj is None:
        return False, why
    if obj.state == "held":
        return False, f"{object} still held"
    if region:
        spec = ctx.scene.regions.get(region)
        if spec is None:
            return False, f"region {region!r} not in the scene"
        if not in_region(obj.position, spec):
            return False, f"{object} at {np.round(obj.position, 3).tolist()} is outside {region}"
    if place is not None:
        err = float(np.linalg.norm(obj.position - np.asarray(place[:3], dtype=float)))
        if err > pos_tol:
            return False, f"{object} is {err * 1000:.0f} mm from where it should be (tolerance {pos_tol * 1000:.0f} mm)"
    return True, f"{object} released in place"

"""Helpers shared by the predicates: where the hand is, whether an object is seen, whether
a point lies in a region. Units: m; frames: the base frame."""
from __future__ import annotations

from typing import Any, Mapping, Sequence

import numpy as np

from bt_arbrain.catalog import GRIPPER_FULLY_CLOSED
from bt_arbrain.types import ObjectDescriptor

from .context import ConditionContext

Result = tuple[bool, str]


def ee_xyz(ctx: ConditionContext) -> np.ndarray:
    return np.asarray(ctx.robot.ee_pose)[:3, 3]


def seen(ctx: ConditionContext, obj_id: str) -> tuple[ObjectDescriptor | None, str]:
    """The object in the refreshed scene, or None and why not."""
    if ctx.scene is None:
        return None, "no refreshed scene"
    obj = ctx.scene.objects.get(obj_id)
    return obj, "" if obj is not None else f"{obj_id} not seen in the refreshed scene"


def in_region(position: Sequence[float], region: Mapping[str, Any]) -> bool:
    """Whether a point's xy lies inside a SceneState region: a disc ({"center", "radius"})
    or an oriented rectangle ({"pose": 4x4, "size": [lx, ly]})."""
    p = np.asarray(position, dtype=float)
    if "radius" in region:
        return float(np.linalg.norm(p[:2] - np.asarray(region["center"], dtype=float)[:2])) <= region["radius"]
    T = np.asarray(region["pose"], dtype=float)
    local = T[:3, :3].T @ (p - T[:3, 3])
    return bool(np.all(np.abs(local[:2]) <= np.asarray(region["size"], dtype=float) / 2.0))


def width_matches(ctx: ConditionContext, width: float | None, tol: float) -> Result:
    """Fingers stopped on something: not fully closed and, when given, near `width`."""
    w = ctx.robot.gripper_width
    if w < GRIPPER_FULLY_CLOSED:
        return False, f"gripper fully closed ({w * 1000:.1f} mm): nothing between the fingers"
    if width is not None and abs(w - width) > tol:
        return False, f"gripper width {w * 1000:.1f} mm, expected {width * 1000:.1f} +- {tol * 1000:.0f} mm"
    return True, f"gripper width {w * 1000:.1f} mm"

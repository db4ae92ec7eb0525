"""Predicates on the arm's pose and contact: where the end effector is, whether a descent
reached its depth or touched something, whether the hand presses on a surface.
Units: m, rad, N; frames: the base frame."""
from __future__ import annotations

import math
from typing import Sequence

import numpy as np

from bt_arbrain.catalog import GRASP_YAW_PERIOD
from bt_arbrain.geometry import wrap_angle, yaw_of

from .context import ConditionContext
from .observed import Result, ee_xyz
from .registry import predicate

#: Default tolerances (m, rad).
POS_TOL = 0.005
YAW_TOL = 0.035  # 2 degrees


def grasp_yaw_error(target: float, measured: float) -> float:
    """|target - measured| (rad) up to the grasp's yaw symmetry, in [0, GRASP_YAW_PERIOD / 2]."""
    d = abs(wrap_angle(target - measured)) % GRASP_YAW_PERIOD
    return min(d, GRASP_YAW_PERIOD - d)


@predicate("ee_at_pose")
def ee_at_pose(
    ctx: ConditionContext, pose: Sequence[float], pos_tol: float = POS_TOL, yaw_tol: float = YAW_TOL,
    check_z: bool = True,
) -> Result:
    """End effector within pos_tol (m) and yaw_tol (rad) of pose [x, y, z, yaw]; check_z=False
    ignores height (contact motions, where the force sets it). The yaw is compared modulo
    the grasp's symmetry (GRASP_YAW_PERIOD): a motion may reach a yaw by its half-turn twin
    to keep the wrist off its limit (control.wrist)."""
    err = np.asarray(pose[:3], dtype=float) - ee_xyz(ctx)
    if not check_z:
        err[2] = 0.0
    dist = float(np.linalg.norm(err))
    dyaw = grasp_yaw_error(float(pose[3]), yaw_of(ctx.robot.ee_pose))
    if dist > pos_tol:
        return False, f"end effector {dist * 1000:.1f} mm from the target (tolerance {pos_tol * 1000:.1f} mm)"
    if dyaw > yaw_tol:
        return False, f"end-effector yaw off by {math.degrees(dyaw):.1f} deg (tolerance {math.degrees(yaw_tol):.1f})"
    return True, f"at pose ({dist * 1000:.1f} mm, {math.degrees(dyaw):.1f} deg)"


@predicate("ee_yaw_at")
def ee_yaw_at(ctx: ConditionContext, yaw: float, tol: float = YAW_TOL) -> Result:
    """End-effector yaw within tol (rad) of yaw (modulo the grasp's symmetry, as ee_at_pose)."""
    dyaw = grasp_yaw_error(float(yaw), yaw_of(ctx.robot.ee_pose))
    if dyaw > tol:
        return False, f"yaw off by {math.degrees(dyaw):.1f} deg (tolerance {math.degrees(tol):.1f})"
    return True, f"yaw within {math.degrees(dyaw):.1f} deg"


@predicate("depth_reached_or_contact")
def depth_reached_or_contact(
    ctx: ConditionContext, z: float, tol: float = POS_TOL, contact_force: float = 5.0
) -> Result:
    """The grasp frame reached height z (m, within tol) or the descent stopped on contact
    (reported by the action, or an upward force of at least contact_force N now)."""
    ez = float(ee_xyz(ctx)[2])
    if ez <= z + tol:
        return True, f"depth reached (z = {ez:.3f} m)"
    if ctx.outcome.get("contact") or float(ctx.robot.force[2]) >= contact_force:
        return True, f"stopped on contact at z = {ez:.3f} m"
    return False, f"hand at z = {ez:.3f} m, above the target {z:.3f} m and not in contact"


@predicate("landed_near")
def landed_near(ctx: ConditionContext, z: float, within: float = 0.01) -> Result:
    """The descent ended no more than `within` (m) above its target height z (m): a placed
    object stopped higher has landed on something else (a neighbour's end), and opening
    the hand there drops it askew."""
    ez = float(ee_xyz(ctx)[2])
    if ez <= z + within:
        return True, f"landed at z = {ez:.3f} m"
    return False, (f"blocked {1000 * (ez - z):.0f} mm above the landing height: what the hand holds "
                   f"rests on something")


@predicate("in_contact")
def in_contact(ctx: ConditionContext, min_force: float = 2.0) -> Result:
    """An upward contact force of at least min_force N on the end effector (e.g. wiping):
    the low-passed force a contact motion reports (outcome "contact_force"), else the force
    measured now."""
    fz = float(ctx.outcome.get("contact_force", ctx.robot.force[2]))
    if fz < min_force:
        return False, f"contact force {fz:.1f} N below {min_force:.1f} N"
    return True, f"in contact ({fz:.1f} N)"

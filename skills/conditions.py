"""Verification conditions nu: named, parameterised predicates over what the robot measures.

A predicate is `fn(ctx: ConditionContext, **args) -> (ok, reason)`. It reads only the
proprioception (`ctx.robot`), the latest *refreshed* scene (`ctx.scene`, or None when no
fresh perception was taken), the planner's hand state and what the action just run
reported (`ctx.outcome`). It never reads simulator ground truth. Predicates marked
`needs_scene` decide from object state: the executor refreshes perception before them.

Units: metres, radians, newtons; frames: the robot base frame.
"""
from __future__ import annotations

import inspect
import math
from dataclasses import dataclass, field
from typing import Any, Callable, Iterator, Mapping, Sequence

import numpy as np

from bt_arbrain.geometry import wrap_angle, yaw_distance, yaw_of
from bt_arbrain.types import Condition, GroundedTask, ObjectDescriptor, RobotState, SceneState

from .base import HandState

Result = tuple[bool, str]

#: Default tolerances (m, rad).
POS_TOL = 0.005
YAW_TOL = 0.035  # 2 degrees
WIDTH_TOL = 0.008  # grasp width vs the object's expected width
FULLY_CLOSED = 0.004  # below this opening the fingers closed on nothing
FINGER_CLEARANCE = 0.004  # opening beyond the object's width that frees it


@dataclass(frozen=True)
class ConditionContext:
    """What a verification predicate may look at.

    robot: proprioception now; scene: the latest refreshed SceneState or None;
    hand: the planner's hand state (what it believes is held); task: the grounded task;
    outcome: what the action just executed reported (e.g. {"contact": True} from Descend).
    """

    robot: RobotState
    scene: SceneState | None = None
    hand: HandState | None = None
    task: GroundedTask | None = None
    outcome: Mapping[str, Any] = field(default_factory=dict)


class UnknownConditionError(KeyError):
    """No predicate of that name is registered; the message lists the known ones."""

    def __str__(self) -> str:
        return str(self.args[0])


class ConditionArgumentError(ValueError):
    """A condition's arguments do not fit its predicate's signature."""


@dataclass(frozen=True)
class Predicate:
    """A registered verification predicate."""

    name: str
    fn: Callable[..., Result]
    needs_scene: bool = False
    #: Arguments whose presence makes the predicate decide from the scene too.
    scene_when: tuple[str, ...] = ()

    def wants_scene(self, args: Mapping[str, Any]) -> bool:
        """Whether evaluating with these args needs a refreshed scene."""
        return self.needs_scene or any(args.get(a) not in (None, "") for a in self.scene_when)

    @property
    def doc(self) -> str:
        """The docstring's first paragraph on one line."""
        return " ".join((self.fn.__doc__ or "").strip().split("\n\n")[0].split())

    def signature(self) -> str:
        """`name(arg, arg=default, ...)` and what it checks, for docs and `arbrain skills`."""
        params = list(inspect.signature(self.fn).parameters.values())[1:]  # drop ctx
        args = ", ".join(p.name if p.default is p.empty else f"{p.name}={p.default!r}" for p in params)
        scene = " [needs a refreshed scene]" if self.needs_scene else ""
        return f"{self.name}({args}){scene}\n        {self.doc}"

    def check_args(self, args: Mapping[str, Any]) -> None:
        """Raise ConditionArgumentError unless `args` bind to the predicate (no motion needed)."""
        try:
            inspect.signature(self.fn).bind(None, **args)
        except TypeError as exc:
            raise ConditionArgumentError(f"condition {self.name}: {exc}") from None

    def __call__(self, ctx: ConditionContext, **args: Any) -> Result:
        self.check_args(args)
        return self.fn(ctx, **args)


_PREDICATES: dict[str, Predicate] = {}


def predicate(
    name: str, needs_scene: bool = False, scene_when: tuple[str, ...] = ()
) -> Callable[[Callable[..., Result]], Callable[..., Result]]:
    """Register `fn(ctx, **args) -> (ok, reason)` under `name`; needs_scene / scene_when say
    when it decides from object state (always / when one of those args is given)."""

    def deco(fn: Callable[..., Result]) -> Callable[..., Result]:
        if name in _PREDICATES and _PREDICATES[name].fn is not fn:
            raise ValueError(f"a condition named {name!r} is already registered")
        _PREDICATES[name] = Predicate(name, fn, needs_scene, scene_when)
        return fn

    return deco


def get(name: str) -> Predicate:
    """The predicate registered under `name`."""
    try:
        return _PREDICATES[name]
    except KeyError:
        known = ", ".join(_PREDICATES)
        raise UnknownConditionError(f"unknown condition {name!r}; known conditions: {known}") from None


def all_predicates() -> Iterator[Predicate]:
    return iter(list(_PREDICATES.values()))


def evaluate(condition: Condition, ctx: ConditionContext) -> Result:
    """Evaluate one Condition(name, args) in `ctx`."""
    return get(condition.name)(ctx, **condition.args)


def needs_scene(condition: Condition) -> bool:
    """Whether the condition decides from object state (refresh perception first)."""
    return get(condition.name).wants_scene(condition.args)


# ---- helpers -------------------------------------------------------------------------
def _ee_xyz(ctx: ConditionContext) -> np.ndarray:
    return np.asarray(ctx.robot.ee_pose)[:3, 3]


def _seen(ctx: ConditionContext, obj_id: str) -> tuple[ObjectDescriptor | None, str]:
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


def _width_matches(ctx: ConditionContext, width: float | None, tol: float) -> Result:
    """Fingers stopped on something: not fully closed and, when given, near `width`."""
    w = ctx.robot.gripper_width
    if w < FULLY_CLOSED:
        return False, f"gripper fully closed ({w * 1000:.1f} mm): nothing between the fingers"
    if width is not None and abs(w - width) > tol:
        return False, f"gripper width {w * 1000:.1f} mm, expected {width * 1000:.1f} +- {tol * 1000:.0f} mm"
    return True, f"gripper width {w * 1000:.1f} mm"


# ---- arm pose ------------------------------------------------------------------------
@predicate("ee_at_pose")
def ee_at_pose(
    ctx: ConditionContext, pose: Sequence[float], pos_tol: float = POS_TOL, yaw_tol: float = YAW_TOL,
    check_z: bool = True,
) -> Result:
    """End effector within pos_tol (m) and yaw_tol (rad) of pose [x, y, z, yaw]; check_z=False
    ignores height (contact motions, where the force sets it)."""
    err = np.asarray(pose[:3], dtype=float) - _ee_xyz(ctx)
    if not check_z:
        err[2] = 0.0
    dist = float(np.linalg.norm(err))
    dyaw = abs(wrap_angle(float(pose[3]) - yaw_of(ctx.robot.ee_pose)))
    if dist > pos_tol:
        return False, f"end effector {dist * 1000:.1f} mm from the target (tolerance {pos_tol * 1000:.1f} mm)"
    if dyaw > yaw_tol:
        return False, f"end-effector yaw off by {math.degrees(dyaw):.1f} deg (tolerance {math.degrees(yaw_tol):.1f})"
    return True, f"at pose ({dist * 1000:.1f} mm, {math.degrees(dyaw):.1f} deg)"


@predicate("ee_yaw_at")
def ee_yaw_at(ctx: ConditionContext, yaw: float, tol: float = YAW_TOL) -> Result:
    """End-effector yaw within tol (rad) of yaw."""
    dyaw = abs(wrap_angle(float(yaw) - yaw_of(ctx.robot.ee_pose)))
    if dyaw > tol:
        return False, f"yaw off by {math.degrees(dyaw):.1f} deg (tolerance {math.degrees(tol):.1f})"
    return True, f"yaw within {math.degrees(dyaw):.1f} deg"


@predicate("depth_reached_or_contact")
def depth_reached_or_contact(
    ctx: ConditionContext, z: float, tol: float = POS_TOL, contact_force: float = 5.0
) -> Result:
    """The grasp frame reached height z (m, within tol) or the descent stopped on contact
    (reported by the action, or an upward force of at least contact_force N now)."""
    ez = float(_ee_xyz(ctx)[2])
    if ez <= z + tol:
        return True, f"depth reached (z = {ez:.3f} m)"
    if ctx.outcome.get("contact") or float(ctx.robot.force[2]) >= contact_force:
        return True, f"stopped on contact at z = {ez:.3f} m"
    return False, f"hand at z = {ez:.3f} m, above the target {z:.3f} m and not in contact"


@predicate("in_contact")
def in_contact(ctx: ConditionContext, min_force: float = 2.0) -> Result:
    """An upward contact force of at least min_force N on the end effector (e.g. wiping)."""
    fz = float(ctx.robot.force[2])
    if fz < min_force:
        return False, f"contact force {fz:.1f} N below {min_force:.1f} N"
    return True, f"in contact ({fz:.1f} N)"


# ---- gripper and held object -----------------------------------------------------------
@predicate("object_held")
def object_held(ctx: ConditionContext, width: float, tol: float = WIDTH_TOL, object: str = "") -> Result:
    """The fingers stopped on an object: opening within tol (m) of its width (m), not fully closed."""
    ok, reason = _width_matches(ctx, width, tol)
    return ok, (f"{object or 'object'} held: {reason}" if ok else reason)


@predicate("object_lifted", scene_when=("origin",))
def object_lifted(
    ctx: ConditionContext, z: float, width: float | None = None, tol: float = WIDTH_TOL, z_tol: float = 0.01,
    object: str = "", origin: Sequence[float] | None = None, moved: float = 0.02,
) -> Result:
    """Still held after rising: hand at height z (m, within z_tol), gripper width near width;
    with a refreshed scene and origin [x, y, z], the object is no longer within moved (m) of it."""
    ez = float(_ee_xyz(ctx)[2])
    if ez < z - z_tol:
        return False, f"hand at z = {ez:.3f} m, below the lift height {z:.3f} m"
    ok, reason = _width_matches(ctx, width, tol)
    if not ok:
        return False, f"object dropped: {reason}"
    if origin is not None and object and ctx.scene is not None:
        obj = ctx.scene.objects.get(object)
        # An unseen object is fine here: the hand occludes what it holds.
        if obj is not None and float(np.linalg.norm(obj.position[:3] - np.asarray(origin[:3]))) < moved:
            return False, f"{object} is still at its old place"
    return True, f"{object or 'object'} lifted to z = {ez:.3f} m ({reason})"


@predicate("gripper_open")
def gripper_open(ctx: ConditionContext, width: float = 0.08, tol: float = POS_TOL) -> Result:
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
    obj, why = _seen(ctx, object)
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


# ---- object state --------------------------------------------------------------------
FLAT_TILT = math.radians(20.0)  # a flat brick's thickness axis is within this of vertical


@predicate("object_tipped_flat", needs_scene=True)
def object_tipped_flat(ctx: ConditionContext, object: str) -> Result:
    """The refreshed scene shows the object lying flat (state "flat"; for state "unknown",
    its thickness axis within 20 deg of vertical)."""
    obj, why = _seen(ctx, object)
    if obj is None:
        return False, why
    if obj.state == "flat" or obj.state == "unknown" and abs(float(obj.pose[2, 2])) >= math.cos(FLAT_TILT):
        return True, f"{object} lies flat"
    return False, f"{object} is {obj.state}, not flat"


# ---- grounded goals (v_k of the paper, decided on a refreshed scene) ------------------------
YAW_SLOT_TOL = math.radians(15.0)


@predicate("in_region", needs_scene=True)
def in_region_goal(ctx: ConditionContext, object: str, region: str, margin: float = 0.0) -> Result:
    """The object rests (not held) with its centre inside the named region, at least
    `margin` (m) inside a disc's rim."""
    obj, why = _seen(ctx, object)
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

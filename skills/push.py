"""Push (a new atomic action): sweep the closed gripper along a horizontal path, e.g. to
tip a vertical or side-oriented brick flat before grasping it. Two ways:

- shove (no press_force): at a set height against the brick's face. A vertical brick tips
  flat with the grasp frame at 6.5 cm; a side brick often slides instead (docs/skills.md);
- press (kappa press_force): the path runs on the brick's top face in the controller's
  contact mode, regulating that normal force, so friction rolls the brick over its far
  edge while the press keeps its base from sliding.

The composer positions the hand at path[0] first (Move + Descend); Push closes the
gripper if it is open, then follows the path.
"""
from __future__ import annotations

from dataclasses import replace
from typing import ClassVar

import py_trees

from bt_arbrain.hand import HandState, Pose, as_pose
from bt_arbrain.params import Param
from bt_arbrain.types import AtomicAction, Condition

from .base import Skill, SkillParameterError
from .context import SkillContext
from .execution import ArmMotion, GripperMotion, MotionSpec, Steps
from .registry import register

#: Push heights (grasp frame z, m) that tipped a brick flat in the measurements.
TIP_HEIGHT = {"vertical": 0.065, "side": 0.0425}
MIN_HEIGHT = 0.02  # m: lower and the fingertips scrape the table
LEVEL_TOL = 0.002  # m: a push path is horizontal
#: Impacts on the pushed object spike the contact force far above a free motion's bound.
PUSH_MAX_FORCE = 200.0


@register
class Push(Skill):
    name: ClassVar[str] = "push"
    summary: ClassVar[str] = "sweep the closed gripper along a horizontal path (tips a standing brick flat)"
    params: ClassVar[tuple[Param, ...]] = (
        Param("path", "path", "xi", "m, rad",
              doc="waypoints [[x, y, z, yaw], ...] at one height; the hand starts at path[0]"),
        Param("speed", "float", "xi", "m/s", required=False, default=0.1, low=0.005, high=0.3,
              doc="push speed (a shove at 0.05 m/s slides a side brick instead of tipping it)"),
        Param("press_force", "float", "kappa", "N", required=False, default=None, low=1.0, high=30.0,
              doc="follow the path pressing down on the object's top with this normal force"),
    )
    condition_names: ClassVar[tuple[str, ...]] = ("object_tipped_flat",)
    cost_doc: ClassVar[str] = "d = path length (m), theta = summed |yaw changes| (rad), g = 1 if the gripper was open"

    @classmethod
    def check(cls, action: AtomicAction) -> None:
        heights = [float(p[2]) for p in action.xi["path"]]
        if max(heights) - min(heights) > LEVEL_TOL:
            raise SkillParameterError(f"push: xi.path must be horizontal (heights {heights} m)")
        if min(heights) < MIN_HEIGHT:
            raise SkillParameterError(f"push: height {min(heights)} m is below {MIN_HEIGHT} m (fingers hit the table)")

    @classmethod
    def waypoints(cls, start: HandState, action: AtomicAction) -> list[Pose]:
        return [as_pose(p) for p in action.xi["path"]]

    @classmethod
    def predict(cls, start: HandState, action: AtomicAction) -> HandState:
        return replace(start.moved_to(cls.waypoints(start, action)[-1]), gripper="closed")

    @classmethod
    def fingers_shut(cls, start: HandState, action: AtomicAction) -> bool:
        return not start.holding  # it closes the gripper before following the path

    @classmethod
    def gripper_operations(cls, start: HandState, action: AtomicAction) -> int:
        return 1 if start.gripper == "open" else 0

    @classmethod
    def default_conditions(cls, action: AtomicAction) -> list[Condition]:
        return [Condition("object_tipped_flat", {"object": action.target})] if action.target else []

    @classmethod
    def behaviour(cls, action: AtomicAction, ctx: SkillContext, name: str = "") -> py_trees.behaviour.Behaviour:

        cls.validate(action)
        return Steps(name or f"Push {action.target}".strip(), [
            GripperMotion("close fingers", cls, action, ctx, lambda robot: robot.gripper_grasp(0.0, 40.0)),
            ArmMotion("sweep", cls, action, ctx,
                      MotionSpec(speed=float(cls.param(action, "speed")), max_force=PUSH_MAX_FORCE,
                                 contact_force=cls.param(action, "press_force"))),
        ])

"""Move: drive the end effector to a target pose or along a path (free or in contact).

MoveAbove / MoveToTarget of the paper are parameterised Moves; wiping is a Move with
kappa mode="contact", which keeps a normal force on the surface while following the path.
"""
from __future__ import annotations

from typing import ClassVar

import py_trees

from bt_arbrain.hand import HandState, Pose, as_pose
from bt_arbrain.params import Param
from bt_arbrain.types import AtomicAction, Condition

from .base import Skill, SkillParameterError
from .context import SkillContext
from .execution import ArmMotion, MotionSpec
from .registry import register


@register
class Move(Skill):
    name: ClassVar[str] = "move"
    summary: ClassVar[str] = "move the end effector to a pose or along a path (free or in contact)"
    params: ClassVar[tuple[Param, ...]] = (
        Param("pose", "pose", "xi", "m, rad", required=False,
              doc="target [x, y, z, yaw] of the grasp frame, base frame"),
        Param("path", "path", "xi", "m, rad", required=False, doc="waypoints [[x, y, z, yaw], ...] followed in order"),
        Param("speed", "float", "xi", "m/s", required=False, default=None, low=0.005, high=1.0,
              doc="peak translational speed (controller default when omitted)"),
        Param("mode", "str", "kappa", required=False, default="free", choices=("free", "contact"),
              doc="contact: regulate the normal force on the surface (wiping)"),
        Param("force", "float", "kappa", "N", required=False, default=10.0, low=0.5, high=60.0,
              doc="desired normal force in contact mode"),
    )
    condition_names: ClassVar[tuple[str, ...]] = ("ee_at_pose", "in_contact")
    cost_doc: ClassVar[str] = "d = path length (m), theta = summed |yaw changes| (rad), g = 0"

    @classmethod
    def check(cls, action: AtomicAction) -> None:
        if ("pose" in action.xi) == ("path" in action.xi):
            raise SkillParameterError("move: give exactly one of xi.pose or xi.path")
        if "force" in action.kappa and cls.param(action, "mode") != "contact":
            raise SkillParameterError("move: kappa.force only applies with kappa.mode='contact'")

    @classmethod
    def targets(cls, action: AtomicAction) -> list[Pose]:
        """The waypoints of the action, whether given as one pose or a path."""
        if "pose" in action.xi:
            return [as_pose(action.xi["pose"])]
        return [as_pose(p) for p in action.xi["path"]]

    @classmethod
    def waypoints(cls, start: HandState, action: AtomicAction) -> list[Pose]:
        return cls.targets(action)

    @classmethod
    def predict(cls, start: HandState, action: AtomicAction) -> HandState:
        return start.moved_to(cls.targets(action)[-1])

    @classmethod
    def default_conditions(cls, action: AtomicAction) -> list[Condition]:
        end = list(cls.targets(action)[-1])
        if cls.param(action, "mode") == "contact":
            # In contact the force, not the target, sets the height; what matters is the
            # hand ended where the path ends and is still pressing on the surface.
            force = float(cls.param(action, "force"))
            return [Condition("ee_at_pose", {"pose": end, "check_z": False}),
                    Condition("in_contact", {"min_force": 0.25 * force})]
        return [Condition("ee_at_pose", {"pose": end})]

    @classmethod
    def behaviour(cls, action: AtomicAction, ctx: SkillContext, name: str = "") -> py_trees.behaviour.Behaviour:

        cls.validate(action)
        contact = float(cls.param(action, "force")) if cls.param(action, "mode") == "contact" else None
        spec = MotionSpec(speed=cls.param(action, "speed"), contact_force=contact)
        return ArmMotion(name or f"Move {action.target}".strip(), cls, action, ctx, spec)

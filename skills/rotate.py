"""Rotate: turn the end effector in place about the vertical axis to an absolute yaw."""
from __future__ import annotations

from typing import ClassVar

import py_trees

from bt_arbrain.hand import HandState
from bt_arbrain.params import Param
from bt_arbrain.types import AtomicAction, Condition

from .base import Skill
from .context import SkillContext
from .execution import ArmMotion, MotionSpec
from .registry import register


@register
class Rotate(Skill):
    name: ClassVar[str] = "rotate"
    summary: ClassVar[str] = "turn the grasp frame in place to an absolute yaw (carrying what it holds)"
    params: ClassVar[tuple[Param, ...]] = (
        Param("yaw", "float", "xi", "rad", low=-6.3, high=6.3, doc="absolute yaw of the grasp frame, base frame"),
        Param("speed", "float", "xi", "rad/s", required=False, default=None, low=0.05, high=3.0,
              doc="peak yaw rate (controller default when omitted)"),
    )
    condition_names: ClassVar[tuple[str, ...]] = ("ee_yaw_at",)
    cost_doc: ClassVar[str] = "d = 0, theta = |yaw change| (rad, shortest way), g = 0"

    @classmethod
    def predict(cls, start: HandState, action: AtomicAction) -> HandState:
        x, y, z, _ = start.pose
        return start.moved_to((x, y, z, float(action.xi["yaw"])))

    @classmethod
    def default_conditions(cls, action: AtomicAction) -> list[Condition]:
        return [Condition("ee_yaw_at", {"yaw": float(action.xi["yaw"])})]

    @classmethod
    def behaviour(cls, action: AtomicAction, ctx: SkillContext, name: str = "") -> py_trees.behaviour.Behaviour:

        cls.validate(action)
        return ArmMotion(name or "Rotate", cls, action, ctx, MotionSpec(yaw_speed=cls.param(action, "speed")))

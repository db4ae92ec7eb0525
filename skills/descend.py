"""Descend: lower the end effector straight down (the approach direction) to a height,
stopping early when the hand touches something."""
from __future__ import annotations

from typing import ClassVar

import py_trees

from bt_arbrain.params import Param
from bt_arbrain.types import AtomicAction, Condition

from .base import VerticalSkill
from .context import SkillContext
from .execution import ArmMotion, MotionSpec
from .registry import register

DEFAULT_CONTACT_FORCE = 5.0  # N: well above sensor noise, far below what damages a brick


@register
class Descend(VerticalSkill):
    name: ClassVar[str] = "descend"
    summary: ClassVar[str] = "lower the grasp frame vertically to a height, stopping on contact"
    params: ClassVar[tuple[Param, ...]] = (
        Param("z", "float", "xi", "m", low=-0.05, high=1.0, doc="target height of the grasp frame (table top z = 0)"),
        Param("speed", "float", "xi", "m/s", required=False, default=0.05, low=0.005, high=0.3,
              doc="descent speed"),
        Param("stop_on_contact", "bool", "kappa", required=False, default=True,
              doc="stop as soon as the upward contact force exceeds contact_force"),
        Param("contact_force", "float", "kappa", "N", required=False, default=DEFAULT_CONTACT_FORCE, low=0.5,
              high=50.0, doc="contact detection threshold"),
        Param("pregrasp_width", "float", "kappa", "m", required=False, default=None, low=0.0, high=0.08,
              doc="pre-shape the fingers to this opening as the descent starts, so a grasp "
                  "descent between close neighbours does not land a finger on them"),
    )
    condition_names: ClassVar[tuple[str, ...]] = ("depth_reached_or_contact",)
    @classmethod
    def default_conditions(cls, action: AtomicAction) -> list[Condition]:
        return [Condition("depth_reached_or_contact",
                          {"z": float(action.xi["z"]), "contact_force": float(cls.param(action, "contact_force"))})]

    @classmethod
    def behaviour(cls, action: AtomicAction, ctx: SkillContext, name: str = "") -> py_trees.behaviour.Behaviour:

        cls.validate(action)
        stop = float(cls.param(action, "contact_force")) if cls.param(action, "stop_on_contact") else None
        spec = MotionSpec(speed=float(cls.param(action, "speed")), stop_force=stop,
                          gripper_width=cls.param(action, "pregrasp_width"))
        return ArmMotion(name or "Descend", cls, action, ctx, spec)

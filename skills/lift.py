"""Lift: raise the end effector (and what it holds) straight up to a clearance height."""
from __future__ import annotations

from typing import ClassVar

import py_trees

from bt_arbrain.params import Param
from bt_arbrain.types import AtomicAction, Condition

from .base import VerticalSkill
from .context import SkillContext
from .execution import ArmMotion, MotionSpec
from .registry import register


@register
class Lift(VerticalSkill):
    name: ClassVar[str] = "lift"
    summary: ClassVar[str] = "raise the grasp frame vertically to a clearance or transport height"
    params: ClassVar[tuple[Param, ...]] = (
        Param("z", "float", "xi", "m", low=0.0, high=1.0, doc="target height of the grasp frame (table top z = 0)"),
        Param("speed", "float", "xi", "m/s", required=False, default=0.1, low=0.005, high=0.5, doc="lift speed"),
        Param("width", "float", "kappa", "m", required=False, default=None, low=0.0, high=0.08,
              doc="expected width of the held object (enables the still-held width check)"),
        Param("max_force", "float", "kappa", "N", required=False, default=None, low=1.0, high=150.0,
              doc="contact-force safety bound while rising (default: the free-motion bound); "
                  "a recovery rise from a jammed hand moves away from the contact"),
    )
    condition_names: ClassVar[tuple[str, ...]] = ("object_lifted",)
    @classmethod
    def default_conditions(cls, action: AtomicAction) -> list[Condition]:
        args = {"z": float(action.xi["z"]), "object": action.target}
        if cls.param(action, "width") is not None:
            args["width"] = float(action.kappa["width"])
        return [Condition("object_lifted", args)]

    @classmethod
    def behaviour(cls, action: AtomicAction, ctx: SkillContext, name: str = "") -> py_trees.behaviour.Behaviour:

        cls.validate(action)
        spec = MotionSpec(speed=float(cls.param(action, "speed")), max_force=cls.param(action, "max_force"))
        return ArmMotion(name or "Lift", cls, action, ctx, spec)

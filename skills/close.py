"""Close: close the gripper on the object between the fingers (the grounded grasp)."""
from __future__ import annotations

from dataclasses import replace
from typing import ClassVar

import py_trees

from bt_arbrain.hand import HandState
from bt_arbrain.params import Param
from bt_arbrain.types import AtomicAction, Condition

from .base import Skill
from .context import SkillContext
from .execution import GripperMotion
from .registry import register


@register
class Close(Skill):
    name: ClassVar[str] = "close"
    summary: ClassVar[str] = "close the gripper on the target object and hold it"
    params: ClassVar[tuple[Param, ...]] = (
        Param("width", "float", "kappa", "m", low=0.0, high=0.08,
              doc="expected width of the object across the fingers (the grasp check)"),
        Param("force", "float", "kappa", "N", required=False, default=40.0, low=5.0, high=70.0,
              doc="grasp force"),
    )
    condition_names: ClassVar[tuple[str, ...]] = ("object_held",)
    cost_doc: ClassVar[str] = "d = 0, theta = 0, g = 1"

    @classmethod
    def predict(cls, start: HandState, action: AtomicAction) -> HandState:
        return replace(start, gripper="closed", holding=action.target)

    @classmethod
    def gripper_operations(cls, start: HandState, action: AtomicAction) -> int:
        return 1

    @classmethod
    def default_conditions(cls, action: AtomicAction) -> list[Condition]:
        return [Condition("object_held", {"width": float(action.kappa["width"]), "object": action.target})]

    @classmethod
    def behaviour(cls, action: AtomicAction, ctx: SkillContext, name: str = "") -> py_trees.behaviour.Behaviour:

        cls.validate(action)
        force = float(cls.param(action, "force"))
        # Command a full close: the fingers stop on the object at its real width, which is
        # what the object_held check compares against the expected one.
        return GripperMotion(name or f"Close {action.target}".strip(), cls, action, ctx,
                             lambda robot: robot.gripper_grasp(0.0, force))

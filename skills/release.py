"""Release: open the gripper to let go of the held object at its target state."""
from __future__ import annotations

from dataclasses import replace
from typing import ClassVar

import py_trees

from bt_arbrain.catalog import GRIPPER_MAX_WIDTH
from bt_arbrain.hand import HandState
from bt_arbrain.params import Param
from bt_arbrain.types import AtomicAction, Condition

from .base import Skill
from .context import SkillContext
from .execution import GripperMotion
from .registry import register


@register
class Release(Skill):
    name: ClassVar[str] = "release"
    summary: ClassVar[str] = "open the gripper and let go of the held object"
    params: ClassVar[tuple[Param, ...]] = (
        Param("region", "str", "xi", required=False, default="",
              doc="SceneState region the object should end in (e.g. bowl), checked from a refreshed scene"),
        Param("place", "point", "xi", "m", required=False, default=None,
              doc="[x, y, z] where the object's centre should end, checked from a refreshed scene"),
        Param("width", "float", "kappa", "m", required=False, default=GRIPPER_MAX_WIDTH, low=0.01,
              high=GRIPPER_MAX_WIDTH, doc="opening between the fingers"),
    )
    condition_names: ClassVar[tuple[str, ...]] = ("gripper_open", "object_released")
    cost_doc: ClassVar[str] = "d = 0, theta = 0, g = 1"

    @classmethod
    def predict(cls, start: HandState, action: AtomicAction) -> HandState:
        return replace(start, gripper="open", holding="")

    @classmethod
    def gripper_operations(cls, start: HandState, action: AtomicAction) -> int:
        return 1

    @classmethod
    def default_conditions(cls, action: AtomicAction) -> list[Condition]:
        released: dict = {"object": action.target}
        if cls.param(action, "region"):
            released["region"] = action.xi["region"]
        if cls.param(action, "place") is not None:
            released["place"] = [float(v) for v in action.xi["place"]]
        return [Condition("gripper_open", {"width": float(cls.param(action, "width"))}),
                Condition("object_released", released)]

    @classmethod
    def behaviour(cls, action: AtomicAction, ctx: SkillContext, name: str = "") -> py_trees.behaviour.Behaviour:

        cls.validate(action)
        width = float(cls.param(action, "width"))
        return GripperMotion(name or f"Release {action.target}".strip(), cls, action, ctx,
                             lambda robot: robot.gripper_open(width))

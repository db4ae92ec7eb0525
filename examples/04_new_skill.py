"""Write a new atomic action and its test: `hover`, the hand to a point at a height.

A skill is one class: typed parameters (`Param`), the hand state it ends in (`predict`),
where it passes (`waypoints`, from which the cost terms d, theta, g follow), its
verification conditions, and the py_trees behaviour that executes it. `@register` adds it
to the library: the planner, the tree files (`type: Skill, kind: hover`) and
`arbrain skills` know it at once. In the project a skill lives in `skills/<name>.py`
and its test in `tests/skills/test_skill_<name>.py`; here both sit in one file.

    python examples/04_new_skill.py          # runs the tests below
    python -m pytest examples/04_new_skill.py   # or through pytest
"""
from __future__ import annotations

import math
from typing import ClassVar

import py_trees
import pytest
from py_trees.common import Status

from bt_arbrain import sim, skills, verification
from bt_arbrain.hand import HandState
from bt_arbrain.params import Param
from bt_arbrain.skills import Skill, SkillParameterError
from bt_arbrain.skills.context import SkillContext
from bt_arbrain.skills.execution import ArmMotion, MotionSpec
from bt_arbrain.types import AtomicAction, Condition


@skills.register
class Hover(Skill):
    """Move the grasp frame to [x, y] at a height above the table, keeping its yaw."""

    name: ClassVar[str] = "hover"
    summary: ClassVar[str] = "move the grasp frame to a point at a height, keeping its yaw"
    params: ClassVar[tuple[Param, ...]] = (
        Param("x", "float", "xi", "m", low=0.2, high=0.85, doc="target x, base frame"),
        Param("y", "float", "xi", "m", low=-0.5, high=0.5, doc="target y, base frame"),
        Param("height", "float", "xi", "m", low=0.05, high=0.6, doc="grasp-frame height above the table"),
        Param("speed", "float", "xi", "m/s", required=False, default=None, low=0.01, high=0.5, doc="peak speed"),
    )
    condition_names: ClassVar[tuple[str, ...]] = ("ee_at_pose",)

    @classmethod
    def predict(cls, start: HandState, action: AtomicAction) -> HandState:
        xi = action.xi
        return start.moved_to((xi["x"], xi["y"], xi["height"], start.pose[3]))

    @classmethod
    def default_conditions(cls, action: AtomicAction) -> list[Condition]:
        xi = action.xi  # the yaw is kept, whatever it was: the check ignores it
        return [Condition("ee_at_pose", {"pose": [xi["x"], xi["y"], xi["height"], 0.0], "yaw_tol": math.pi})]

    @classmethod
    def behaviour(cls, action: AtomicAction, ctx: SkillContext, name: str = "") -> py_trees.behaviour.Behaviour:
        cls.validate(action)
        return ArmMotion(name or "Hover", cls, action, ctx, MotionSpec(speed=cls.param(action, "speed")))


# ---- its test -------------------------------------------------------------------------------
def test_parameters_are_checked_before_any_motion() -> None:
    with pytest.raises(SkillParameterError, match="hover.xi.height"):
        Hover.validate(AtomicAction("hover", xi={"x": 0.5, "y": 0.0, "height": 2.0}))
    with pytest.raises(SkillParameterError, match="missing parameter xi.y"):
        Hover.validate(AtomicAction("hover", xi={"x": 0.5, "height": 0.2}))


def test_cost_terms_follow_the_predicted_motion() -> None:
    start = HandState((0.5, 0.0, 0.2, 0.3))
    action = AtomicAction("hover", xi={"x": 0.5, "y": 0.1, "height": 0.2})
    assert Hover.predict(start, action).pose == (0.5, 0.1, 0.2, 0.3)
    terms = Hover.cost_terms(start, action)
    assert terms.d == pytest.approx(0.1) and terms.theta == 0.0 and terms.g == 0


def test_hover_reaches_its_point_in_the_simulator() -> None:
    with sim.make_scene("pick-place", seed=0, options={"blocks": "1"}) as scene:
        ctx = SkillContext.create(scene.robot)
        action = AtomicAction("hover", xi={"x": 0.45, "y": -0.1, "height": 0.25})
        behaviour = Hover.behaviour(action, ctx)
        while behaviour.status not in (Status.SUCCESS, Status.FAILURE):
            behaviour.tick_once()
        assert behaviour.status == Status.SUCCESS
        for condition in Hover.verification(action):
            ok, reason = verification.evaluate(condition, ctx.condition_context())
            assert ok, reason


if __name__ == "__main__":
    for test in (test_parameters_are_checked_before_any_motion, test_cost_terms_follow_the_predicted_motion,
                 test_hover_reaches_its_point_in_the_simulator):
        test()
        print(f"{test.__name__}: passed")
    print("\n" + Hover.describe())

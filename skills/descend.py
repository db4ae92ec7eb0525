"""Descend: lower the end effector straight down (the approach direction) to a height,
stopping early when the hand touches something; a place may drift sideways by a small
`shift` on the way down, chosen when it starts to keep what it lowers clear of the
neighbours perceived beside its landing spot (`skills/clearance.py`)."""
from __future__ import annotations

from dataclasses import replace
from typing import ClassVar

import numpy as np
import py_trees
from py_trees.common import Status

from bt_arbrain.geometry import yaw_of
from bt_arbrain.hand import HandState
from bt_arbrain.params import Param
from bt_arbrain.types import AtomicAction, Condition

from .base import VerticalSkill
from .clearance import ESCALATION, FIRST_SHIFT, MAX_SHIFT, landing_drift
from .context import SkillContext
from .execution import ArmMotion, MotionSpec, SkillBehaviour
from .registry import get, register

DEFAULT_CONTACT_FORCE = 5.0  # N: well above sensor noise, far below what damages a brick
#: A pre-grasp opening (m) below this descends with the fingers shut (as a push does).
SHUT_WIDTH = 0.01
#: A placing descent that stops on contact more than this (m) above its height landed on
#: something (the `landed_near` guard judges the same). It must exceed how far a brick
#: slides down between the fingers while carried (up to 8 mm measured in the skill tests):
#: such a brick meets the table before the hand reaches its height. At 5 mm every slid
#: brick counted as blocked.
LAND_WITHIN = 0.01
#: A blocked landing rises this far (m) before it tries again, at most RETRIES times.
RETRY_RISE = 0.015
RETRIES = 2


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
        Param("clearance", "float", "xi", "m", required=False, default=None, low=0.0, high=0.03,
              doc="placing: keep the held object at least this far from the objects perceived "
                  "beside its landing spot, drifting sideways (set as `shift` when the action starts)"),
        Param("landing_z", "float", "xi", "m", required=False, default=None, low=-0.05, high=1.0,
              doc="placing: the held object's centre height where it lands (what counts as beside it)"),
        Param("shift", "numbers", "xi", "m", required=False, default=None,
              doc="[dx, dy] (base frame) the hand drifts sideways on the way down"),
    )
    condition_names: ClassVar[tuple[str, ...]] = ("depth_reached_or_contact",)
    @classmethod
    def default_conditions(cls, action: AtomicAction) -> list[Condition]:
        return [Condition("depth_reached_or_contact",
                          {"z": float(action.xi["z"]), "contact_force": float(cls.param(action, "contact_force"))})]

    @classmethod
    def fingers_shut(cls, start: HandState, action: AtomicAction) -> bool:
        width = cls.param(action, "pregrasp_width")
        return super().fingers_shut(start, action) or (
            not start.holding and width is not None and float(width) < SHUT_WIDTH)

    @classmethod
    def predict(cls, start: HandState, action: AtomicAction) -> HandState:
        x, y, _, yaw = start.pose
        dx, dy = action.xi.get("shift") or (0.0, 0.0)
        return start.moved_to((x + float(dx), y + float(dy), float(action.xi["z"]), yaw))

    @classmethod
    def behaviour(cls, action: AtomicAction, ctx: SkillContext, name: str = "") -> py_trees.behaviour.Behaviour:

        cls.validate(action)
        stop = float(cls.param(action, "contact_force")) if cls.param(action, "stop_on_contact") else None
        spec = MotionSpec(speed=float(cls.param(action, "speed")), stop_force=stop,
                          gripper_width=cls.param(action, "pregrasp_width"))
        if action.xi.get("clearance") is not None and action.xi.get("landing_z") is not None and stop is not None:
            return GuardedLanding(name or "Descend", cls, action, ctx, spec)
        return ArmMotion(name or "Descend", cls, action, ctx, spec)


class GuardedLanding(SkillBehaviour):
    """A placing descent among neighbours: drift clear of the objects perceived beside the
    landing spot (`clearance.landing_drift`) and descend, stopping on contact; a stop more
    than LAND_WITHIN above the height has landed on something, so rise RETRY_RISE and try
    again with the clearance widened by ESCALATION (at most RETRIES times). Each phase is
    an ArmMotion; the deadline follows the phase that runs."""

    def __init__(self, name: str, skill: type[Descend], action: AtomicAction, ctx: SkillContext,
                 spec: MotionSpec) -> None:
        super().__init__(name, skill, action, ctx)
        self.spec = spec
        self.phase: ArmMotion | None = None
        self.lowering = True
        self.tries = 0
        self.origin, self.yaw = np.zeros(2), 0.0

    def start(self) -> float:
        """The first landing, drifting from where the hand is now (every try's drift is
        measured from here, so they never add up past the largest one)."""
        self.tries = 0
        T = self.ctx.ee_pose()
        self.origin, self.yaw = T[:2, 3].copy(), yaw_of(T)
        return self._lower()

    def _lower(self) -> float:
        xi = self.action.xi
        drift = landing_drift(self.ctx.scene(), self.ctx.hand.holding, self.origin, self.yaw, float(xi["landing_z"]),
                              float(xi["clearance"]) + ESCALATION * self.tries,
                              FIRST_SHIFT if self.tries == 0 else MAX_SHIFT)
        offset = self.origin + np.array([drift.dx, drift.dy]) - self.ctx.ee_pose()[:2, 3]
        shift = [round(float(offset[0]), 4), round(float(offset[1]), 4)]
        self.ctx.outcome.pop("contact", None)
        self.ctx.outcome["shift"] = shift
        self.lowering = True
        self.phase = ArmMotion(self.name, self.skill, replace(self.action, xi={**xi, "shift": shift}), self.ctx,
                               self.spec)
        return self.phase.start()

    def _rise(self) -> float:
        z = float(self.ctx.ee_pose()[2, 3]) + RETRY_RISE
        self.lowering = False
        # The registry's Lift (importing it here would register it before Rotate and Close).
        self.phase = ArmMotion(self.name, get("lift"), AtomicAction("lift", self.action.target, {"z": z}), self.ctx,
                               MotionSpec(speed=self.spec.speed))
        return self.phase.start()

    def advance(self) -> Status:
        """One control period of the phase running; the next phase when it ends."""
        assert self.phase is not None
        status = self.phase.advance()
        self.feedback_message = self.phase.feedback_message
        if status != Status.SUCCESS:
            return status
        if self.lowering:
            above = float(self.ctx.ee_pose()[2, 3]) - float(self.action.xi["z"])
            if above <= LAND_WITHIN or self.tries >= RETRIES:
                return Status.SUCCESS
            self.tries += 1
            self.ctx.outcome["blocked_landings"] = self.tries
            expected = self._rise()
        else:
            expected = self._lower()
        self._deadline = self.ctx.robot.time() + expected + self.ctx.timeout_margin
        return Status.RUNNING

    def halt(self) -> None:
        if self.phase is not None:
            self.phase.halt()

"""Grasp slips: the gripper opens mid-transport and what it holds falls."""
from __future__ import annotations

from typing import Any

from .base import Fault

CARRY_S = 0.4  # s into a transport
MIN_HEIGHT = 0.08  # m: the hand is this high (grasp frame), so the object falls, not just settles


class GraspSlip(Fault):
    """Open the gripper CARRY_S into a transport, `slips` times, each in a new transport
    (one that starts after the hand was seen empty again)."""

    name = "grasp-slip"
    summary = f"the gripper opens once, {CARRY_S} s into the first transport"
    slips = 1

    def __init__(self, scene: Any, rng: Any) -> None:
        super().__init__(scene, rng)
        self._carry_since: float | None = None
        self._count = 0

    def tick(self) -> list[dict[str, Any]]:
        held = self.held()
        now = self.now()
        if held is None:
            self._carry_since = None
            return []
        if self._carry_since is None:
            self._carry_since = now
        if now - self._carry_since <= CARRY_S or self.scene.robot.ee_pose()[2, 3] <= MIN_HEIGHT:
            return []
        self.scene.faults.slip()
        self._count += 1
        self.done = self._count >= self.slips
        # Until the hand is seen empty, the falling object still counts as this transport.
        self._carry_since = float("inf")
        return [{"fault": self.name, "t": round(now, 3), "object": held}]


class DoubleSlip(GraspSlip):
    name = "double-slip"
    summary = f"the gripper opens twice, {CARRY_S} s into the first transport and into the next one after it"
    slips = 2

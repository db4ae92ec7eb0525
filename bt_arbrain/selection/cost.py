"""The paper's execution-time cost: c = a_d d + a_theta theta + a_g g per action, J = sum c.

d: end-effector translation (m), theta: absolute yaw rotation (rad), g: gripper operations,
all from `Skill.cost_terms` while the hand state is chained through `Skill.predict`.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Iterable

from bt_arbrain import skills
from bt_arbrain.hand import HandState
from bt_arbrain.skills import CostTerms
from bt_arbrain.types import AtomicAction


@dataclass(frozen=True)
class CostModel:
    """Coefficients converting the terms to seconds: a_d = 1 / mean speed (s/m),
    a_theta = 1 / mean yaw rate (s/rad), a_g = mean gripper operation time (s).
    Defaults: the paper's real-robot calibration."""

    alpha_d: float = 27.39
    alpha_theta: float = 2.72
    alpha_g: float = 1.23

    def of(self, terms: CostTerms) -> float:
        """c (s) of one action's terms."""
        return self.alpha_d * terms.d + self.alpha_theta * terms.theta + self.alpha_g * terms.g


def sequence_terms(start: HandState, actions: Iterable[AtomicAction]) -> CostTerms:
    """Summed (d, theta, g) of a sequence run from `start`."""
    total = CostTerms()
    state = start
    for a in actions:
        skill = skills.get(a.kind)
        total = total + skill.cost_terms(state, a)
        state = skill.predict(state, a)
    return total


def sequence_cost(model: CostModel, start: HandState, actions: Iterable[AtomicAction]) -> tuple[float, CostTerms]:
    """J (s) and its summed terms for a sequence run from `start`."""
    terms = sequence_terms(start, actions)
    return model.of(terms), terms

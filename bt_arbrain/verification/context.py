"""ConditionContext: everything a verification predicate may look at, and nothing more.

Predicates read proprioception, the latest *refreshed* scene, the planner's hand state,
what the action just run reported and, for run-level guards, the run's state (the task,
the verified record M_t, the installed plan's bookkeeping). Never simulator ground truth.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Mapping

from bt_arbrain.hand import HandState
from bt_arbrain.types import GroundedTask, RobotState, RunState, SceneState


@dataclass(frozen=True)
class ConditionContext:
    """robot: proprioception now; scene: the latest refreshed SceneState or None; hand: the
    planner's hand state (what it believes is held); task: the grounded task; outcome: what
    the action just executed reported (e.g. {"contact": True} from Descend); run: the run's
    state (None outside a run, e.g. when a skill is tested alone)."""

    robot: RobotState
    scene: SceneState | None = None
    hand: HandState | None = None
    task: GroundedTask | None = None
    outcome: Mapping[str, Any] = field(default_factory=dict)
    run: RunState | None = None

"""One call from a command to the selected plan: ground -> compose -> select.

    from bt_arbrain.selection import plan
    result = plan("build a pyramid", scene, record, grounder="rules")
    result.sequence.actions   # the AtomicActions to compile into the tree

Selection modes (`select.MODES`): "cost" (argmin J, the method), "first" (the first
feasible candidate: the paper's ablation without cost-based selection) and "random" (a
seeded random feasible candidate).
"""
from __future__ import annotations

from dataclasses import dataclass

from bt_arbrain.composition import compose
from bt_arbrain.grounding import Grounder
from bt_arbrain.grounding.factory import make_grounder
from bt_arbrain.types import ActionSequence, ExecutionRecord, GroundedTask, SceneState

from .cost import PAPER_COST, CostModel
from .feasibility import Feasibility
from .select import MODES, SelectionReport, select


@dataclass
class PlanResult:
    """The grounded task, the selected sequence (empty when every goal is verified) and the
    selection report."""

    task: GroundedTask
    sequence: ActionSequence
    report: SelectionReport

    @property
    def done(self) -> bool:
        """Every goal of the command is already verified: nothing to execute."""
        return not self.task.goals


def plan(
    command: str,
    scene: SceneState,
    record: ExecutionRecord | None = None,
    grounder: Grounder | str = "rules",
    mode: str = "cost",
    *,
    feasibility: Feasibility | None = None,
    model: CostModel = PAPER_COST,
    seed: int = 0,
) -> PlanResult:
    """Gamma, Psi and argmin J in one call. Raises GroundingError (the command),
    CompositionError (no candidate can be built) or SelectionError (none is feasible)."""
    if mode not in MODES:
        raise ValueError(f"unknown selection mode {mode!r} (known: {', '.join(MODES)})")
    grounder = make_grounder(grounder) if isinstance(grounder, str) else grounder
    task = grounder.ground(command, scene, record)
    if not task.goals:
        return PlanResult(task, ActionSequence([], 0.0, label="all goals verified"), SelectionReport(mode))
    sequence, report = select(compose(task, scene, record), mode=mode, model=model, feasibility=feasibility, seed=seed)
    return PlanResult(task, sequence, report)


__all__ = ["PlanResult", "plan"]

"""One call from a command to the selected plan: ground -> compose -> select.

    from bt_arbrain.selection import plan
    result = plan("build a pyramid", scene, record, grounder="rules")
    result.sequence.actions   # the AtomicActions to compile into the tree

Variants (the paper's ablation of cost-based selection): "full" (argmin J), "first"
(first feasible candidate) and "random" (a seeded random feasible candidate).
"""
from __future__ import annotations

from dataclasses import dataclass

from bt_arbrain.composition import compose
from bt_arbrain.grounding import Grounder
from bt_arbrain.grounding.factory import make_grounder
from bt_arbrain.types import ActionSequence, ExecutionRecord, GroundedTask, SceneState

from .cost import CostModel
from .feasibility import Feasibility
from .select import SelectionReport, select

VARIANT_MODES = {"full": "cost", "no-cost-selection": "first", "first": "first", "random": "random"}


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
    variant: str = "full",
    *,
    feasibility: Feasibility | None = None,
    model: CostModel = CostModel(),
    seed: int = 0,
) -> PlanResult:
    """Gamma, Psi and argmin J in one call. Raises GroundingError (the command),
    CompositionError (no candidate can be built) or SelectionError (none is feasible)."""
    mode = VARIANT_MODES.get(variant)
    if mode is None:
        raise ValueError(f"unknown planning variant {variant!r} (known: {', '.join(VARIANT_MODES)})")
    grounder = make_grounder(grounder) if isinstance(grounder, str) else grounder
    task = grounder.ground(command, scene, record)
    if not task.goals:
        return PlanResult(task, ActionSequence([], 0.0, label="all goals verified"), SelectionReport(mode))
    sequence, report = select(compose(task, scene, record), mode=mode, model=model, feasibility=feasibility, seed=seed)
    return PlanResult(task, sequence, report)


__all__ = ["PlanResult", "VARIANT_MODES", "plan"]

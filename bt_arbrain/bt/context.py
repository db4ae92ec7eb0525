"""BuildContext: what building a tree's nodes needs besides their specs."""
from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Callable

from bt_arbrain.selection import PlanResult

from .brain import Brain
from .ports import Scope, run_scope

#: Receives a new plan from the replanning subtree; the runner swaps it in after the tick.
Installer = Callable[[PlanResult], None]


@dataclass(frozen=True)
class BuildContext:
    """brain: the run's shared state; install: where Replan sends new plans (None where a
    tree has no replanning, e.g. a compiled plan); scope: the blackboard scope of the
    nodes being built (a SubTree enters its own)."""

    brain: Brain
    install: Installer | None = None
    scope: Scope = Scope("/arbrain")

    @classmethod
    def for_run(cls, brain: Brain, install: Installer | None = None) -> "BuildContext":
        """A context with a fresh blackboard scope for one run."""
        return cls(brain, install, run_scope())

    def within(self, scope: Scope) -> "BuildContext":
        return replace(self, scope=scope)

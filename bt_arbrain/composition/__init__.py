"""Stage 2 of the cerebellum: composition Psi(S_t, G_t, M_t; A_atom) -> plan problems.

    from bt_arbrain.composition import compose
    problems = compose(task, scene, record)     # list[PlanProblem], one per way to compose

Each PlanProblem describes its candidate action sequences implicitly (orders x
assignments x options over units built from the skill library); selection searches them.
`candidates(problem)` lists them explicitly (small problems, tests, brute force).
"""
from __future__ import annotations

from bt_arbrain.types import ExecutionRecord, GroundedTask, SceneState

from .clean_board import compose_clean_board
from .common import CompositionError
from .pick_place import compose_pick_place
from .problem import Option, PlanProblem, Slot
from .pyramid import compose_pyramid
from .tabletop import compose_tabletop

COMPOSERS = {"pick-place": compose_pick_place, "tabletop": compose_tabletop, "pyramid": compose_pyramid,
             "clean-board": compose_clean_board}


def compose(task: GroundedTask, scene: SceneState, record: ExecutionRecord | None = None) -> list[PlanProblem]:
    """The plan problems (alternative compositions) for a grounded task."""
    composer = COMPOSERS.get(task.family)
    if composer is None:
        raise CompositionError(f"no composer for task family {task.family!r}")
    return composer(task, scene, record)


__all__ = ["COMPOSERS", "CompositionError", "Option", "PlanProblem", "Slot", "compose"]

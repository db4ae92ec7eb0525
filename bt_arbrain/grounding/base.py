"""Stage 1 of the cerebellum: the grounder protocol and its error.

A grounder maps (command L, scene S_t, record M_t) to a GroundedTask G_t. Every grounder's
output passes `validate_task` against the scene, so an LLM's reply is data, never trusted.
"""
from __future__ import annotations

from dataclasses import replace
from typing import Protocol

from bt_arbrain.errors import ArbrainError
from bt_arbrain.types import ExecutionRecord, GroundedTask, SceneState


class GroundingError(ArbrainError, ValueError):
    """The command cannot be grounded in the scene; str() is a one-line reason."""


class Grounder(Protocol):
    """Γ(L, S_t, M_t): goals already verified in M_t are left out of the returned task."""

    name: str

    def ground(self, command: str, scene: SceneState, record: ExecutionRecord | None = None) -> GroundedTask:
        ...


def drop_verified(task: GroundedTask, record: ExecutionRecord | None) -> GroundedTask:
    """The task without the goals the record has verified (they are not planned again), the
    open roles of the others narrowed by what the verified ones took: a var a verified goal
    fixed keeps that value, and a value it took in a distinct group is no longer free."""
    if record is None:
        return task
    fixed: dict[str, str] = {}
    taken: dict[str, set[str]] = {}
    for goal in task.goals:
        binding = record.bindings.get(goal.id, {}) if record.is_verified(goal.id) else {}
        for role, choice in goal.choices.items():
            if role in binding:
                if choice.var:
                    fixed[choice.var] = binding[role]
                if choice.distinct:
                    taken.setdefault(choice.distinct, set()).add(binding[role])
    goals = []
    for goal in task.goals:
        if record.is_verified(goal.id):
            continue
        choices = {}
        for role, choice in goal.choices.items():
            options = (fixed[choice.var],) if choice.var in fixed else \
                tuple(v for v in choice.options if v not in taken.get(choice.distinct, set()))
            if not options:
                raise GroundingError(f"goal {goal.id}: every value of its {role} is taken by a verified goal")
            choices[role] = replace(choice, options=options)
        goals.append(replace(goal, choices=choices) if choices != goal.choices else goal)
    return GroundedTask(task.command, task.family, goals)

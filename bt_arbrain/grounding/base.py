"""Stage 1 of the cerebellum: the grounder protocol and its error.

A grounder maps (command L, scene S_t, record M_t) to a GroundedTask G_t. Every grounder's
output passes `validate_task` against the scene, so an LLM's reply is data, never trusted.
"""
from __future__ import annotations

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
    """The task without the goals the record has verified (they are not planned again)."""
    if record is None:
        return task
    goals = [g for g in task.goals if not record.is_verified(g.id)]
    return GroundedTask(task.command, task.family, goals)

"""A grounder for tasks given in the goal language rather than in words
(`arbrain run --goals TASK.json`): scripted experiments, and composition tested apart from
language. It grounds the same goals against every fresh scene, as the other grounders do.
"""
from __future__ import annotations

import json
from pathlib import Path

from bt_arbrain.goal_language import GoalLanguageError, TaskSpec, parse_task
from bt_arbrain.types import ExecutionRecord, GroundedTask, SceneState

from .base import GroundingError, drop_verified
from .resolve import resolve_task
from .validate import validate_task


class GivenTaskGrounder:
    """Γ for a task written in the goal language: the command is only its label."""

    name = "goals"

    def __init__(self, spec: TaskSpec) -> None:
        self.spec = spec

    @classmethod
    def from_file(cls, path: str | Path) -> "GivenTaskGrounder":
        """Read TASK.json; GroundingError "file: path: reason" when it cannot be read or
        does not follow the goal language."""
        try:
            data = json.loads(Path(path).read_text())
        except OSError as exc:
            raise GroundingError(f"{path}: cannot read the task file ({exc.strerror})") from None
        except json.JSONDecodeError as exc:
            raise GroundingError(f"{path}: not JSON (line {exc.lineno}: {exc.msg})") from None
        try:
            return cls(parse_task(data))
        except GoalLanguageError as exc:
            raise GroundingError(f"{path}: {exc}") from None

    def ground(self, command: str, scene: SceneState, record: ExecutionRecord | None = None) -> GroundedTask:
        task = resolve_task(self.spec, command, scene)
        validate_task(task, scene)
        return drop_verified(task, record)

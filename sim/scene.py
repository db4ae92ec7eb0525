"""Scene: one built world with its robot, camera, referee and fault hooks."""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Mapping

from bt_arbrain.goal_language import TaskSpec

from . import truth
from .camera import SimCamera
from .faults import Faults
from .goal_referee import GoalReferee, goal_referee
from .referee import Referee
from .robot import SimRobot
from .world import SimWorld


@dataclass
class Scene:
    """What `make_scene` returns. `options` are the typed scene options in effect."""

    name: str
    family: str  # "pick-place" | "pyramid" | "clean-board" | "tabletop"
    seed: int
    world: SimWorld
    robot: SimRobot
    camera: SimCamera
    referee: Referee
    faults: Faults
    options: dict[str, Any] = field(default_factory=dict)

    def ground_truth(self) -> dict[str, dict[str, Any]]:
        """Per object id: concept, pose (4x4, base frame), extent (m, own axes), state,
        color (tests and benchmarks only; the brain never sees this)."""
        return truth.describe(self.world, self.robot)

    def regions(self) -> dict[str, dict[str, Any]]:
        """Ground-truth task regions (bowl, pyramid_area with slots, board with its ink grid)."""
        return truth.regions(self.world, self.referee.area, self.referee.ink)

    def expect(self, expected: TaskSpec | Mapping[str, Any] | None) -> GoalReferee:
        """Judge this scene against `expected` (a TaskSpec or its JSON form, from a command
        set or --expect, never the brain's grounding): the scene's GoalReferee takes it, or
        a GoalReferee replaces the family referee (keeping its pyramid area, ink board and
        start). Returns the referee; a one-line ValueError names what the scene lacks."""
        if isinstance(self.referee, GoalReferee):
            self.referee.expect(expected)
        else:
            self.referee = goal_referee(self, expected)
        return self.referee

    def close(self) -> None:
        """Disconnect the physics client."""
        self.world.close()

    def __enter__(self) -> "Scene":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

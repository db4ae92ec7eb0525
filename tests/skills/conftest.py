"""Run one skill alone in a small headless scene (sim.make_scene) and report what happened.

    def test_x(skill_bench):
        bench = skill_bench("pick-place", blocks="1")
        run = bench.run(AtomicAction("move", xi={"pose": [...]}))
        assert run.status == Status.SUCCESS

`bench.truth()` is simulator ground truth (tests only, never the brain); `bench.scene_state()`
turns it into a SceneState, the stand-in for a refreshed perception when a test evaluates
a verification predicate that needs one.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Callable, Iterator

import numpy as np
import py_trees
import pytest
from py_trees.common import Status

from bt_arbrain import skills, verification
from bt_arbrain.skills.context import SkillContext
from bt_arbrain.types import AtomicAction, Condition, ObjectDescriptor, RobotState, SceneState

#: Enough ticks for the slowest single action here (about 10 s of robot time at 8 periods/tick).
MAX_TICKS = 400


@dataclass
class SkillRun:
    """One skill's run: end status, ticks used, robot seconds taken, the final robot state,
    the behaviour's feedback message and what the action reported."""

    status: Status
    ticks: int
    sim_time: float
    state: RobotState
    message: str
    outcome: dict[str, Any]


class SkillBench:
    """A scene, a SkillContext on its robot, and helpers to run and judge skills."""

    def __init__(self, scene: Any) -> None:
        self.scene = scene
        self.robot = scene.robot
        self.ctx = SkillContext.create(scene.robot, perceive=self.scene_state)

    def behaviour(self, action: AtomicAction) -> py_trees.behaviour.Behaviour:
        return skills.get(action.kind).behaviour(action, self.ctx)

    def run(self, action: AtomicAction, max_ticks: int = MAX_TICKS) -> SkillRun:
        """Tick the action's behaviour until it ends (or max_ticks, then stop it)."""
        node = self.behaviour(action)
        t0 = self.robot.time()
        ticks = 0
        while ticks < max_ticks:
            node.tick_once()
            ticks += 1
            if node.status != Status.RUNNING:
                break
        else:
            node.stop(Status.INVALID)
        return SkillRun(node.status, ticks, self.robot.time() - t0, self.ctx.robot_state(),
                        node.feedback_message, dict(self.ctx.outcome))

    def run_all(self, actions: list[AtomicAction]) -> list[SkillRun]:
        """Run actions in order, stopping at the first that does not succeed."""
        runs = []
        for a in actions:
            runs.append(self.run(a))
            if runs[-1].status != Status.SUCCESS:
                break
        return runs

    def truth(self, obj_id: str | None = None) -> Any:
        gt = self.scene.ground_truth()
        return gt if obj_id is None else gt[obj_id]

    def position(self, obj_id: str) -> np.ndarray:
        return self.truth(obj_id)["pose"][:3, 3].copy()

    def scene_state(self) -> SceneState:
        """Ground truth as a SceneState (what an ideal perception would report)."""
        objects = {
            k: ObjectDescriptor(k, v["concept"], v["pose"], v["extent"], v["state"])
            for k, v in self.truth().items()
        }
        return SceneState(objects, regions=self.scene.regions(), robot=self.ctx.robot_state())

    def check(self, condition: Condition, with_scene: bool = False) -> tuple[bool, str]:
        """Evaluate a verification condition now, with the ground-truth scene if asked
        (or if the condition needs one)."""
        refresh = with_scene or verification.needs_scene(condition)
        return verification.evaluate(condition, self.ctx.condition_context(refresh=refresh))

    def verify(self, action: AtomicAction) -> dict[str, tuple[bool, str]]:
        """All of the action's verification conditions, evaluated with a refreshed scene."""
        return {c.name: self.check(c, with_scene=True) for c in skills.get(action.kind).verification(action)}


@pytest.fixture
def skill_bench() -> Iterator[Callable[..., SkillBench]]:
    """Factory: skill_bench(scene_name="pick-place", seed=0, **options) -> SkillBench;
    every scene it builds is closed after the test."""
    from bt_arbrain.sim import make_scene

    built = []

    def make(name: str = "pick-place", seed: int = 0, **options: str) -> SkillBench:
        scene = make_scene(name, seed=seed, options={k: str(v) for k, v in options.items()})
        built.append(scene)
        return SkillBench(scene)

    yield make
    for scene in built:
        scene.close()

"""Tabletop goals under disturbance on the real simulator: a block knocked off the tower
after its level was verified is caught, un-verified from observation and rebuilt."""
from __future__ import annotations

import pytest

from bt_arbrain import sim
from bt_arbrain.bt import Brain, BrainConfig, Runner
from bt_arbrain.goal_language import parse_task
from bt_arbrain.grounding import GivenTaskGrounder

pytestmark = pytest.mark.slow


def test_a_knocked_off_level_is_rebuilt_from_the_verified_record():
    goals = {"goals": [{"relation": "on", "object": "red_block", "support": "green_block"},
                       {"relation": "on", "object": "blue_block", "support": "red_block"}]}
    scene = sim.make_scene("tabletop", seed=2, options={"blocks": "red,green,blue"})
    try:
        scene.expect(goals)
        brain = Brain(scene.robot, scene.camera, "stack them", BrainConfig(), GivenTaskGrounder(parse_task(goals)))
        brain.perceive_scene()
        runner = Runner(brain, brain.make_plan())
        knocked: list[float] = []

        def person(_tree) -> None:
            """Once red is verified on green, put red back on the table, out of the way."""
            if not knocked and brain.record.is_verified("on:red_block:green_block"):
                scene.world.set_xyzyaw("red_block", (0.40, -0.22, 0.02, 0.3))
                knocked.append(scene.robot.time())

        runner.observe(person)
        outcome = runner.run()
        scene.world.settle(1.0)
        assert knocked, "the disturbance never happened"
        assert brain.record.replans >= 1
        assert outcome.success and scene.referee.success() and scene.referee.progress() == 100.0
        assert [a.target for a in brain.record.actions if a.kind == "close"].count("red_block") == 2
    finally:
        scene.close()

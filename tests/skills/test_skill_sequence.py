"""Skills composed by hand: the paper's 7-action pick-and-place judged by the referee, the
hand state tracked along it, and preemption of a running skill."""
from __future__ import annotations

import numpy as np
import pytest
from py_trees.common import Status
from skill_helpers import HOVER, act, pick

from bt_arbrain import skills
from bt_arbrain.catalog import BLOCK


def pick_and_place(bench) -> list:
    """MoveAbove -> Descend -> Close -> Lift -> MoveToTarget -> Descend -> Release."""
    width = BLOCK.size[1]
    bowl = bench.scene.regions()["bowl"]
    bx, by, rim = bowl["center"]
    grasp = pick("red_block", bench.truth("red_block")["pose"], width, lift_z=rim + HOVER)
    yaw = grasp[0].xi["pose"][3]
    return grasp + [
        act("move", "bowl", xi={"pose": [bx, by, rim + HOVER, yaw]}),
        act("descend", "red_block", xi={"z": BLOCK.size[2] / 2}),  # stops when the block meets the floor
        act("release", "red_block", xi={"region": "bowl"}),
    ]


def test_seven_action_pick_and_place_puts_the_block_in_the_bowl(skill_bench):
    bench = skill_bench("pick-place", blocks="1")
    plan = pick_and_place(bench)
    assert [a.kind for a in plan] == ["move", "descend", "close", "lift", "move", "descend", "release"]
    for a in plan:
        run = bench.run(a)
        assert run.status == Status.SUCCESS, f"{a.kind}: {run.message}"
        results = bench.verify(a)
        assert all(ok for ok, _ in results.values()), (a.kind, results)
    bench.robot.hold(120)  # let the block settle
    assert bench.scene.referee.progress() == 100.0
    assert bench.scene.referee.success()


def test_predicted_costs_match_the_executed_motion(skill_bench):
    bench = skill_bench("pick-place", blocks="1")
    plan = pick_and_place(bench)[:4]
    predicted, travelled = 0.0, 0.0
    for a in plan:
        skill = skills.get(a.kind)
        predicted += skill.cost_terms(bench.ctx.hand, a).d
        before = bench.ctx.robot_state().ee_pose[:3, 3]
        assert bench.run(a).status == Status.SUCCESS
        travelled += float(np.linalg.norm(bench.ctx.robot_state().ee_pose[:3, 3] - before))
    assert travelled == pytest.approx(predicted, abs=0.005)
    assert bench.ctx.hand.holding == "red_block" and bench.ctx.hand.gripper == "closed"


@pytest.mark.parametrize("action", [
    act("move", xi={"pose": [0.55, 0.20, 0.15, 1.0]}),
    act("descend", xi={"z": 0.05}, kappa={"stop_on_contact": False}),
])
def test_preempting_a_running_skill_stops_the_arm(skill_bench, action):
    bench = skill_bench("pick-place", blocks="1")
    node = bench.behaviour(action)
    for _ in range(10):
        node.tick_once()
    assert node.status == Status.RUNNING
    assert np.abs(bench.robot.joint_velocities()).max() > 0.05  # it was moving
    node.stop(Status.INVALID)  # what py_trees does to a preempted node
    bench.scene.world.step(24)  # 0.1 s with no further commands
    assert np.abs(bench.robot.joint_velocities()).max() < 0.01
    held = bench.ctx.robot_state().ee_pose[:3, 3]
    bench.scene.world.step(48)
    assert np.linalg.norm(bench.ctx.robot_state().ee_pose[:3, 3] - held) < 0.001
    assert bench.ctx.outcome.get("preempted") is True


def test_a_behaviour_validates_its_action_at_construction(skill_bench):
    bench = skill_bench("pick-place", blocks="1")
    with pytest.raises(skills.SkillParameterError, match="xi.z"):
        bench.behaviour(act("descend", xi={}))
    assert np.abs(bench.robot.joint_velocities()).max() < 1e-3  # nothing moved

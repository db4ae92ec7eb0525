"""The tree at run time on the real simulator: replanning from verified progress after a
failed guard, recovery from a grasp slip, preemption, the live view and the log."""
from __future__ import annotations

import io
import json
import re
from pathlib import Path

import numpy as np
import pybullet as p
import pytest
from py_trees.common import Status

from bt_arbrain import sim
from bt_arbrain.bt import trees_dir
from bt_arbrain.bt.brain import Brain, BrainConfig
from bt_arbrain.bt.nodes import SkillNode
from bt_arbrain.bt.runner import Runner
from bt_arbrain.eval.trial import RunOptions, TrialSpec, run_trial
from bt_arbrain.grounding import make_grounder

pytestmark = pytest.mark.slow


def test_moved_object_fails_a_guard_and_the_new_plan_keeps_verified_progress():
    rec = run_trial(TrialSpec("pick-place", seed=1, fault="human-disturbance", scene_opts=(("blocks", "2"),)))
    moved = [f for f in rec["faults_injected"] if f["fault"] == "human-disturbance"]
    assert moved, "the disturbance was not injected"
    assert rec["replans"] >= 1
    assert rec["success"] and rec["task_progress"] == 100.0
    closes = [a["target"] for a in rec["actions"] if a["kind"] == "close"]
    first = closes[0]
    # The block verified before the disturbance is never grasped again.
    assert closes.count(first) == 1 and moved[0]["object"] != first


def test_grasp_slip_is_caught_mid_transport_and_recovered():
    rec = run_trial(TrialSpec("pick-place", seed=2, fault="grasp-slip", scene_opts=(("blocks", "1"),)))
    assert [f["fault"] for f in rec["faults_injected"]] == ["grasp-slip"]
    assert rec["replans"] >= 1
    assert rec["success"] and rec["task_progress"] == 100.0


def test_a_verified_goal_the_scene_contradicts_is_planned_again():
    """A block verified in the bowl and later seen on the table (knocked back out) is not
    left to the record: the next plan un-verifies it and picks it again."""
    scene = sim.make_scene("pick-place", seed=0, options={"blocks": "1"})
    try:
        brain = Brain(scene.robot, scene.camera, "put the red block in the bowl", BrainConfig(), make_grounder("rules"))
        brain.perceive_scene()
        goal = brain.make_plan().task.goals[0]
        brain.record.mark_verified(goal.id)  # as if verified, but the block never moved
        result = brain.make_plan()
        assert not brain.record.is_verified(goal.id)
        assert brain.last_failure().startswith(f"goal {goal.id} undone")
        assert [a.kind for a in result.sequence.actions][:3] == ["move", "descend", "close"]
    finally:
        scene.close()


def test_preempting_the_tree_stops_the_arm():
    scene = sim.make_scene("pick-place", seed=0, options={"blocks": "1"})
    try:
        brain = Brain(scene.robot, scene.camera, "put the red block in the bowl", BrainConfig(), make_grounder("rules"))
        brain.perceive_scene()
        runner = Runner(brain, brain.make_plan())
        moving = None
        for _ in range(400):
            runner.tree.tick()
            moving = next((n for n in runner.root.iterate() if isinstance(n, SkillNode) and n.status == Status.RUNNING
                           and n.action.kind == "move"), None)
            if moving is not None and np.linalg.norm(scene.robot.joint_velocities()) > 0.2:
                break
        assert moving is not None, "no move started"
        runner.root.stop(Status.INVALID)
        assert moving.status == Status.INVALID
        hold = brain.skill_ctx.q_command
        for _ in range(48):  # 0.2 s holding the last command, as a real controller does
            scene.robot.command(hold)
        before = brain.kinematics.fk(scene.robot.joint_positions())[:3, 3]
        for _ in range(48):
            scene.robot.command(hold)
        after = brain.kinematics.fk(scene.robot.joint_positions())[:3, 3]
        assert np.linalg.norm(scene.robot.joint_velocities()) < 0.01
        assert np.linalg.norm(after - before) < 1e-3
    finally:
        scene.close()


def test_live_view_prints_snapshots_on_change_and_log_records_transitions(tmp_path):
    stream = io.StringIO()
    log = tmp_path / "run.jsonl"
    rec = run_trial(TrialSpec("clean-board", seed=0), RunOptions(show_tree=True, tree_stream=stream, log_path=str(log)))
    assert rec["success"]
    snapshots = [s for s in re.split(r"^(?=t=)", stream.getvalue(), flags=re.M) if s.strip()]
    assert len(snapshots) > 10
    assert all(a != b for a, b in zip(snapshots, snapshots[1:]))  # only on change
    assert "\x1b[" not in stream.getvalue()  # not a terminal: no colour codes
    assert "Root" in snapshots[-1] and "Replan" in snapshots[-1]
    lines = [json.loads(line) for line in log.read_text().splitlines()]
    assert {"t", "node", "from", "to", "feedback"} <= set(lines[0])
    assert any(r["node"] == "Root" and r["to"] == "SUCCESS" for r in lines)
    assert all(r["from"] != r["to"] for r in lines)


def brain_for(scene, command="put the red block in the bowl", **config) -> Brain:
    brain = Brain(scene.robot, scene.camera, command, BrainConfig(**config), make_grounder("rules"))
    brain.perceive_scene()
    return brain


def test_the_replanning_budget_runs_out_with_the_last_failure_as_the_reason(tmp_path):
    """A block fixed to the table can be grasped but never lifted: every plan fails the
    same way, and a root tree allowing one replan ends after it."""
    root = tmp_path / "root.yaml"
    shipped = (Path(trees_dir()) / "root.yaml").read_text()
    root.write_text(shipped.replace("max_replans: 8", "max_replans: 1"))
    scene = sim.make_scene("pick-place", seed=0, options={"blocks": "1"})
    try:
        p.changeDynamics(scene.world.uid("red_block"), -1, mass=0.0, physicsClientId=scene.world.cid)
        brain = brain_for(scene)
        outcome = Runner(brain, brain.make_plan(), root_file=root).run()
        assert not outcome.success and brain.record.replans == 1
        assert outcome.reason.startswith("replanning budget of 1 spent; last failure: ")
    finally:
        scene.close()


def test_replanning_that_finds_no_plan_ends_the_run_with_its_reason():
    """The block disappears while the hand closes on it: the replan's grounding finds no
    red block and the run ends there, with that reason."""
    scene = sim.make_scene("pick-place", seed=0, options={"blocks": "1"})
    try:
        brain = brain_for(scene)
        runner = Runner(brain, brain.make_plan())

        def person(_tree) -> None:
            if any(a.kind == "descend" for a in brain.record.actions) and scene.world.pose("red_block")[2, 3] > 0:
                scene.world.set_xyzyaw("red_block", (2.0, 2.0, -1.0, 0.0))  # off the table, out of view

        runner.observe(person)
        outcome = runner.run()
        assert not outcome.success and brain.record.replans == 1
        assert outcome.reason == "replanning failed: there is no red block in the scene"
    finally:
        scene.close()


def test_a_plan_failing_on_its_first_tick_spends_the_replan_budget(monkeypatch):
    """A composer that wrongly thinks the block is already in the bowl plans nothing: each
    new plan fails on the tick it is installed (its goal check, the arm already out of
    view). Every such failure must go through the budget, not loop in place."""
    from bt_arbrain.composition import pick_place
    monkeypatch.setattr(pick_place, "_satisfied", lambda goal, scene: True)
    scene = sim.make_scene("pick-place", seed=0, options={"blocks": "1"})
    try:
        brain = brain_for(scene)
        runner = Runner(brain, brain.make_plan())
        ticks = []

        def bounded(_tree) -> None:
            ticks.append(1)
            assert len(ticks) < 1000, "replanning loops without spending its budget"  # it takes < 100

        runner.observe(bounded)
        outcome = runner.run()
        assert not outcome.success and brain.record.replans == 8
        assert outcome.reason.startswith("replanning budget of 8 spent; last failure: goal in:red_block:bowl")
    finally:
        scene.close()


@pytest.mark.parametrize("fault, scene_name, opts", [
    ("human-takes-back", "pick-place", (("blocks", "2"),)),
    ("double-slip", "pick-place", (("blocks", "1"),)),
    ("human-moves-eraser", "clean-board", ()),
    ("human-knocks-pyramid", "pyramid-flat", ()),
])
def test_harder_faults_are_injected_and_recovered(fault, scene_name, opts):
    rec = run_trial(TrialSpec(scene_name, seed=0, fault=fault, scene_opts=opts))
    injected = [f for f in rec["faults_injected"] if f["fault"] == fault]
    assert len(injected) == {"double-slip": 2, "human-knocks-pyramid": 2}.get(fault, 1)
    assert rec["replans"] >= 1
    assert rec["success"] and rec["task_progress"] == 100.0


def test_the_time_limit_stops_the_run():
    scene = sim.make_scene("pick-place", seed=0, options={"blocks": "1"})
    try:
        brain = brain_for(scene, time_limit_s=3.0)
        outcome = Runner(brain, brain.make_plan()).run()
        assert not outcome.success and outcome.reason == "time limit of 3 s reached"
        assert 3.0 < scene.robot.time() < 3.5
    finally:
        scene.close()


def test_a_skills_inner_steps_and_the_recovery_are_nodes_of_the_tree():
    """Every behaviour that runs is a node: a push's two steps, the recovery's motions."""
    scene = sim.make_scene("pick-place", seed=0, options={"blocks": "1"})
    try:
        brain = brain_for(scene)
        runner = Runner(brain, brain.make_plan())
        names = {n.name for n in runner.root.iterate()}
        assert {"replans left?", "recover", "recover: open", "recover: rise", "recover: clear view",
                "replan: perceive", "plan again"} <= names
        skill = next(n for n in runner.root.iterate() if isinstance(n, SkillNode))
        runner.tree.tick()
        assert skill.status == Status.RUNNING and skill.decorated.status == Status.RUNNING
        assert skill.decorated.name == skill.action.kind
    finally:
        scene.close()

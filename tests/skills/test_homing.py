"""Joint-space homing: the posture comes back from near a limit, the hand stays put."""
from __future__ import annotations

import numpy as np
from py_trees.common import Status

from bt_arbrain.control.margin import limit_margin
from bt_arbrain.geometry import pose_from_xyzyaw
from bt_arbrain.sim import make_scene
from bt_arbrain.skills.context import SkillContext
from bt_arbrain.skills.homing import JointHoming, min_jerk


def drifted_context():
    """A pick-place scene whose arm holds the observe pose in a posture far from the nominal
    one (found by IK started from the shoulder turned far round)."""
    scene = make_scene("pick-place", 0)
    ctx = SkillContext.create(scene.robot)
    kin = ctx.kinematics
    T_home = pose_from_xyzyaw((0.25, 0.0, 0.45, 0.0))
    start = kin.nominal.copy()
    start[0] = 2.0
    q = kin.ik(T_home, q0=start)
    assert q is not None
    scene.robot.reset(q)
    return scene, ctx, T_home


def run(node: JointHoming, limit: int = 4000) -> Status:
    node.tick_once()
    while node.status == Status.RUNNING and limit:
        node.tick_once()
        limit -= 1
    return node.status


def test_homing_restores_the_margin_and_keeps_the_hand():
    scene, ctx, T_home = drifted_context()
    kin = ctx.kinematics
    q0 = scene.robot.joint_positions()
    before = limit_margin(q0, kin.limits).margin
    node = JointHoming("home", ctx, min_margin=before + 0.01)
    commands = []
    real = scene.robot.command
    scene.robot.command = lambda q: (commands.append(np.array(q)), real(q))[1]
    assert run(node) == Status.SUCCESS and "homed" in node.feedback_message
    after = limit_margin(scene.robot.joint_positions(), kin.limits).margin
    assert after > before + 0.1
    np.testing.assert_allclose(kin.fk(scene.robot.joint_positions())[:3, 3], T_home[:3, 3], atol=2e-3)
    steps = np.abs(np.diff(np.array([q0, *commands]), axis=0))
    assert (steps <= kin.limits.velocity * scene.robot.control_period + 1e-9).all()
    scene.close()


def test_no_homing_where_the_hand_would_swing_low():
    scene = make_scene("pick-place", 0)
    ctx = SkillContext.create(scene.robot)
    kin = ctx.kinematics
    start = kin.nominal.copy()
    start[2] = 2.6  # the elbow swung round: going back swings the hand down to ~0.21 m
    q = kin.ik(pose_from_xyzyaw((0.25, 0.0, 0.45, 0.0)), q0=start)
    scene.robot.reset(q)
    t = scene.robot.time()
    node = JointHoming("home", ctx)
    assert run(node) == Status.SUCCESS and "bring the hand down" in node.feedback_message
    assert scene.robot.time() == t
    scene.close()


def test_no_homing_with_room_to_spare():
    scene = make_scene("pick-place", 0)
    ctx = SkillContext.create(scene.robot)
    node = JointHoming("home", ctx)
    t = scene.robot.time()
    assert run(node) == Status.SUCCESS and "no homing" in node.feedback_message
    assert scene.robot.time() == t  # nothing commanded
    scene.close()


def test_min_jerk_starts_and_ends_at_rest():
    assert min_jerk(0.0) == 0.0 and min_jerk(1.0) == 1.0 and min_jerk(0.5) == 0.5
    eps = 1e-4
    assert (min_jerk(eps) - min_jerk(0.0)) / eps < 1e-6
    assert (min_jerk(1.0) - min_jerk(1.0 - eps)) / eps < 1e-6


def test_joint_space_move_to_a_target_pose_and_its_refusal():
    """The recovery's fallback: from a folded posture, the hand is brought to the target
    pose in joint space; a pose no posture reaches is refused with FAILURE, nothing moved."""
    scene, ctx, _ = drifted_context()
    kin = ctx.kinematics
    target = (0.3, 0.1, 0.4, 0.5)
    assert run(JointHoming("to target", ctx, target=target)) == Status.SUCCESS
    reached = kin.fk(scene.robot.joint_positions())
    np.testing.assert_allclose(reached[:3, 3], target[:3], atol=3e-3)
    assert limit_margin(scene.robot.joint_positions(), kin.limits).margin > 0.3
    q_before = scene.robot.joint_positions().copy()
    node = JointHoming("out of reach", ctx, target=(1.5, 0.0, 0.4, 0.0))
    assert run(node) == Status.FAILURE and "refused" in node.feedback_message
    np.testing.assert_allclose(scene.robot.joint_positions(), q_before, atol=2e-3)
    scene.close()

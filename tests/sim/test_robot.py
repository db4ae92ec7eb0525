"""SimRobot: the Robot protocol, physical grasps, the yaw convention, contact force."""
from __future__ import annotations

import numpy as np
import pytest

from bt_arbrain.catalog import BLOCK, BRICK
from bt_arbrain.geometry import yaw_of
from bt_arbrain.robot import Robot
from bt_arbrain.sim import HOME_Q, move_hand
from bt_arbrain.sim.robot import URDF


def _pick(robot, world, obj_id: str, grasp_z: float, width: float, lift_z: float = 0.25) -> None:
    """Top-down grasp at the object's yaw, then lift."""
    T = world.pose(obj_id)
    x, y, yaw = T[0, 3], T[1, 3], yaw_of(T)
    robot.gripper_open(0.08)
    move_hand(robot, [x, y, 0.15, yaw], seconds=1.0)
    move_hand(robot, [x, y, grasp_z, yaw], seconds=0.6)
    robot.gripper_grasp(width, 40.0)
    robot.hold(90)
    move_hand(robot, [x, y, lift_z, yaw], seconds=0.8)


def test_protocol(scene_factory):
    r = scene_factory("pick-place", 0).robot
    assert isinstance(r, Robot)
    assert r.joint_names == tuple(f"panda_joint{i}" for i in range(1, 8))
    assert r.ee_frame == "panda_grasptarget_hand" and r.control_period == pytest.approx(1 / 240)
    assert r.urdf_path() == URDF and URDF.endswith("franka_panda/panda.urdf")
    np.testing.assert_allclose(r.joint_positions(), HOME_Q, atol=2e-3)
    assert r.joint_velocities().shape == (7,)
    assert r.gripper_width() == pytest.approx(0.08, abs=1e-3)
    T = r.ee_pose()
    assert T[2, 2] == pytest.approx(-1.0, abs=1e-3) and yaw_of(T) == pytest.approx(0.0, abs=1e-3)
    assert r.sticky_grasp is False


def test_command_tracks_and_advances_time(scene_factory):
    r = scene_factory("pick-place", 0).robot
    q = HOME_Q + np.array([0.1, -0.1, 0.0, 0.1, 0.0, 0.05, -0.1])
    t0 = r.time()
    for _ in range(240):
        r.command(q)
    assert r.time() - t0 == pytest.approx(1.0)
    np.testing.assert_allclose(r.joint_positions(), q, atol=1e-3)


def test_a_longer_control_period_steps_the_physics_several_times_and_ramps_the_target(scene_factory):
    r = scene_factory("pick-place", 0, control_substeps=2).robot
    assert r.control_period == pytest.approx(2 / 240)
    q0 = r.last_command()
    q = q0 + np.array([0.02, -0.02, 0.0, 0.02, 0.0, 0.01, -0.02])
    steps, targets = r.world.steps, []
    r.world.add_hook(lambda: targets.append(r._q_motor.copy()))
    r.command(q)
    assert r.world.steps - steps == 2 and r.time() == pytest.approx(steps / 240 + 2 / 240)
    # halfway after the first physics step, the command itself after the second
    np.testing.assert_allclose(targets[0], (q0 + q) / 2, atol=1e-12)
    np.testing.assert_allclose(targets[1], q, atol=1e-12)
    for _ in range(120):
        r.command(q)
    np.testing.assert_allclose(r.joint_positions(), q, atol=1e-3)


def test_hold_keeps_the_target_as_sent_without_fresh_noise(scene_factory):
    r = scene_factory("pick-place", 0, actuation_noise=0.01).robot
    r.command(HOME_Q)
    sent = r.last_command()
    r.hold(60)
    np.testing.assert_array_equal(r.last_command(), sent)  # once re-noised every step: a random walk
    np.testing.assert_allclose(r.joint_positions(), sent, atol=2e-3)


def test_gripper_open_and_close_in_air(scene_factory):
    r = scene_factory("pick-place", 0).robot
    r.gripper_grasp(0.0, 40.0)
    r.hold(240)  # 8 cm at 0.1 m/s
    assert r.gripper_width() < 2e-3
    r.gripper_open(0.05, speed=0.1)
    r.hold(180)
    assert r.gripper_width() == pytest.approx(0.05, abs=1e-3)


def test_physical_grasp_of_a_block_holds_through_lift(scene_factory):
    s = scene_factory("pick-place", 0)
    r, w = s.robot, s.world
    _pick(r, w, "red_block", grasp_z=BLOCK.size[2] / 2.0, width=BLOCK.size[1])
    assert w.pose("red_block")[2, 3] > 0.2
    assert r.gripper_width() == pytest.approx(0.04, abs=2e-3)
    assert r.held_body() == w.uid("red_block") and s.ground_truth()["red_block"]["state"] == "held"
    np.testing.assert_allclose(r.contact_force(), 0.0, atol=1e-9)  # nothing touches it in the air


def test_brick_grasp_fingers_close_across_its_width(scene_factory):
    """With hand yaw = brick yaw, the fingers close along the brick's y axis (4 cm)."""
    s = scene_factory("pyramid-flat", 2)
    r, w = s.robot, s.world
    _pick(r, w, "brick_3", grasp_z=BRICK.size[2] / 2.0, width=BRICK.size[1])
    T = w.pose("brick_3")
    assert T[2, 3] > 0.2 and r.gripper_width() == pytest.approx(BRICK.size[1], abs=2e-3)
    hand = r.ee_pose()
    assert abs(hand[:3, 1] @ T[:3, 1]) > 0.99  # closing axis = grasp-frame y = brick y
    move_hand(r, [0.45, -0.1, 0.25, yaw_of(T)], seconds=1.0)  # transport
    assert w.pose("brick_3")[2, 3] > 0.2


def test_contact_force_pushes_up_when_pressing_the_table(scene_factory):
    s = scene_factory("pick-place", 0)
    r = s.robot
    r.gripper_grasp(0.0, 40.0)
    move_hand(r, [0.45, -0.2, 0.05, 0.0], seconds=0.8)
    assert np.linalg.norm(r.contact_force()) == 0.0
    move_hand(r, [0.45, -0.2, -0.003, 0.0], seconds=0.5)  # fingertips 3 mm into the table
    f = r.contact_force()
    assert f[2] > 5.0 and abs(f[0]) < 0.2 * f[2] and abs(f[1]) < 0.2 * f[2]


def test_pressing_down_on_a_block_is_contact_not_a_grasp(scene_factory):
    # Both closed fingertips pressing on an object's top face must read as a contact force,
    # not as the object being held (which would hide the force from Descend's contact stop).
    s = scene_factory("pick-place", 0)
    r = s.robot
    x, y, z = s.world.pose("red_block")[:3, 3]
    r.gripper_grasp(0.0, 40.0)
    move_hand(r, [x, y, 0.12, 0.0], seconds=1.0)
    move_hand(r, [x, y, z + BLOCK.size[2] / 2 - 0.003, 0.0], seconds=0.6)
    assert r.held_body() is None
    assert r.contact_force()[2] > 5.0


def test_sticky_grasp_attaches_and_slip_drops(scene_factory):
    s = scene_factory("pick-place", 1, sticky_grasp="1")
    r, w = s.robot, s.world
    assert r.sticky_grasp and s.referee.report()["sticky_grasp"] is True
    _pick(r, w, "green_block", grasp_z=0.02, width=0.04)
    assert r.held_body() == w.uid("green_block") and w.pose("green_block")[2, 3] > 0.2
    s.faults.slip()
    r.hold(120)
    assert r.held_body() is None and w.pose("green_block")[2, 3] < 0.05

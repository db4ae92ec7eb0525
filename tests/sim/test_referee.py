"""The referee on constructed states, per the paper's task-progress table."""
from __future__ import annotations

import json

import numpy as np
import pybullet as p
import pytest

from bt_arbrain.catalog import BLOCK, BOWL
from bt_arbrain.geometry import object_pose, rot_z
from bt_arbrain.sim import move_hand


def _build_pyramid(scene) -> None:
    for k, (slot, T) in enumerate(scene.referee.area.slots().items()):
        scene.world.set_pose(f"brick_{k}", T)
    scene.world.settle(0.5)


def test_finished_pyramid_is_100_percent_and_stable(scene_factory):
    s = scene_factory("pyramid-flat", 1)
    assert s.referee.progress() == 0.0
    _build_pyramid(s)
    assert s.referee.progress() == 100.0
    t = s.world.time
    assert s.referee.success()
    assert s.world.time == t  # the stability check leaves the world untouched
    report = s.referee.report()
    json.dumps(report)
    assert report["success"] and report["family"] == "pyramid"
    assert set(report["subgoals"].values()) == {f"brick_{k}" for k in range(6)}
    assert len(report["regions"]["pyramid_area"]["slots"]) == 6 and "brick_0" in report["objects"]


def test_one_brick_2cm_off_is_five_sixths(scene_factory):
    s = scene_factory("pyramid-flat", 1)
    _build_pyramid(s)
    T = s.world.pose("brick_5")  # the top brick, still supported after the shift
    T[:3, 3] += T[:3, 0] * 0.02
    s.world.set_pose("brick_5", T)
    s.world.settle(0.3)
    assert s.referee.progress() == pytest.approx(500.0 / 6.0)
    assert not s.referee.success()


def test_brick_on_slot_but_turned_or_on_its_side_does_not_count(scene_factory):
    s = scene_factory("pyramid-flat", 2)
    slot = s.referee.area.slots()["L0_0"]
    T = slot.copy()
    T[:3, :3] = rot_z(np.radians(25.0)) @ slot[:3, :3]
    s.world.set_pose("brick_0", T)
    s.world.settle(0.3)
    assert s.referee.progress() == 0.0
    T[:3, :3] = rot_z(np.radians(178.0)) @ slot[:3, :3]  # yaw modulo 180 deg
    s.world.set_pose("brick_0", T)
    s.world.settle(0.3)
    assert s.referee.progress() == pytest.approx(100.0 / 6.0)


def test_unstable_pyramid_fails(scene_factory):
    s = scene_factory("pyramid-flat", 1)
    _build_pyramid(s)
    s.world.set_pose("brick_3", object_pose((0.2, 0.6, 0.015), 0.0))  # remove a support
    s.world.settle(0.05)
    assert not s.referee.success()


def test_a_full_pyramid_that_then_falls_is_not_a_success(scene_factory):
    """Every brick on its slot, 9 mm high (inside the 1 cm tolerance) and at rest for an
    instant: full progress, but the structure drops onto the table: only stability fails it."""
    s = scene_factory("pyramid-flat", 1)
    for k, (slot, T) in enumerate(s.referee.area.slots().items()):
        lifted = T.copy()
        lifted[2, 3] += 0.009
        s.world.set_pose(f"brick_{k}", lifted)
    assert s.referee.progress() == 100.0
    assert not s.referee.stable() and not s.referee.success()


def test_a_pyramid_the_hand_touches_does_not_stand_by_itself(scene_factory):
    s = scene_factory("pyramid-flat", 1)
    _build_pyramid(s)
    assert s.referee.success()
    top = s.referee.area.slots()["L2_0"][:3, 3]
    s.robot.gripper_grasp(0.0)
    move_hand(s.robot, (top[0], top[1], top[2] + 0.02, 0.0), seconds=3.0)  # closed fingertips resting on the top brick
    assert p.getContactPoints(bodyA=s.world.robot_uid, bodyB=s.world.uid("brick_5"), physicsClientId=s.world.cid)
    assert s.referee.progress() == 100.0 and not s.referee.success()


def test_a_block_still_moving_in_the_bowl_is_not_in_yet(scene_factory):
    s = scene_factory("pick-place", 2)
    c = s.regions()["bowl"]["center"]
    s.world.set_pose("red_block", object_pose((c[0], c[1], BOWL.floor_thickness + BLOCK.size[2] / 2 + 0.002), 0.0))
    s.world.settle(1.0)
    assert s.referee.subgoals()["red_block"]
    p.resetBaseVelocity(s.world.uid("red_block"), [0.3, 0.0, 0.0], [0.0, 0.0, 0.0], physicsClientId=s.world.cid)
    assert not s.referee.subgoals()["red_block"]  # inside, but moving: not placed


def test_blocks_in_bowl_and_required_set(scene_factory):
    s = scene_factory("pick-place", 2)
    ref = s.referee
    c = s.regions()["bowl"]["center"]
    inside_z = c[2] - BOWL.wall_height + BOWL.floor_thickness + BLOCK.size[2] / 2.0 + 1e-3
    s.world.set_pose("red_block", object_pose((c[0] + 0.02, c[1], inside_z), 0.3))
    s.world.settle(0.5)
    assert s.ground_truth()["red_block"]["state"] == "in_bowl"
    assert ref.progress() == pytest.approx(100.0 / 3.0) and not ref.success()
    ref.required = ["red_block"]
    assert ref.progress() == 100.0 and ref.success()
    with pytest.raises(ValueError):
        ref.required = ["pink_block"]
    # A block merely next to the bowl does not count.
    ref.required = ["green_block"]
    s.world.set_pose("green_block", object_pose((c[0] + 0.14, c[1], 0.02), 0.0))
    s.world.settle(0.3)
    assert ref.progress() == 0.0


def test_block_held_over_the_bowl_is_not_in(scene_factory):
    s = scene_factory("pick-place", 2, sticky_grasp="1")
    r, w = s.robot, s.world
    c = s.regions()["bowl"]["center"]
    T = w.pose("blue_block")
    move_hand(r, [T[0, 3], T[1, 3], 0.12, 0.0], seconds=0.8)
    move_hand(r, [T[0, 3], T[1, 3], 0.02, 0.0], seconds=0.5)
    r.gripper_grasp(0.04)
    r.hold(60)
    move_hand(r, [c[0], c[1], 0.12, 0.0], seconds=1.0)
    move_hand(r, [c[0], c[1], 0.035, 0.0], seconds=0.5)  # inside, still held
    s.referee.required = ["blue_block"]
    assert s.referee.progress() == 0.0
    r.gripper_open()
    r.hold(60)
    move_hand(r, [c[0], c[1], 0.15, 0.0], seconds=0.5)
    assert s.referee.progress() == 100.0


def test_clean_board_progress_formula(scene_factory):
    s = scene_factory("clean-board", 0)
    ink, ref = s.referee.ink, s.referee
    ink.set(np.ones((60, 40), bool))
    assert ref.progress() == 0.0 and not ref.success()
    half = np.ones((60, 40), bool)
    half[:30] = False
    ink.set(half, initial=False)
    assert ref.progress() == pytest.approx(50.0)
    few = np.zeros((60, 40), bool)
    few[:4, :40] = True  # 160 of 2400 cells left: 93.3 %
    ink.set(few, initial=False)
    assert ref.progress() == pytest.approx(100.0 * (1 - 160 / 2400)) and ref.success()
    assert ref.report()["regions"]["board"]["residual_area"] == pytest.approx(160 / 2400)


def _eraser_on_board(s, push_n: float, steps: int) -> int:
    """Put the eraser flat on the board's centre, push it down with push_n (N) for steps;
    returns the inked cells left."""
    ink = s.referee.ink
    ink.set(np.ones((60, 40), bool))
    top = ink.top_pose()
    T = top.copy()
    T[:3, 3] += top[:3, 2] * 0.015 + top[:3, 0] * 0.05
    s.world.set_pose("eraser", T)
    uid = s.world.uid("eraser")
    for _ in range(steps):
        if push_n:
            p.applyExternalForce(uid, -1, [0, 0, -push_n], T[:3, 3].tolist(), p.WORLD_FRAME,
                                 physicsClientId=s.world.cid)
        s.world.step()
    return int(ink.cells.sum())


def test_ink_is_removed_only_under_force(scene_factory):
    s = scene_factory("clean-board", 1)
    assert _eraser_on_board(s, 0.0, 60) == 2400  # resting on its own weight (0.8 N): nothing
    left = _eraser_on_board(s, 10.0, 60)
    footprint = round(0.09 * 0.04 / 0.005 ** 2)  # 144 cells of 5 mm under a 9 x 4 cm face
    assert 2400 - left == pytest.approx(footprint, abs=30)
    # Lifted off the board: nothing more is wiped.
    T = s.world.pose("eraser")
    T[2, 3] += 0.05
    s.world.set_pose("eraser", T)
    before = int(s.referee.ink.cells.sum())
    s.world.step(8)
    assert int(s.referee.ink.cells.sum()) == before


def test_robot_pressing_the_eraser_wipes(scene_factory):
    s = scene_factory("clean-board", 1)
    r, w, ink = s.robot, s.world, s.referee.ink
    E = w.pose("eraser")
    yaw = float(np.arctan2(E[1, 0], E[0, 0]))
    move_hand(r, [E[0, 3], E[1, 3], 0.12, yaw], seconds=0.8)
    move_hand(r, [E[0, 3], E[1, 3], 0.015, yaw], seconds=0.5)
    r.gripper_grasp(0.04, 40.0)
    r.hold(60)
    B = ink.top_pose()
    move_hand(r, [B[0, 3], B[1, 3], 0.06, yaw], seconds=1.0)
    start = int(ink.cells.sum())
    move_hand(r, [B[0, 3], B[1, 3], 0.03, yaw], seconds=0.3)  # hovering 5 mm above the board
    assert int(ink.cells.sum()) == start and np.linalg.norm(r.contact_force()) == 0.0
    move_hand(r, [B[0, 3], B[1, 3], 0.021, yaw], seconds=0.3, settle_steps=10)  # pressing
    assert r.contact_force()[2] > 2.0 and ink.pressing_force() > 2.0
    move_hand(r, [B[0, 3] + 0.06, B[1, 3], 0.021, yaw], seconds=0.8)  # wipe along
    assert int(ink.cells.sum()) < start

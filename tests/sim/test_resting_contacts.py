"""Boxes at rest stay where they are, and per-step contact queries agree with pybullet."""
from __future__ import annotations

import numpy as np

from bt_arbrain.catalog import BRICK
from bt_arbrain.sim import ik, make_scene
from bt_arbrain.sim.robot import HOME_Q
from bt_arbrain.sim.world import SimWorld


def _drift_mm(world: SimWorld, ids: list[str], seconds: float) -> list[float]:
    start = [world.pose(i)[:3, 3].copy() for i in ids]
    world.step(int(round(seconds * 240)))
    return [float(np.linalg.norm(world.pose(i)[:3, 3] - a)) * 1000.0 for i, a in zip(ids, start)]


def test_bricks_touching_end_to_end_under_a_third_do_not_creep():
    """Two bricks end to end with a third across them: a pyramid's base row and a brick
    on it, as a pyramid scene's bricks (anchored). Unanchored, pybullet lets the pair
    creep about 1 mm a minute."""
    scene = make_scene("pyramid-flat", 0)
    try:
        world, h, length = scene.world, BRICK.size[2], BRICK.size[0]
        for name, xyz in (("brick_0", (0.5, 0.0, h / 2)), ("brick_1", (0.5 + length, 0.0, h / 2)),
                          ("brick_2", (0.5 + length / 2, 0.0, 1.5 * h + 0.0001)),
                          ("brick_3", (0.35, 0.3, h / 2)), ("brick_4", (0.45, 0.3, h / 2)),
                          ("brick_5", (0.55, 0.3, h / 2))):  # the others out of the way
            world.set_xyzyaw(name, (*xyz, 0.0))
        world.step(1)
        drift = _drift_mm(world, ["brick_0", "brick_1", "brick_2"], 60.0)
        assert max(drift) < 0.3, drift
    finally:
        scene.close()


def test_cached_contact_queries_follow_every_step():
    """contact_force and held_body are computed once per physics step: within a step the
    value is reused, after one it is pybullet's new one."""
    scene = make_scene("pick-place", 0)
    try:
        robot = scene.robot
        robot.reset(ik(robot, [0.45, 0.25, -0.004, 0.0]))  # fingertips into the table
        robot.hold(2)
        pressed = robot.contact_force()
        assert pressed[2] > 1.0
        pressed[:] = 0.0  # a caller changing the returned array does not change the cache
        assert robot.contact_force()[2] > 1.0
        robot.reset(HOME_Q)  # a teleport changes no contact until the next step
        assert robot.contact_force()[2] > 1.0
        before = scene.world.generation
        robot.hold(2)
        assert scene.world.generation == before + 2
        assert np.allclose(robot.contact_force(), 0.0) and robot.held_body() is None
    finally:
        scene.close()

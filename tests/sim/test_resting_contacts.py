"""Boxes at rest stay where they are, and per-step contact queries agree with pybullet."""
from __future__ import annotations

import numpy as np
import pybullet as p

from bt_arbrain.catalog import BRICK
from bt_arbrain.sim import bodies, ik, make_scene
from bt_arbrain.sim.robot import HOME_Q
from bt_arbrain.sim.world import SimWorld


def test_bricks_touching_end_to_end_under_a_third_do_not_creep():
    """Two bricks end to end with a third across them: a pyramid's base row and a brick
    on it. Without friction anchors pybullet lets the pair creep about 1 mm a minute."""
    world = SimWorld()
    try:
        h = BRICK.size[2]
        uids = [bodies.box(world.cid, BRICK.size, BRICK.mass, bodies.COLORS["tan"], pos)
                for pos in ((0.5, 0.0, h / 2), (0.5 + BRICK.size[0], 0.0, h / 2),
                            (0.5 + BRICK.size[0] / 2, 0.0, 1.5 * h + 0.0001))]
        world.step(1)
        start = [np.asarray(p.getBasePositionAndOrientation(u, physicsClientId=world.cid)[0]) for u in uids]
        world.step(240 * 60)
        end = [np.asarray(p.getBasePositionAndOrientation(u, physicsClientId=world.cid)[0]) for u in uids]
        drift_mm = [float(np.linalg.norm(b - a)) * 1000.0 for a, b in zip(start, end)]
        assert max(drift_mm) < 0.3, drift_mm
    finally:
        world.close()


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

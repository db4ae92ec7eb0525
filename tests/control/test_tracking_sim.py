"""The controller on the simulated Panda (sim.make_scene): reach targets over the workspace."""
from __future__ import annotations

import math

import numpy as np

from bt_arbrain.control import LinearTrajectory, MotionExecutor
from bt_arbrain.control.kinematics import wrist_friendly_yaw
from bt_arbrain.geometry import pose_from_xyzyaw, xyzyaw_of

TRANSIT_Z = 0.35
#: Horizontal room (m) the hand needs around an object's footprint when it is low.
CLEARANCE = 0.12


def sample_targets(objects: dict, n: int, rng: np.random.Generator) -> list[tuple[float, float, float, float]]:
    """Targets in x 0.35-0.7, y +-0.28, z 0.02-0.35 with a random (wrist-friendly) yaw,
    redrawn while the hand would sit in one of the scene's objects."""
    out = []
    while len(out) < n:
        x, y, z = rng.uniform(0.35, 0.7), rng.uniform(-0.28, 0.28), rng.uniform(0.02, 0.35)
        blocked = any(
            math.hypot(x - o["pose"][0, 3], y - o["pose"][1, 3]) < 0.5 * math.hypot(*o["extent"][:2]) + CLEARANCE
            and z < o["pose"][2, 3] + 0.5 * o["extent"][2] + 0.15
            for o in objects.values()
        )
        if not blocked:
            # A top-down grasp is symmetric under a half turn: take the wrist-friendly twin.
            out.append((x, y, z, wrist_friendly_yaw(rng.uniform(-math.pi, math.pi), x, y)))
    return out


def test_reaches_20_workspace_targets_within_1mm(pick_place, kin, sim_ctrl):
    robot = pick_place.robot
    q_cmd = robot.joint_positions()
    for target in sample_targets(pick_place.ground_truth(), 20, np.random.default_rng(0)):
        here = xyzyaw_of(kin.fk(q_cmd))
        # Up, across (turning), down: straight lines at low height would sweep through objects.
        for waypoint in ((*here[:2], TRANSIT_Z, here[3]), (*target[:2], TRANSIT_Z, target[3]), target):
            T_goal = pose_from_xyzyaw(waypoint)
            ex = MotionExecutor(robot, sim_ctrl, LinearTrajectory(kin.fk(q_cmd), T_goal), q_start=q_cmd)
            while not ex.step():
                pass
            q_cmd = ex.q_command
            assert ex.result.converged, (waypoint, ex.result)
        T = kin.fk(robot.joint_positions())
        assert np.linalg.norm(T[:3, 3] - T_goal[:3, 3]) <= 1e-3
        assert ex.result.rot_err <= math.radians(0.1)

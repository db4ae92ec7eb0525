"""The controller on the pybullet Panda: reach targets spread over the workspace."""
from __future__ import annotations

import math

import numpy as np

from bt_arbrain.control import LinearTrajectory, MotionExecutor
from bt_arbrain.control.kinematics import wrist_friendly_yaw
from bt_arbrain.geometry import pose_from_xyzyaw


def test_reaches_20_workspace_targets_within_1mm(arm, kin, sim_ctrl):
    rng = np.random.default_rng(0)
    q_cmd = arm.joint_positions()
    for _ in range(20):
        x, y, z = rng.uniform(0.35, 0.7), rng.uniform(-0.28, 0.28), rng.uniform(0.02, 0.35)
        # A top-down grasp is symmetric under a half turn: pick the wrist-friendly twin.
        yaw = wrist_friendly_yaw(rng.uniform(-math.pi, math.pi), x, y)
        T_goal = pose_from_xyzyaw((x, y, z, yaw))
        ex = MotionExecutor(arm, sim_ctrl, LinearTrajectory(kin.fk(q_cmd), T_goal), q_start=q_cmd)
        while not ex.step():
            pass
        q_cmd = ex.q_command
        T = kin.fk(arm.joint_positions())
        assert ex.result.converged, ex.result
        assert np.linalg.norm(T[:3, 3] - T_goal[:3, 3]) <= 1e-3
        assert ex.result.rot_err <= math.radians(0.1)

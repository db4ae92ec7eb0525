"""Helpers shared by the controller's tests (a uniquely named module: every tests/ folder
has a conftest.py, so importing "conftest" by name would pick the wrong one)."""
from __future__ import annotations

import os

import numpy as np
import pybullet_data

from bt_arbrain.control import PandaKinematics

URDF = os.path.join(pybullet_data.getDataPath(), "franka_panda", "panda.urdf")


def random_q(kin: PandaKinematics, rng: np.random.Generator) -> np.ndarray:
    return rng.uniform(kin.limits.lower, kin.limits.upper)


def hold(robot, q: np.ndarray, steps: int) -> None:
    """Command q for `steps` periods (the gripper moves meanwhile)."""
    for _ in range(steps):
        robot.command(q)

"""Fixtures for the controller's tests: the kinematic model and seeded sim scenes."""
from __future__ import annotations

import os

import numpy as np
import pybullet_data
import pytest

from bt_arbrain.control import CartesianQPController, PandaKinematics
from sim import SimRobot, make_scene


URDF = os.path.join(pybullet_data.getDataPath(), "franka_panda", "panda.urdf")


@pytest.fixture(scope="session")
def kin() -> PandaKinematics:
    return PandaKinematics(URDF, ee_frame=SimRobot.ee_frame)


@pytest.fixture
def sim_ctrl(kin) -> CartesianQPController:
    return CartesianQPController(kin, dt=SimRobot.control_period)


@pytest.fixture
def pick_place():
    scene = make_scene("pick-place", seed=0)
    yield scene
    scene.close()


def random_q(kin: PandaKinematics, rng: np.random.Generator) -> np.ndarray:
    return rng.uniform(kin.limits.lower, kin.limits.upper)


def hold(robot, q: np.ndarray, steps: int) -> None:
    """Command q for `steps` periods (the gripper moves meanwhile)."""
    for _ in range(steps):
        robot.command(q)

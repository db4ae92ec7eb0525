"""Fixtures for the controller's tests: the kinematic model and seeded sim scenes."""
from __future__ import annotations

import pytest
from control_helpers import URDF

from bt_arbrain.control import CartesianQPController, PandaKinematics
from bt_arbrain.sim import DT, SimRobot, make_scene
from bt_arbrain.sim.robot import CONTROL_SUBSTEPS


@pytest.fixture(scope="session")
def kin() -> PandaKinematics:
    return PandaKinematics(URDF, ee_frame=SimRobot.ee_frame)


@pytest.fixture
def sim_ctrl(kin) -> CartesianQPController:
    return CartesianQPController(kin, dt=DT * CONTROL_SUBSTEPS)  # a default scene's control period


@pytest.fixture
def pick_place():
    scene = make_scene("pick-place", seed=0)
    yield scene
    scene.close()

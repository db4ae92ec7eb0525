import numpy as np
import pytest

from bt_arbrain.control import CartesianQPController, PandaKinematics
from bt_arbrain.control.limits import FER_READY

from control_arm import URDF, PybulletArm


@pytest.fixture(scope="session")
def kin() -> PandaKinematics:
    return PandaKinematics(URDF)


@pytest.fixture
def arm():
    a = PybulletArm(FER_READY)
    yield a
    a.close()


@pytest.fixture
def sim_ctrl(kin) -> CartesianQPController:
    return CartesianQPController(kin, dt=PybulletArm.control_period)


def random_q(kin: PandaKinematics, rng: np.random.Generator) -> np.ndarray:
    return rng.uniform(kin.limits.lower, kin.limits.upper)

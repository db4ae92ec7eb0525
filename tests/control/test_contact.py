"""Contact mode on the simulated Panda: the eraser of the clean-board scene, held (sticky
grasp, to take grasp physics out), pressed on the board; force from SimRobot.contact_force()."""
from __future__ import annotations

import numpy as np
import pytest
from control_helpers import hold

from bt_arbrain.control import (
    ContactController,
    ContactParams,
    ControlError,
    LinearTrajectory,
    MotionExecutor,
    PathTrajectory,
    execute,
)
from bt_arbrain.control.contact import MAX_LOOP_GAIN, PRESS_STIFFNESS, admittance_for
from bt_arbrain.control.kinematics import wrist_friendly_yaw
from bt_arbrain.geometry import pose_from_xyzyaw, yaw_of
from bt_arbrain.sim import make_scene


@pytest.fixture
def board_scene():
    scene = make_scene("clean-board", seed=0, options={"sticky_grasp": "1"})
    yield scene
    scene.close()


def eraser_over_board(scene, kin, ctrl, height: float = 0.01) -> tuple[np.ndarray, np.ndarray, float]:
    """Pick the eraser up and hold it `height` above the board, 5 cm left of its centre.
    Returns that pose, the joint command there and the grasp-frame height at contact."""
    robot, truth = scene.robot, scene.ground_truth()
    eraser, board = truth["eraser"]["pose"], truth["board"]
    x, y, z = eraser[:3, 3]
    yaw = wrist_friendly_yaw(yaw_of(eraser), x, y)
    q = robot.joint_positions()
    for pose in ((x, y, 0.1, yaw), (x, y, z, yaw)):
        q = execute(robot, ctrl, LinearTrajectory(kin.fk(q), pose_from_xyzyaw(pose)), q_start=q).q_command
    robot.gripper_grasp(0.04, 40.0)
    hold(robot, q, 240)
    # The grasp frame sits at the eraser's centre: contact when it is half a thickness up.
    z_contact = board["pose"][2, 3] + 0.5 * board["extent"][2] + 0.5 * truth["eraser"]["extent"][2]
    centre = board["pose"][:3, 3]
    T = pose_from_xyzyaw((centre[0] - 0.05, centre[1], z_contact + height, 0.0))
    for pose in (pose_from_xyzyaw((x, y, 0.1, yaw)), T):
        q = execute(robot, ctrl, LinearTrajectory(kin.fk(q), pose), q_start=q).q_command
    return T, q, z_contact


def press(robot, cc: ContactController, T: np.ndarray, q: np.ndarray, steps: int) -> np.ndarray:
    """Hold x, y, yaw at T while the admittance loop finds the surface."""
    for _ in range(steps):
        q = cc.step(q, T, np.zeros(6), robot.contact_force())
        robot.command(q)
    return q


def test_wipe_holds_the_normal_force(board_scene, kin, sim_ctrl):
    robot = board_scene.robot
    T0, q, z_contact = eraser_over_board(board_scene, kin, sim_ctrl)
    cc = ContactController(sim_ctrl, z_contact=z_contact)
    q = press(robot, cc, T0, q, 240)
    assert abs(cc.force_error) < 1.0
    T1 = T0.copy()
    T1[0, 3] += 0.10
    ex = MotionExecutor(robot, sim_ctrl, PathTrajectory([T0, T1, T0], v_max=0.1), contact=cc, q_start=q)
    forces = []
    while not ex.step():
        forces.append(robot.contact_force()[2])
    assert ex.result.converged
    assert np.all(np.abs(np.array(forces) - 10.0) <= 3.0), (min(forces), max(forces))
    assert board_scene.referee.progress() > 0.0  # the stroke erased ink


def test_a_longer_control_period_lowers_the_admittance_to_keep_its_loop_gain():
    default = ContactParams().admittance
    assert admittance_for(default, 1 / 240) == default  # the defaults sit at the bound: unchanged
    for dt in (2 / 240, 3 / 240, 0.01):
        k = admittance_for(default, dt)
        assert k < default and k * PRESS_STIFFNESS * dt == pytest.approx(MAX_LOOP_GAIN)
    assert admittance_for(0.0005, 2 / 240) == 0.0005  # a gentle one is left alone


def test_force_over_bound_is_a_safe_stop(board_scene, kin, sim_ctrl):
    with pytest.raises(ValueError):
        ContactController(sim_ctrl, 0.0, ContactParams(force=10.0, max_force=5.0))
    T0, q, z_contact = eraser_over_board(board_scene, kin, sim_ctrl)
    cc = ContactController(sim_ctrl, z_contact=z_contact, params=ContactParams(max_force=10.5, filter_tau=0.0))
    q = press(board_scene.robot, cc, T0, q, 240)  # in contact, near 10 N
    cc.z_ref -= 0.002  # a 2 mm press: ~100 N under position control
    with pytest.raises(ControlError, match="over its bound"):
        press(board_scene.robot, cc, T0, q, 60)


def test_missing_surface_is_a_safe_stop(board_scene, kin, sim_ctrl):
    T0, q, z_contact = eraser_over_board(board_scene, kin, sim_ctrl, height=0.05)
    cc = ContactController(sim_ctrl, z_contact=z_contact + 0.05, params=ContactParams(max_depth=0.005))
    with pytest.raises(ControlError, match="no contact"):
        press(board_scene.robot, cc, T0, q, 2000)

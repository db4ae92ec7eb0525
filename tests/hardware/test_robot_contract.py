"""The contract every `Robot` implementation passes, run on the pybullet `SimRobot` and on
`FrankaRobot` against franky-sim (a simulator speaking the libfranka protocol).

What franky-sim cannot show is not tested here (docs/hardware.md): contact force (it
reports zero), a real-time kernel's timing, the sign of the force estimate on an FR3.
"""
from __future__ import annotations

from typing import Iterator

import numpy as np
import pytest
from franka_env import home

from bt_arbrain.hardware.contract import drive_line, hold, static_error
from bt_arbrain.robot import Robot
from bt_arbrain.sim import make_scene

#: Stated tracking errors of a 20 cm line at 0.15 m/s (m): the largest distance of the
#: measured grasp point from the line, and its final distance from the goal, on top of the
#: robot's own static error (a held target's; franky-sim's joint servo leaves a few mm).
CROSS_TRACK = 0.001
FINAL = 0.001


@pytest.fixture(params=["sim", "franka"])
def robot(request: pytest.FixtureRequest) -> Iterator[Robot]:
    if request.param == "sim":
        scene = make_scene("pick-place", 0, {})
        yield scene.robot
        scene.close()
    else:
        from bt_arbrain.hardware.franka import FrankaRobot

        with FrankaRobot(request.getfixturevalue("franky_sim")) as arm:
            # The server outlives the test: start from its posture at power-on, streamed
            # there smoothly (a joint-space move through the same shaping).
            home(arm)
            yield arm


def test_is_a_robot_with_its_arms_model(robot):
    assert isinstance(robot, Robot)
    assert robot.arm_model in ("fer", "fr3") and len(robot.joint_names) == 7
    assert robot.joint_positions().shape == (7,) and robot.joint_velocities().shape == (7,)


def test_each_command_advances_the_robot_clock_by_one_period(robot):
    q = robot.joint_positions()
    robot.command(q)  # the first call may resynchronise with a stream already running
    t0 = robot.time()
    hold(robot, q, 200 * robot.control_period)
    assert robot.time() - t0 == pytest.approx(200 * robot.control_period, abs=1.5 * robot.control_period)


def test_a_cartesian_line_is_tracked_within_the_stated_error_and_every_limit_holds(robot):
    base = static_error(robot)
    run = drive_line(robot, (0.0, 0.20, 0.0))
    assert run.reached
    assert run.cross_track <= base + CROSS_TRACK, run
    assert run.final_error <= base + FINAL, run
    assert run.beyond_limits == 0.0 and run.speed_fraction <= 1.0, run


def test_preempted_motion_comes_to_rest_smoothly(robot):
    run = drive_line(robot, (0.0, -0.20, 0.0), stop_after=0.6)
    assert not run.reached and run.beyond_limits == 0.0
    # At rest: held for 0.3 s more, no joint moves (measured positions; franky-sim's joint 7
    # reports a velocity while standing still).
    q = robot.joint_positions()
    hold(robot, q, 0.3)
    assert float(np.max(np.abs(robot.joint_positions() - q))) < 1e-3


def _settle_gripper(robot: Robot, seconds: float = 3.0) -> float:
    q = robot.joint_positions()
    last, still = robot.gripper_width(), 0
    for _ in range(int(seconds / robot.control_period)):
        robot.command(q)
        width = robot.gripper_width()
        still = still + 1 if abs(width - last) < 2e-4 and not robot.gripper_busy() else 0
        last = width
        if still * robot.control_period >= 0.15:
            break
    return last


def test_gripper_opens_closes_and_reports_its_width(robot):
    robot.gripper_open(0.08)
    assert _settle_gripper(robot) > 0.075
    robot.gripper_grasp(0.0, 20.0)
    assert _settle_gripper(robot) < 0.005
    robot.gripper_open(0.04)
    assert _settle_gripper(robot) == pytest.approx(0.04, abs=0.003)

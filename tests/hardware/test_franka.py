"""FrankaRobot against franky-sim: the streamed commands keep the FR3's bounds, the skills
that need no contact force run alone on it, and a dead address fails fast."""
from __future__ import annotations

import time
from typing import Iterator

import numpy as np
import pytest
from franka_env import FRANKA_MISSING, FRANKY_SIM_START, home, loopback_for_worker, start_franky_sim, stop
from py_trees.common import Status

from bt_arbrain.hardware.contract import drive_line, hold
from bt_arbrain.skills.alone import run_alone
from bt_arbrain.skills.context import SkillContext
from bt_arbrain.types import AtomicAction

#: Floating-point room on a bound the follower meets exactly.
AT_BOUND = 1.0 + 1e-6


@pytest.fixture
def arm(franky_sim: str) -> Iterator:
    from bt_arbrain.hardware.franka import FrankaRobot

    with FrankaRobot(franky_sim) as robot:
        home(robot)
        yield robot


def test_streamed_commands_keep_the_fr3_bounds_through_motion_and_preemption(arm):
    drive_line(arm, (0.10, 0.10, -0.10), v_max=0.25)
    drive_line(arm, (-0.10, -0.10, 0.10), v_max=0.25, stop_after=0.3)
    hold(arm, arm.joint_positions(), 0.2)
    stats = arm.monitor.stats()
    assert stats.periods > 1000
    assert stats.velocity <= AT_BOUND and stats.acceleration <= AT_BOUND and stats.jerk <= AT_BOUND, stats
    assert stats.outside == 0.0


def test_a_joint_jump_commanded_is_streamed_smoothly(arm):
    """Even a target 0.3 rad away, sent at once, reaches the arm within the bounds."""
    target = FRANKY_SIM_START + np.array([0.3, 0.0, 0.0, 0.0, 0.0, 0.0, -0.3])
    hold(arm, target, 1.5)
    assert np.max(np.abs(arm.joint_positions() - target)) < 5e-3
    stats = arm.monitor.stats()
    assert stats.acceleration <= AT_BOUND and stats.jerk <= AT_BOUND, stats


@pytest.mark.parametrize("action, needs", [
    (AtomicAction("move", xi={"pose": [0.50, 0.10, 0.40, 0.3]}), "ee_at_pose"),
    (AtomicAction("rotate", xi={"yaw": -0.4}), "ee_yaw_at"),
    (AtomicAction("lift", xi={"z": 0.45}), "object_lifted"),
    (AtomicAction("release"), "gripper_open"),
])
def test_a_skill_that_needs_no_contact_force_runs_alone_on_the_fr3(arm, action, needs):
    run = run_alone(action, SkillContext.create(arm), max_seconds=15.0)
    assert run.status == Status.SUCCESS, run.message
    names = [name for name, _, _ in run.checks]
    assert needs in names and run.verified, run.checks


def test_close_on_nothing_ends_closed_and_says_nothing_is_held(arm):
    run = run_alone(AtomicAction("close", kappa={"width": 0.04}), SkillContext.create(arm), max_seconds=15.0)
    assert arm.gripper_width() < 0.005
    assert run.status == Status.FAILURE or not run.verified, run


def test_an_address_where_no_arm_answers_fails_within_the_connect_timeout():
    from bt_arbrain.hardware.franka import FrankaRobot, FrankaSettings, FrankaUnavailable

    t0 = time.monotonic()
    with pytest.raises(FrankaUnavailable, match="no Franka answers"):
        FrankaRobot("127.0.0.250", FrankaSettings(connect_timeout=1.0))
    assert time.monotonic() - t0 < 3.0


@pytest.mark.skipif(FRANKA_MISSING is not None, reason=str(FRANKA_MISSING))
def test_an_arm_that_goes_away_mid_motion_is_a_fault_on_one_line(tmp_path):
    """The server dies while the brain streams: the next command raises FrankaFault with
    one line (the command line prints it and exits 1), within the stall timeout."""
    from bt_arbrain.hardware.franka import FrankaFault, FrankaRobot

    server = start_franky_sim(loopback_for_worker(41), tmp_path / "server.log")
    try:
        arm = FrankaRobot(loopback_for_worker(41))
        q = arm.joint_positions()
        hold(arm, q, 0.2)
        server.kill()
        t0 = time.monotonic()
        with pytest.raises(FrankaFault) as fault:
            hold(arm, q, 3.0)
        assert time.monotonic() - t0 < 2.5
        assert "\n" not in str(fault.value) and str(fault.value).startswith("franka")
        arm.close()
    finally:
        stop(server)

"""Move: specification (pure) and execution in the simulator."""
from __future__ import annotations

import math

import numpy as np
import pytest
from py_trees.common import Status
from skill_helpers import HOME, act

from bt_arbrain import skills
from bt_arbrain.geometry import wrap_angle, yaw_of
from bt_arbrain.hand import HandState
from bt_arbrain.types import Condition

Move = skills.get("move")


def test_pose_move_spec():
    a = act("move", xi={"pose": [0.55, 0.1, 0.2, math.pi / 2]})
    Move.validate(a)
    assert Move.predict(HOME, a) == HandState((0.55, 0.1, 0.2, math.pi / 2))
    terms = Move.cost_terms(HOME, a)
    assert terms.d == pytest.approx(math.dist(HOME.pose[:3], (0.55, 0.1, 0.2)))
    assert terms.theta == pytest.approx(math.pi / 2) and terms.g == 0
    assert Move.verification(a) == [Condition("ee_at_pose", {"pose": [0.55, 0.1, 0.2, math.pi / 2]})]


def test_path_costs_are_summed_along_the_path():
    path = [[0.45, 0.1, 0.3, 0.5], [0.55, 0.1, 0.3, 0.0], [0.55, 0.0, 0.3, 0.0]]
    terms = Move.cost_terms(HOME, act("move", xi={"path": path}))
    assert terms.d == pytest.approx(0.3) and terms.theta == pytest.approx(1.0)


def test_contact_move_checks_position_in_the_plane_and_the_contact():
    a = act("move", xi={"path": [[0.5, 0, 0.01, 0], [0.6, 0, 0.01, 0]]}, kappa={"mode": "contact", "force": 10.0})
    Move.validate(a)
    names = [c.name for c in Move.verification(a)]
    assert names == ["ee_at_pose", "in_contact"]
    assert Move.verification(a)[0].args["check_z"] is False


# ---- in the simulator -------------------------------------------------------------------

def test_move_reaches_poses_within_2mm(skill_bench):
    bench = skill_bench("pick-place", blocks="1")
    for pose in ([0.45, 0.15, 0.25, 0.0], [0.55, -0.10, 0.12, 1.0], [0.35, 0.05, 0.35, -0.6]):
        a = act("move", xi={"pose": pose})
        run = bench.run(a)
        assert run.status == Status.SUCCESS, run.message
        assert np.linalg.norm(run.state.ee_pose[:3, 3] - pose[:3]) < 0.002
        assert abs(wrap_angle(yaw_of(run.state.ee_pose) - pose[3])) < 0.01
        assert bench.check(Move.verification(a)[0])[0]


def test_move_along_a_path_ends_at_its_last_waypoint(skill_bench):
    bench = skill_bench("pick-place", blocks="1")
    path = [[0.40, 0.15, 0.20, 0.0], [0.50, 0.15, 0.20, 0.0], [0.50, 0.25, 0.15, 0.5]]
    run = bench.run(act("move", xi={"path": path}))
    assert run.status == Status.SUCCESS, run.message
    assert np.linalg.norm(run.state.ee_pose[:3, 3] - path[-1][:3]) < 0.002


@pytest.mark.parametrize("substeps", [1, 2])
def test_contact_move_keeps_pressing_while_it_wipes(skill_bench, substeps):
    """At 240 Hz control and at 120 Hz, where the admittance gain is lowered to keep its
    loop gain (with the 240 Hz gain the fingers bounced: 0-28 N, no contact in 40 % of
    the periods)."""
    bench = skill_bench("pick-place", blocks="1", control_substeps=str(substeps))
    z = 0.0  # the fingertips reach ~1 cm below the grasp frame: contact is above the path's z
    setup = [act("move", xi={"pose": [0.45, 0.18, 0.05, 0.0]}), act("close", kappa={"width": 0.0}),
             act("descend", xi={"z": -0.02})]
    assert [r.status for r in bench.run_all(setup)] == [Status.SUCCESS] * 3
    wipe = act("move", xi={"path": [[0.45, 0.18, z, 0.0], [0.53, 0.18, z, 0.0], [0.53, 0.24, z, 0.0]], "speed": 0.05},
               kappa={"mode": "contact", "force": 10.0})
    measure = bench.robot.contact_force
    forces = []
    bench.robot.contact_force = lambda: forces.append(measure()) or forces[-1]
    run = bench.run(wipe)
    assert run.status == Status.SUCCESS, run.message
    assert 4.0 < run.state.force[2] < 16.0
    pressing = np.array(forces[len(forces) // 4:])[:, 2]  # once the stroke is under way
    assert pressing.min() > 4.0 and pressing.std() < 1.5, (pressing.min(), pressing.std())
    assert all(bench.check(c)[0] for c in Move.verification(wipe)), [bench.check(c) for c in Move.verification(wipe)]

"""Push (the new action): specification (pure) and tipping bricks in the simulator."""
from __future__ import annotations

import math

import numpy as np
import pytest
from py_trees.common import Status
from skill_helpers import HOME, act

from bt_arbrain import skills
from bt_arbrain.composition.pyramid import ROLL_CONTACT_ABOVE, ROLL_FORCE, ROLL_OFFSET, ROLL_SPEED, ROLL_TRAVEL
from bt_arbrain.hand import HandState
from bt_arbrain.skills.push import TIP_HEIGHT

Push = skills.get("push")
PATH = [[0.5, -0.08, 0.065, 0.0], [0.5, 0.02, 0.065, 0.0]]


def test_push_spec():
    a = act("push", "brick_0", xi={"path": PATH})
    Push.validate(a)
    assert Push.predict(HOME, a) == HandState((0.5, 0.02, 0.065, 0.0), "closed", "")
    terms = Push.cost_terms(HOME, a)
    assert terms.g == 1 and terms.d == pytest.approx(
        ((0.05**2 + 0.08**2 + 0.235**2) ** 0.5) + 0.1)
    assert Push.cost_terms(HandState(HOME.pose, "closed"), a).g == 0  # already closed
    assert [c.name for c in Push.verification(a)] == ["object_tipped_flat"]


# ---- in the simulator -------------------------------------------------------------------
def push_path(truth: dict, brick_id: str, height: float) -> list[list[float]]:
    """A straight push along the brick's thin (thickness, z) axis, from 9 cm before its
    centre to 3 cm past it, taking the direction whose path keeps clear of other objects."""
    T = truth[brick_id]["pose"]
    centre = T[:3, 3]
    axis = T[:3, 2].copy()
    axis[2] = 0.0
    axis /= np.linalg.norm(axis)
    others = [v["pose"][:2, 3] for k, v in truth.items() if k != brick_id and v["concept"] == "brick"]

    def clearance(d: np.ndarray) -> float:
        samples = [centre[:2] + s * d[:2] for s in np.linspace(-0.12, 0.03, 16)]
        return min(np.linalg.norm(p - o) for p in samples for o in others)

    d = max((axis, -axis), key=clearance)
    yaw = math.atan2(d[1], d[0])
    start, end = centre - 0.09 * d, centre + 0.03 * d
    return [[start[0], start[1], height, yaw], [end[0], end[1], height, yaw]]


def test_push_tips_a_vertical_brick_flat(skill_bench):
    """The shove: a push across the brick at its tipping height."""
    bench = skill_bench("pyramid-irregular", seed=0, irregular="3")
    truth = bench.truth()
    assert truth["brick_4"]["state"] == "vertical"
    path = push_path(truth, "brick_4", TIP_HEIGHT["vertical"])
    x, y, _, yaw = path[0]
    approach = [act("move", xi={"pose": [x, y, 0.12, yaw]}), act("descend", xi={"z": path[0][2]})]
    _tips_flat(bench, "brick_4", approach, act("push", "brick_4", xi={"path": path}))


def test_a_pressing_push_rolls_a_brick_on_its_side_flat(skill_bench):
    """The roll, the way the pyramid composer tips a brick lying on its side: the shut
    fingers land on its top face and drag it, pressing, over its far edge (a shove at the
    face tips side bricks about one time in four, docs/reasoning.md)."""
    bench = skill_bench("pyramid-irregular", seed=0, irregular="3")
    truth = bench.truth()
    assert truth["brick_3"]["state"] == "side"
    start, end = push_path(truth, "brick_3", 0.0)  # its direction: the clearer side
    d = np.asarray(end[:2]) - np.asarray(start[:2])
    d /= np.linalg.norm(d)
    T = truth["brick_3"]["pose"]
    top = float(T[2, 3] + (np.abs(T[:3, :3]) @ np.asarray(truth["brick_3"]["extent"]))[2] / 2.0)
    a = T[:2, 3] + ROLL_OFFSET * d
    b = a + ROLL_TRAVEL["side"] * d
    yaw = math.atan2(d[1], d[0])
    z = top + ROLL_CONTACT_ABOVE
    approach = [act("move", xi={"pose": [a[0], a[1], 0.12, yaw]}),
                act("descend", "brick_3", xi={"z": top - 0.005},
                    kappa={"stop_on_contact": True, "pregrasp_width": 0.0})]
    roll = act("push", "brick_3", xi={"path": [[a[0], a[1], z, yaw], [b[0], b[1], z, yaw]], "speed": ROLL_SPEED},
               kappa={"press_force": ROLL_FORCE})
    _tips_flat(bench, "brick_3", approach, roll)


def _tips_flat(bench, brick_id: str, approach: list, push) -> None:
    (tipped,) = Push.verification(push)
    assert not bench.check(tipped)[0]  # standing before
    assert [r.status for r in bench.run_all(approach)] == [Status.SUCCESS] * 2
    run = bench.run(push)
    assert run.status == Status.SUCCESS, run.message
    assert bench.run(act("lift", xi={"z": 0.15})).status == Status.SUCCESS
    bench.scene.world.settle(0.5)
    assert bench.truth(brick_id)["state"] == "flat"  # simulator ground truth
    ok, reason = bench.check(tipped)
    assert ok, reason

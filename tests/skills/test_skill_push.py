"""Push (the new action): specification (pure) and tipping bricks in the simulator."""
from __future__ import annotations

import math

import numpy as np
import pytest
from py_trees.common import Status
from skill_helpers import HOME, act

from bt_arbrain import skills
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


@pytest.mark.parametrize("brick_id, state", [("brick_4", "vertical"), ("brick_3", "side")])
def test_push_tips_a_standing_brick_flat(skill_bench, brick_id, state):
    bench = skill_bench("pyramid-irregular", seed=0, irregular="3")
    truth = bench.truth()
    assert truth[brick_id]["state"] == state
    path = push_path(truth, brick_id, TIP_HEIGHT[state])
    push = act("push", brick_id, xi={"path": path})
    (tipped,) = Push.verification(push)
    assert not bench.check(tipped)[0]  # standing before
    x, y, _, yaw = path[0]
    approach = [act("move", xi={"pose": [x, y, 0.12, yaw]}), act("descend", xi={"z": path[0][2]})]
    assert [r.status for r in bench.run_all(approach)] == [Status.SUCCESS] * 2
    run = bench.run(push)
    assert run.status == Status.SUCCESS, run.message
    assert bench.run(act("lift", xi={"z": 0.15})).status == Status.SUCCESS
    bench.scene.world.settle(0.5)
    assert bench.truth(brick_id)["state"] == "flat"  # simulator ground truth
    ok, reason = bench.check(tipped)
    assert ok, reason

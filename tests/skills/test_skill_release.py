"""Release: specification (pure) and letting go in the simulator."""
from __future__ import annotations

import numpy as np
from py_trees.common import Status
from skill_helpers import act, pick

from bt_arbrain import skills
from bt_arbrain.hand import HandState

Release = skills.get("release")


def test_release_spec():
    start = HandState((0.5, -0.2, 0.08, 0.0), "closed", "red_block")
    a = act("release", "red_block", xi={"region": "bowl"}, kappa={"width": 0.07})
    Release.validate(a)
    assert Release.predict(start, a) == HandState(start.pose, "open", "")
    assert Release.cost_terms(start, a) == skills.CostTerms(0.0, 0.0, 1)
    gripper, released = Release.verification(a)
    assert gripper.args == {"width": 0.07}
    assert released.args == {"object": "red_block", "region": "bowl"}


# ---- in the simulator -------------------------------------------------------------------
def test_release_lets_go_of_the_block(skill_bench):
    bench = skill_bench("pick-place", blocks="1")
    origin = bench.position("red_block")
    carry = pick("red_block", bench.truth("red_block")["pose"], 0.04, lift_z=0.08)
    assert [r.status for r in bench.run_all(carry)] == [Status.SUCCESS] * 4
    release = act("release", "red_block", xi={"place": origin.tolist()})
    run = bench.run(release)
    assert run.status == Status.SUCCESS, run.message
    bench.scene.world.settle(0.5)  # let the dropped block come to rest
    assert bench.truth("red_block")["state"] == "on_table"
    assert np.linalg.norm(bench.position("red_block")[:2] - origin[:2]) < 0.02
    results = bench.verify(release)
    assert all(ok for ok, _ in results.values()), results
    assert bench.ctx.hand.gripper == "open" and bench.ctx.hand.holding == ""

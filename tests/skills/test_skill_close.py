"""Close: specification (pure) and grasps in the simulator."""
from __future__ import annotations

from py_trees.common import Status
from skill_helpers import HOME, act, pick

from bt_arbrain import skills
from bt_arbrain.catalog import BLOCK, BRICK
from bt_arbrain.hand import HandState

Close = skills.get("close")


def test_close_spec():
    a = act("close", "red_block", kappa={"width": 0.04})
    Close.validate(a)
    assert Close.predict(HOME, a) == HandState(HOME.pose, "closed", "red_block")
    assert Close.cost_terms(HOME, a) == skills.CostTerms(0.0, 0.0, 1)
    (cond,) = Close.verification(a)
    assert cond.name == "object_held" and cond.args == {"width": 0.04, "object": "red_block"}


# ---- in the simulator -------------------------------------------------------------------
def grasp(bench, obj_id: str, width: float):
    """Move above, descend and close on an object; returns the Close run and action."""
    move, descend, close, _ = pick(obj_id, bench.truth(obj_id)["pose"], width)
    assert [r.status for r in bench.run_all([move, descend])] == [Status.SUCCESS] * 2
    return bench.run(close), close


def test_close_grasps_a_4cm_block(skill_bench):
    bench = skill_bench("pick-place", blocks="1")
    run, close = grasp(bench, "red_block", BLOCK.size[1])
    assert run.status == Status.SUCCESS, run.message
    ok, reason = bench.check(Close.verification(close)[0])
    assert ok, reason
    assert bench.truth("red_block")["state"] == "held"
    assert bench.ctx.hand.gripper == "closed" and bench.ctx.hand.holding == "red_block"


def test_close_grasps_a_brick_across_its_width(skill_bench):
    bench = skill_bench("pyramid-flat")
    run, close = grasp(bench, "brick_0", BRICK.size[1])
    assert run.status == Status.SUCCESS, run.message
    assert bench.check(Close.verification(close)[0])[0]


def test_closing_on_nothing_executes_but_fails_its_verification(skill_bench):
    bench = skill_bench("pick-place", blocks="1")
    assert bench.run(act("move", xi={"pose": [0.45, 0.22, 0.02, 0.0]})).status == Status.SUCCESS
    close = act("close", "red_block", kappa={"width": 0.04})
    run = bench.run(close)
    assert run.status == Status.SUCCESS  # the fingers did close ...
    ok, reason = bench.check(Close.verification(close)[0])
    assert not ok and "nothing between the fingers" in reason  # ... on nothing

"""Selection: the cost model, exactness against brute force, feasibility rejections,
bounded search and the no-cost-selection ablation."""
import itertools
import math

import numpy as np
import pytest
import reasoning_scenes as scenes

from bt_arbrain.composition import compose
from bt_arbrain.geometry import object_pose
from bt_arbrain.grounding import RulesGrounder
from bt_arbrain.hand import HandState
from bt_arbrain.selection import PAPER_COST, Feasibility, SelectionError, plan, search, select, sequence_cost
from bt_arbrain.selection.evaluate import EvaluatedProblem
from bt_arbrain.types import ActionSequence, AtomicAction, ExecutionRecord, ObjectDescriptor

G = RulesGrounder()


def problems(command, scene):
    return compose(G.ground(command, scene), scene)


def test_cost_model_is_the_papers():
    model = PAPER_COST
    assert (model.alpha_d, model.alpha_theta, model.alpha_g) == (27.39, 2.72, 1.23)
    start = HandState((0.4, 0.0, 0.3, 0.0))
    actions = [AtomicAction("move", xi={"pose": [0.4, 0.5, 0.3, 1.0]}), AtomicAction("close", kappa={"width": 0.04})]
    cost, terms = sequence_cost(model, start, actions)
    assert (terms.d, terms.theta, terms.g) == (pytest.approx(0.5), pytest.approx(1.0), 1)
    assert cost == pytest.approx(27.39 * 0.5 + 2.72 + 1.23)


def every_candidate(problem):
    """All complete candidates of a drop-spot chain, built explicitly (order x options)."""
    resources = problem.resources
    for order in itertools.permutations(resources):
        per_step = [problem.options[(problem.slots[k].name, r)] for k, r in enumerate(order)]
        for choice in itertools.product(*per_step):
            actions, state = [], problem.start
            for option in choice:
                actions.append(problem.connect(state, option))
                actions += option.body
                state = option.exit
            yield ActionSequence(actions, label=" | ".join(o.label for o in choice))


def test_dp_equals_explicit_brute_force_for_three_blocks():
    scene = scenes.pick_place()
    (problem,) = problems("put all blocks in the bowl", scene)
    best, report = select(problem)
    explicit = list(every_candidate(problem))
    assert len(explicit) == report.candidates == 6 * 4 ** 3
    brute, brute_report = select(explicit, start=problem.start)
    assert best.cost == pytest.approx(brute.cost, abs=1e-9)
    assert brute_report.ranking[0]["cost"] == pytest.approx(best.cost)
    assert report.method == "exact-dp" and report.gap_bound == 0.0


@pytest.mark.parametrize("layout", ["flat", "irregular"])
def test_pyramid_dp_equals_brute_force_over_orders_and_assignments(layout):
    for problem in problems("build a pyramid", scenes.pyramid(layout)):
        ev = EvaluatedProblem(problem, PAPER_COST, Feasibility())
        exact, brute = search.exact(ev), search.brute_force(ev)
        assert exact.cost == pytest.approx(brute.cost, abs=1e-9)
        assert search.realise(ev, exact).cost == pytest.approx(exact.cost, abs=1e-9)


def test_reported_cost_is_the_chained_sequence_cost():
    scene = scenes.pyramid("irregular")
    best, report = select(problems("build a pyramid", scene))
    cost, _ = sequence_cost(PAPER_COST, HandState(scenes.HAND), best.actions)
    assert best.cost == pytest.approx(cost) == pytest.approx(report.cost)
    assert [r["cost"] for r in report.ranking] == sorted(r["cost"] for r in report.ranking)


def test_bounded_search_is_sandwiched_by_the_lower_bound():
    scene = scenes.random_blocks(6, seed=3)
    (problem,) = problems("put all blocks in the bowl", scene)
    exact, _ = select(problem)
    bounded, report = select(problem, exact_limit=0)
    assert "beam" in report.method and "2opt" in report.method
    assert report.lower_bound <= exact.cost + 1e-9 <= bounded.cost + 1e-9
    assert report.gap_bound == pytest.approx((bounded.cost - report.lower_bound) / report.lower_bound)


def test_block_out_of_reach_is_rejected_with_a_reason():
    blocks = [scenes.block("red", 0.45, 0.0), scenes.block("blue", 0.95, 0.0)]
    scene = scenes.pick_place(blocks)
    with pytest.raises(SelectionError, match="no complete feasible candidate") as err:
        select(problems("put all blocks in the bowl", scene))
    reasons = {r["reason"] for r in err.value.report.rejected}
    assert any("from the base axis" in r for r in reasons)


def test_ik_rejection_steers_to_another_grasp_yaw():
    scene = scenes.pick_place([scenes.block("red", 0.45, 0.0, yaw=0.1)])

    def banned(pose) -> bool:  # only yaw 0.1 + k pi/2, k != 0
        return abs(math.remainder(pose[3] - 0.1, 2 * math.pi)) > 1e-3

    best, report = select(problems("put the red block in the bowl", scene), feasibility=Feasibility(banned))
    yaws = {round(a.xi["pose"][3], 6) for a in best.actions if a.kind == "move" and "pose" in a.xi}
    assert all(abs(math.remainder(y - 0.1, 2 * math.pi)) > 1e-3 for y in yaws)
    assert any("not reachable (IK)" in r["reason"] for r in report.rejected)
    with pytest.raises(SelectionError):
        select(problems("put the red block in the bowl", scene), feasibility=Feasibility(lambda pose: False))


def test_object_on_top_of_a_block_blocks_its_grasp():
    scene = scenes.pick_place()
    red = scene.objects["red_block"].position
    scene.objects["yellow_cylinder"] = ObjectDescriptor(
        "yellow_cylinder", "cylinder", object_pose((red[0], red[1], 0.06), 0.0), np.array([0.04, 0.04, 0.04]))
    with pytest.raises(SelectionError) as err:
        select(problems("put the red block in the bowl", scene))
    assert any("collides with yellow_cylinder" in r["reason"] for r in err.value.report.rejected)


def test_lower_brick_of_a_stack_waits_for_the_top_one():
    top_first = problems("build a pyramid", scenes.pyramid("irregular"))[0]
    ev = EvaluatedProblem(top_first, PAPER_COST, Feasibility())
    assert {u.needs for u in ev.units if u.option.resource == "brick_3"} == {frozenset({"brick_4"})}
    assert all(not u.needs for u in ev.units if u.option.resource == "brick_4")


@pytest.mark.parametrize("mode", ["first", "random"])
def test_no_cost_selection_gives_a_feasible_but_costlier_plan(mode):
    scene = scenes.pyramid("irregular")
    full = plan("build a pyramid", scene)
    ablated = plan("build a pyramid", scene, mode=mode, seed=4)
    assert ablated.sequence.cost > full.sequence.cost * 1.01  # strictly costlier on this scene, by more than 1 %
    assert ablated.report.method in ("first-feasible", "random(seed=4)")
    assert sum(a.kind == "close" for a in ablated.sequence.actions) >= 6


def test_plan_is_one_call_and_respects_the_record():
    scene = scenes.pick_place()
    result = plan("put all blocks in the bowl", scene)
    assert result.task.family == "pick-place" and len(result.sequence.actions) == 21
    record = ExecutionRecord(verified_goals=["in:red_block:bowl", "in:green_block:bowl"])
    partial = plan("put all blocks in the bowl", scene, record)
    assert {a.goal for a in partial.sequence.actions} == {"in:blue_block:bowl"}
    record.mark_verified("in:blue_block:bowl")
    done = plan("put all blocks in the bowl", scene, record)
    assert done.done and done.sequence.actions == []
    with pytest.raises(ValueError, match="unknown selection mode"):
        plan("put all blocks in the bowl", scene, mode="fast")

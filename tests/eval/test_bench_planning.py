"""The planning benchmark's references: the independent pick-and-place reference costs a
plan exactly as the skills do, finds a hand-computed optimum, and the benchmark reports
signed gaps (a broken search or reference would show, not be clamped away)."""
from __future__ import annotations

import math

import numpy as np
import pytest

from bt_arbrain.catalog import BLOCK, BOWL
from bt_arbrain.composition import compose
from bt_arbrain.eval import bench_planning as bench
from bt_arbrain.eval.reference_pick_place import GRID_STEP, cost_of_actions, reference_optimum
from bt_arbrain.grounding import RulesGrounder
from bt_arbrain.selection import Feasibility, select
from bt_arbrain.selection.cost import PAPER_COST

MODEL = PAPER_COST


@pytest.mark.parametrize("n, seed", [(1, 0), (2, 3), (3, 1), (4, 2)])
def test_the_reference_costs_the_planners_plan_exactly_as_the_skills_do(n, seed):
    scene = bench.random_blocks(n, seed=seed)
    best, _ = select(compose(RulesGrounder().ground("put all blocks in the bowl", scene), scene), model=MODEL,
                     feasibility=Feasibility())
    assert cost_of_actions(scene, "bowl", best.actions, MODEL) == pytest.approx(best.cost, abs=1e-9)


def test_the_reference_optimum_of_one_block_is_the_hand_computed_one():
    """One cube right in front of the bowl's centre, the hand above it at its yaw: the best
    plan carries it straight to the grid spot nearest it, with no turn."""
    bx, by = bench.BOWL_XY[0], bench.BOWL_XY[1] - 0.20
    scene = bench.pick_place([bench.block("red", bx, by, 0.0)], hand=(bx, by, 0.35, 0.0))
    ref = reference_optimum(scene, "bowl", MODEL)
    reach = BOWL.inner_radius - math.hypot(*BLOCK.size[:2]) / 2.0 - 0.005
    spot_y = bench.BOWL_XY[1] - GRID_STEP * int(reach // GRID_STEP)  # the grid's row nearest the block
    assert ref.spots == (pytest.approx((bx, spot_y)),) and ref.yaws == (pytest.approx(0.0),)
    safe_z, grasp_z = 0.15, BLOCK.size[2] / 2.0
    release_z = BOWL.floor_thickness + BLOCK.size[2] / 2.0 + 0.01  # 1 cm above the floor (bowl on the table)
    d = (0.35 - safe_z) + 2 * (safe_z - grasp_z) + (spot_y - by) + (safe_z - release_z)
    assert ref.cost_s == pytest.approx(MODEL.alpha_d * d + 2 * MODEL.alpha_g, abs=1e-9)


def test_more_cubes_than_fit_side_by_side_are_refused_by_the_reference():
    with pytest.raises(ValueError, match="enumerates 1..4 blocks, not 5"):
        reference_optimum(bench.random_blocks(5, seed=0), "bowl", MODEL)


def test_a_case_reports_signed_gaps_and_the_search_is_optimal_over_its_candidates():
    kin = bench.PandaKinematics(bench.URDF)
    name, build, command = bench.CASES[0]
    row = bench.run_case(name, build, command, kin, MODEL, instances=2, repeats=1)
    assert row["instances"] == 2 and row["gap_composed_reference"].startswith("optimal over the composed candidates")
    assert row["gap_composed"]["min"] == pytest.approx(0.0, abs=1e-9) == row["gap_composed"]["max"]
    assert row["cost_disagreement_s"] == pytest.approx(0.0, abs=1e-9)
    # The composer's ring of drop spots costs at most a few per cent over the grid's best.
    assert -0.01 < row["gap_independent"]["min"] <= row["gap_independent"]["max"] < 0.05
    assert np.isfinite(row["latency_ms"])

"""Planning benchmark: latency, candidate count and optimality gaps of compose -> select
(grounding excepted) on hand-built SceneStates (no simulator), each case over INSTANCES
seeded scenes: pick-and-place with 3, 4, 6, 10 and 20 blocks, the 6-brick pyramid flat and
irregular, and tabletop tasks on 6 blocks and 3 bowls (matching colours, 4 blocks in
different corners, a 4-tower with a named top, the Sussman anomaly). Reachability uses the
Panda's IK (pinocchio), as on the robot.

Two gaps, both signed (J_plan - J_ref) / J_ref, min / mean / max over the instances:
- `gap_composed`: against plain enumeration of the same composed candidates with the same
  cost tables (n <= 7): 0 everywhere says the search is optimal over the composed
  candidates, not that the plan is optimal; beyond n = 7 the search's own bound instead;
- `gap_independent` (pick-and-place, <= 4 blocks): against `reference_pick_place`, which
  enumerates orders, grasp yaws and drop spots on a grid by itself and costs plans with its
  own statement of the cost, so it measures what the composer's candidate list leaves out.

    arbrain bench planning --json
    python -m bt_arbrain.eval.bench_planning

The scene builders below are also the reasoning tests' fixtures (tests/reasoning/reasoning_scenes.py).
Frames per docs/contracts.md: base frame, table at z = 0, metres, radians.
"""
from __future__ import annotations

import json
import math
import os
import statistics
import time
from dataclasses import asdict
from typing import Any, Callable

import numpy as np
import pybullet_data

from bt_arbrain.catalog import BLOCK, BOARD, BOWL, BRICK, ERASER, PYRAMID
from bt_arbrain.composition import compose
from bt_arbrain.control import PandaKinematics
from bt_arbrain.eval.progress import terminal_bar
from bt_arbrain.eval.reference_pick_place import cost_of_actions, reference_optimum
from bt_arbrain.geometry import object_pose, pose_from_xyzyaw, rot_z
from bt_arbrain.goal_language import parse_task
from bt_arbrain.grounding import GivenTaskGrounder, RulesGrounder
from bt_arbrain.selection import Feasibility, ik_reachable, select
from bt_arbrain.selection.cost import PAPER_COST, CostModel, sequence_cost
from bt_arbrain.selection.evaluate import EvaluatedProblem
from bt_arbrain.selection.search import brute_force, exhaustive
from bt_arbrain.types import ObjectDescriptor, Relation, RobotState, SceneState

HAND = (0.40, 0.0, 0.35, 0.0)
BOWL_XY = (0.45, 0.32)
PYRAMID_XY = (0.55, -0.22)


def robot(pose=HAND, width: float = 0.08) -> RobotState:
    return RobotState(q=np.zeros(7), gripper_width=width, ee_pose=pose_from_xyzyaw(pose))


def block(color: str, x: float, y: float, yaw: float = 0.0, suffix: str = "",
          state: str = "on_table") -> ObjectDescriptor:
    return ObjectDescriptor(f"{color}_block{suffix}", "block", object_pose((x, y, BLOCK.size[2] / 2), yaw),
                            BLOCK.extent, state, attrs={"color": color})


def bowl_object() -> ObjectDescriptor:
    d = 2 * (BOWL.inner_radius + BOWL.wall_thickness)
    return ObjectDescriptor("bowl", "bowl", object_pose((*BOWL_XY, BOWL.wall_height / 2), 0.0),
                            np.array([d, d, BOWL.wall_height]), "unknown")


def bowl_region() -> dict:
    return {"center": np.array([*BOWL_XY, BOWL.wall_height]), "radius": BOWL.inner_radius}


def pick_place(blocks: list[ObjectDescriptor] | None = None, hand=HAND) -> SceneState:
    """Three blocks (red, green, blue) in front of the robot and a bowl to the left."""
    blocks = blocks if blocks is not None else [
        block("red", 0.45, -0.05, 0.3), block("green", 0.55, 0.10, -0.5), block("blue", 0.62, -0.15, 1.2)]
    objects = {o.id: o for o in [*blocks, bowl_object()]}
    return SceneState(objects, robot=robot(hand), regions={"bowl": bowl_region()})


COLORS = ("red", "green", "blue", "yellow", "orange", "purple", "pink", "white", "black", "brown")


def random_blocks(n: int, seed: int = 0) -> SceneState:
    """n blocks at seeded, non-overlapping table positions within reach."""
    rng = np.random.default_rng(seed)
    placed: list[ObjectDescriptor] = []
    while len(placed) < n:
        x, y = rng.uniform(0.35, 0.68), rng.uniform(-0.30, 0.18)
        if any(math.dist((x, y), o.position[:2]) < 0.07 for o in placed):
            continue
        k = len(placed)
        placed.append(block(COLORS[k % len(COLORS)], x, y, rng.uniform(-math.pi, math.pi),
                            suffix="" if k < len(COLORS) else f"_{k // len(COLORS) + 1}"))
    return pick_place(placed)


def brick(k: int, x: float, y: float, yaw: float = 0.0, state: str = "flat", z_base: float = 0.0) -> ObjectDescriptor:
    """A brick in one of the perception states; poses follow perception's box_rotation
    (side: width axis up; vertical: long axis up, width axis along yaw)."""
    c, s = math.cos(yaw), math.sin(yaw)
    if state in ("flat", "stacked"):
        R, height = rot_z(yaw), BRICK.size[2]
    elif state == "side":
        R, height = np.column_stack([(c, s, 0), (0, 0, 1), np.cross((c, s, 0), (0, 0, 1))]), BRICK.size[1]
    else:  # vertical
        R, height = np.column_stack([(0, 0, 1), (c, s, 0), np.cross((0, 0, 1), (c, s, 0))]), BRICK.size[0]
    T = np.eye(4)
    T[:3, :3] = R
    T[:3, 3] = (x, y, z_base + height / 2)
    return ObjectDescriptor(f"brick_{k}", "brick", T, BRICK.extent, state)


def pyramid_region() -> dict:
    return {"pose": object_pose((*PYRAMID_XY, 0.0), 0.0), "size": list(PYRAMID.area_size)}


def pyramid(layout: str = "flat", n_bricks: int = 6, with_area: bool = True, seed: int | None = None) -> SceneState:
    """Six bricks: "flat" all lying flat; "irregular": one side, one vertical, one stacked.
    With `seed`, each brick's spot moves up to JITTER_XY and turns up to JITTER_YAW."""
    spots = _jittered([(0.40, 0.05, 0.2), (0.50, 0.12, -0.4), (0.62, 0.08, 1.0), (0.42, 0.22, 0.6),
                       (0.58, 0.22, -1.2), (0.68, -0.02, 0.1), (0.35, -0.10, 0.0)], seed)
    bricks = [brick(k, *spots[k]) for k in range(n_bricks)]
    relations = []
    if layout == "irregular":
        bricks[1] = brick(1, *spots[1], state="side")
        bricks[2] = brick(2, *spots[2], state="vertical")
        x, y, yaw = spots[3]
        bricks[4] = brick(4, x + 0.005, y, yaw + 0.2, state="stacked", z_base=BRICK.size[2])
        relations.append(Relation("on", "brick_4", "brick_3"))
    regions = {"pyramid_area": pyramid_region()} if with_area else {}
    return SceneState({b.id: b for b in bricks}, relations, robot(), regions)


JITTER_XY = 0.01  # m: how far a seeded instance moves each nominal spot (per axis)
JITTER_YAW = 0.3  # rad: and how far it turns it


def _jittered(spots: list[tuple[float, ...]], seed: int | None) -> list[tuple[float, ...]]:
    """The nominal (x, y[, yaw]) spots, or with `seed` each moved and turned at random.
    Nominal spots lie >= 0.117 m apart and move <= 0.028 m closer, more than a brick's
    diagonal (0.089 m), so jittered objects never overlap."""
    if seed is None:
        return spots
    rng = np.random.default_rng(seed)
    out = []
    for spot in spots:
        x, y = (v + rng.uniform(-JITTER_XY, JITTER_XY) for v in spot[:2])
        out.append((x, y, *(v + rng.uniform(-JITTER_YAW, JITTER_YAW) for v in spot[2:])))
    return out


def clean_board(residual: np.ndarray | None = None, held: bool = False) -> SceneState:
    """A board in front of the robot, inked in a band, and the eraser beside it."""
    board_T = object_pose((0.55, 0.0, BOARD.size[2]), 0.0)
    ink = np.zeros(BOARD.grid, dtype=bool)
    if residual is None:
        ink[10:45, 8:30] = True
    else:
        ink = residual
    board = ObjectDescriptor("board", "board", object_pose((0.55, 0.0, BOARD.size[2] / 2), 0.0),
                             np.array(BOARD.size), "unknown")
    eraser_pose = (0.40, 0.20, ERASER.size[2] / 2)
    hand = HAND
    width = 0.08
    state = "unknown"
    if held:
        eraser_pose, hand, width, state = (0.45, 0.0, 0.2), (0.45, 0.0, 0.2, 0.0), ERASER.size[1], "held"
    eraser = ObjectDescriptor("eraser", "eraser", object_pose(eraser_pose, 0.3 if not held else 0.0),
                              ERASER.extent, state)
    regions = {"board": {"pose": board_T, "size": list(BOARD.size[:2]), "residual": ink,
                         "residual_area": float(ink.mean())}}
    return SceneState({"board": board, "eraser": eraser}, robot=robot(hand, width), regions=regions)


def bowl(color: str, x: float, y: float) -> tuple[ObjectDescriptor, dict]:
    """A coloured bowl (the object and its region, both keyed "<color>_bowl" by perception)."""
    d = 2 * (BOWL.inner_radius + BOWL.wall_thickness)
    obj = ObjectDescriptor(f"{color}_bowl", "bowl", object_pose((x, y, BOWL.wall_height / 2), 0.0),
                           np.array([d, d, BOWL.wall_height]), "on_table", attrs={"color": color})
    return obj, {"center": np.array([x, y, BOWL.wall_height]), "radius": BOWL.inner_radius}


def stacked(color: str, support: ObjectDescriptor, suffix: str = "", yaw: float = 0.0) -> ObjectDescriptor:
    """A block resting on `support` (state "stacked", its support in attrs)."""
    top = float(support.pose[2, 3] + (np.abs(support.pose[:3, :3]) @ (support.extent / 2.0))[2])
    x, y = support.position[:2]
    return ObjectDescriptor(f"{color}_block{suffix}", "block", object_pose((x, y, top + BLOCK.size[2] / 2), yaw),
                            BLOCK.extent, "stacked", attrs={"color": color, "support": support.id})


def tabletop(objects: list[ObjectDescriptor], bowls: list[tuple[str, float, float]] = (), hand=HAND) -> SceneState:
    """Blocks (and bricks, stacks) and coloured bowls as perception reports them: stacked
    objects' "on" relations, one region per bowl."""
    made = [bowl(*b) for b in bowls]
    scene_objects = {o.id: o for o in [*objects, *(m[0] for m in made)]}
    relations = [Relation("on", o.id, o.attrs["support"]) for o in objects if "support" in o.attrs]
    return SceneState(scene_objects, relations, robot=robot(hand), regions={m[0].id: m[1] for m in made})


# ---- the benchmark ------------------------------------------------------------------------
URDF = os.path.join(pybullet_data.getDataPath(), "franka_panda", "panda.urdf")
BRUTE_FORCE_MAX = 7
REPEATS = 3

TABLETOP_COLORS = ("red", "green", "blue", "yellow", "orange", "purple")
TABLETOP_SPOTS = ((0.40, 0.10), (0.50, -0.10), (0.55, 0.06), (0.63, -0.05), (0.66, 0.17), (0.42, -0.02))
#: Bowls (colour, x, y): clear of the blocks and of the workspace's corners, which are places.
TABLETOP_BOWLS = (("red", 0.525, 0.24), ("green", 0.525, -0.24), ("blue", 0.76, 0.05))
CORNERS = ("top left corner", "top right corner", "bottom left corner", "bottom right corner")


def tabletop_six(stacks: int = 0, seed: int | None = None) -> SceneState:
    """Six blocks and three bowls (red, green, blue) within reach; with `stacks`, that many
    blocks start on top of the one before them in TABLETOP_COLORS; with `seed`, the blocks'
    spots are jittered (see `_jittered`) and their yaws drawn at random."""
    rng = np.random.default_rng(seed)
    yaws = [0.2 * k if seed is None else rng.uniform(-math.pi, math.pi) for k in range(len(TABLETOP_COLORS))]
    blocks: list[ObjectDescriptor] = []
    for k, (color, (x, y)) in enumerate(zip(TABLETOP_COLORS, _jittered(list(TABLETOP_SPOTS), seed))):
        if 0 < k <= stacks:
            blocks.append(stacked(color, blocks[-1], yaw=0.0 if seed is None else yaws[k]))
        else:
            blocks.append(block(color, x, y, yaws[k]))
    return tabletop(blocks, TABLETOP_BOWLS)


def _goals(*goals: dict) -> dict:
    return {"goals": list(goals)}


def _tower_named_top(top: str, n: int, candidates: list[str]) -> dict:
    """A tower of n blocks with `top` named: the levels below are open, all different."""
    levels = [top] + [{"one_of": candidates, "var": f"x{k}", "distinct": "tower"} for k in range(1, n)]
    return _goals(*({"relation": "on", "object": a, "support": b} for a, b in zip(levels[:-1], levels[1:])))


_BLOCKS = [f"{c}_block" for c in TABLETOP_COLORS]
Builder = Callable[[int | None], SceneState]
#: Planning cases: (name, scene builder taking a seed, command for the rules grounder or a
#: task in the goal language).
CASES: list[tuple[str, Builder, str | dict]] = [
    ("pick-place-3", lambda s: random_blocks(3, seed=s), "put all blocks in the bowl"),
    ("pick-place-4", lambda s: random_blocks(4, seed=s), "put all blocks in the bowl"),
    ("pick-place-6", lambda s: random_blocks(6, seed=s), "put all blocks in the bowl"),
    ("pick-place-10", lambda s: random_blocks(10, seed=s), "put all blocks in the bowl"),
    ("pick-place-20", lambda s: random_blocks(20, seed=s), "put all blocks in the bowl"),
    ("pyramid-flat", lambda s: pyramid("flat", seed=s), "build a pyramid"),
    ("pyramid-irregular", lambda s: pyramid("irregular", seed=s), "build a pyramid"),
    ("tabletop-matching-3", lambda s: tabletop_six(seed=s), _goals(
        *({"relation": "in", "object": f"{c}_block", "container": f"{c}_bowl"} for c in ("red", "green", "blue")))),
    ("tabletop-corners-4", lambda s: tabletop_six(seed=s), _goals(
        *({"relation": "at", "object": b, "place": {"one_of": list(CORNERS), "distinct": "c"}} for b in _BLOCKS[:4]))),
    ("tabletop-tower-4-named-top", lambda s: tabletop_six(seed=s),
     _tower_named_top("blue_block", 4, [b for b in _BLOCKS if b != "blue_block"])),
    ("tabletop-sussman", lambda s: tabletop_six(stacks=1, seed=s), _goals(
        {"relation": "on", "object": "red_block", "support": "blue_block"},
        {"relation": "on", "object": "blue_block", "support": "green_block"})),
]
INSTANCES = 5  # seeded instances per case (seeds 0 .. INSTANCES-1)
INDEPENDENT_MAX = 4  # blocks: pick-and-place cases this small are also checked against the independent reference


def _reference(problems: list, model: CostModel, feasibility: Feasibility) -> float:
    """The optimum J (s) over every composed plan problem by plain enumeration, every unit
    IK-checked up front: every order x assignment for the paper's families (brute force),
    every sequence of units for tabletop tasks, whose options consume tokens (exhaustive).
    Same candidates and cost tables as the search: this checks the search, not the composer."""
    best = math.inf
    for problem in problems:
        ev = EvaluatedProblem(problem, model, feasibility)
        ev.ban({i: "IK" for i, u in enumerate(ev.units) if not u.rejected and feasibility.not_reachable(u.poses)})
        sol = exhaustive(ev) if problem.family == "tabletop" else brute_force(ev)
        if sol is not None:
            prefix, _ = sequence_cost(model, problem.initial or problem.start, problem.prefix)
            best = min(best, prefix + sol.cost)
    return best


def _signed(values: list[float]) -> dict[str, float]:
    """min / mean / max of signed relative gaps, rounded (not clamped: a negative gap is a
    finding, the reference or the plan is wrong)."""
    # + 0.0 turns the -0.0 of rounding noise (1e-16) into 0.0; a real negative gap stays.
    return {"min": round(min(values), 6) + 0.0, "mean": round(statistics.fmean(values), 6) + 0.0,
            "max": round(max(values), 6) + 0.0}


def run_case(name: str, build: Builder, command: str | dict, kin: PandaKinematics, model: CostModel,
             instances: int = INSTANCES, repeats: int = REPEATS) -> dict[str, Any]:
    """One case over `instances` seeded scenes: latency (median of compose + select, IK cache
    cleared each time), candidates, plan cost, and the signed gaps described in `run`."""
    times, costs, actions, candidates, composed_gaps, bounds = [], [], [], [], [], []
    independent_gaps, disagreement = [], 0.0
    method, n = "", 0
    for seed in range(instances):
        scene = build(seed)
        grounder = RulesGrounder() if isinstance(command, str) else GivenTaskGrounder(parse_task(command))
        task = grounder.ground(command if isinstance(command, str) else name, scene)
        for _ in range(repeats):
            feasibility = Feasibility(ik_reachable(kin))
            t0 = time.perf_counter()  # grounding excepted: composition and selection
            problems = compose(task, scene)
            best, report = select(problems, model=model, feasibility=feasibility)
            times.append((time.perf_counter() - t0) * 1000.0)
        n, method = len(problems[0].resources), report.method
        costs.append(best.cost)
        actions.append(len(best.actions))
        candidates.append(report.candidates or 0)
        if n <= BRUTE_FORCE_MAX:
            ref = _reference(problems, model, feasibility)
            composed_gaps.append((best.cost - ref) / ref)
        else:
            bounds.append(report.gap_bound)
        if problems[0].family == "pick-place" and n <= INDEPENDENT_MAX:
            independent = reference_optimum(scene, "bowl", model)
            independent_gaps.append((best.cost - independent.cost_s) / independent.cost_s)
            disagreement = max(disagreement, abs(cost_of_actions(scene, "bowl", best.actions, model) - best.cost))
    row: dict[str, Any] = {"case": name, "n_objects": n, "instances": instances,
                           "latency_ms": round(statistics.median(times), 2),
                           "latency_max_ms": round(max(times), 2), "method": method,
                           "candidates": int(statistics.median(candidates)) or None,
                           "plan_cost_s": round(statistics.fmean(costs), 3), "actions": max(actions)}
    if composed_gaps:
        row["gap_composed"] = _signed(composed_gaps)
        row["gap_composed_reference"] = ("optimal over the composed candidates: exhaustive over unit sequences"
                                         if problems[0].family == "tabletop" else
                                         "optimal over the composed candidates: brute force over orders x options")
    else:
        row["gap_bound"] = round(max(bounds), 4)
        row["gap_composed_reference"] = "upper bound from the search's relaxation (too large to enumerate)"
    if independent_gaps:
        row["gap_independent"] = _signed(independent_gaps)
        row["cost_disagreement_s"] = round(disagreement, 9)
    return row


def run(repeats: int = REPEATS, instances: int = INSTANCES) -> dict[str, Any]:
    """{"cases": [...]} with, per case over seeded instances: latency (median and worst, ms),
    candidates, mean plan cost (s), and signed gaps (J_plan - J_ref) / J_ref as min/mean/max:
    `gap_composed` against plain enumeration of the same composed candidates (n <= 7; the
    search is then optimal over the composed candidates when every gap is 0), or the
    search's own bound beyond that; for pick-and-place with <= 4 blocks `gap_independent`
    against `reference_pick_place` (every order, grasp yaw and grid drop spot, its own cost
    statement), with `cost_disagreement_s`, the largest difference between the planner's J
    of its plan and the reference's J of the same plan."""
    kin = PandaKinematics(URDF)
    model = PAPER_COST
    bar = terminal_bar(len(CASES))
    cases = []
    for name, build, command in CASES:
        cases.append(run_case(name, build, command, kin, model, instances, repeats))
        bar.advance()
    bar.close()
    return {"cases": cases, "cost_model": asdict(model), "reachability": "Panda IK (pinocchio)",
            "instances": instances, "repeats": repeats}


if __name__ == "__main__":
    print(json.dumps(run(), indent=2))

"""An independent reference optimum for small pick-and-place instances, to check the
planner against something it did not build.

The planner's optimum is optimal over the candidates the composer lists (4 grasp yaws per
cube, one fixed ring of drop spots in the bowl). This module enumerates a larger plan space
on its own: every order of the blocks, every grasp yaw of each cube (90 deg symmetry) and
every assignment of drop spots on a square grid inside the bowl (pairwise far enough apart
that two cubes never touch), and costs each plan with its own statement of the paper's cost
J = a_d d + a_theta theta + a_g g over the motion the skills perform:

    approach (rise to the transport height first when below it) -> descend to the grasp
    -> close -> lift -> move above the spot -> descend to the release height -> release.

It shares with the composer only the conventions of that motion (transport height, grasp
and release heights), never its candidate list, its cost tables or its search. A negative
gap (planner below the reference) means the planner found a spot off the grid; a positive
one is what the composer's fixed drop spots cost.

Frames: base frame, table at z = 0, metres, radians; poses [x, y, z, yaw] of the grasp frame.
"""
from __future__ import annotations

import itertools
import math
from dataclasses import dataclass
from typing import Sequence

import numpy as np

from bt_arbrain.catalog import BLOCK, BOWL
from bt_arbrain.composition.common import grasp_z, safe_height
from bt_arbrain.composition.pick_place import DROP_LIFT
from bt_arbrain.geometry import wrap_angle, yaw_of
from bt_arbrain.selection.cost import LinearCostModel
from bt_arbrain.types import AtomicAction, SceneState

GRID_STEP = 0.02  # m: spacing of the candidate drop spots
#: m: a spot's distance from the bowl's axis leaves the cube's half diagonal plus this
#: much to the inner wall, so it lands on the floor at any yaw.
WALL_CLEARANCE = 0.005
SPOT_GAP = BLOCK.size[0] + 0.01  # m: centre distance of two cubes side by side with 1 cm between
RISE_EPS = 1e-3  # m: below the transport height by more than this, the approach rises first


@dataclass(frozen=True)
class ReferencePlan:
    """The reference optimum: its cost J (s), the block order, grasp yaws (rad) and drop
    spots ([x, y], m), and how many plans the enumeration covered."""

    cost_s: float
    order: tuple[str, ...]
    yaws: tuple[float, ...]
    spots: tuple[tuple[float, float], ...]
    plans: int


@dataclass(frozen=True)
class _Instance:
    start: tuple[float, float, float, float]
    blocks: dict[str, tuple[float, float, float]]  # id -> (x, y, grasp z)
    yaw_options: dict[str, tuple[float, ...]]
    safe_z: float
    release_z: float
    spots: np.ndarray  # (S, 2) candidate drop spots


def _instance(scene: SceneState, region_name: str) -> _Instance:
    region = scene.regions[region_name]
    blocks = {o.id: o for o in scene.objects.values() if o.concept == "block"}
    if any(o.state not in ("on_table", "unknown") for o in blocks.values()):
        raise ValueError("the reference handles cubes standing on the table only")
    centre = np.asarray(region["center"], dtype=float)
    reach = float(region["radius"]) - math.hypot(*BLOCK.size[:2]) / 2.0 - WALL_CLEARANCE
    k = int(reach // GRID_STEP)
    offsets = [(i * GRID_STEP, j * GRID_STEP) for i in range(-k, k + 1) for j in range(-k, k + 1)]
    spots = np.array([centre[:2] + o for o in offsets if math.hypot(*o) <= reach + 1e-9])
    floor = centre[2] - BOWL.wall_height + BOWL.floor_thickness
    x, y, z = (float(v) for v in scene.robot.ee_pose[:3, 3])
    held = max(float(np.max(o.extent)) for o in blocks.values())
    return _Instance(
        start=(x, y, z, yaw_of(scene.robot.ee_pose)),
        blocks={b: (float(o.position[0]), float(o.position[1]), grasp_z(o)) for b, o in blocks.items()},
        yaw_options={b: tuple(wrap_angle(yaw_of(o.pose) + k * math.pi / 2) for k in range(4))
                     for b, o in blocks.items()},
        safe_z=safe_height(scene.objects.values(), held, also=float(centre[2])),
        release_z=floor + BLOCK.size[2] / 2.0 + DROP_LIFT,
        spots=spots)


def _approach(prev: Sequence[float], xy: Sequence[float], safe_z: float) -> float:
    """Translation (m) from `prev` ([x, y, z]) to above `xy` at the transport height."""
    planar = math.dist(prev[:2], xy)
    if prev[2] < safe_z - RISE_EPS and planar > RISE_EPS:
        return (safe_z - prev[2]) + planar
    return math.dist(prev[:3], (xy[0], xy[1], safe_z))


def plan_cost(inst: _Instance, order: Sequence[str], yaws: Sequence[float], spots: Sequence[Sequence[float]],
              model: LinearCostModel) -> float:
    """J (s) of one plan, from the motion above (every block placed on the bowl's floor)."""
    d = theta = 0.0
    prev = inst.start
    for block, yaw, spot in zip(order, yaws, spots):
        bx, by, bz = inst.blocks[block]
        d += _approach(prev, (bx, by), inst.safe_z)
        theta += abs(wrap_angle(yaw - prev[3]))
        d += 2.0 * (inst.safe_z - bz)  # descend to the grasp, lift back
        d += math.dist((bx, by), spot[:2]) + (inst.safe_z - inst.release_z)
        prev = (float(spot[0]), float(spot[1]), inst.release_z, yaw)
    return model.alpha_d * d + model.alpha_theta * theta + model.alpha_g * 2 * len(order)


def _spot_tuples(spots: np.ndarray, n: int) -> np.ndarray:
    """(T, n) index tuples of n distinct spots pairwise at least SPOT_GAP apart."""
    far = np.linalg.norm(spots[:, None] - spots[None], axis=-1) >= SPOT_GAP - 1e-9
    tuples: list[tuple[int, ...]] = []

    def extend(prefix: tuple[int, ...]) -> None:
        if len(prefix) == n:
            tuples.append(prefix)
            return
        for s in range(len(spots)):
            if all(far[s, p] for p in prefix):
                extend(prefix + (s,))

    extend(())
    return np.array(tuples, dtype=int).reshape(-1, n)


def reference_optimum(scene: SceneState, region_name: str, model: LinearCostModel,
                      max_blocks: int = 4) -> ReferencePlan:
    """The cheapest plan putting every block of `scene` into `region_name`, over every order,
    grasp yaw and grid drop-spot assignment. The cost separates: yaws only change theta,
    spots only change d, so each order's best yaws and best spots are found apart."""
    inst = _instance(scene, region_name)
    ids = sorted(inst.blocks)
    if not ids or len(ids) > max_blocks:
        raise ValueError(f"the reference enumerates 1..{max_blocks} blocks, not {len(ids)}")
    tuples = _spot_tuples(inst.spots, len(ids))
    if not len(tuples):
        raise ValueError(f"{len(ids)} cubes do not fit side by side on the bowl's floor")
    placed = inst.spots[tuples]  # (T, n, 2)
    best: ReferencePlan | None = None
    plans = 0
    for order in itertools.permutations(ids):
        xy = np.array([inst.blocks[b][:2] for b in order])
        # The spot-dependent part of d: carrying block i to spot i, then leaving spot i for block i+1.
        spot_d = np.linalg.norm(placed - xy[None], axis=-1).sum(axis=1)
        spot_d += np.linalg.norm(placed[:, :-1] - xy[None, 1:], axis=-1).sum(axis=1)
        spots = placed[int(np.argmin(spot_d))]
        yaw_sets = list(itertools.product(*(inst.yaw_options[b] for b in order)))
        yaws = min(yaw_sets, key=lambda ys: _turning(inst.start[3], ys))
        cost = plan_cost(inst, order, yaws, spots, model)
        plans += len(tuples) * len(yaw_sets)
        if best is None or cost < best.cost_s:
            best = ReferencePlan(cost, order, tuple(yaws), tuple((float(x), float(y)) for x, y in spots), 0)
    assert best is not None
    return ReferencePlan(best.cost_s, best.order, best.yaws, best.spots, plans)


def _turning(start_yaw: float, yaws: Sequence[float]) -> float:
    """Summed |yaw change| (rad) from `start_yaw` through `yaws`."""
    prev, total = start_yaw, 0.0
    for y in yaws:
        total += abs(wrap_angle(y - prev))
        prev = y
    return total


def cost_of_actions(scene: SceneState, region_name: str, actions: Sequence[AtomicAction],
                    model: LinearCostModel) -> float:
    """The reference's J (s) of a plan the planner chose: its order, grasp yaws and drop spots
    read off the actions, then costed by `plan_cost`, which shares no code with the skills'
    cost terms, so a disagreement shows an error in one of the two statements."""
    inst = _instance(scene, region_name)
    order, yaws, spots = [], [], []
    for a, nxt in zip(actions, actions[1:]):
        if a.kind == "close":
            order.append(a.target)
        if a.kind == "lift" and nxt.kind == "move":
            pose = nxt.xi["pose"]
            yaws.append(float(pose[3]))
            spots.append((float(pose[0]), float(pose[1])))
    return plan_cost(inst, order, yaws, spots, model)

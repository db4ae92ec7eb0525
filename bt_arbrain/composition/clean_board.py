"""Clean-board composition: grasp the eraser, then cover the residual ink with
boustrophedon strokes pressed onto the board, then lift:

    [Move(above eraser) -> Descend -> Close -> Lift] -> Move(above first stroke)
    -> Descend(stop on contact) -> Move(contact, 10 N) x strokes -> Lift

The strokes cover the bounding box of the residual cells (board grid, regions["board"])
with the eraser's 9 x 4 cm footprint, neighbouring strokes overlapping by 1 cm, the eraser
centre kept inside the board. Options: strokes along the board's x or y axis, the eraser's
long side across the stroke (9 cm swath) or along it (4 cm), the start corner and the
grasp yaw. The eraser is kept in the hand afterwards: a replan for leftover ink wipes again
without regrasping (docs/reasoning.md).
"""
from __future__ import annotations

import itertools
import math

import numpy as np

from bt_arbrain.catalog import ERASER
from bt_arbrain.geometry import yaw_of
from bt_arbrain.hand import HandState, hand_state_of
from bt_arbrain.types import ExecutionRecord, GroundedGoal, GroundedTask, SceneState

from .common import CompositionError, act, chain, closest_yaw, grasp_z, pick_body, safe_height, symmetric_yaws
from .problem import Option, PlanProblem, Slot

OVERLAP = 0.01  # m between neighbouring strokes
MIN_STROKE = 0.01  # m: a stroke at least this long, even over a single inked cell
PRESS = 0.005  # m: the contact descent aims this far below the board surface (stops on contact)
WIPE_FORCE = 10.0  # N, the admittance loop's set point (MEASURED.md)
CONTACT_FORCE = 5.0  # N: the descent's contact threshold
SWATHS = {"wide": (ERASER.size[0], ERASER.size[1]), "narrow": (ERASER.size[1], ERASER.size[0])}  # (across, along)


def compose_clean_board(task: GroundedTask, scene: SceneState,
                        record: ExecutionRecord | None = None) -> list[PlanProblem]:
    """One plan problem: the board is the only slot, the eraser its resource."""
    goal = task.goals[0]
    board = scene.regions[goal.target]
    eraser = scene.objects[goal.params["tool"]]
    start = hand_state_of(scene)
    if start.holding and start.holding != eraser.id:
        raise CompositionError(f"the hand holds {start.holding}, not the {eraser.id}")
    residual = np.asarray(board["residual"], dtype=bool)
    safe_z = safe_height(scene.objects.values(), ERASER.size[2])
    if not residual.any():
        return [PlanProblem("clean-board", "board already clean", start, [], {}, safe_z)]
    T = np.asarray(board["pose"], dtype=float)
    contact_z = float(T[2, 3]) + ERASER.size[2] / 2.0
    grasp_yaws = [start.pose[3]] if start.holding else symmetric_yaws(yaw_of(eraser.pose), 2)
    options = []
    for axis, swath, flip_across, flip_along, yaw in itertools.product(
            (0, 1), SWATHS, (False, True), (False, True), grasp_yaws):
        points = strokes(residual, np.asarray(board["size"], dtype=float), axis, SWATHS[swath], flip_across, flip_along)
        stroke_yaw = yaw_of(T) + (0.0 if axis == 0 else math.pi / 2)
        long_side = stroke_yaw + (math.pi / 2 if swath == "wide" else 0.0)
        wipe_yaw = closest_yaw(symmetric_yaws(long_side, 2), yaw)
        world = [(T @ np.array([u, v, 0.0, 1.0]))[:2] for u, v in points]
        label = (f"strokes along board {'xy'[axis]}, {swath} swath, corner {int(flip_across)}{int(flip_along)}, "
                 f"grasp yaw {math.degrees(yaw):.0f}")
        options.append(_option(goal, eraser.id, start, yaw, wipe_yaw, world, contact_z, safe_z, label,
                               held=bool(start.holding), z_grasp=grasp_z(eraser), eraser_xy=eraser.position[:2]))
    return [PlanProblem("clean-board", f"wipe {goal.target} with the {eraser.id}", start, [Slot(goal.target)],
                        {(goal.target, eraser.id): options}, safe_z, obstacles=list(scene.objects.values()))]


def strokes(residual: np.ndarray, size: np.ndarray, axis: int, footprint: tuple[float, float],
            flip_across: bool, flip_along: bool) -> list[tuple[float, float]]:
    """Waypoints (u, v) of the eraser centre in the board frame (m, origin at the board's
    centre): boustrophedon strokes along `axis` covering the residual cells' bounding box;
    footprint = (width across the stroke, length along it) in m."""
    cells = np.argwhere(residual)
    cell = size / np.asarray(residual.shape, dtype=float)
    lo = -size / 2.0 + cells.min(axis=0) * cell
    hi = -size / 2.0 + (cells.max(axis=0) + 1) * cell
    across, along = 1 - axis, axis
    width, length = footprint
    if width > size[across] or length > size[along]:
        raise CompositionError("the eraser is larger than the board")
    n = max(1, math.ceil((hi[across] - lo[across] - width) / (width - OVERLAP)) + 1)
    centres = np.linspace(lo[across] + width / 2.0, hi[across] - width / 2.0, n) if n > 1 else \
        np.array([(lo[across] + hi[across]) / 2.0])
    centres = np.clip(centres, -size[across] / 2.0 + width / 2.0, size[across] / 2.0 - width / 2.0)
    limit = size[along] / 2.0 - length / 2.0
    a, b = lo[along] + length / 2.0, hi[along] - length / 2.0
    if b - a < MIN_STROKE:
        mid = (a + b) / 2.0
        a, b = mid - MIN_STROKE / 2.0, mid + MIN_STROKE / 2.0
    a, b = float(np.clip(a, -limit, limit)), float(np.clip(b, -limit, limit))
    if flip_along:
        a, b = b, a
    if flip_across:
        centres = centres[::-1]
    points = []
    for i, c in enumerate(centres):
        ends = (a, b) if i % 2 == 0 else (b, a)
        for e in ends:
            uv = [0.0, 0.0]
            uv[along], uv[across] = e, float(c)
            points.append((uv[0], uv[1]))
    return points


def _option(goal: GroundedGoal, eraser: str, start: HandState, grasp_yaw: float, wipe_yaw: float,
            points: list[np.ndarray], contact_z: float, safe_z: float, label: str, held: bool,
            z_grasp: float, eraser_xy: np.ndarray) -> Option:
    width = ERASER.size[1]
    first = points[0]
    if held:
        entry = HandState((start.pose[0], start.pose[1], safe_z, grasp_yaw), "closed", eraser)
        body = []
    else:
        entry = HandState((float(eraser_xy[0]), float(eraser_xy[1]), safe_z, grasp_yaw), "open", "")
        body = pick_body(eraser, z_grasp, width, safe_z, goal.id)
    body.append(act("move", eraser, {"pose": [float(first[0]), float(first[1]), safe_z, wipe_yaw]}, goal=goal.id))
    body.append(act("descend", goal.target, {"z": contact_z - PRESS},
                    {"stop_on_contact": True, "contact_force": CONTACT_FORCE}, goal=goal.id))
    for p in points[1:]:
        body.append(act("move", goal.target, {"pose": [float(p[0]), float(p[1]), contact_z, wipe_yaw]},
                        {"mode": "contact", "force": WIPE_FORCE}, goal=goal.id))
    body.append(act("lift", eraser, {"z": safe_z}, {"width": width}, goal=goal.id,
                    extra=[goal.verify] if goal.verify else []))
    return Option(goal.target, eraser, label, entry, tuple(body), chain(entry, body), goal.id)

"""Perception benchmark: `perceive` on seeded rendered scenes, scored against sim ground truth.

Four scene kinds, taken in turn: irregular pyramids (side / vertical / stacked bricks),
touching bricks (a pyramid-flat scene with one brick teleported against another, offset
along the seam so the pair is not a perfect 8 x 8 cm square, which no top view can split),
blocks in the bowl (some of a pick-place scene's blocks teleported into it), partly
wiped boards (a clean-board scene with eraser-sized strips of ink removed); then pyramids
under construction (2-6 of a pyramid-flat scene's bricks in their slots with a few
millimetres of placement error, placed in a random order that respects support
precedence; bricks end to end, partly covered and, from 5 bricks on, the fully hidden
middle one).

Perception runs with every concept, as the brain calls it, so a false detection of one
family's concept in another family's scene (the bowl's white floor as a board) counts
against precision. Scored objects: bricks, blocks, the bowl, the board and the eraser
(distractors are not perception concepts). Detections are matched to ground truth per concept, nearest first
within MATCH_GATE. Timed: `perceive` alone, not rendering.

    python -m bt_arbrain.eval.bench_perception        # prints the JSON of run()
"""
from __future__ import annotations

import json
import math
import time
from typing import Any, Callable

import numpy as np

from bt_arbrain import catalog
from bt_arbrain.geometry import object_pose, rotation_angle, yaw_distance, yaw_of
from bt_arbrain.perception import perceive
from bt_arbrain.perception.tracking import greedy_match
from bt_arbrain.types import SceneState

#: Largest centre distance (m) at which a detection counts as the ground-truth object.
MATCH_GATE = 0.03
SCORED = ("brick", "block", "bowl", "board", "eraser")
#: The rotations that map a box with three distinct sides onto itself.
BOX_SYMMETRIES = [np.diag(d) for d in ((1, 1, 1), (1, -1, -1), (-1, 1, -1), (-1, -1, 1))]


def _touching_bricks(scene: Any, rng: np.random.Generator) -> None:
    """Teleport brick_1 against brick_0: side by side or end to end, offset along the seam."""
    T0 = scene.world.pose("brick_0")
    L, W, H = catalog.BRICK.size
    if rng.random() < 0.5:
        local = (rng.choice([-1, 1]) * rng.uniform(0.012, 0.035), rng.choice([-1, 1]) * (W + 0.001))
    else:
        local = (rng.choice([-1, 1]) * (L + 0.001), rng.choice([-1, 1]) * rng.uniform(0.008, 0.02))
    T1 = T0.copy()
    T1[:3, 3] = T0[:3, 3] + T0[:3, :2] @ np.array(local)
    scene.world.set_pose("brick_1", T1)
    scene.world.settle(0.3)


def slot_order(rng: np.random.Generator) -> list[str]:
    """A random order of the pyramid's slots in which every slot comes after its supports."""
    supports = catalog.PYRAMID.supports()
    order: list[str] = []
    while len(order) < len(supports):
        ready = sorted(k for k, below in supports.items() if k not in order and set(below) <= set(order))
        order.append(ready[int(rng.integers(len(ready)))])
    return order


#: Placement error of a staged brick, uniform within (along the row m, across it m, yaw
#: rad): about what the arm leaves in real runs (the 8 mm gap between neighbours shrinks
#: to a few millimetres), small enough that neighbours never interpenetrate.
PLACEMENT_ERROR = (0.0025, 0.002, np.radians(1.5))


def place_in_slots(scene: Any, slots: list[str], rng: np.random.Generator | None = None) -> None:
    """Teleport the scene's bricks (by id order) into the given slots, one at a time and
    settled, so each rests on the ones placed before it; with rng, each off its slot by a
    seeded PLACEMENT_ERROR."""
    poses = scene.regions()["pyramid_area"]["slots"]
    bricks = sorted(k for k, v in scene.ground_truth().items() if v["concept"] == "brick")
    for brick, slot in zip(bricks, slots):
        x, y, z, yaw = poses[slot]
        du, dv, dyaw = rng.uniform(-1.0, 1.0, 3) * PLACEMENT_ERROR if rng is not None else np.zeros(3)
        c, s = math.cos(yaw), math.sin(yaw)
        xyz = (x + c * du - s * dv, y + s * du + c * dv, z + 0.001)  # 1 mm up: no interpenetration
        scene.world.set_pose(brick, object_pose(xyz, yaw + dyaw))
        scene.world.settle(0.3)


def _pyramid_stage(scene: Any, rng: np.random.Generator) -> None:
    """A pyramid under construction: 2-6 bricks in their slots (placed with the arm's
    error), the rest loose on the table."""
    place_in_slots(scene, slot_order(rng)[:int(rng.integers(2, 7))], rng)


def _blocks_in_bowl(scene: Any, rng: np.random.Generator) -> None:
    """Teleport one or more blocks into the bowl, apart from each other."""
    bowl = scene.regions()["bowl"]["center"]
    blocks = sorted(k for k, v in scene.ground_truth().items() if v["concept"] == "block")
    n = int(rng.integers(1, len(blocks) + 1))
    spots = [(-0.035, -0.035), (0.035, 0.035), (-0.035, 0.035), (0.035, -0.035), (0.0, 0.0)]
    for obj_id, (dx, dy) in zip(blocks[:n], spots):
        z = catalog.BOWL.floor_thickness + catalog.BLOCK.size[2] / 2 + 0.002
        scene.world.set_pose(obj_id, object_pose((bowl[0] + dx, bowl[1] + dy, z), float(rng.uniform(-0.7, 0.7))))
    scene.world.settle(0.5)


def _wipe_board(scene: Any, rng: np.random.Generator) -> None:
    """Remove 1-4 eraser-sized strips (18 x 8 cells) of ink."""
    ink = scene.referee.ink
    cells = ink.cells.copy()
    gx, gy = cells.shape
    for _ in range(int(rng.integers(1, 5))):
        i, j = int(rng.integers(0, gx - 18)), int(rng.integers(0, gy - 8))
        cells[i:i + 18, j:j + 8] = False
    ink.set(cells, initial=False)


#: (scene name, options for scene k, preparation) of each benchmark kind.
KINDS: list[tuple[str, Callable[[int], dict[str, str]], Callable[[Any, np.random.Generator], None] | None]] = [
    ("pyramid-irregular", lambda k: {"irregular": str(1 + k % 3)}, None),
    ("pyramid-flat", lambda k: {}, _touching_bricks),
    ("pick-place", lambda k: {"blocks": str(3 + k % 4), "distractors": str(k % 3)}, _blocks_in_bowl),
    ("clean-board", lambda k: {"strokes": str(2 + k % 5)}, _wipe_board),
]
#: Pyramids under construction, benchmarked after the kinds above (their own seeds).
STAGES = ("pyramid-flat", lambda k: {}, _pyramid_stage)
#: First seed (past seed0) of the pyramid-stage scenes.
STAGE_SEED = 1000


def rotation_error(concept: str, R_est: np.ndarray, R_gt: np.ndarray) -> float:
    """Orientation error (rad) modulo the object's symmetry: yaw modulo a quarter turn for
    a cube, a half turn for the board, the box symmetries for bricks and the eraser."""
    if concept == "block":
        return yaw_distance(yaw_of(R_est), yaw_of(R_gt), 4)
    if concept == "board":
        return yaw_distance(yaw_of(R_est), yaw_of(R_gt), 2)
    return min(rotation_angle(R_gt @ g, R_est) for g in BOX_SYMMETRIES)


def score_scene(state: SceneState, truth: dict[str, dict], regions: dict[str, dict]) -> dict[str, Any]:
    """Matches, errors and state agreement of one perceived scene."""
    out: dict[str, Any] = {"gt": 0, "det": 0, "matched": 0, "pos": [], "yaw": [], "states": [], "residual": []}
    for concept in SCORED:
        gts = [(k, v) for k, v in sorted(truth.items()) if v["concept"] == concept]
        dets = state.of_concept(concept)
        out["gt"] += len(gts)
        out["det"] += len(dets)
        G = np.array([v["pose"][:3, 3] for _, v in gts]).reshape(-1, 3)
        D = np.array([d.position for d in dets]).reshape(-1, 3)
        for i, j in greedy_match(D, G, MATCH_GATE):
            d, (gid, g) = dets[i], gts[j]
            out["matched"] += 1
            out["pos"].append(float(np.linalg.norm(d.position - g["pose"][:3, 3])))
            if concept != "bowl":
                out["yaw"].append(rotation_error(concept, d.pose[:3, :3], g["pose"][:3, :3]))
            if concept in ("brick", "block"):
                out["states"].append(d.state == g["state"])
    if "board" in regions and "board" in state.regions:
        out["residual"].append(abs(state.regions["board"]["residual_area"] - regions["board"]["residual_area"]))
    return out


def run(n_scenes: int = 52, depth_noise: float = 0.0, seed0: int = 0, n_stages: int = 20) -> dict[str, Any]:
    """Benchmark over n_scenes seeded scenes (kinds in turn) and n_stages pyramids under
    construction; returns the summary dict."""
    from bt_arbrain.sim import make_scene  # the benchmark, not the brain, may use the simulator

    totals = {"gt": 0, "det": 0, "matched": 0, "pos": [], "yaw": [], "states": [], "residual": []}
    times: list[float] = []
    jobs = [(KINDS[k % len(KINDS)], seed0 + k, k) for k in range(n_scenes)]
    jobs += [(STAGES, seed0 + STAGE_SEED + j, j) for j in range(n_stages)]
    for (name, options, prepare), seed, k in jobs:
        scene = make_scene(name, seed, {**options(k), "depth_noise": str(depth_noise)})
        try:
            if prepare is not None:
                prepare(scene, np.random.default_rng(seed))
            frame = scene.camera.capture()
            t0 = time.perf_counter()
            state = perceive(frame)  # every concept, as the brain perceives
            times.append(time.perf_counter() - t0)
            result = score_scene(state, scene.ground_truth(), scene.regions())
        finally:
            scene.close()
        for key, value in result.items():
            totals[key] += value
    pos = np.array(totals["pos"]) * 1e3
    yaw = np.degrees(totals["yaw"])
    return {
        "scenes": n_scenes,
        "pyramid_stages": n_stages,
        "depth_noise_m": depth_noise,
        "recall": totals["matched"] / max(totals["gt"], 1),
        "precision": totals["matched"] / max(totals["det"], 1),
        "pos_err_mm_median": float(np.median(pos)) if pos.size else math.nan,
        "pos_err_mm_p95": float(np.percentile(pos, 95)) if pos.size else math.nan,
        "yaw_err_deg_median": float(np.median(yaw)) if yaw.size else math.nan,
        "yaw_err_deg_p95": float(np.percentile(yaw, 95)) if yaw.size else math.nan,
        "state_accuracy": float(np.mean(totals["states"])) if totals["states"] else math.nan,
        "residual_area_err_pts": float(100.0 * np.max(totals["residual"])) if totals["residual"] else math.nan,
        "ms_per_frame": float(1e3 * np.median(times)),
        "ms_per_frame_max": float(1e3 * np.max(times)),
    }


if __name__ == "__main__":
    print(json.dumps(run(), indent=2))

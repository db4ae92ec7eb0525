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

Then tabletop scenes (their own seeds): blocks of all ten colours, coloured bowls with
blocks in them (of the bowl's colour and others), towers of 2-4 blocks (one standing in a
bowl), distractors and bricks; in turn perceived as set up (no history), with a block put
on a brick, with two blocks stacked one after the other in view of the previous scenes
(`perceive(..., previous=...)`: covered blocks keep their identity), and with a tower's
top lifted off onto the table (no ghost may stay behind).

Perception runs with every concept, as the brain calls it, so a false detection of one
family's concept in another family's scene (the bowl's white floor as a board) counts
against precision. Scored objects: bricks, blocks, the bowl, the board and the eraser
(distractors are not perception concepts). Detections are matched to ground truth per concept, nearest first
within MATCH_GATE. Blocks and bowls, whose ids carry their colour, must also have the
ground truth's id (id accuracy), and a block's attrs["support"] must name what it
stands on (support accuracy). Timed: `perceive` alone, not rendering; every frame
perceived counts. Figures are reported over all scenes and per group.

    python -m bt_arbrain.eval.bench_perception        # prints the JSON of run()
"""
from __future__ import annotations

import json
import math
import time
from typing import Any, Callable

import numpy as np

from bt_arbrain import catalog
from bt_arbrain.eval.progress import terminal_bar
from bt_arbrain.geometry import object_pose, rotation_angle, yaw_distance, yaw_of
from bt_arbrain.perception import perceive
from bt_arbrain.perception.tracking import greedy_match
from bt_arbrain.sim import make_scene  # the benchmark, not the brain, may use the simulator
from bt_arbrain.types import SceneState

#: Largest centre distance (m) at which a detection counts as the ground-truth object.
MATCH_GATE = 0.03
SCORED = ("brick", "block", "bowl", "board", "eraser")
#: Concepts whose ids carry their colour ("red_block", "red_bowl", the white "bowl").
IDENTIFIED = ("block", "bowl")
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
    """Matches, errors, state, id and support agreement of one perceived scene."""
    out: dict[str, Any] = {"gt": 0, "det": 0, "matched": 0, "pos": [], "yaw": [], "states": [], "residual": [],
                           "ids": [], "supports": []}
    to_truth: dict[str, str] = {}  # perceived id -> ground-truth id
    for concept in SCORED:
        gts = [(k, v) for k, v in sorted(truth.items()) if v["concept"] == concept]
        dets = state.of_concept(concept)
        out["gt"] += len(gts)
        out["det"] += len(dets)
        G = np.array([v["pose"][:3, 3] for _, v in gts]).reshape(-1, 3)
        D = np.array([d.position for d in dets]).reshape(-1, 3)
        for i, j in greedy_match(D, G, MATCH_GATE):
            d, (gid, g) = dets[i], gts[j]
            to_truth[d.id] = gid
            out["matched"] += 1
            out["pos"].append(float(np.linalg.norm(d.position - g["pose"][:3, 3])))
            if concept != "bowl":
                out["yaw"].append(rotation_error(concept, d.pose[:3, :3], g["pose"][:3, :3]))
            if concept in ("brick", "block"):
                out["states"].append(d.state == g["state"])
            if concept in IDENTIFIED:
                out["ids"].append(d.id == gid)
    for det_id, gid in to_truth.items():
        if truth[gid]["concept"] == "block" and "support" in truth[gid]:
            support = state.objects[det_id].attrs.get("support")
            out["supports"].append(to_truth.get(support, support) == truth[gid]["support"])
    if "board" in regions and "board" in state.regions:
        out["residual"].append(abs(state.regions["board"]["residual_area"] - regions["board"]["residual_area"]))
    return out


# -- tabletop -------------------------------------------------------------------------------
#: The ten block and bowl colours, in the order the scenes take them.
TABLETOP_COLORS = ("red", "pink", "purple", "orange", "brown", "gray", "yellow", "green", "cyan", "blue")
#: First seed (past seed0) of the tabletop scenes.
TABLETOP_SEED = 2000


def tabletop_options(k: int) -> dict[str, str]:
    """Scene options of the k-th tabletop scene: six blocks (all ten colours every five
    scenes), 2-4 bowls whose first takes the colour of the block put in it or of one beside
    it, a tower of 2-4 blocks (its bottom in the second bowl every third scene, else on the
    table), bricks (flat or on their side) and distractors."""
    colors = [TABLETOP_COLORS[(3 * k + i) % len(TABLETOP_COLORS)] for i in range(6)]
    n_bowls = 2 + k % 3
    # The first bowl has the colour of the block put in it, or of a block beside it.
    bowls = [colors[5 if k % 2 else 0]] + [TABLETOP_COLORS[(3 * k + 6 + i) % len(TABLETOP_COLORS)]
                                            for i in range(n_bowls - 1)]
    height = 2 + k % 3
    tower = colors[1:1 + height]
    inbowl = [f"{colors[-1]}/{bowls[0]}"] + ([f"{tower[-1]}/{bowls[1]}"] if k % 3 == 0 else [])
    return {"blocks": ",".join(colors), "bowls": ",".join(bowls), "stacks": "/".join(tower),
            "inbowl": "+".join(inbowl), "bricks": str(1 + k % 2), "brick_states": "flat,side",
            "distractors": str(k % 3), "spacing": "0.09"}


def _free_spot(truth: dict[str, dict], rng: np.random.Generator, gap: float = 0.02) -> np.ndarray | None:
    """A table point (x, y) in the workspace where a block stands `gap` (m) clear of every
    object (a bowl's outer radius, 5 cm for anything else); None on a table too full."""
    reach = {k: (catalog.BOWL.inner_radius + catalog.BOWL.wall_thickness if v["concept"] == "bowl" else 0.05)
             for k, v in truth.items()}
    for _ in range(5000):
        xy = rng.uniform((0.37, -0.26), (0.68, 0.26))
        if all(np.hypot(*(xy - v["pose"][:2, 3])) > gap + reach[k] for k, v in truth.items()):
            return xy
    return None


def put_on(scene: Any, obj_id: str, support_id: str, rng: np.random.Generator) -> None:
    """Teleport a block onto the top of another object as the arm would leave it (a few
    millimetres off its centre, turned a little) and let it settle."""
    T = scene.world.pose(support_id)
    top = T[2, 3] + 0.5 * float(np.abs(T[2, :3]) @ scene.ground_truth()[support_id]["extent"])
    xy = T[:2, 3] + rng.uniform(-0.003, 0.003, 2)
    z = top + catalog.BLOCK.size[2] / 2.0 + 0.001
    scene.world.set_pose(obj_id, object_pose((xy[0], xy[1], z), yaw_of(T) + float(rng.uniform(-0.3, 0.3))))
    scene.world.settle(0.3)


def _loose_blocks(scene: Any) -> list[str]:
    """Blocks on the table with nothing on them, by id."""
    truth = scene.ground_truth()
    carrying = {v.get("support") for v in truth.values()}
    return sorted(k for k, v in truth.items()
                  if v["concept"] == "block" and v["state"] == "on_table" and k not in carrying)


def _top_blocks(scene: Any) -> list[str]:
    """Blocks standing on another block with nothing on them (tower tops), by id."""
    truth = scene.ground_truth()
    carrying = {v.get("support") for v in truth.values()}
    return sorted(k for k, v in truth.items() if v["concept"] == "block" and v["state"] == "stacked"
                  and k not in carrying and truth.get(v.get("support"), {}).get("concept") == "block")


Perceive = Callable[[Any, "SceneState | None"], SceneState]


def _as_set_up(scene: Any, rng: np.random.Generator, look: Perceive) -> SceneState:
    """The scene as built (its tower and blocks in bowls seen for the first time)."""
    return look(scene, None)


def _block_on_brick(scene: Any, rng: np.random.Generator, look: Perceive) -> SceneState:
    """A loose block put on a brick (its ends, or one end, stick out from under it)."""
    put_on(scene, _loose_blocks(scene)[0], "brick_0", rng)
    return look(scene, None)


def _take_top_off(scene: Any, rng: np.random.Generator) -> None:
    """Put a tower's top block down elsewhere: on the table, or (a table too full) on a
    loose block."""
    top = _top_blocks(scene)[0]
    xy = _free_spot(scene.ground_truth(), rng)
    if xy is None:
        put_on(scene, top, next(b for b in _loose_blocks(scene) if b != top), rng)
    else:
        scene.world.set_pose(top, object_pose((xy[0], xy[1], catalog.BLOCK.size[2] / 2.0 + 0.001),
                                              float(rng.uniform(-np.pi, np.pi))))
        scene.world.settle(0.3)


def _stacked_in_view(scene: Any, rng: np.random.Generator, look: Perceive) -> SceneState:
    """Two loose blocks stacked one after the other onto a third, perceiving in between
    (with fewer loose blocks, tower tops are taken off first): each covered block must keep
    its identity from the scene before."""
    state = look(scene, None)
    for _ in range(2):  # a 4-tower leaves one loose block of six
        if len(_loose_blocks(scene)) >= 3 or not _top_blocks(scene):
            break
        _take_top_off(scene, rng)
        state = look(scene, state)
    loose = _loose_blocks(scene)
    for block, support in zip(loose[1:3], loose):
        put_on(scene, block, support, rng)
        state = look(scene, state)
    return state


def _top_lifted(scene: Any, rng: np.random.Generator, look: Perceive) -> SceneState:
    """A tower's top block put down elsewhere: nothing may stay where it was."""
    state = look(scene, None)
    _take_top_off(scene, rng)
    return look(scene, state)


#: How the tabletop scenes are perceived, taken in turn: each returns the scene state to score.
TABLETOP_CASES: list[Callable[[Any, np.random.Generator, Perceive], SceneState]] = [
    _as_set_up, _block_on_brick, _stacked_in_view, _top_lifted]


class Tally:
    """Sums of score_scene results and perception times of one group of scenes."""

    KEYS = ("gt", "det", "matched", "pos", "yaw", "states", "residual", "ids", "supports")

    def __init__(self) -> None:
        self.totals: dict[str, Any] = {k: 0 if k in ("gt", "det", "matched") else [] for k in self.KEYS}
        self.times: list[float] = []
        self.scenes = 0

    def add(self, result: dict[str, Any]) -> None:
        self.scenes += 1
        for key, value in result.items():
            self.totals[key] += value

    def merge(self, other: "Tally") -> None:
        for key in self.KEYS:
            self.totals[key] += other.totals[key]
        self.times += other.times
        self.scenes += other.scenes

    def summary(self) -> dict[str, Any]:
        t = self.totals
        pos = np.array(t["pos"]) * 1e3
        yaw = np.degrees(t["yaw"])

        def mean(xs: list) -> float:
            return float(np.mean(xs)) if xs else math.nan
        return {
            "recall": t["matched"] / max(t["gt"], 1),
            "precision": t["matched"] / max(t["det"], 1),
            "pos_err_mm_median": float(np.median(pos)) if pos.size else math.nan,
            "pos_err_mm_p95": float(np.percentile(pos, 95)) if pos.size else math.nan,
            "yaw_err_deg_median": float(np.median(yaw)) if yaw.size else math.nan,
            "yaw_err_deg_p95": float(np.percentile(yaw, 95)) if yaw.size else math.nan,
            "state_accuracy": mean(t["states"]),
            "residual_area_err_pts": float(100.0 * np.max(t["residual"])) if t["residual"] else math.nan,
            "id_accuracy": mean(t["ids"]),
            "support_accuracy": mean(t["supports"]),
            "ms_per_frame": float(1e3 * np.median(self.times)) if self.times else math.nan,
            "ms_per_frame_max": float(1e3 * np.max(self.times)) if self.times else math.nan,
        }


def run(n_scenes: int = 52, depth_noise: float = 0.0, seed0: int = 0, n_stages: int = 20,
        n_tabletop: int = 40) -> dict[str, Any]:
    """Benchmark over n_scenes seeded scenes (kinds in turn), n_stages pyramids under
    construction and n_tabletop tabletop scenes (TABLETOP_CASES in turn); returns the
    summary over all of them, and per group under "groups"."""
    groups: dict[str, Tally] = {}

    def look(tally: Tally) -> Perceive:
        def perceive_timed(scene: Any, previous: SceneState | None) -> SceneState:
            frame = scene.camera.capture()
            t0 = time.perf_counter()
            state = perceive(frame, previous=previous)  # every concept, as the brain perceives
            tally.times.append(time.perf_counter() - t0)
            return state
        return perceive_timed

    jobs: list[tuple[str, str, dict[str, str], int, Callable[..., SceneState]]] = []
    for k in range(n_scenes):
        name, options, prepare = KINDS[k % len(KINDS)]
        jobs.append((name, name, options(k), seed0 + k, _prepared(prepare)))
    for j in range(n_stages):
        jobs.append(("pyramid-stages", STAGES[0], STAGES[1](j), seed0 + STAGE_SEED + j, _prepared(STAGES[2])))
    for j in range(n_tabletop):
        case = TABLETOP_CASES[j % len(TABLETOP_CASES)]
        jobs.append((f"tabletop{case.__name__}", "tabletop", tabletop_options(j), seed0 + TABLETOP_SEED + j, case))
    bar = terminal_bar(len(jobs))
    for group, name, options, seed, case in jobs:
        tally = groups.setdefault(group, Tally())
        scene = make_scene(name, seed, {**options, "depth_noise": str(depth_noise)})
        try:
            state = case(scene, np.random.default_rng(seed), look(tally))
            tally.add(score_scene(state, scene.ground_truth(), scene.regions()))
        finally:
            scene.close()
            bar.advance()
    bar.close()
    total = Tally()
    for tally in groups.values():
        total.merge(tally)
    return {"scenes": n_scenes, "pyramid_stages": n_stages, "tabletop_scenes": n_tabletop,
            "depth_noise_m": depth_noise, **total.summary(),
            "groups": {g: {"scenes": t.scenes, **t.summary()} for g, t in groups.items()}}


def _prepared(prepare: Callable[[Any, np.random.Generator], None] | None) -> Callable[..., SceneState]:
    """A scene kind's preparation as a case: prepare, then perceive once without history."""
    def case(scene: Any, rng: np.random.Generator, look: Perceive) -> SceneState:
        if prepare is not None:
            prepare(scene, rng)
        return look(scene, None)
    return case


if __name__ == "__main__":
    print(json.dumps(run(), indent=2))

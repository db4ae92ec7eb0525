"""tabletop: coloured blocks and bowls, pyramid bricks and distractors, for open-ended
tabletop commands (blocks-and-bowls, stacking, named places; docs/sim.md).

Options (strings, as `--scene-opt KEY=VALUE`):
- `blocks=red,green,blue` (default): 1-6 block colours from COLORS, repeats allowed; ids
  `red_block`, `red_block_2`, ... (pick-place's `block_ids`).
- `bowls=red,yellow`: 0-4 bowl colours (catalog.BOWL); ids `red_bowl`, `red_bowl_2`, ...;
  default `none` (no bowls).
- `bricks=N`: 0-4 pyramid bricks (catalog.BRICK, tan) `brick_0`..., each in a seeded state
  drawn from `brick_states=flat,side,vertical` (default: all three), built as
  pyramid-irregular builds them.
- `distractors=N`: 0-4 of pick-place's distractors (`yellow_cylinder`, `purple_sphere`, ...).
- `stacks=TOP/.../BOTTOM[+...]`: towers of 2-4 blocks at the start (`stacks=red/green`: the
  red block on the green one); a name is a colour (the first block of it) or a block id.
- `inbowl=BLOCK/BOWL[+...]`: a block starts inside a bowl (a tower's bottom takes its tower
  along), at most 3 per bowl; names as for stacks, bowls by colour or id.
- `spacing=M`: least distance (m) between the xy centres of any two objects that do not
  share a tower or a bowl (default 0.12).
- `free=X,Y[+X,Y...]`: points (m, inside W) kept free at the start as if a block stood
  there: nothing starts within `spacing` of them (a command set's target place, so no
  trial starts already done).
- `at=BLOCK:X,Y[+...]`: a loose block (or a tower, by its bottom block) starts centred at
  the point (m, its footprint inside W), turned by a seeded yaw; the rest of the layout
  keeps `spacing` from it (a command set that must know where a block starts: "swap").

Layout (seeded): bowls first, their centres inside the place rectangle (5 cm inside the
workspace W, `places.PLACE_X/Y`), so their insides are reachable and the rims overhang W
by at most 4.3 cm (W is 35 cm deep: 19 cm bowls wholly inside it leave no room for four
of them with anything else). Then bricks, towers, blocks and distractors, biggest first,
each wholly inside W. Every pair keeps `spacing` between centres, footprints keep
layout.CLEARANCE between them and from bowl rims, bowls BOWL_GAP between rims. A table too
full for that after LAYOUT_ATTEMPTS seeded attempts is a SceneOptionError.
"""
from __future__ import annotations

import math
from typing import Any

import numpy as np

from bt_arbrain.catalog import BLOCK, BOWL, BRICK
from bt_arbrain.geometry import object_pose

from .. import bodies, places
from ..goal_referee import GoalReferee
from ..robot import SimRobot
from ..world import SimObject, SimWorld, quat_from_matrix
from . import layout, pick_place, pyramid
from .options import SceneOptionError, chains, integer, named_points, points, real, words

#: Colours of blocks and bowls.
COLORS = ("red", "green", "blue", "yellow", "orange", "purple", "pink", "cyan", "brown", "gray")
BRICK_STATES = ("flat", "side", "vertical")
MAX_BRICKS = 4
MAX_STACK = 4
MAX_PER_BOWL = 3
BOWL_OUTER = BOWL.inner_radius + BOWL.wall_thickness
#: Least gap between two bowls' rims (m).
BOWL_GAP = 0.02
#: Blocks inside one bowl sit this far from its centre (m), evenly around it (one: at it).
BOWL_SPOT_RADIUS = 0.045
#: A tower's upper blocks turn by up to this much (rad) from the one below.
STACK_YAW_JITTER = 0.3
#: Seeded whole-layout attempts, and candidate positions drawn per object per attempt.
LAYOUT_ATTEMPTS = 100
CANDIDATES = 1000
#: Bodies start this far (m) above where they rest, so none starts interpenetrating.
DROP = 0.0005

SPEC = {
    "blocks": (words(COLORS, 1, 6), None),
    "bowls": (words(COLORS, 0, 4, empty="none"), None),
    "bricks": (integer(0, MAX_BRICKS), 0),
    "brick_states": (words(BRICK_STATES, 1, len(BRICK_STATES)), None),
    "distractors": (integer(0, len(pick_place.DISTRACTORS)), 0),
    "stacks": (chains(2, MAX_STACK, 3), None),
    "inbowl": (chains(2, 2, 6), None),
    "spacing": (real(0.06, 0.20), 0.12),
    "free": (points(layout.WORKSPACE_X, layout.WORKSPACE_Y, 9), None),
    "at": (named_points(layout.WORKSPACE_X, layout.WORKSPACE_Y, 6), None),
}
SETTLE_S = 1.0


def bowl_ids(colors: list[str]) -> list[str]:
    """"red_bowl", "red_bowl_2", ...: pick-place's block ids with the concept swapped."""
    return [i.replace("_block", "_bowl", 1) for i in pick_place.block_ids(colors)]


def object_ids(opts: dict[str, Any]) -> list[str]:
    """Every object id a scene with these (resolved) options holds, without building it."""
    return (bowl_ids(opts["bowls"]) + [f"brick_{k}" for k in range(opts["bricks"])]
            + pick_place.block_ids(opts["blocks"])
            + [f"{c}_{concept}" for c, concept, _ in pick_place.DISTRACTORS[: opts["distractors"]]])


def _name(option: str, token: str, colors: list[str], ids: list[str], what: str) -> str:
    """A colour (its first object) or an id, as an id."""
    if token in ids:
        return token
    if token in colors:
        return ids[colors.index(token)]
    raise SceneOptionError(f"option {option}: no {what} {token!r} (have: {', '.join(ids) or 'none'})")


def resolve(opts: dict[str, Any]) -> dict[str, Any]:
    """Defaults, and stacks / inbowl as ids: stacks a list of towers (top first), inbowl
    {block id: bowl id}; a block in two places is an error."""
    opts["blocks"] = list(opts["blocks"] or ("red", "green", "blue"))
    opts["bowls"] = list(opts["bowls"] or [])
    opts["brick_states"] = list(opts["brick_states"] or BRICK_STATES)
    opts["free"] = list(opts["free"] or [])
    blocks, bowls = pick_place.block_ids(opts["blocks"]), bowl_ids(opts["bowls"])
    towers: list[list[str]] = []
    used: set[str] = set()
    for chain in opts["stacks"] or []:
        tower = [_name("stacks", t, opts["blocks"], blocks, "block") for t in chain]
        twice = next((b for b in tower if b in used or tower.count(b) > 1), None)
        if twice:
            raise SceneOptionError(f"option stacks: {twice} is used twice")
        used |= set(tower)
        towers.append(tower)
    on_top = {b for tower in towers for b in tower[:-1]}
    inbowl: dict[str, str] = {}
    for block_token, bowl_token in opts["inbowl"] or []:
        block = _name("inbowl", block_token, opts["blocks"], blocks, "block")
        bowl = _name("inbowl", bowl_token, opts["bowls"], bowls, "bowl")
        if block in inbowl:
            raise SceneOptionError(f"option inbowl: {block} is used twice")
        if block in on_top:
            raise SceneOptionError(f"option inbowl: {block} stands on another block; put its tower's bottom "
                                   f"in the bowl instead")
        inbowl[block] = bowl
        if list(inbowl.values()).count(bowl) > MAX_PER_BOWL:
            raise SceneOptionError(f"option inbowl: at most {MAX_PER_BOWL} blocks start in one bowl ({bowl})")
    pinned: dict[str, tuple[float, float]] = {}
    for block_token, xy in opts["at"] or []:
        block = _name("at", block_token, opts["blocks"], blocks, "block")
        if block in pinned or block in on_top or block in inbowl:
            why = "is used twice" if block in pinned else "stands on another block" if block in on_top else \
                "starts in a bowl"
            raise SceneOptionError(f"option at: {block} {why}")
        f = layout.Footprint(xy[0], xy[1], 0.0, *BLOCK.size[:2])
        if not all(layout.Footprint(f.x, f.y, yaw, f.lx, f.ly).inside(layout.WORKSPACE_X, layout.WORKSPACE_Y)
                   for yaw in (0.0, math.pi / 4.0)):
            raise SceneOptionError(f"option at: {block} at {xy[0]:g},{xy[1]:g} would stick out of the workspace")
        pinned[block] = xy
    opts["stacks"], opts["inbowl"], opts["at"] = towers, inbowl, pinned
    return opts


# -- layout -------------------------------------------------------------------------------
def _disc_gap(f: layout.Footprint, centre: np.ndarray) -> float:
    """Distance (m) from a point (x, y) to the footprint rectangle (0 inside it)."""
    c, s = math.cos(f.yaw), math.sin(f.yaw)
    dx, dy = centre[0] - f.x, centre[1] - f.y
    u, v = c * dx + s * dy, -s * dx + c * dy
    return math.hypot(max(abs(u) - f.lx / 2.0, 0.0), max(abs(v) - f.ly / 2.0, 0.0))


def _place_bowl(rng: np.random.Generator, bowls: list[np.ndarray], kept: list[layout.Footprint],
                packed: bool) -> np.ndarray | None:
    """A bowl centre in the place rectangle, BOWL_GAP from the other bowls' rims, its rim
    layout.CLEARANCE from the `kept` footprints: the first candidate drawn, or (packed) the
    one closest to the rectangle's edges and the other bowls, which keeps the middle free
    for smaller things."""
    xy = np.stack([rng.uniform(*places.PLACE_X, CANDIDATES), rng.uniform(*places.PLACE_Y, CANDIDATES)], 1)
    slack = np.minimum(np.minimum(xy[:, 0] - places.PLACE_X[0], places.PLACE_X[1] - xy[:, 0]),
                       np.minimum(xy[:, 1] - places.PLACE_Y[0], places.PLACE_Y[1] - xy[:, 1]))
    for b in bowls:
        slack = np.minimum(slack, np.hypot(*(xy - b).T) - (2.0 * BOWL_OUTER + BOWL_GAP))
    for f in kept:  # conservative: the footprint's circumscribed circle
        slack = np.minimum(slack, np.hypot(xy[:, 0] - f.x, xy[:, 1] - f.y)
                           - (BOWL_OUTER + layout.CLEARANCE + math.hypot(f.lx, f.ly) / 2.0))
    k = np.flatnonzero(slack >= 0.0)
    if not k.size:
        return None
    return xy[k[np.argmin(slack[k])]] if packed else xy[k[0]]


def _place_box(rng: np.random.Generator, size: tuple[float, float], bowls: list[np.ndarray],
               taken: list[layout.Footprint], spacing: float, packed: bool) -> layout.Footprint | None:
    """A footprint wholly inside W, `spacing` from every placed centre, clear of the placed
    footprints (layout.clear) and of the bowls' rims (layout.CLEARANCE): the first candidate
    drawn that passes, or (packed) the passing one with the least room to its neighbours."""
    xy = np.stack([rng.uniform(*layout.WORKSPACE_X, CANDIDATES), rng.uniform(*layout.WORKSPACE_Y, CANDIDATES)], 1)
    yaw = rng.uniform(-math.pi, math.pi, CANDIDATES)
    # Cheap vectorised necessary conditions first (slack >= 0), the exact rectangle tests after.
    slack = np.minimum(np.minimum(xy[:, 0] - layout.WORKSPACE_X[0], layout.WORKSPACE_X[1] - xy[:, 0]),
                       np.minimum(xy[:, 1] - layout.WORKSPACE_Y[0], layout.WORKSPACE_Y[1] - xy[:, 1])) - min(size) / 2
    for f in taken:
        slack = np.minimum(slack, np.hypot(xy[:, 0] - f.x, xy[:, 1] - f.y) - spacing)
    for b in bowls:
        slack = np.minimum(slack, np.hypot(*(xy - b).T) - max(spacing, BOWL_OUTER + min(size) / 2.0 + layout.CLEARANCE))
    k = np.flatnonzero(slack >= 0.0)
    for i in (k[np.argsort(slack[k], kind="stable")] if packed else k):
        f = layout.Footprint(float(xy[i, 0]), float(xy[i, 1]), float(yaw[i]), *size)
        if (f.inside(layout.WORKSPACE_X, layout.WORKSPACE_Y)
                and all(_disc_gap(f, b) >= BOWL_OUTER + layout.CLEARANCE for b in bowls)
                and all(layout.clear(f, t) for t in taken)):
            return f
    return None


def lay_out(rng: np.random.Generator, n_bowls: int, sizes: list[tuple[float, float]], spacing: float,
            free: list[tuple[float, float]] | None = None,
            pinned: list[layout.Footprint] = ()) -> tuple[list[np.ndarray], list[layout.Footprint]]:
    """Seeded bowl centres (x, y) and footprints for objects of the given sizes (m, in
    the order given, best biggest first), keeping the `free` points as if a block stood
    on each and the `pinned` footprints where they are. The first half of the
    LAYOUT_ATTEMPTS take the first free candidate (uniform positions); a table too full for
    that is packed (each object where it leaves the most room). SceneOptionError when both
    fail."""
    kept = [layout.Footprint(x, y, 0.0, *BLOCK.size[:2]) for x, y in free or []] + list(pinned)
    for i, a in enumerate(pinned):
        if any(math.hypot(a.x - b.x, a.y - b.y) < spacing for b in pinned[:i]):
            raise SceneOptionError(f"tabletop: two pinned blocks (option at) lie closer than spacing={spacing:g} m")
    for attempt in range(LAYOUT_ATTEMPTS):
        packed = attempt >= LAYOUT_ATTEMPTS // 2
        bowls: list[np.ndarray] = []
        taken: list[layout.Footprint] = list(kept)
        for _ in range(n_bowls):
            b = _place_bowl(rng, bowls, kept, packed)
            if b is None:
                break
            bowls.append(b)
        if len(bowls) < n_bowls:
            continue
        for size in sizes:
            f = _place_box(rng, size, bowls, taken, spacing, packed)
            if f is None:
                break
            taken.append(f)
        if len(taken) == len(kept) + len(sizes):
            return bowls, taken[len(kept):]
    raise SceneOptionError(f"tabletop: cannot lay out {n_bowls} bowls and {len(sizes)} other objects or towers "
                           f"{spacing:.2f} m apart after {LAYOUT_ATTEMPTS} tries (use fewer objects or a smaller "
                           f"spacing=)")


# -- building -------------------------------------------------------------------------------
def build(world: SimWorld, robot: SimRobot, rng: np.random.Generator, opts: dict[str, Any]) -> GoalReferee:
    """Bowls, bricks, towers and loose blocks, distractors; the referee has no expectation
    yet (the trial sets it: `scene.expect(task)`)."""
    cid = world.cid
    block_colors = dict(zip(pick_place.block_ids(opts["blocks"]), opts["blocks"]))
    bowl_colors = dict(zip(bowl_ids(opts["bowls"]), opts["bowls"]))
    brick_states = [str(rng.choice(opts["brick_states"])) for _ in range(opts["bricks"])]
    # Layout units: each tower and each loose block on the table is one 4 cm footprint;
    # blocks that start in a bowl take no room of their own.
    towers = [t for t in opts["stacks"] if t[-1] not in opts["inbowl"]]
    in_towers = {b for t in opts["stacks"] for b in t}
    loose = [b for b in block_colors if b not in in_towers and b not in opts["inbowl"]]
    table_units = [[b] for b in loose] + towers
    # Units pinned by option `at` are laid out first, where they were asked to stand.
    pinned = {u[-1]: layout.Footprint(*opts["at"][u[-1]], float(rng.uniform(-math.pi, math.pi)), *BLOCK.size[:2])
              for u in table_units if u[-1] in opts["at"]}
    table_units = [u for u in table_units if u[-1] not in pinned]
    distractors = pick_place.DISTRACTORS[: opts["distractors"]]
    sizes = ([pyramid._STATES[s][2] for s in brick_states] + [BLOCK.size[:2]] * len(table_units)
             + [d[2][:2] for d in distractors])
    order = sorted(range(len(sizes)), key=lambda k: -sizes[k][0] * sizes[k][1])  # biggest first
    bowl_xy, feet = lay_out(rng, len(bowl_colors), [sizes[k] for k in order], opts["spacing"], opts["free"],
                            list(pinned.values()))
    foot = {k: feet[i] for i, k in enumerate(order)}

    for (bowl_id, color), xy in zip(bowl_colors.items(), bowl_xy):
        uid = bodies.bowl(cid, BOWL, pick_place.BOWL_MASS, bodies.COLORS[color],
                          (float(xy[0]), float(xy[1]), BOWL.wall_height / 2.0))
        world.add(SimObject(bowl_id, uid, "bowl", np.array([2 * BOWL_OUTER, 2 * BOWL_OUTER, BOWL.wall_height]), color))

    for k, state in enumerate(brick_states):
        f = foot[k]
        R, z, _ = pyramid._STATES[state]  # pyramid-irregular's orientation, height per state
        T = object_pose((f.x, f.y, z + DROP), f.yaw)
        T[:3, :3] = T[:3, :3] @ R
        uid = bodies.box(cid, BRICK.size, BRICK.mass, bodies.COLORS[pyramid.BRICK_COLOR], T[:3, 3],
                         quat_from_matrix(T[:3, :3]), anchored=True)
        world.add(SimObject(f"brick_{k}", uid, "brick", BRICK.extent, pyramid.BRICK_COLOR, {"initial_state": state}))

    # Where each tower (a loose block is a tower of one) stands: (x, y, z of its base, yaw).
    bases: dict[str, tuple[float, float, float, float]] = {}
    for i, unit in enumerate(table_units):
        f = foot[len(brick_states) + i]
        bases[unit[-1]] = (f.x, f.y, 0.0, f.yaw)
    bases.update({b: (f.x, f.y, 0.0, f.yaw) for b, f in pinned.items()})
    floor = BOWL.floor_thickness  # a bowl's floor top above the table (it starts upright)
    for bowl_id, xy in zip(bowl_colors, bowl_xy):
        inside = [b for b, w in opts["inbowl"].items() if w == bowl_id]
        phase = float(rng.uniform(-math.pi, math.pi))
        for j, b in enumerate(inside):
            r = 0.0 if len(inside) == 1 else BOWL_SPOT_RADIUS
            a = phase + 2.0 * math.pi * j / len(inside)
            bases[b] = (float(xy[0]) + r * math.cos(a), float(xy[1]) + r * math.sin(a), floor,
                        float(rng.uniform(-math.pi, math.pi)))
    tower_of = {t[-1]: t for t in opts["stacks"]}
    for base, (x, y, z0, yaw) in bases.items():
        tower = tower_of.get(base, [base])
        for level, b in enumerate(reversed(tower)):
            if level:
                yaw += float(rng.uniform(-STACK_YAW_JITTER, STACK_YAW_JITTER))
            z = z0 + (level + 0.5) * BLOCK.size[2] + (level + 1) * DROP
            uid = bodies.box(cid, BLOCK.size, BLOCK.mass, bodies.COLORS[block_colors[b]], (x, y, z),
                             bodies.yaw_quat(yaw))
            world.add(SimObject(b, uid, "block", BLOCK.extent, block_colors[b]))

    for i, (color, concept, extent) in enumerate(distractors):
        f = foot[len(brick_states) + len(table_units) + i]
        uid = bodies.shape(cid, concept, extent, pick_place.DISTRACTOR_MASS, bodies.COLORS[color],
                           (f.x, f.y, extent[2] / 2.0 + DROP), bodies.yaw_quat(f.yaw))
        world.add(SimObject(f"{color}_{concept}", uid, concept, np.array(extent), color))
    return GoalReferee(world, robot, None, family="tabletop")

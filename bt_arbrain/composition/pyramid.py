"""Pyramid composition, conditioned on each brick's observed state.

- flat (and the top brick of a stack): pick at its centre, place at the slot;
- side / vertical: first tip it flat with a Push along its thin (3 cm) axis at the measured
  height (grasp frame 4.25 cm for side, 6.5 cm for vertical bricks), in either direction,
  then pick it where it is predicted to land. A top-down regrasp cannot turn a standing
  brick over, so pushing is the only reorientation offered (see docs/reasoning.md);
- stacked: either use the top brick first (selection's precedence: the lower brick's grasp
  passes through the top one until it has been moved) or separate it first (a prefix puts
  it flat in a free spot): one plan problem each.

A tip or slide carries what its predicted landing comes close to (`Pickup.lands_near`):
selection waits until a brick there has been used, and rejects a landing against the
pyramid or a fixed object.

Options per (slot, brick): push direction x hand yaw (180 deg symmetry); placement yaw is
the slot yaw or its flip, whichever is closer to the grasp yaw. A slot's supports are its
`requires`, so selection places a brick only after both supports.
"""
from __future__ import annotations

import itertools
import math
from dataclasses import replace

import numpy as np

from bt_arbrain.catalog import BRICK, PYRAMID
from bt_arbrain.geometry import convex_hull, footprint, footprint_gap, object_pose, yaw_of
from bt_arbrain.grounding.goals import SlotSpec, pyramid_slots
from bt_arbrain.hand import HAND_POINTS, HandState, hand_state_of
from bt_arbrain.skills.push import TIP_HEIGHT
from bt_arbrain.types import Condition, ExecutionRecord, GroundedGoal, GroundedTask, ObjectDescriptor, SceneState

from .common import (
    PALM_REACH,
    PALM_Z,
    RELEASE_GAP,
    CompositionError,
    Landing,
    act,
    approach,
    chain,
    closest_yaw,
    grasp_z,
    pick_body,
    place_body,
    safe_height,
    symmetric_yaws,
    top_z,
    wrist_fits,
)
from .problem import Option, Pickup, PlanProblem, Slot

PUSH_BACKOFF = 0.03  # m: the push starts this far behind the brick's face
#: The push ends when the fingers' leading face is this far (m) past the brick's far bottom
#: edge (its pivot): past the point where its centre of mass crosses the pivot, so gravity
#: finishes the tip, but short of the ground the brick lands on (the fingertips pass only
#: ~1.5 mm above a fallen brick's top, and would wedge on it).
PUSH_PAST_PIVOT = 0.006
FINGER_HALF_DEPTH = 0.0145  # m: half the closed fingers' depth along the push (URDF collision shapes)
PLACED_TOL = 0.02  # m: a brick this close to a verified slot is part of the pyramid
MAX_SEPARATIONS = 8
FREE_SPOT_RADII = (0.12, 0.16)  # m from the stack
WORKSPACE_RADII = (0.3, 0.72)  # m from the base axis, where a brick may be set down


def compose_pyramid(task: GroundedTask, scene: SceneState, record: ExecutionRecord | None = None) -> list[PlanProblem]:
    """Plan problems (one per choice of stacked bricks to separate first) for the task's unfilled slots."""
    slots = pyramid_slots(scene)
    goals = {g.params["slot"]: g for g in task.goals}
    placed = _placed_bricks(scene, [s for name, s in slots.items() if name not in goals])
    bricks = [b for b in scene.of_concept("brick") if b.id not in placed]
    unknown = [b.id for b in bricks if b.state not in ("flat", "side", "vertical", "stacked")]
    bricks = [b for b in bricks if b.id not in unknown]
    if len(bricks) < len(goals):
        raise CompositionError(f"{len(goals)} slots to fill but only {len(bricks)} usable bricks"
                               + (f" ({', '.join(unknown)} in an unknown state)" if unknown else ""))
    start = hand_state_of(scene)
    if start.holding:
        raise CompositionError(f"the hand holds {start.holding}; release it before planning the pyramid")
    safe_z = safe_height(scene.objects.values(), BRICK.size[2], also=BRICK.size[2] * len(PYRAMID.levels))
    tops = [b for b in bricks if b.state == "stacked"]
    separations = [()] + [c for k in range(1, len(tops) + 1) for c in itertools.combinations(tops, k)]
    # Bricks still to be tipped that a push has been tried on: the problems that tip them
    # another way come first (rank 0), those free to repeat the push as a fallback (rank 1).
    pushed = {k: v for k, v in pushes_tried(record).items()
              if k in scene.objects and scene.objects[k].state in REORIENTATIONS}
    variants = ((pushed, 0), ({}, 1)) if pushed else (({}, 0),)
    problems, skipped = [], []
    for separated in separations[:MAX_SEPARATIONS]:
        for avoid, rank in variants:
            try:
                problem = _problem(scene, goals, slots, bricks, list(separated), start, safe_z, avoid)
            except CompositionError as exc:  # e.g. no free spot to set a separated brick down
                skipped.append(str(exc))
                continue
            problem.rank = rank
            if rank:
                problem.label += ", repeating a push"
            problems.append(problem)
    if not problems:
        raise CompositionError("; ".join(skipped))
    for p in problems:
        p.notes += [f"separation skipped: {why}" for why in skipped]
        p.notes += [f"{b} ignored: unknown state" for b in unknown]
    return problems


def _problem(scene: SceneState, goals: dict[str, GroundedGoal], slots: dict[str, SlotSpec],
             bricks: list[ObjectDescriptor], separated: list[ObjectDescriptor], start: HandState,
             safe_z: float, pushed: dict[str, list[np.ndarray]] | None = None) -> PlanProblem:
    objects = dict(scene.objects)
    prefix = []
    hand = start
    for top in separated:
        moved, actions = _separate(top, objects, scene, slots, hand, safe_z)
        objects[top.id] = moved
        prefix += actions
        hand = chain(hand, actions)
    usable = [objects[b.id] for b in bricks]
    base_row = [footprint(object_pose(s.pose[:3], s.pose[3]), BRICK.extent) for s in slots.values() if not s.supports]
    outlines = outlines_of(list(objects.values()), base_row)
    boxes = {name: object_pose(s.pose[:3], s.pose[3]) for name, s in slots.items() if name in goals}
    pushed = pushed or {}
    pickups = {b.id: brick_pickups(b, safe_z, list(objects.values()), outlines, boxes, pushed.get(b.id, []))
               for b in usable}
    plan_slots = [Slot(name, frozenset(s for s in slots[name].supports if s in goals)) for name in goals]
    # A pickup the slots in_the_way_of would block serves only a slot built on them all:
    # selection fills that slot, and so the pickup runs, before them.
    built_after = {name: {name} | _above(name, slots) for name in goals}
    options = {(name, b.id): [_unit(goal, slots[name], b.id, p) for p in pickups[b.id]
                              if p.in_the_way_of <= built_after[name]]
               for name, goal in goals.items() for b in usable if not goal.target or goal.target == b.id}
    label = "separate " + ", ".join(b.id for b in separated) + " first" if separated else "stacks used top-first"
    return PlanProblem("pyramid", label, hand, plan_slots, options, safe_z, math.pi, prefix,
                       obstacles=list(objects.values()), initial=start)


def _placed_bricks(scene: SceneState, verified: list[SlotSpec]) -> set[str]:
    return {b.id for b in scene.of_concept("brick") for s in verified
            if np.linalg.norm(b.position - np.asarray(s.pose[:3])) < PLACED_TOL}


#: Reorientation strategies per brick state. "shove": push the face at TIP_HEIGHT; "roll":
#: press on the top face and drag it over its far edge. Measured on pyramid-irregular
#: seeds 0-29 (docs/reasoning.md): side bricks tipped flat 4/15 by shove, 14/15 by roll;
#: vertical bricks 14/15 by either, so side bricks are only rolled.
REORIENTATIONS = {"side": ("roll",), "vertical": ("shove", "roll")}


#: A flat brick with a tall object (top above PALM_Z) under the reach of the palm
#: (PALM_REACH, common.py) may be ungraspable where it lies - e.g. a dropped brick beside the
#: pyramid. It also gets "slide" pickups: shut fingers push it SLIDE_DISTANCE (m) straight
#: away from that object, low enough (SLIDE_HEIGHT, grasp frame) that it slides rather
#: than tips, and it is grasped where it lands; selection keeps them only when they pay.
STACK_PARTNER = 0.03  # m: a brick this close (xy) is its stack partner, not a neighbour
SLIDE_DISTANCE = 0.07
SLIDE_HEIGHT = 0.022
#: A brick tipped or slid must land this far (m) from every other object: a roll lands
#: within about a centimetre of its prediction, and one landing against a neighbour ends
#: up leaning on it, in no state any strategy can pick up.
LANDING_CLEARANCE = 0.015
#: Every point of a brick's (or smaller box's) outline is this close (m) to one of its corners.
OUTLINE_HALF_EDGE = 0.045
#: Penetration (m) into a slot's brick the hand may make before it counts as hitting it.
HIT_SHRINK = 0.003
#: How far (m, xy) from the grasp a slot's centre can be and the hand still reach its brick.
HAND_REACH_XY = 0.17
#: What a landing next to the pyramid's base row conflicts with (never movable).
PYRAMID_ID = "the pyramid"


Outlines = list[tuple[str, np.ndarray]]


def outlines_of(objects: list[ObjectDescriptor], pyramid: list[np.ndarray]) -> Outlines:
    """(id, footprint) of each object, and (PYRAMID_ID, outline) of each of the pyramid's
    level-0 slots (built or not)."""
    return [(o.id, footprint(o.pose, o.extent)) for o in objects] + [(PYRAMID_ID, p) for p in pyramid]


def landing_conflicts(brick: ObjectDescriptor, landed: ObjectDescriptor, outlines: Outlines) -> frozenset[str]:
    """What `brick`, moved to `landed`, would come too close to (keys of `outlines`): what
    it lands within LANDING_CLEARANCE of or runs into on the way (the hull of its
    footprints before and after; what it touches already does not count)."""
    before, after = footprint(brick.pose, brick.extent), footprint(landed.pose, landed.extent)
    swept = convex_hull(np.vstack([before, after]))
    centre = swept.mean(0)
    reach = float(np.linalg.norm(swept - centre, axis=1).max()) + LANDING_CLEARANCE
    out = set()
    for key, outline in outlines:
        if key == brick.id or np.linalg.norm(outline - centre, axis=1).min() > reach + OUTLINE_HALF_EDGE:
            continue  # no point of its outline can be within reach
        if (footprint_gap(after, outline) < LANDING_CLEARANCE
                or footprint_gap(swept, outline) <= 0.0 < footprint_gap(before, outline)):
            out.add(key)
    return frozenset(out)


def _above(name: str, slots: dict[str, SlotSpec]) -> set[str]:
    """The slots built on a slot, all the way up."""
    out: set[str] = set()
    grew = True
    while grew:
        grew = False
        for other, spec in slots.items():
            if other not in out and (name in spec.supports or out & set(spec.supports)):
                out.add(other)
                grew = True
    return out


def hand_hits(brick: ObjectDescriptor, yaw: float, boxes: dict[str, np.ndarray]) -> frozenset[str]:
    """The keys of the boxes (4x4 brick poses) the hand (HAND_POINTS: fingers and palm)
    enters going down to grasp `brick` at hand yaw `yaw` (rad), over the last 10 cm of the
    descent; a box the brick itself overlaps is left out (the brick is what stands there)."""
    c, s_ = math.cos(yaw), math.sin(yaw)
    grasp = np.array([*brick.position[:2], grasp_z(brick)])
    hand = HAND_POINTS @ np.array([[c, s_, 0.0], [-s_, c, 0.0], [0.0, 0.0, 1.0]])
    points = (grasp + np.array([[0.0, 0.0, dz] for dz in np.arange(0.0, 0.1, 0.01)])[:, None, :] + hand).reshape(-1, 3)
    own = footprint(brick.pose, brick.extent)
    half = np.asarray(BRICK.extent, float) / 2.0 - HIT_SHRINK
    out = set()
    for key, pose in boxes.items():
        if float(np.linalg.norm(pose[:2, 3] - grasp[:2])) > HAND_REACH_XY or \
                footprint_gap(own, footprint(pose, BRICK.extent)) <= 0.0:
            continue
        local = (points - pose[:3, 3]) @ pose[:3, :3]
        if np.all(np.abs(local) < half, axis=1).any():
            out.add(key)
    return frozenset(out)


#: Two pushes count as the same way when their directions are within about 25 degrees.
SAME_PUSH = 0.9


def push_direction(kind: str, xi: dict) -> np.ndarray | None:
    """A push's horizontal unit direction (base frame, first waypoint to last), or None."""
    path = xi.get("path") if kind == "push" else None
    if not path or len(path) < 2:
        return None
    d = np.asarray(path[-1][:2], dtype=float) - np.asarray(path[0][:2], dtype=float)
    n = float(np.linalg.norm(d))
    return d / n if n > 1e-6 else None


def pushes_tried(record: ExecutionRecord | None) -> dict[str, list[np.ndarray]]:
    """Per object, the directions of the pushes already run on it in this run, whatever
    their outcome."""
    out: dict[str, list[np.ndarray]] = {}
    for a in record.actions if record is not None else ():
        d = push_direction(a.kind, a.xi)
        if d is not None:
            out.setdefault(a.target, []).append(d)
    return out


def _pushes(pickup: Pickup) -> list[np.ndarray]:
    return [d for a in pickup.actions if (d := push_direction(a.kind, a.xi)) is not None]


def brick_pickups(brick: ObjectDescriptor, safe_z: float, others: list[ObjectDescriptor],
                  outlines: Outlines, slots: dict[str, np.ndarray] | None = None,
                  pushed: list[np.ndarray] | None = None) -> list[Pickup]:
    """Every way to get `brick` into the hand, lying flat: grasp it (two yaws), slide it
    away from a close neighbour first, or tip it over first (strategies x two directions
    x two hand yaws) and grasp it where it lands. A tip or slide records what its landing
    comes close to (landing_conflicts), for selection to clear first or reject. Each
    pickup also records which pyramid slots (`slots`: name -> 4x4 brick pose) the hand
    would hit at its grasp were they built (`Pickup.in_the_way_of`): the brick lies there
    until it is picked (pyramid-irregular seed 109: a brick tipped beside the base row,
    picked once the row stood, met it with a finger). With `pushed` (the directions pushes
    were tried in on this brick, which still needs tipping) only the ways to tip it in
    another direction are offered, when there are any: the same push from the same
    perceived pose tends to fail the same way again (pyramid-irregular under actuation
    noise: closed fingers sliding across the top of a brick on its side, six times in one
    direction). compose_pyramid offers that as a preferred problem, with the unrestricted
    one behind it."""
    found = _pickups(brick, safe_z, others, outlines)
    if pushed and brick.state in REORIENTATIONS:
        untried = [(p, at) for p, at in found
                   if all(float(np.dot(mine, d)) < SAME_PUSH for mine in _pushes(p) for d in pushed)]
        found = untried or found
    return [replace(p, in_the_way_of=hand_hits(at, p.yaw, slots)) if slots else p for p, at in found]


def _pickups(brick: ObjectDescriptor, safe_z: float, others: list[ObjectDescriptor],
             outlines: Outlines) -> list[tuple[Pickup, ObjectDescriptor]]:
    """brick_pickups' pickups, each with the brick as it lies when grasped."""
    if brick.state not in REORIENTATIONS:
        grasps = [(_grasp(brick, yaw, safe_z, f"grasp {brick.id} yaw {math.degrees(yaw):.0f}"), brick)
                  for yaw in wrist_fits(symmetric_yaws(yaw_of(brick.pose), 2), brick.position[:2])]
        return grasps + _slides(brick, safe_z, others, outlines)
    # Where it lands depends on the direction only, not on the strategy.
    landings = {sign: _tipped(brick, sign) for sign in (1.0, -1.0)}
    near_by_sign = {sign: landing_conflicts(brick, landed, outlines) for sign, (_, landed) in landings.items()}
    out = []
    for strategy in REORIENTATIONS[brick.state]:
        tip = _shove if strategy == "shove" else _roll
        for sign in (1.0, -1.0):
            (push_dir, landed), near = landings[sign], near_by_sign[sign]
            for push_yaw in symmetric_yaws(math.atan2(push_dir[1], push_dir[0]), 2):
                pre, entry = tip(brick, push_dir, push_yaw, safe_z)
                yaw = closest_yaw(symmetric_yaws(yaw_of(landed.pose), 2), push_yaw, landed.position[:2])
                label = (f"{strategy} {brick.id} {'+' if sign > 0 else '-'}thin axis at yaw "
                         f"{math.degrees(push_yaw):.0f}, grasp")
                out.append((_grasp(landed, yaw, safe_z, label, pre, entry, near), landed))
    return out


def _slides(brick: ObjectDescriptor, safe_z: float, others: list[ObjectDescriptor],
            outlines: Outlines) -> list[tuple[Pickup, ObjectDescriptor]]:
    """Slide pickups away from the nearest tall object under the palm's reach, if any."""
    R = brick.pose[:2, :2]
    blockers = [o for o in others if o.id != brick.id and top_z(o) > PALM_Z
                and STACK_PARTNER < float(np.linalg.norm(o.position[:2] - brick.position[:2]))
                and abs(float((R.T @ (o.position[:2] - brick.position[:2]))[1])) < PALM_REACH[0]
                and abs(float((R.T @ (o.position[:2] - brick.position[:2]))[0])) < PALM_REACH[1]]
    if not blockers:
        return []
    nearest = min(blockers, key=lambda o: float(np.linalg.norm(o.position[:2] - brick.position[:2])))
    away = brick.position[:2] - nearest.position[:2]
    d = away / float(np.linalg.norm(away))
    landed = replace(brick, pose=object_pose((*(brick.position[:2] + SLIDE_DISTANCE * d), brick.position[2]),
                                             yaw_of(brick.pose)))
    near = landing_conflicts(brick, landed, outlines) - {nearest.id}
    out = []
    for push_yaw in symmetric_yaws(math.atan2(d[1], d[0]), 2):
        pre, entry = _slide(brick, d, push_yaw, safe_z)
        yaw = closest_yaw(symmetric_yaws(yaw_of(brick.pose), 2), push_yaw, landed.position[:2])
        label = f"slide {brick.id} away from {nearest.id} at yaw {math.degrees(push_yaw):.0f}, grasp"
        out.append((_grasp(landed, yaw, safe_z, label, pre, entry, near), landed))
    return out


def _slide(brick: ObjectDescriptor, d: np.ndarray, yaw: float, safe_z: float) -> tuple[list, HandState]:
    """Descend behind the brick -> Push it SLIDE_DISTANCE along d, low -> rise -> open."""
    half = float(np.abs(brick.pose[:2, :2].T @ d) @ (np.asarray(brick.extent[:2]) / 2.0))
    a = brick.position[:2] - (half + PUSH_BACKOFF + FINGER_HALF_DEPTH) * d
    b = brick.position[:2] - (half + FINGER_HALF_DEPTH) * d + SLIDE_DISTANCE * d
    return _push_actions(brick, a, b, SLIDE_HEIGHT, yaw, safe_z), HandState((float(a[0]), float(a[1]), safe_z, yaw),
                                                                            "open", "")


def _push_actions(brick: ObjectDescriptor, a: np.ndarray, b: np.ndarray, h: float, yaw: float,
                  safe_z: float) -> list:
    """Descend at a with the fingers shut (open, they would land on a neighbour) -> Push to
    b at height h -> rise -> open (ready to grasp)."""
    return [
        act("descend", brick.id, {"z": h}, {"stop_on_contact": False, "pregrasp_width": 0.0}),
        act("push", brick.id, {"path": [[float(a[0]), float(a[1]), h, yaw], [float(b[0]), float(b[1]), h, yaw]]}),
        act("move", brick.id, {"pose": [float(b[0]), float(b[1]), safe_z, yaw]}),
        act("release"),
    ]


def _grasp(brick: ObjectDescriptor, yaw: float, safe_z: float, label: str, pre: list | None = None,
           entry: HandState | None = None, lands_near: frozenset[str] = frozenset()) -> Pickup:
    """[pre from entry -> approach the brick] -> pick; without `pre` it starts above the brick."""
    above = (float(brick.position[0]), float(brick.position[1]), safe_z, yaw)
    actions = list(pre or [])
    if entry is not None:
        actions.append(approach(chain(entry, actions), above, safe_z, brick.id))
    else:
        entry = HandState(above, "open", "")
    actions += pick_body(brick.id, grasp_z(brick), BRICK.size[1], safe_z)
    return Pickup(label, entry, tuple(actions), yaw, lands_near)


def _unit(goal: GroundedGoal, slot: SlotSpec, brick: str, pickup: Pickup) -> Option:
    """Pickup -> place at the slot, turned to the slot yaw or its flip (less rotation)."""
    safe_z = pickup.entry_state.pose[2]
    place_yaw = closest_yaw(symmetric_yaws(slot.pose[3], 2), pickup.yaw, slot.pose[:2])
    x, y, z, _ = slot.pose
    checks = [Condition("object_released", {"object": brick, "place": [x, y, z], "pos_tol": goal.tolerance["pos"]})]
    if goal.verify is not None:
        checks.append(Condition(goal.verify.name, {**goal.verify.args, "object": brick}))
    body = pickup.actions + tuple(place_body(brick, (x, y, safe_z, place_yaw), z + RELEASE_GAP, goal.id,
                                             {"place": [x, y, z]}, checks, landing=Landing(z)))
    return Option(slot.name, brick, f"{pickup.label} -> {slot.name}", pickup.entry_state, body,
                  chain(pickup.entry_state, body), goal.id, pickup)


def _tipped(brick: ObjectDescriptor, sign: float) -> tuple[np.ndarray, ObjectDescriptor]:
    """Push direction (unit xy) along the brick's thin axis and the flat brick it becomes:
    it rolls over its far bottom edge, so its centre travels half the thickness plus half
    the dimension that was upright, and a vertical brick's long axis ends along the push."""
    thin = np.asarray(brick.pose[:2, 2], dtype=float)
    d = sign * thin / max(np.linalg.norm(thin), 1e-9)
    half_thin = BRICK.size[2] / 2.0
    if brick.state == "vertical":
        shift, yaw = half_thin + BRICK.size[0] / 2.0, math.atan2(d[1], d[0])
    else:
        shift, yaw = half_thin + BRICK.size[1] / 2.0, yaw_of(brick.pose)
    xy = brick.position[:2] + shift * d
    pose = object_pose((xy[0], xy[1], BRICK.size[2] / 2.0), yaw)
    return d, replace(brick, pose=pose, state="flat", extent=BRICK.extent)


def _shove(brick: ObjectDescriptor, d: np.ndarray, yaw: float, safe_z: float) -> tuple[list, HandState]:
    """Descend beside the brick -> Push across it at TIP_HEIGHT -> rise -> open (ready to grasp)."""
    half_thin = BRICK.size[2] / 2.0
    a = brick.position[:2] - (half_thin + PUSH_BACKOFF) * d
    b = brick.position[:2] + (half_thin + PUSH_PAST_PIVOT - FINGER_HALF_DEPTH) * d
    entry = HandState((float(a[0]), float(a[1]), safe_z, yaw), "open", "")
    return _push_actions(brick, a, b, TIP_HEIGHT[brick.state], yaw, safe_z), entry


#: Roll: the closed fingers land this far (m) past the brick's centre towards its far face,
#: press on the top face with ROLL_FORCE (N) and drag ROLL_TRAVEL (m) along the thin axis at
#: ROLL_SPEED (m/s): friction on the top tips it over its far bottom edge, while the press
#: keeps its base from sliding.
ROLL_OFFSET = 0.008
ROLL_FORCE = 10.0
ROLL_SPEED = 0.03
ROLL_TRAVEL = {"side": 0.04, "vertical": 0.05}
#: Expected grasp-frame height above the top face at first contact (m; the admittance
#: loop finds the actual contact from there).
ROLL_CONTACT_ABOVE = 0.006


def _roll(brick: ObjectDescriptor, d: np.ndarray, yaw: float, safe_z: float) -> tuple[list, HandState]:
    """Descend onto the brick's top (stop on contact) -> Push pressing on the top face
    along the thin axis -> rise -> open (ready to grasp)."""
    top = top_z(brick)
    a = brick.position[:2] + ROLL_OFFSET * d
    b = a + ROLL_TRAVEL[brick.state] * d
    z = top + ROLL_CONTACT_ABOVE
    entry = HandState((float(a[0]), float(a[1]), safe_z, yaw), "open", "")
    actions = [
        act("descend", brick.id, {"z": top - 0.005}, {"stop_on_contact": True, "pregrasp_width": 0.0}),
        act("push", brick.id, {"path": [[float(a[0]), float(a[1]), z, yaw], [float(b[0]), float(b[1]), z, yaw]],
                               "speed": ROLL_SPEED}, {"press_force": ROLL_FORCE}),
        act("move", brick.id, {"pose": [float(b[0]), float(b[1]), safe_z, yaw]}),
        act("release"),
    ]
    return actions, entry


def _separate(top: ObjectDescriptor, objects: dict[str, ObjectDescriptor], scene: SceneState,
              slots: dict[str, SlotSpec], hand: HandState, safe_z: float) -> tuple[ObjectDescriptor, list]:
    """Take a stacked brick off its stack and lay it flat in a free spot (no goal yet)."""
    spot = _free_spot(top, objects, scene)
    yaw = closest_yaw(symmetric_yaws(yaw_of(top.pose), 2), hand.pose[3], top.position[:2])
    place_yaw = closest_yaw(symmetric_yaws(next(iter(slots.values())).pose[3], 2), yaw, spot[:2])
    z = BRICK.size[2] / 2.0
    above = (float(top.position[0]), float(top.position[1]), safe_z, yaw)
    actions = [approach(hand, above, safe_z, top.id)]
    actions += pick_body(top.id, grasp_z(top), BRICK.size[1], safe_z, "")
    actions += place_body(top.id, (spot[0], spot[1], safe_z, place_yaw), z + RELEASE_GAP, "",
                          {"place": [spot[0], spot[1], z]})
    moved = replace(top, pose=object_pose((spot[0], spot[1], z), place_yaw), state="flat")
    return moved, actions


def _free_spot(top: ObjectDescriptor, objects: dict[str, ObjectDescriptor], scene: SceneState) -> tuple[float, float]:
    """A table spot near the stack, clear of every object and of the pyramid area, inside
    the arm's comfortable reach; the one nearest the pyramid area wins (shorter transport)."""
    area = scene.regions["pyramid_area"]
    area_xy = np.asarray(area["pose"], dtype=float)[:2, 3]
    clear = math.hypot(*BRICK.size[:2]) / 2.0 + 0.01
    others = [o for o in objects.values() if o.id != top.id]
    spots = []
    for r in FREE_SPOT_RADII:
        for k in range(16):
            a = 2.0 * math.pi * k / 16
            xy = top.position[:2] + r * np.array([math.cos(a), math.sin(a)])
            if not WORKSPACE_RADII[0] <= np.linalg.norm(xy) <= WORKSPACE_RADII[1]:
                continue
            if _in_rect(xy, area, margin=clear):
                continue
            if any(np.linalg.norm(xy - o.position[:2]) < clear + np.max(o.extent[:2]) / 2.0 for o in others):
                continue
            spots.append((float(np.linalg.norm(xy - area_xy)), float(xy[0]), float(xy[1])))
    if not spots:
        raise CompositionError(f"no free spot to set {top.id} down")
    _, x, y = min(spots)
    return x, y


def _in_rect(xy: np.ndarray, region: dict, margin: float) -> bool:
    T = np.asarray(region["pose"], dtype=float)
    local = T[:2, :2].T @ (xy - T[:2, 3])
    return bool(np.all(np.abs(local) <= np.asarray(region["size"], dtype=float) / 2.0 + margin))

"""Tabletop composition: any conjunction of in / on / at goals over blocks, bricks and
bowls, with open roles decided by selection (docs/reasoning.md, "The goal language").

Every goal is a slot to fill once; an option fills it with one object at one destination:

    [reorient a standing brick] -> Move(above object) -> Descend -> Close -> Lift
    -> Move(above the destination, turned to it) -> Descend -> Release,

with the approach Move added by selection between units. Destinations:
- `in`: a drop spot of the container; spots of one bowl are a chain of tokens (spot k
  needs spot k-1), so the k-th block into a bowl takes spot k (pick_place.drop_spots);
- `at`: the place's point on the table; each point is a token (two objects cannot stand
  on one point);
- `on`: the top of the support. Goals linked into a tower (stacks.py) are levels over the
  tower's base: level k stands at the base's xy, k heights up, and requires level k-1;
  which block fills a level is selection's choice (a var), and a tower whose base no goal
  names or places is composed once per candidate base (one plan problem each).
Open roles add their values as tokens of their `distinct` group. Dependent goals are
ordered by the slots' requirements (a support placed before what goes on it, a reference
before the place beside it) and by needs (an object on top of one to be moved is moved
first). What must be out of the way and has no goal of its own — a block on one to be
moved, the base of a Sussman tower resting on a block the task lifts, a block standing on
a target point — is moved to a free spot first (the problem's prefix), and so is one member
of goals that wait on each other in a ring (a swap: each block's point is where the other
stands).
"""
from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field, replace

import numpy as np

from bt_arbrain import verification
from bt_arbrain.catalog import BOWL, BRICK
from bt_arbrain.geometry import half_extent_along, object_pose, top_z, yaw_of
from bt_arbrain.grounding.goals import bind_goal
from bt_arbrain.hand import HandState, hand_state_of
from bt_arbrain.places import DIRECTION_VECTORS, WORKSPACE, offset_point
from bt_arbrain.types import Condition, ExecutionRecord, GroundedGoal, GroundedTask, ObjectDescriptor, SceneState

from .common import (
    PALM_REACH,
    CompositionError,
    approach,
    chain,
    closest_yaw,
    grasp_z,
    pick_body,
    place_body,
    release_opening,
    safe_height,
    symmetric_yaws,
)
from .pick_place import DROP_LIFT, block_pickups, bowl_around, clear_of_the_wall, drop_spots, grasp_axes
from .problem import Option, Pickup, PlanProblem, Slot
from .pyramid import brick_pickups, outlines_of
from .stacks import Chain, base_label, chains, term

#: Release heights above where the object comes to rest (m): on a support (a gap the
#: descent's contact stop closes gently) and on the table.
STACK_GAP = 0.004
TABLE_DROP = DROP_LIFT
#: The highest top (m above the table) a tower may reach: a held block must still clear it
#: top-down within the arm's comfortable reach (the transport height follows it).
MAX_TOWER_TOP = 0.30
#: Plan problems offered at most (choices of free tower bases, and so on).
MAX_PROBLEMS = 12
#: An object this close (m, xy) to a target point, beyond the two objects' half sizes, is in the way.
POINT_CLEARANCE = 0.015
#: A cleared object's footprint keeps this gap (m) from every other object and destination.
CLEAR_GAP = 0.03
#: Grid step (m) of the candidate free spots.
SPOT_STEP = 0.02


@dataclass
class _Dest:
    """One destination of an option: where the object's centre comes to rest (x, y, z, m),
    how far above that it is released (m) and what the release checks (its xi), the yaws it
    may be released at (None: keep the grasp yaw), what it consumes and needs (tokens), and
    what it decides of the goal's open roles."""

    xyz: tuple[float, float, float]
    label: str
    lift: float
    release: dict = field(default_factory=dict)
    yaws: list[float] | None = None
    consumes: frozenset[str] = frozenset()
    needs: frozenset[str] = frozenset()
    binding: dict[str, str] = field(default_factory=dict)
    binding_from: dict[str, str] = field(default_factory=dict)


def compose_tabletop(task: GroundedTask, scene: SceneState, record: ExecutionRecord | None = None) -> list[PlanProblem]:
    """The plan problems of a tabletop task: one, or one per choice of free tower bases."""
    start = hand_state_of(scene)
    goals = _open_goals(task.goals, scene)
    if not goals:
        return [PlanProblem(task.family, "nothing to move", start, [], {}, start.pose[2])]
    towers = chains(goals)
    moved = {g.target for g in goals if g.target}
    bases = [_base_candidates(c, scene, moved) for c in towers]
    problems, skipped = [], []
    pickups: dict[tuple, list[Pickup]] = {}  # shared by the problems: most objects stand alike in each
    for choice in itertools.islice(itertools.product(*bases), MAX_PROBLEMS):
        try:
            problems.append(_Composer(task, goals, towers, dict(zip([c.base for c in towers], choice)), scene,
                                      start, pickups).problem())
        except CompositionError as exc:
            skipped.append(str(exc))
    if not problems:
        raise CompositionError(skipped[0] if len(set(skipped)) == 1 else "; ".join(dict.fromkeys(skipped)))
    for p in problems:
        p.notes += [f"base choice skipped: {why}" for why in dict.fromkeys(skipped)]
    return problems


def _open_goals(goals: list[GroundedGoal], scene: SceneState) -> list[GroundedGoal]:
    """The goals still to act on: a fully named goal that already holds is left out, unless
    something it rests on is still to be moved (then the whole stack above is redone)."""
    holding = {g.id for g in goals if not g.choices and g.verify is not None and _holds(g.verify, scene)}
    moved = {g.target for g in goals if g.id not in holding and g.target}
    changed = True
    while changed:  # a kept goal whose support moves is redone, and so on up the stack
        changed = False
        for g in goals:
            if g.id in holding and g.relation == "on" and g.params.get("support") in moved:
                holding.discard(g.id)
                moved.add(g.target)
                changed = True
    return [g for g in goals if g.id not in holding]


def _holds(condition: Condition, scene: SceneState) -> bool:
    if scene.robot is None:
        return False
    ok, _ = verification.evaluate(condition, verification.ConditionContext(robot=scene.robot, scene=scene))
    return ok


def _base_candidates(tower: Chain, scene: SceneState, moved: set[str]) -> list[str]:
    """The bases to compose a tower on: its named base, or each candidate of a free base
    that no goal moves by name (a free base stays where it stands)."""
    if not tower.free_base and tower.base.startswith("$") and tower.base_goal is not None:
        # an open base with a place of its own ("a tower of the blocks at the top left corner,
        # red on top"): each of its candidates, moved there
        choice = tower.base_goal.choices.get("object")
        options = [o for o in (choice.options if choice is not None else []) if o not in moved]
        if not options:
            raise CompositionError(f"{tower.base_goal.id}: no object is left to be the tower's base")
        return sorted(options, key=lambda o: (_on_top(scene, o) != [], o))
    if not tower.free_base:
        return [tower.base]
    choice = tower.levels[0].choices["support"]  # the base is what the first level rests on
    options = [o for o in choice.options if o not in moved]
    if not options:
        raise CompositionError(f"{tower.levels[0].id}: every support it may go on is itself to be moved; "
                               "name the one to stack on")
    # A candidate with something on it makes a poor base: try the clear ones first.
    return sorted(options, key=lambda o: (_on_top(scene, o) != [], o))


def _on_top(scene: SceneState, obj_id: str) -> list[str]:
    """Ids of the objects resting on `obj_id` (perception's "on" relations)."""
    return sorted(r.subject for r in scene.related("on", obj=obj_id))


def _ring(waits: dict[str, set[str]]) -> list[str]:
    """A cycle of the wait-for graph (its members in order), [] if there is none."""
    done: set[str] = set()

    def walk(node: str, path: list[str]) -> list[str]:
        if node in path:
            return path[path.index(node):]
        if node in done:
            return []
        for nxt in sorted(waits.get(node, ())):
            found = walk(nxt, path + [node])
            if found:
                return found
        done.add(node)
        return []

    for start in sorted(waits):
        found = walk(start, [])
        if found:
            return found
    return []


def _height(obj: ObjectDescriptor) -> float:
    """How tall the object stands once placed (m): a brick is placed lying flat."""
    return BRICK.size[2] if obj.concept == "brick" else float(obj.extent[2])


class _Composer:
    """One plan problem: the task's goals with each tower's base fixed."""

    def __init__(self, task: GroundedTask, goals: list[GroundedGoal], towers: list[Chain], bases: dict[str, str],
                 scene: SceneState, start: HandState, pickups: dict[tuple, list[Pickup]]) -> None:
        self.task, self.goals, self.towers, self.scene = task, goals, towers, scene
        self.base_of = bases  # tower base term -> the object id it is in this problem
        self.start = start
        self.objects = dict(scene.objects)
        self.by_id = {g.id: g for g in goals}
        placed = {t.base for t in towers if t.base_goal is not None}
        # chosen free bases stay where they are (a base with a place of its own goes there)
        self.fixed = {b for t, b in bases.items() if t.startswith("$") and t not in placed}
        self.prefix: list = []
        self.movers: list[str] = []  # every object some goal may move (problem() fills it)
        self.hand = start
        self.notes: list[str] = []
        self.pickup_cache = pickups

    # ---- the problem -------------------------------------------------------------------
    def problem(self) -> PlanProblem:
        movers = self.movers = self._movers()
        if self.start.holding and self.start.holding not in movers:
            raise CompositionError(f"the hand holds {self.start.holding}, which no goal places")
        self._clear_the_way(movers)
        heights = [_height(self.objects[m]) for m in movers]
        tops = [self._tower_top(t) for t in self.towers]
        rims = [float(r["center"][2]) for r in self.scene.regions.values() if "radius" in r]
        self.safe_z = safe_height(self.objects.values(), max(heights), also=max([0.0, *tops, *rims]))
        slots, options = [], {}
        for goal in self.goals:
            slots.append(Slot(goal.id, self._requires(goal)))
            for obj_id in self._candidates(goal, "object"):
                for dest in self._destinations(goal, obj_id):
                    options.setdefault((goal.id, obj_id), []).extend(self._options(goal, obj_id, dest))
        orders = [grasp_axes(self.objects[m])[2] for m in movers]
        label = ", ".join(f"{base_label(t)}={b}" for t, b in self.base_of.items() if t.startswith("$"))
        problem = PlanProblem(self.task.family, f"{len(self.goals)} goals" + (f" on {label}" if label else ""),
                              self.hand, slots, options, self.safe_z, 2.0 * math.pi / min(orders), self.prefix,
                              obstacles=list(self.objects.values()), notes=self.notes,
                              initial=self.start if self.prefix else None)
        return problem

    def _movers(self) -> list[str]:
        """Every object some goal may move (named, or a candidate of an open object role)."""
        out: list[str] = []
        for goal in self.goals:
            out += [o for o in self._candidates(goal, "object") if o not in out]
        return out

    def _candidates(self, goal: GroundedGoal, role: str) -> list[str]:
        """The values a role may take in this problem (a free base chosen here is fixed: it
        holds the tower up and moves nowhere)."""
        choice = goal.choices.get(role)
        if choice is None:
            return [goal.target] if role == "object" else []
        if term(goal, role) in self.base_of:
            return [self.base_of[term(goal, role)]]
        return [v for v in choice.options if not (role == "object" and v in self.fixed)]

    # ---- what must be out of the way first -----------------------------------------------
    def _clear_the_way(self, movers: list[str]) -> None:
        """Move aside, before anything else, what rests on an object to be moved or on a
        tower's base and has no goal of its own (or one that needs that object first), and
        what stands on a target point; and a tower's base that rests on an object to be moved."""
        goal_of = {g.target: g for g in self.goals if g.target}
        keep_free = set(movers) | {b for b in self.base_of.values()}
        aside: dict[str, str] = {}
        for below in sorted(keep_free):
            for top in _on_top(self.scene, below):
                if top in goal_of and not self._depends_on(goal_of[top], below) or self._is_level_one(top, below):
                    continue  # its own goal moves it away first (needs), or it belongs there
                aside.setdefault(top, f"it rests on {below}")
        # Highest first: a block is set aside only once nothing rests on it any more.
        for top in sorted(aside, key=lambda o: (-float(self.objects[o].position[2]), o)):
            self._set_aside(top, aside[top])
        for tower in self.towers:
            base = self.base_of[tower.base]
            support = self._support_of(base)
            if tower.base_goal is None and support is not None and support in keep_free:
                self._set_aside(base, f"the tower's base rests on {support}, which must move")
        contested: dict[tuple[str, ...], list[GroundedGoal]] = {}
        for goal in self.goals:
            if goal.relation != "at":
                continue
            choice = goal.choices.get("place")
            if choice:
                contested.setdefault(tuple(sorted(choice.options)), []).append(goal)
                continue
            xy = self._point(goal.params)
            for other in self._blocking(xy, goal):
                if other in goal_of:
                    continue  # its goal moves it (the at goal needs it gone: see _options)
                self._set_aside(other, f"it stands on {goal.params['place']}")
        for labels, members in contested.items():
            self._make_room(labels, members, set(goal_of))
        self._break_cycles(goal_of)

    def _break_cycles(self, goal_of: dict[str, GroundedGoal]) -> None:
        """Goals that wait on each other in a ring — "swap the red and blue blocks": each
        one's point is where the other stands — can never be ordered. Set one member aside
        first (the prefix), nothing resting on it, and look again, until no ring is left
        or every member of one has been set aside once (then selection reports no plan)."""
        set_aside: set[str] = set()
        for _ in range(len(goal_of)):
            ring = _ring(self._waits(goal_of))
            free = [m for m in ring if m not in set_aside and not _on_top(self.scene, m) and m != self.hand.holding]
            if not free:
                return
            self._set_aside(free[0], "it and " + ", ".join(m for m in ring if m != free[0])
                            + " wait on each other's places")
            set_aside.add(free[0])

    def _waits(self, goal_of: dict[str, GroundedGoal]) -> dict[str, set[str]]:
        """Object -> the objects whose goals must be done before its own: those standing on
        its fixed target point, on top of it, or placing its support or reference."""
        placers = {g.id: g.target for g in self.goals if g.target}
        out: dict[str, set[str]] = {}
        for obj, goal in goal_of.items():
            wait = out.setdefault(obj, set())
            if goal.relation == "at" and not goal.choices.get("place"):
                wait |= {b for b in self._blocking(self._point(goal.params), goal) if b in goal_of}
            wait |= {t for t in _on_top(self.scene, obj) if t in goal_of and not self._is_level_one(t, obj)}
            wait |= {placers[r] for r in self._requires(goal) if r in placers}
            wait.discard(obj)
        return out

    def _make_room(self, labels: tuple[str, ...], members: list[GroundedGoal], movers: set[str]) -> None:
        """Goals choosing among the same places each take a different one (a point holds one
        object): when fewer of them are free than goals want one, set aside what stands on
        the blocked places with the fewest objects in the way, until enough are free. A
        place under a bowl never frees (bowls stay put); one beside a reference is left to
        the options (its point moves with the reference)."""
        goal = members[0]
        free, blocked, covered = 0, [], []
        for label in labels:
            spec = goal.params["points"][label]
            if "point" not in spec:
                free += 1
                continue
            xy = self._point(spec)
            bowl = self._bowl_over(xy, goal)
            if bowl:
                covered.append(f"the {label} is under {bowl}")
                continue
            in_way = [b for b in self._blocking(xy, goal) if b not in movers]
            if in_way:
                blocked.append((len(in_way), label, in_way))
            else:
                free += 1
        if free + len(blocked) < len(members):
            raise CompositionError(f"{len(members)} goals need a place each among {len(labels)}, but "
                                   + ", ".join(covered))
        for _, label, in_way in sorted(blocked)[:max(len(members) - free, 0)]:
            for other in in_way:
                if other in self.objects and other not in movers:
                    self._set_aside(other, f"it stands on the {label}, which {len(members)} goals need one of")

    def _bowl_over(self, xy: tuple[float, float], goal: GroundedGoal) -> str:
        """The bowl whose footprint covers the point for the goal's objects ("" if none)."""
        size = max((float(np.max(self.objects[o].extent[:2])) for o in self._candidates(goal, "object")), default=0.04)
        for obj in self.objects.values():
            region = self.scene.regions.get(obj.id)
            if obj.concept == "bowl" and region is not None and "radius" in region:
                reach = float(region["radius"]) + BOWL.wall_thickness + size / 2.0
                if math.dist(obj.position[:2], xy) < reach:
                    return obj.id
        return ""

    def _is_level_one(self, top: str, below: str) -> bool:
        """`top` is where a goal wants it: on `below`, the base of its tower, which stays
        where it is (a base with a goal of its own moves, and cannot carry it along)."""
        return any(self.base_of.get(t.base) == below and t.levels and t.levels[0].target == top
                   and t.base_goal is None for t in self.towers)

    def _depends_on(self, goal: GroundedGoal, obj_id: str) -> bool:
        """Whether the goal's destination is defined by `obj_id` (it goes on it, on its tower,
        or beside it): then it cannot be moved before `obj_id` is."""
        for tower in self.towers:
            names = [self.base_of[tower.base]] + [g.target for g in tower.levels]
            if goal in tower.levels and obj_id in names[:[g.id for g in tower.levels].index(goal.id) + 1]:
                return True
        if goal.relation == "on" and goal.params.get("support") == obj_id:
            return True
        return goal.relation == "at" and goal.params.get("ref") == obj_id

    def _support_of(self, obj_id: str) -> str | None:
        below = self.scene.related("on", subject=obj_id)
        return below[0].object if below else None

    def _blocking(self, xy: tuple[float, float], goal: GroundedGoal) -> list[str]:
        """Objects standing on a target point (other than the goal's own object)."""
        size = max((float(np.max(self.objects[o].extent[:2])) for o in self._candidates(goal, "object")), default=0.04)
        out = []
        for obj in self.objects.values():
            if obj.id in self._candidates(goal, "object") or obj.concept in ("bowl", "board", "table"):
                continue
            reach = size / 2.0 + float(np.max(obj.extent[:2])) / 2.0 + POINT_CLEARANCE
            if math.dist(obj.position[:2], xy) < reach:
                out.append(obj.id)
        return out

    def _set_aside(self, obj_id: str, why: str) -> None:
        """Prefix: take the object to the nearest free spot and set it down there."""
        if obj_id == self.start.holding:
            raise CompositionError(f"{obj_id} is in the hand and {why}")
        obj = self.objects[obj_id]
        spot = self._free_spot(obj)
        safe_z = safe_height(self.objects.values(), _height(obj), also=max(
            [0.0, *(float(r["center"][2]) for r in self.scene.regions.values() if "radius" in r)]))
        yaw, width, order = grasp_axes(obj)
        yaws = symmetric_yaws(yaw, order)
        bowl = bowl_around(obj, self.scene.regions)
        if bowl is not None:
            yaws = clear_of_the_wall(yaws, obj, bowl)
        grasp_yaw = min(yaws, key=lambda y: abs(math.remainder(y - self.hand.pose[3], 2 * math.pi)))
        above = (float(obj.position[0]), float(obj.position[1]), safe_z, grasp_yaw)
        z = _height(obj) / 2.0
        actions = [approach(self.hand, above, safe_z, obj_id)]
        actions += pick_body(obj_id, grasp_z(obj), width, safe_z)
        actions += place_body(obj_id, (spot[0], spot[1], safe_z, grasp_yaw), z + TABLE_DROP, "",
                              {"place": [spot[0], spot[1], z]})
        self.prefix += actions
        self.hand = chain(self.hand, actions)
        self.objects[obj_id] = replace(obj, pose=object_pose((spot[0], spot[1], z), yaw_of(obj.pose)), state="on_table")
        kept = [r for r in self.scene.relations if obj_id not in (r.subject, r.object)]
        self.scene = replace(self.scene, relations=kept)
        self.notes.append(f"set {obj_id} aside to ({spot[0]:.3f}, {spot[1]:.3f}): {why}")

    def _free_spot(self, obj: ObjectDescriptor) -> tuple[float, float]:
        """The nearest point of the workspace where the object's footprint keeps CLEAR_GAP
        from every other object, every target point and every tower base — and, where there
        is such a point, out of the palm's reach of every object still to be grasped: what is
        set aside may become a tower's base, and the palm would knock the tower over while
        the fingers go down beside it (tabletop seed 64, a Sussman start)."""
        keep = [(o.position[:2], float(np.max(o.extent[:2])) / 2.0) for o in self.objects.values()
                if o.id != obj.id and o.concept not in ("table",)]
        keep += [(np.asarray(r["center"][:2]), float(r["radius"]) + BOWL.wall_thickness)
                 for r in self.scene.regions.values() if "radius" in r]
        for goal in self.goals:
            for label, spec in (goal.params.get("points") or {"": goal.params}).items():
                if "point" in spec:
                    keep.append((np.asarray(spec["point"]), 0.03))
        keep += [(self.objects[b].position[:2], 0.03) for b in self.base_of.values() if b in self.objects]
        half = float(np.max(obj.extent[:2])) / 2.0
        grasped = [self.objects[m].position[:2] for m in self.movers if m != obj.id and m in self.objects]
        best = None
        for x in np.arange(WORKSPACE.x_range[0] + half, WORKSPACE.x_range[1] - half + 1e-9, SPOT_STEP):
            for y in np.arange(WORKSPACE.y_range[0] + half, WORKSPACE.y_range[1] - half + 1e-9, SPOT_STEP):
                if all(math.dist((x, y), c) >= r + half + CLEAR_GAP for c, r in keep):
                    under_palm = any(math.dist((x, y), g) < PALM_REACH[0] for g in grasped)
                    key = (under_palm, math.dist((x, y), obj.position[:2]))
                    if best is None or key < best[0]:
                        best = (key, float(x), float(y))
        if best is None:
            raise CompositionError(f"no free spot to set {obj.id} aside")
        return best[1], best[2]

    # ---- slots and their order -------------------------------------------------------------
    def _requires(self, goal: GroundedGoal) -> frozenset[str]:
        """Slots to fill first: the level below (or the goal placing the base), the goal
        placing a support or a reference."""
        need: set[str] = set()
        for tower in self.towers:
            ids = [g.id for g in tower.levels]
            if goal.id in ids:
                k = ids.index(goal.id)
                if k:
                    need.add(ids[k - 1])
                elif tower.base_goal is not None:
                    need.add(tower.base_goal.id)
        placer = {g.target: g.id for g in self.goals if g.target}
        support = goal.params.get("support") if goal.relation == "on" else None
        ref = goal.params.get("ref") if goal.relation == "at" else None
        for obj_id in (support, ref, *[p.get("ref") for p in (goal.params.get("points") or {}).values()]):
            if obj_id in placer and placer[obj_id] != goal.id:
                need.add(placer[obj_id])
        return frozenset(need)

    # ---- destinations -------------------------------------------------------------------------
    def _destinations(self, goal: GroundedGoal, obj_id: str) -> list[_Dest]:
        obj = self.objects[obj_id]
        if goal.relation == "in":
            return self._spots(goal, obj)
        if goal.relation == "at":
            return self._points(goal, obj)
        tower = next(t for t in self.towers if goal in t.levels)  # chains() puts every on goal in one
        return [self._level(tower, goal, obj)]

    def _spots(self, goal: GroundedGoal, obj: ObjectDescriptor) -> list[_Dest]:
        out = []
        containers = self._candidates(goal, "container") or [goal.params["region"]]
        for name in containers:
            region = self.scene.regions[name]
            users = sum(1 for g in self.goals if g.relation == "in"
                        and name in (self._candidates(g, "container") or [g.params.get("region")]))
            occupied = [o for o in self.objects.values()
                        if o.concept != "bowl" and verification.in_region(o.position, region)]
            if self._is_base(goal):  # a tower in a bowl stands on the bowl's centre
                x, y, floor, _ = self._surface(self.objects[name])
                return [_Dest((x, y, floor + _height(obj) / 2.0), f"{name} centre", STACK_GAP, {"region": name},
                              binding=self._bound(goal, "container", name))]
            for k, spot in enumerate(drop_spots(region, users, occupied)):
                out.append(_Dest((spot.x, spot.y, spot.z - DROP_LIFT), f"{name} spot {k}", DROP_LIFT,
                                 {"region": name}, yaws=None if spot.yaw is None else symmetric_yaws(spot.yaw, 4),
                                 consumes=frozenset({f"{name}#{k}"}) | self._distinct(goal, "container", name),
                                 needs=frozenset({f"{name}#{k - 1}"}) if k else frozenset(),
                                 binding=self._bound(goal, "container", name)))
        return out

    def _points(self, goal: GroundedGoal, obj: ObjectDescriptor) -> list[_Dest]:
        choice = goal.choices.get("place")
        specs = {label: goal.params["points"][label] for label in choice.options} if choice else {
            goal.params["place"]: goal.params}
        out = []
        for label, spec in specs.items():
            xy = self._point(spec)
            if self._is_base(goal) and len(specs) > 1:
                raise CompositionError(f"the tower's base goes to one of several places ({goal.id}): name the place")
            if not WORKSPACE.contains(xy, margin=float(np.max(obj.extent[:2])) / 2.0):
                continue  # beside an object near the edge: off the reachable table
            bowl = self._bowl_over(xy, goal)
            if bowl and not choice:
                raise CompositionError(f"{goal.id}: the {label} is under {bowl}, which stays where it is")
            if bowl:
                continue
            blockers = [b for b in self._blocking(xy, goal) if b in self.objects]
            needs = frozenset(blockers)  # objects standing there must have been moved by their goals
            out.append(_Dest((xy[0], xy[1], _height(obj) / 2.0), label, TABLE_DROP, consumes=frozenset({f"at:{label}"})
                             | self._distinct(goal, "place", label), needs=needs,
                             binding=self._bound(goal, "place", label)))
        if not out:
            raise CompositionError(f"{goal.id}: no place of the goal lies free on the reachable table")
        return out

    def _point(self, spec: dict) -> tuple[float, float]:
        """A place's point now: explicit, or beside its reference where that will stand."""
        if "point" in spec:
            return float(spec["point"][0]), float(spec["point"][1])
        ref = self._final(spec["ref"])
        half = half_extent_along(ref.pose, ref.extent, DIRECTION_VECTORS[spec["direction"]])
        return offset_point(ref.position[:2], half, spec["direction"], float(spec["gap"]))

    def _final(self, obj_id: str) -> ObjectDescriptor:
        """An object as it will stand once its own goal (a fully named one) is met."""
        obj = self.objects[obj_id]
        goal = next((g for g in self.goals if g.target == obj_id and not g.choices), None)
        if goal is None:
            return obj
        dests = self._destinations(goal, obj_id)
        if len(dests) != 1 and goal.relation != "in":
            raise CompositionError(f"{obj_id} is a reference, but where {goal.id} puts it is still open")
        x, y, z = dests[0].xyz
        return replace(obj, pose=object_pose((x, y, z), yaw_of(obj.pose)))

    def _surface(self, support: ObjectDescriptor) -> tuple[float, float, float, float]:
        """(x, y, top z, yaw) of what something is set on: a bowl's floor at its centre, or a
        box's top face."""
        region = self.scene.regions.get(support.id)
        if support.concept == "bowl" and region is not None:
            c = np.asarray(region["center"], dtype=float)
            return float(c[0]), float(c[1]), float(c[2]) - BOWL.wall_height + BOWL.floor_thickness, 0.0
        return (float(support.position[0]), float(support.position[1]), top_z(support.pose, support.extent),
                yaw_of(support.pose))

    def _base_surface(self, tower: Chain) -> tuple[float, float, float, float]:
        """Where a tower's first level goes: on its base as the base will stand."""
        base = self.objects[self.base_of[tower.base]]
        if tower.base_goal is not None:
            goal = tower.base_goal
            if goal.relation == "in":  # a tower in a bowl stands on the bowl's centre
                region = self.scene.regions[goal.params.get("region") or self._candidates(goal, "container")[0]]
                c = np.asarray(region["center"], dtype=float)
                floor = float(c[2]) - BOWL.wall_height + BOWL.floor_thickness
                return float(c[0]), float(c[1]), floor + _height(base), 0.0
            specs = goal.params.get("points")
            if specs and len(specs) > 1:
                raise CompositionError(f"the tower's base goes to one of several places ({goal.id}): name the place")
            xy = self._point(next(iter(specs.values())) if specs else goal.params)
            return xy[0], xy[1], _height(base), 0.0
        return self._surface(base)

    def _tower_top(self, tower: Chain) -> float:
        """The finished tower's top (m): CompositionError when it is higher than MAX_TOWER_TOP."""
        x, y, top, _ = self._base_surface(tower)
        for goal in tower.levels:
            top += self._level_height(goal)
        if top > MAX_TOWER_TOP:
            raise CompositionError(f"a tower of {len(tower.levels) + 1} would reach {top * 100:.0f} cm, above the "
                                   f"{MAX_TOWER_TOP * 100:.0f} cm the arm can stack to")
        return top

    def _level_height(self, goal: GroundedGoal) -> float:
        heights = {round(_height(self.objects[o]), 4) for o in self._candidates(goal, "object")}
        if len(heights) != 1:
            raise CompositionError(f"{goal.id}: its candidates differ in height; name the object of this level")
        return heights.pop()

    def _level(self, tower: Chain, goal: GroundedGoal, obj: ObjectDescriptor) -> _Dest:
        x, y, top, yaw = self._base_surface(tower)
        k = tower.levels.index(goal)
        for below in tower.levels[:k]:
            top += self._level_height(below)
        binding, binding_from = {}, {}
        support_term = term(goal, "support")
        if "support" in goal.choices:
            if k == 0:
                binding["support"] = self.base_of[tower.base]
            else:
                binding_from["support"] = tower.levels[k - 1].id
        base = self.base_of[tower.base]
        in_the_way = frozenset(t for t in _on_top(self.scene, base)
                               if k == 0 and any(g.target == t for g in self.goals))
        return _Dest((x, y, top + _height(obj) / 2.0), f"level {k + 1} on {base_label(support_term or '?')}",
                     STACK_GAP, yaws=symmetric_yaws(yaw, grasp_axes(obj)[2]), needs=in_the_way, binding=binding,
                     binding_from=binding_from)

    def _is_base(self, goal: GroundedGoal) -> bool:
        return any(t.base_goal is goal for t in self.towers)

    # ---- tokens and bindings -----------------------------------------------------------------------
    @staticmethod
    def _distinct(goal: GroundedGoal, role: str, value: str) -> frozenset[str]:
        choice = goal.choices.get(role)
        return frozenset({f"{choice.distinct}={value}"}) if choice is not None and choice.distinct else frozenset()

    @staticmethod
    def _bound(goal: GroundedGoal, role: str, value: str) -> dict[str, str]:
        return {role: value} if role in goal.choices else {}

    # ---- options ----------------------------------------------------------------------------------
    def _pickups(self, obj_id: str) -> list[Pickup]:
        """The ways to pick an object up (computed once for every problem where it, the hand
        and the transport height are alike; a brick's depend on its neighbours too)."""
        obj = self.objects[obj_id]
        key = (obj_id, obj.pose.tobytes(), self.hand, round(self.safe_z, 6),
               tuple(sorted((o.id, o.pose.tobytes()) for o in self.objects.values())) if obj.concept == "brick" else ())
        if key not in self.pickup_cache:
            if obj.concept == "brick" and obj_id != self.hand.holding:
                others = list(self.objects.values())
                self.pickup_cache[key] = brick_pickups(obj, self.safe_z, others, outlines_of(others, []))
            else:
                bowl = bowl_around(obj, self.scene.regions)
                self.pickup_cache[key] = block_pickups(obj, self.hand, self.safe_z, bowl)[1]
        return self.pickup_cache[key]

    def _options(self, goal: GroundedGoal, obj_id: str, dest: _Dest) -> list[Option]:
        needs = set(dest.needs) - {obj_id}
        # What rests on the object must have been taken off it by its own goal.
        needs |= {t for t in _on_top(self.scene, obj_id) if any(g.target == t for g in self.goals)}
        if self.hand.holding and obj_id != self.hand.holding:
            needs.add(self.hand.holding)  # what the hand holds is set down first
        x, y, z = dest.xyz
        binding = {**dest.binding, **self._bound(goal, "object", obj_id)}
        extra: list[Condition] = []
        if not dest.binding_from:
            bound = bind_goal(goal, binding) if goal.choices else goal
            if bound.verify is not None:
                extra.append(bound.verify)
        out = []
        for pickup in self._pickups(obj_id):
            yaw = closest_yaw(dest.yaws, pickup.yaw, (x, y)) if dest.yaws else pickup.yaw
            release = dest.release or {"place": [x, y, z]}
            opening = release_opening(grasp_axes(self.objects[obj_id])[1]) if "region" in release else None
            place = place_body(obj_id, (x, y, self.safe_z, yaw), z + dest.lift, goal.id, release, extra, opening)
            body = pickup.actions + tuple(place)
            out.append(Option(goal.id, obj_id, f"{pickup.label} -> {dest.label}", pickup.entry_state, body,
                              chain(pickup.entry_state, body), goal.id, pickup, tokens=dest.consumes,
                              needs=frozenset(needs), binding=tuple(sorted(binding.items())),
                              binding_from=tuple(sorted(dest.binding_from.items()))))
        return out


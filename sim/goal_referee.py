"""The goal referee: any task of the goal language, judged from physics ground truth.

What it expects is a `bt_arbrain.goal_language.TaskSpec` handed to it from outside the
brain (a family's command set, `--expect GOALS.json`, or the scene's own default task),
never the brain's grounding. Thresholds are the referee's own (docs/goal-language.md,
"How the referee judges"; docs/sim.md):

- in: the object's centre within the bowl's inner radius (xy) and above its floor;
- on: its centre within ON_XY (4 cm, xy) of the support's centre and its bottom within
  ON_GAP (1 cm) of the support's top, below or above (directly on it); a bowl's "top" is
  the top of its floor;
- at: its centre within AT_XY (6 cm, xy) of the place, standing on the table (its bottom
  within 1 cm of the table top, not in a bowl or on another object);
- at_slot: a flat brick on the slot as the pyramid referee judges it (`referee.on_slot`);
  without an object, any brick;
- clean: more than 80 % of the board's initial ink gone (`referee.ink_progress`);
and for in, on, at and at_slot the object at rest and not held.

Open terms are decided by brute force: every assignment that respects vars (one value per
var) and distinct groups (pairwise different values) is tried, branch and bound, and the
one meeting the most goals is kept (the first such in candidate order). Progress = percent
of goals met by it. Success = every goal met, the goals' objects stable for 2 s more (as
the pyramid referee), and no object outside the command (named in no role, candidate list
or relative place; `at_slot` without an object names every brick, `clean` without a tool
the eraser) ended in a bowl, on another object, knocked over, off the table or still held,
compared with where it was at the start.

Units: m, rad, percent; frame: robot base, table top z = 0.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Callable, Iterator, Mapping, Protocol

import numpy as np

from bt_arbrain.geometry import yaw_distance, yaw_of
from bt_arbrain.goal_language import GoalSpec, RelativePlace, TaskSpec, Value, parse_task, place_to_json, task_to_json

from . import places, truth
from .ink import InkBoard
from .referee import CLEAN_SUCCESS, Referee, ink_progress, on_slot, stable
from .robot import SimRobot
from .world import SimObject, SimWorld

#: on: largest xy distance (m) between the object's and the support's centres ...
ON_XY = 0.04
#: ... and largest height (m) between the object's bottom and the support's top, either way
#: (resting directly on it, not on something in between).
ON_GAP = 0.01
#: at: largest xy distance (m) from the place; the object stands on the table
#: (`truth.resting_on`: its bottom within truth.CONTACT_GAP of z = 0, nothing under it).
AT_XY = 0.06
#: An object is knocked over when its most vertical own axis leans more than this (rad) ...
TILT = math.radians(15.0)
#: ... or another kind of face is down than at the start (own extents differing by more
#: than this, m: a brick from flat to side, a cylinder on its side); bowls must stay upright.
SAME_FACE = 1e-3
#: Concepts that never count as knocked over (a ball rests on any side).
ANY_SIDE_DOWN = ("sphere",)
#: Concepts that must keep their own +z up (an upside-down bowl is knocked over).
OPEN_TOP = ("bowl",)


@dataclass(frozen=True)
class Verdict:
    """One goal under one assignment: met, and if not why (a sentence with numbers)."""

    met: bool
    why: str = ""


_MET = Verdict(True)


@dataclass(frozen=True)
class _Choice:
    """A decision of the search: a var (shared by its terms) or one open term."""

    key: str
    options: tuple[Value, ...]
    group: str


@dataclass
class Judgement:
    """The best assignment and what it meets: values per choice key, per-goal role values
    and verdicts, and the objects outside the command that were disturbed (id -> why)."""

    assignment: dict[str, Value]
    values: list[dict[str, Value]]
    verdicts: list[Verdict]
    outside: dict[str, str]

    @property
    def met(self) -> int:
        return sum(v.met for v in self.verdicts)


class GoalReferee(Referee):
    """Judges a TaskSpec (the expectation) against ground truth on any scene.

    Without an expectation it has nothing to judge: progress 0, success False, and its
    subgoals say so. `expect(spec)` sets or replaces the expectation (validated against
    the scene: a one-line ValueError names the first problem).
    """

    def __init__(self, world: SimWorld, robot: SimRobot, expected: TaskSpec | Mapping[str, Any] | None = None, *,
                 area: truth.PyramidArea | None = None, ink: InkBoard | None = None, family: str = "goals",
                 start: dict[str, truth.Placement] | None = None) -> None:
        super().__init__(world, robot, area=area, ink=ink)
        self.family = family
        self.start = start if start is not None else truth.placements(world)
        self._spec: TaskSpec | None = None
        self._choices: list[_Choice] = []
        self._terms: list[dict[str, int | Value]] = []  # per goal: role -> choice index (int) or constant
        self._in_command: set[str] = set()
        self._arranged: set[str] = set()  # what must end at rest (success's stability check)
        self.expect(expected)

    # -- the expectation ----------------------------------------------------------------
    @property
    def expected(self) -> TaskSpec | None:
        """The TaskSpec being judged (None: nothing to judge)."""
        return self._spec

    def expect(self, expected: TaskSpec | Mapping[str, Any] | None) -> None:
        """Set what is expected: a TaskSpec, its JSON form, or None to clear it. Raises a
        one-line ValueError (GoalLanguageError for bad JSON) for objects, bowls, slots or a
        board the scene lacks, or open terms that admit no assignment."""
        if expected is None:
            self._spec, self._choices, self._terms, self._in_command = None, [], [], set()
            self._arranged = set()
            return
        spec = expected if isinstance(expected, TaskSpec) else parse_task(expected)
        self._check(spec)
        choices, terms = _choices_of(spec)
        _check_assignable(choices)
        self._spec, self._choices, self._terms = spec, choices, terms
        self._in_command = self._objects_in_command(spec)
        self._arranged = self._objects_arranged(spec)

    def _check(self, spec: TaskSpec) -> None:
        have = set(self.world.objects)
        unknown = sorted(spec.objects() - have)
        if unknown:
            raise ValueError(f"the expectation names {unknown[0]!r}, which is not in this scene "
                             f"(objects: {', '.join(sorted(have))})")
        for goal in spec.goals:
            if goal.relation == "in":
                for v in goal.roles["container"].options:
                    if self.world.objects[str(v)].concept != "bowl":
                        raise ValueError(f"{goal.path}.container: {v!r} is not a bowl")
            elif goal.relation == "at_slot":
                if self.area is None:
                    raise ValueError(f"{goal.path}: at_slot needs a pyramid target area, and this scene has none")
                slots = self.area.slots()
                for v in goal.roles["slot"].options:
                    if v not in slots:
                        raise ValueError(f"{goal.path}.slot: unknown slot {v!r} (slots: {', '.join(slots)})")
            elif goal.relation == "clean":
                if self.ink is None:
                    raise ValueError(f"{goal.path}: clean needs a board with ink, and this scene has none")
                for v in goal.roles["object"].options:
                    if self.world.uid(str(v)) != self.ink.board_uid:
                        raise ValueError(f"{goal.path}.object: {v!r} is not the board with the ink")

    def _objects_in_command(self, spec: TaskSpec) -> set[str]:
        out = set(spec.objects())
        for goal in spec.goals:
            if goal.relation == "at_slot" and "object" not in goal.roles:
                out |= {o.id for o in self.world.objects.values() if o.concept == "brick"}
            if goal.relation == "clean" and "tool" not in goal.roles and "eraser" in self.world.objects:
                out.add("eraser")
        return out

    def _objects_arranged(self, spec: TaskSpec) -> set[str]:
        """The objects the task arranges (every in / on / at / at_slot goal's objects and what
        they go in, on or beside), which must stand still, the arm clear of them, for
        success. A clean goal's board and tool are left out: the eraser stays in the hand."""
        arranged = TaskSpec(tuple(g for g in spec.goals if g.relation != "clean"))
        return self._objects_in_command(arranged) if arranged.goals else set()

    # -- judging ------------------------------------------------------------------------
    def judge(self) -> Judgement | None:
        """The best assignment now and what it meets (None: nothing to judge)."""
        if self._spec is None:
            return None
        held = self.robot.held_body()
        memo: dict[tuple[int, tuple], Verdict] = {}

        def verdict(k: int, values: dict[str, Value]) -> Verdict:
            key = (k, tuple(sorted(values.items(), key=lambda kv: kv[0])))
            if key not in memo:
                memo[key] = self._verdict(self._spec.goals[k], values, held)
            return memo[key]

        best = _search(self._choices, self._terms, verdict)
        values = [_bind(t, best) for t in self._terms]
        verdicts = [verdict(k, v) for k, v in enumerate(values)]
        assignment = {c.key: best[i] for i, c in enumerate(self._choices)}
        return Judgement(assignment, values, verdicts, self._outside(held))

    def progress(self) -> float:
        j = self.judge()
        if j is None or not j.verdicts:
            return 0.0
        return 100.0 * j.met / len(j.verdicts)

    def success(self) -> bool:
        j = self.judge()
        if j is None or j.met < len(j.verdicts) or j.outside:
            return False
        return stable(self.world, sorted(self._arranged))

    def subgoals(self) -> dict[str, Any]:
        """{"goals": [{"relation", "values" (role -> value, places with their point), "met",
        "why"}], "assignment" (choice -> value), "outside" (id -> what happened to it)}."""
        j = self.judge()
        if j is None:
            return {"goals": [], "assignment": {}, "outside": {}, "note": "no expectation set: nothing to judge"}
        assert self._spec is not None
        goals = []
        for goal, vals, v in zip(self._spec.goals, j.values, j.verdicts):
            goals.append({"relation": goal.relation, "values": {r: self._value_json(x) for r, x in vals.items()},
                          "met": v.met, "why": v.why})
        return {"goals": goals, "assignment": {k: self._value_json(v) for k, v in j.assignment.items()},
                "outside": j.outside}

    def report(self) -> dict[str, Any]:
        out = super().report()
        out["expected"] = task_to_json(self._spec) if self._spec is not None else None
        return out

    def _value_json(self, value: Value) -> Any:
        if isinstance(value, str):
            return value
        return {"place": place_to_json(value), "point": self._point(value).tolist()}

    # -- the relations --------------------------------------------------------------------
    def _verdict(self, goal: GoalSpec, values: dict[str, Value], held: int | None) -> Verdict:
        rel = goal.relation
        if rel == "clean":
            return self._clean()
        if rel == "at_slot":
            return self._at_slot(values.get("object"), str(values["slot"]), held)
        obj = str(values["object"])
        if rel == "in":
            v = self._in(obj, str(values["container"]))
        elif rel == "on":
            v = self._on(obj, str(values["support"]))
        else:
            v = self._at(obj, values["place"])
        return v if not v.met else self._free(obj, held)

    def _free(self, obj: str, held: int | None) -> Verdict:
        if held == self.world.uid(obj):
            return Verdict(False, f"{obj} is held by the gripper")
        if not self.world.is_resting(obj):
            lin, ang = self.world.velocity(obj)
            return Verdict(False, f"{obj} is still moving ({100 * np.linalg.norm(lin):.1f} cm/s, "
                                  f"{np.linalg.norm(ang):.2f} rad/s)")
        return _MET

    def _in(self, obj: str, bowl: str) -> Verdict:
        if obj == bowl:
            return Verdict(False, f"{obj} cannot be in itself")
        g = truth.bowl_geometry(self.world, bowl)
        c = self.world.pose(obj)[:3, 3]
        if truth.within_bowl(g, c):
            return _MET
        d = float(np.hypot(*(c[:2] - g.center)))
        if d > g.inner_radius:
            return Verdict(False, f"{obj} is {100 * d:.1f} cm (xy) from {bowl}'s centre "
                                  f"(inside: {100 * g.inner_radius:.1f} cm)")
        return Verdict(False, f"{obj}'s centre is {100 * (g.floor_z - c[2]):.1f} cm below {bowl}'s floor")

    def _on(self, obj: str, support: str) -> Verdict:
        if obj == support:
            return Verdict(False, f"{obj} cannot be on itself")
        d = float(np.linalg.norm(self.world.pose(obj)[:2, 3] - self.world.pose(support)[:2, 3]))
        if d > ON_XY:
            return Verdict(False, f"{obj} is {100 * d:.1f} cm (xy) from {support}'s centre (on: {100 * ON_XY:.0f} cm)")
        gap = truth.vertical_span(self.world, obj)[0] - truth.support_top(self.world, support)
        if gap < -ON_GAP:
            return Verdict(False, f"{obj}'s bottom is {-100 * gap:.1f} cm below {support}'s top")
        if gap > ON_GAP:
            return Verdict(False, f"{obj}'s bottom is {100 * gap:.1f} cm above {support}'s top "
                                  f"(not directly on it)")
        return _MET

    def _at(self, obj: str, place: Value) -> Verdict:
        assert not isinstance(place, str)
        if isinstance(place, RelativePlace) and place.of == obj:
            return Verdict(False, f"{obj} cannot be beside itself")
        target = self._point(place)
        d = float(np.linalg.norm(self.world.pose(obj)[:2, 3] - target))
        if d > AT_XY:
            return Verdict(False, f"{obj} is {100 * d:.1f} cm (xy) from {places.describe(place)} "
                                  f"[{target[0]:.3f}, {target[1]:.3f}] (at: {100 * AT_XY:.0f} cm)")
        support = truth.resting_on(self.world, obj)
        if support != "table":
            bottom = truth.vertical_span(self.world, obj)[0]
            on = f"it stands on {support}" if support else f"its bottom is {100 * bottom:.1f} cm up"
            return Verdict(False, f"{obj} is not on the table ({on})")
        return _MET

    def _point(self, place: Value) -> np.ndarray:
        assert not isinstance(place, str)

        def geometry(obj_id: str) -> tuple[np.ndarray, Callable[[int], float]]:
            return self.world.pose(obj_id)[:2, 3], lambda axis: truth.half_extent(self.world, obj_id, axis)

        return places.point(place, geometry)

    def _at_slot(self, obj: Value | None, slot: str, held: int | None) -> Verdict:
        assert self.area is not None
        S = self.area.slots()[slot]
        row_yaw = yaw_of(self.area.pose)
        bricks = [str(obj)] if obj is not None else sorted(
            o.id for o in self.world.objects.values() if o.concept == "brick")
        for b in bricks:
            if on_slot(self.world.pose(b), S, row_yaw) and self._free(b, held).met:
                return _MET
        if not bricks:
            return Verdict(False, "no brick in this scene")
        # Why not: the nearest candidate, by what it misses.
        b = min(bricks, key=lambda k: float(np.linalg.norm(self.world.pose(k)[:3, 3] - S[:3, 3])))
        T = self.world.pose(b)
        d = float(np.linalg.norm(T[:3, 3] - S[:3, 3]))
        yaw_err = math.degrees(yaw_distance(yaw_of(T), row_yaw, symmetry=2))
        if on_slot(T, S, row_yaw):
            return Verdict(False, f"slot {slot}: {self._free(b, held).why}")
        return Verdict(False, f"slot {slot}: nearest brick {b} is {100 * d:.1f} cm away, yaw off by {yaw_err:.0f} deg, "
                              f"{truth.brick_state(T)}")

    def _clean(self) -> Verdict:
        assert self.ink is not None
        done = ink_progress(self.ink)
        if done > CLEAN_SUCCESS:
            return _MET
        return Verdict(False, f"{done:.1f} % of the ink wiped (clean: more than {CLEAN_SUCCESS:.0f} %)")

    # -- objects outside the command ------------------------------------------------------
    def outside_disturbed(self) -> dict[str, str]:
        """Objects the command does not mention that ended in a bowl or on another object
        they were not in or on at the start, knocked over, off the table or still held
        (id -> what happened). Clearing moves that leave them elsewhere on the table are fine."""
        return self._outside(self.robot.held_body())

    def _outside(self, held: int | None) -> dict[str, str]:
        if self._spec is None:
            return {}
        out: dict[str, str] = {}
        for obj in sorted(set(self.world.objects) - self._in_command):
            why = self._disturbed(self.world.objects[obj], held)
            if why:
                out[obj] = why
        return out

    def _disturbed(self, obj: SimObject, held: int | None) -> str:
        T = self.world.pose(obj.id)
        start = (self.start or {}).get(obj.id)
        if held == obj.uid:
            return "still held by the gripper"
        if T[2, 3] < 0.0:
            return "fell off the table"
        bowl = truth.container_of(self.world, obj.id)
        if bowl is not None and (start is None or start.bowl != bowl):
            return f"ended in {bowl}"
        support = truth.resting_on(self.world, obj.id)
        if support not in (None, "table") and (start is None or start.support != support):
            return f"ended on {support}"
        if start is not None and knocked_over(obj, start.pose, T):
            return "knocked over"
        return ""


def knocked_over(obj: SimObject, T0: np.ndarray, T1: np.ndarray) -> bool:
    """Whether an object that rested as at pose T0 now rests otherwise at T1: leaning (its
    most vertical own axis more than TILT off), another kind of face down (a brick from
    flat to side or vertical, a cylinder on its side: the vertical axes' extents differ)
    or, for open-topped objects (bowls), upside down. Balls never are."""
    if obj.concept in ANY_SIDE_DOWN:
        return False
    k0, k1 = int(np.argmax(np.abs(T0[2, :3]))), int(np.argmax(np.abs(T1[2, :3])))
    if abs(T1[2, k1]) < math.cos(TILT):
        return True
    if abs(float(obj.extent[k0]) - float(obj.extent[k1])) > SAME_FACE:
        return True
    return obj.concept in OPEN_TOP and T1[2, 2] < math.cos(TILT)


# -- open terms -----------------------------------------------------------------------------
def _choices_of(spec: TaskSpec) -> tuple[list[_Choice], list[dict[str, int | Value]]]:
    """The decisions of a task (one per var, one per open term without a var) and, per goal,
    each role as a decision index or a constant."""
    choices: list[_Choice] = []
    by_key: dict[str, int] = {}
    terms: list[dict[str, int | Value]] = []
    for goal in spec.goals:
        roles: dict[str, int | Value] = {}
        for role, term in goal.roles.items():
            if term.fixed and not term.var and not term.distinct:
                roles[role] = term.value
                continue
            key = term.var or f"{goal.path}.{role}"
            if key not in by_key:
                by_key[key] = len(choices)
                choices.append(_Choice(key, term.options, term.distinct))
            roles[role] = by_key[key]
        terms.append(roles)
    return choices, terms


def _bind(roles: dict[str, int | Value], assignment: list[Value]) -> dict[str, Value]:
    # Constants are strings or places, never ints, so an int is a decision index.
    return {r: (assignment[v] if isinstance(v, int) else v) for r, v in roles.items()}


def _assignments(choices: list[_Choice]) -> Iterator[list[Value]]:
    """Every assignment respecting the distinct groups, depth first in candidate order."""
    values: list[Value] = []
    used: dict[str, set] = {}

    def walk(i: int) -> Iterator[list[Value]]:
        if i == len(choices):
            yield list(values)
            return
        c = choices[i]
        taken = used.setdefault(c.group, set()) if c.group else set()
        for v in c.options:
            if v in taken:
                continue
            if c.group:
                taken.add(v)
            values.append(v)
            yield from walk(i + 1)
            values.pop()
            if c.group:
                taken.discard(v)

    return walk(0)


def _check_assignable(choices: list[_Choice]) -> None:
    """A one-line ValueError when the distinct groups leave no assignment at all."""
    groups: dict[str, list[_Choice]] = {}
    for c in choices:
        if c.group:
            groups.setdefault(c.group, []).append(c)
    for name, members in groups.items():
        pool = {v for c in members for v in c.options}
        if len(members) > len(pool):
            raise ValueError(f"distinct group {name!r} has {len(members)} choices but only {len(pool)} candidates")
    if next(_assignments(choices), None) is None:
        raise ValueError("the open terms admit no assignment that keeps every distinct group different")


def _search(choices: list[_Choice], terms: list[dict[str, int | Value]],
            verdict: Callable[[int, dict[str, Value]], Verdict]) -> list[Value]:
    """The assignment meeting the most goals (the first in depth-first candidate order among
    equals): branch and bound, each goal judged once all its decisions are made."""
    n = len(choices)
    # Goals become judgeable at the depth of their last decision (0: no decision at all).
    ready: list[list[int]] = [[] for _ in range(n + 1)]
    for k, roles in enumerate(terms):
        deps = [v for v in roles.values() if isinstance(v, int)]
        ready[max(deps) + 1 if deps else 0].append(k)
    pending_after = [sum(len(ready[d]) for d in range(i + 1, n + 1)) for i in range(n + 1)]
    best: list[Value] = []
    best_met = -1
    values: list[Value] = []
    used: dict[str, set] = {}

    def score(depth: int) -> int:
        return sum(verdict(k, _bind(terms[k], values)).met for k in ready[depth])

    def walk(i: int, met: int) -> bool:
        """Returns True when every goal is met (search over)."""
        nonlocal best, best_met
        if met + pending_after[i] <= best_met:
            return False
        if i == n:
            best, best_met = list(values), met
            return best_met == len(terms)
        c = choices[i]
        taken = used.setdefault(c.group, set()) if c.group else set()
        for v in c.options:
            if v in taken:
                continue
            if c.group:
                taken.add(v)
            values.append(v)
            done = walk(i + 1, met + score(i + 1))
            values.pop()
            if c.group:
                taken.discard(v)
            if done:
                return True
        return False

    walk(0, score(0))
    return best


# -- building one for a scene -----------------------------------------------------------------
class SceneParts(Protocol):
    """What a GoalReferee needs of a `Scene` (scene.py imports this module, not the reverse)."""

    family: str
    world: SimWorld
    robot: SimRobot
    referee: Referee


def goal_referee(scene: SceneParts, expected: TaskSpec | Mapping[str, Any] | None) -> GoalReferee:
    """A GoalReferee for any scene, with the scene's pyramid area and ink board (for at_slot
    and clean goals) and its start (the world as it was handed over)."""
    old = scene.referee
    return GoalReferee(scene.world, scene.robot, expected, area=old.area, ink=old.ink, family=scene.family,
                       start=old.start)


def default_goals(scene: SceneParts) -> TaskSpec | None:
    """The paper's default task of a scene in the goal language (every block in the bowl,
    every pyramid slot, the board clean), for checks against the family referees; None for
    scenes without one (tabletop)."""
    ids = sorted(scene.world.objects)
    if scene.family == "pick-place":
        goals = [{"relation": "in", "object": b, "container": "bowl"}
                 for b in ids if scene.world.objects[b].concept == "block"]
    elif scene.family == "pyramid" and scene.referee.area is not None:
        goals = [{"relation": "at_slot", "slot": s} for s in scene.referee.area.slots()]
    elif scene.family == "clean-board":
        goals = [{"relation": "clean", "object": "board", "tool": "eraser"}]
    else:
        return None
    return parse_task({"goals": goals})

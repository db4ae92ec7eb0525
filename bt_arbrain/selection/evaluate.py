"""Costs and feasibility of a plan problem's units, computed once and shared by the searches.

Each Option gets its body cost (s, from its entry state) and its feasibility: rejected with
a reason (workspace, a collision with a fixed object), or usable once the movable
resources its motion passes through have been used. The approach cost between units is
evaluated on demand and cached. Exit states are keyed by position and yaw modulo the
problem's grasp symmetry: the cheapest option of a (slot, resource) pair costs the same
from any exit with that key, which is what makes the DP over keys exact.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

from bt_arbrain.composition import Option, PlanProblem
from bt_arbrain.hand import HandState
from bt_arbrain.skills import CostTerms

from .cost import CostModel, sequence_cost
from .feasibility import Feasibility, Obstacles, Trace, trace

ExitKey = tuple
#: What a step decides: (slot, resource, everything it consumes).
Choice = tuple[str, str, frozenset[str]]


def choice_of(option: Option) -> Choice:
    return (option.slot, option.resource, option.consumes)


@dataclass
class Unit:
    """One evaluated option."""

    option: Option
    cost: float  # s, body only
    terms: CostTerms
    exit_key: ExitKey
    needs: frozenset[str] = frozenset()  # tokens used before: its option's needs, movable objects in its way
    consumes: frozenset[str] = frozenset()  # what choosing it uses up (Option.consumes, kept: the DP asks often)
    rejected: str = ""
    poses: list = field(default_factory=list)  # every pose of entry + body, for the IK check


class EvaluatedProblem:
    """A PlanProblem with its units costed and filtered; `moves(done, used)` lists the
    units that may come next."""

    def __init__(self, problem: PlanProblem, model: CostModel, feasibility: Feasibility,
                 obstacles: Obstacles | None = None) -> None:
        self.problem = problem
        self.model = model
        self.feasibility = feasibility
        obstacles = obstacles or Obstacles(problem.obstacles)
        self.movable = problem.movable  # asked for every unit: computed once
        self._pickups: dict[int, Trace] = {}
        self.units: list[Unit] = []
        for opts in problem.options.values():
            for option in opts:
                self.units.append(self._unit(option, obstacles))
        self.slot_names = [s.name for s in problem.slots]
        self.requires = {s.name: s.requires for s in problem.slots}
        self.by_slot: dict[str, list[int]] = {name: [] for name in self.slot_names}
        self.by_choice: dict[Choice, list[int]] = {}
        for i, u in enumerate(self.units):
            if not u.rejected:
                self.by_slot[u.option.slot].append(i)
                self.by_choice.setdefault(choice_of(u.option), []).append(i)
        self.start_key = self.key(problem.start)
        self.exits: dict[ExitKey, HandState] = {self.start_key: problem.start}
        for u in self.units:
            self.exits.setdefault(u.exit_key, u.option.exit)
        self._conn: dict[tuple[int, int], float] = {}
        self._moves: dict[tuple[frozenset[str], frozenset[str]], list[int]] = {}
        self.banned: dict[int, str] = {}  # units removed from by_slot by the lazy IK check

    def key(self, state: HandState) -> ExitKey:
        x, y, z, yaw = state.pose
        return (round(x, 4), round(y, 4), round(z, 4), round(yaw % self.problem.yaw_period, 3),
                state.gripper, state.holding)

    def _unit(self, option: Option, obstacles: Obstacles) -> Unit:
        walk = self._trace(option)
        segments = walk.segments
        poses = [option.entry, *walk.poses, (*option.exit.pose[:2], self.problem.safe_z, option.exit.pose[3])]
        body_cost = sum(self.model.action_cost(kind, terms) for kind, terms in walk.steps)
        unit = Unit(option, body_cost, walk.terms, self.key(option.exit), consumes=option.consumes, poses=poses)
        unit.rejected = self.feasibility.outside_workspace(poses)
        landing = option.pickup.lands_near if option.pickup is not None else frozenset()
        if not unit.rejected and landing - self.movable:
            unit.rejected = f"would set {option.resource} down against {', '.join(sorted(landing - self.movable))}"
        if not unit.rejected:
            hits = obstacles.hits(segments) - {option.resource}
            fixed = hits - self.movable
            if fixed:
                unit.rejected = f"collides with {', '.join(sorted(fixed))}"
            unit.needs = ((hits | landing) & self.movable) | option.needs
        return unit

    def _trace(self, option: Option) -> Trace:
        """trace() of the body, its shared pickup part walked once for all slots."""
        if option.pickup is None:
            return trace(option.entry_state, option.body)
        key = id(option.pickup)
        head = self._pickups.get(key)
        if head is None:
            head = self._pickups[key] = trace(option.entry_state, option.pickup.actions)
        tail = trace(head.end, option.body[len(option.pickup.actions):])
        return Trace(head.terms + tail.terms, head.poses + tail.poses, head.segments + tail.segments, tail.end,
                     head.steps + tail.steps)

    def conn(self, start: HandState, index: int) -> float:
        """Cost (s) of the approach Move from `start` to unit `index`'s entry. The cache is
        keyed by object identity: exits and entry states live as long as the problem, and
        many units (one block, every drop spot) share one entry state."""
        option = self.units[index].option
        key = (id(start), id(option.entry_state))
        cost = self._conn.get(key)
        if cost is None:
            cost = self._conn[key] = sequence_cost(self.model, start,
                                                   [self.problem.connect(start, option, checked=False)])[0]
        return cost

    def moves(self, done: frozenset[str], used: frozenset[str]) -> list[int]:
        """Units that may fill a next slot: its requirements done, nothing it consumes used
        yet and everything it needs (the tokens before it, the movable objects in its way)
        used already. Cached: the DP asks once per exit state of the same (done, used)."""
        cached = self._moves.get((done, used))
        if cached is not None:
            return cached
        out = []
        for slot in self.slot_names:
            if slot in done or not self.requires[slot] <= done:
                continue
            units = self.units
            out += [i for i in self.by_slot[slot] if used.isdisjoint(units[i].consumes) and units[i].needs <= used]
        self._moves[(done, used)] = out
        return out

    def ban(self, banned: dict[int, str]) -> None:
        """Remove units (index -> reason) from the search, e.g. after an IK failure."""
        self.banned.update(banned)
        self._moves.clear()
        self.by_slot = {s: [i for i in ids if i not in self.banned] for s, ids in self.by_slot.items()}
        self.by_choice = {k: [i for i in ids if i not in self.banned] for k, ids in self.by_choice.items()}

    def choice_moves(self, slot: str, resource: str, consumes: frozenset[str] | None, done: frozenset[str],
                     used: frozenset[str]) -> list[int]:
        """The usable units that fill `slot` with `resource` next, consuming exactly
        `consumes` (None: whatever they consume); empty when not allowed now."""
        if slot in done or not self.requires[slot] <= done:
            return []
        keys = [(slot, resource, consumes)] if consumes is not None else \
            [k for k in self.by_choice if k[0] == slot and k[1] == resource]
        return [i for k in keys for i in self.by_choice.get(k, ())
                if used.isdisjoint(self.units[i].consumes) and self.units[i].needs <= used]

    def rejections(self) -> list[dict[str, str]]:
        """Every unit rejected so far, with its reason."""
        out = [{"candidate": u.option.label, "reason": u.rejected} for u in self.units if u.rejected]
        out += [{"candidate": self.units[i].option.label, "reason": why} for i, why in self.banned.items()]
        return out

    def entry_bound(self) -> tuple[dict[int, float], dict[int, float]]:
        """Per usable unit, lower bounds (s) on its approach from the start and from any unit's
        exit: the approach Move's seconds per metre times the path length, which rises to
        safe_z first from a lower exit."""
        safe_z = self.problem.safe_z
        rate = self.model.approach_s_per_m
        exits = {tuple(round(v, 4) for v in u.option.exit.pose[:3]) for u in self.units if not u.rejected}

        def bound(e: tuple, entry: tuple) -> float:
            return rate * (max(0.0, safe_z - e[2])
                                         + math.hypot(math.dist(e[:2], entry[:2]), entry[2] - max(e[2], safe_z)))

        start = self.problem.start.pose[:3]
        from_start = {i: bound(start, u.option.entry) for i, u in enumerate(self.units) if not u.rejected}
        from_exits = {i: min((bound(e, u.option.entry) for e in exits), default=math.inf)
                      for i, u in enumerate(self.units) if not u.rejected}
        return from_start, from_exits

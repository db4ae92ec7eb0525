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
from skills import CostTerms, HandState

from .cost import CostModel, sequence_terms
from .feasibility import Feasibility, Obstacles, trace

ExitKey = tuple


@dataclass
class Unit:
    """One evaluated option."""

    option: Option
    cost: float  # s, body only
    terms: CostTerms
    exit_key: ExitKey
    needs_moved: frozenset[str] = frozenset()
    rejected: str = ""
    poses: list = field(default_factory=list)  # every pose of entry + body, for the IK check


class EvaluatedProblem:
    """A PlanProblem with its units costed and filtered; `moves(done, used)` lists the
    units that may come next."""

    def __init__(self, problem: PlanProblem, model: CostModel, feasibility: Feasibility) -> None:
        self.problem = problem
        self.model = model
        self.feasibility = feasibility
        obstacles = Obstacles(problem.obstacles)
        self.units: list[Unit] = []
        for opts in problem.options.values():
            for option in opts:
                self.units.append(self._unit(option, obstacles))
        self.slot_names = [s.name for s in problem.slots]
        self.requires = {s.name: s.requires for s in problem.slots}
        self.by_slot: dict[str, list[int]] = {name: [] for name in self.slot_names}
        self.by_pair: dict[tuple[str, str], list[int]] = {}
        for i, u in enumerate(self.units):
            if not u.rejected:
                self.by_slot[u.option.slot].append(i)
                self.by_pair.setdefault((u.option.slot, u.option.resource), []).append(i)
        self.start_key = self.key(problem.start)
        self.exits: dict[ExitKey, HandState] = {self.start_key: problem.start}
        for u in self.units:
            self.exits.setdefault(u.exit_key, u.option.exit)
        self._conn: dict[tuple[HandState, tuple], float] = {}
        self.banned: dict[int, str] = {}  # units removed from by_slot by the lazy IK check

    def key(self, state: HandState) -> ExitKey:
        x, y, z, yaw = state.pose
        return (round(x, 4), round(y, 4), round(z, 4), round(yaw % self.problem.yaw_period, 3),
                state.gripper, state.holding)

    def _unit(self, option: Option, obstacles: Obstacles) -> Unit:
        walk = trace(option.entry_state, option.body)
        segments = walk.segments
        poses = [option.entry, *walk.poses, (*option.exit.pose[:2], self.problem.safe_z, option.exit.pose[3])]
        unit = Unit(option, self.model.of(walk.terms), walk.terms, self.key(option.exit), poses=poses)
        unit.rejected = self.feasibility.outside_workspace(poses)
        if not unit.rejected:
            hits = frozenset().union(*(obstacles.hits(s) for s in segments)) - {option.resource}
            fixed = hits - self.problem.movable
            if fixed:
                unit.rejected = f"collides with {', '.join(sorted(fixed))}"
            unit.needs_moved = hits & self.problem.movable
        return unit

    def conn(self, start: HandState, index: int) -> float:
        """Cost (s) of the approach Move from `start` to unit `index`'s entry."""
        option = self.units[index].option
        key = (start, option.entry)  # many units (e.g. one block, every drop spot) share an entry
        cost = self._conn.get(key)
        if cost is None:
            terms = sequence_terms(start, [self.problem.connect(start, option, checked=False)])
            cost = self._conn[key] = self.model.of(terms)
        return cost

    def moves(self, done: frozenset[str], used: frozenset[str]) -> list[int]:
        """Units that may fill a next slot: its requirements done, its resource unused and
        every movable object in its way already used."""
        out = []
        for slot in self.slot_names:
            if slot in done or not self.requires[slot] <= done:
                continue
            out += [i for i in self.by_slot[slot]
                    if self.units[i].option.resource not in used
                    and self.units[i].needs_moved <= used]
        return out

    def ban(self, banned: dict[int, str]) -> None:
        """Remove units (index -> reason) from the search, e.g. after an IK failure."""
        self.banned.update(banned)
        self.by_slot = {s: [i for i in ids if i not in self.banned] for s, ids in self.by_slot.items()}
        self.by_pair = {k: [i for i in ids if i not in self.banned] for k, ids in self.by_pair.items()}

    def pair_moves(self, slot: str, resource: str, done: frozenset[str], used: frozenset[str]) -> list[int]:
        """The usable units that fill `slot` with `resource` next (empty if not allowed)."""
        if slot in done or resource in used or not self.requires[slot] <= done:
            return []
        return [i for i in self.by_pair.get((slot, resource), ()) if self.units[i].needs_moved <= used]

    def rejections(self) -> list[dict[str, str]]:
        """Every unit rejected so far, with its reason."""
        out = [{"candidate": u.option.label, "reason": u.rejected} for u in self.units if u.rejected]
        out += [{"candidate": self.units[i].option.label, "reason": why} for i, why in self.banned.items()]
        return out

    def entry_bound(self) -> dict[int, float]:
        """Per usable unit, a lower bound (s) on its approach: a_d times the straight-line
        distance from the nearest exit any unit (or the start) can leave the hand at."""
        exits = {tuple(round(v, 4) for v in s.pose[:3]) for s in self.exits.values()}
        return {i: self.model.alpha_d * min(math.dist(e, u.option.entry[:3]) for e in exits)
                for i, u in enumerate(self.units) if not u.rejected}

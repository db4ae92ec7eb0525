"""Searches over a plan problem's implicit candidates (orders x assignments x options).

- `exact`: dynamic programming over (slots filled, resources used, exit state) — Held-Karp
  for pick-and-place (the exit is the last drop spot and grasp yaw), assignment with
  precedence for the pyramid. It also counts the complete candidates it covers.
- `beam` + `two_opt`: bounded search for large problems, with `lower_bound` (each slot
  filled by its cheapest unit, entered from the nearest possible exit) to report a bound
  on the optimality gap.
- `rollout`: the ablation without cost-based selection (first feasible or seeded random).
- `brute_force`: every order and assignment (the benchmark's reference for small n).
All costs come from EvaluatedProblem's cached unit and approach costs.
"""
from __future__ import annotations

import itertools
import math
import random
from dataclasses import dataclass
from typing import Callable

from .evaluate import EvaluatedProblem, choice_of

State = tuple  # (frozenset done slots, frozenset used resources, exit key)


@dataclass
class Solution:
    """Unit indices in execution order, their total cost J (s, prefix excluded), how it was
    found, how many complete candidates the search covered and how many steps it costed."""

    steps: list[int]
    cost: float
    method: str
    candidates: int = 0
    transitions: int = 0


def _expand(ev: EvaluatedProblem, layer: dict[State, float]) -> tuple[dict[State, float], dict, dict, int]:
    """One layer of the DP: every state's feasible next units."""
    nxt: dict[State, float] = {}
    back: dict[State, tuple[State, int]] = {}
    edges: list[tuple[State, State]] = []
    n = 0
    for state, cost in layer.items():
        done, used, exit_key = state
        for i in ev.moves(done, used):
            u = ev.units[i]
            c = cost + ev.conn(ev.exits[exit_key], i) + u.cost
            ns = (done | {u.option.slot}, used | u.option.consumes, u.exit_key)
            edges.append((state, ns))
            n += 1
            if c < nxt.get(ns, math.inf):
                nxt[ns] = c
                back[ns] = (state, i)
    return nxt, back, edges, n


def _start(ev: EvaluatedProblem) -> State:
    return (frozenset(), frozenset(), ev.start_key)


def _trace(backs: list[dict], final: State) -> list[int]:
    steps, state = [], final
    for back in reversed(backs):
        state, i = back[state]
        steps.append(i)
    return steps[::-1]


def exact(ev: EvaluatedProblem) -> Solution | None:
    """The optimum over every candidate (None when no complete candidate is feasible)."""
    layer = {_start(ev): 0.0}
    counts = {_start(ev): 1}
    backs, transitions = [], 0
    for _ in ev.slot_names:
        layer, back, edges, n = _expand(ev, layer)
        transitions += n
        new_counts: dict[State, int] = {}
        for s, ns in edges:
            new_counts[ns] = new_counts.get(ns, 0) + counts[s]
        counts = new_counts
        backs.append(back)
        if not layer:
            return None
    final = min(layer, key=layer.get)
    return Solution(_trace(backs, final), layer[final], "exact-dp", sum(counts.values()), transitions)


def beam(ev: EvaluatedProblem, width: int = 64) -> Solution | None:
    """Best-first layers keeping the `width` cheapest states (no optimality guarantee)."""
    layer = {_start(ev): 0.0}
    backs, transitions = [], 0
    for _ in ev.slot_names:
        layer, back, _, n = _expand(ev, layer)
        transitions += n
        layer = dict(sorted(layer.items(), key=lambda kv: kv[1])[:width])
        backs.append(back)
        if not layer:
            return None
    final = min(layer, key=layer.get)
    return Solution(_trace(backs, final), layer[final], f"beam({width})", 0, transitions)


Step = tuple[str, str, "frozenset[str] | None"]


def order_cost(ev: EvaluatedProblem, order: list[Step]) -> tuple[float, list[int]] | None:
    """Cost and units of a fixed sequence of (slot, resource, consumes) steps, each taking
    its cheapest feasible option from the hand state the previous one really ends in
    (consumes None: whatever the option consumes). None when the order is infeasible."""
    done, used, state = frozenset(), frozenset(), ev.problem.start
    total, steps = 0.0, []
    for slot, res, consumes in order:
        legal = ev.choice_moves(slot, res, consumes, done, used)
        if not legal:
            return None
        c, i = min((ev.conn(state, i) + ev.units[i].cost, i) for i in legal)
        total += c
        steps.append(i)
        done, used, state = done | {slot}, used | ev.units[i].option.consumes, ev.units[i].option.exit
    return total, steps


def realise(ev: EvaluatedProblem, sol: Solution) -> Solution:
    """The solution's order with options re-chosen from the real exit states (a key's
    representative exit may differ by a symmetry turn); the cost is unchanged for exact DP."""
    result = order_cost(ev, [choice_of(ev.units[i].option) for i in sol.steps])
    assert result is not None, "a feasible solution's order stays feasible"
    return Solution(result[1], result[0], sol.method, sol.candidates, sol.transitions)


def two_opt(ev: EvaluatedProblem, sol: Solution, deadline: Callable[[], bool]) -> Solution:
    """Improve a solution by reversing runs of its resource order (slots keep their order,
    as in a drop-spot chain) until no reversal helps or the deadline passes."""
    slots = [ev.units[i].option.slot for i in sol.steps]
    order = [ev.units[i].option.resource for i in sol.steps]
    best, steps = sol.cost, sol.steps
    improved, evaluated = True, 0
    while improved and not deadline():
        improved = False
        for i, j in itertools.combinations(range(len(order)), 2):
            cand = order[:i] + order[i:j + 1][::-1] + order[j + 1:]
            result = order_cost(ev, [(s, r, None) for s, r in zip(slots, cand)])
            evaluated += 1
            if result is not None and result[0] < best - 1e-9:
                best, steps = result
                order, improved = cand, True
            if deadline():
                break
    return Solution(steps, best, sol.method + "+2opt", sol.candidates, sol.transitions + evaluated * len(order))


def lower_bound(ev: EvaluatedProblem) -> float:
    """A relaxation's optimum (s): every slot (and, when all must be used, every resource)
    filled by its cheapest unit, entered from the nearest exit any unit can leave the hand
    at, except that one of them may be entered from the start instead."""
    from_start, from_exits = ev.entry_bound()

    def relaxed(group_of) -> float:
        later: dict[str, float] = {}
        first: dict[str, float] = {}
        for i in from_exits:
            g, body = group_of(i), ev.units[i].cost
            later[g] = min(later.get(g, math.inf), body + from_exits[i])
            first[g] = min(first.get(g, math.inf), body + from_start[i])
        return sum(later.values()) - max((max(0.0, later[g] - first[g]) for g in later), default=0.0)

    bound = relaxed(lambda i: ev.units[i].option.slot) if len(ev.slot_names) else 0.0
    if len(ev.problem.resources) == len(ev.slot_names):
        bound = max(bound, relaxed(lambda i: ev.units[i].option.resource))
    return bound


def rollout(ev: EvaluatedProblem, choose: Callable[[list[int]], int], method: str) -> Solution | None:
    """One candidate built step by step with `choose` picking among the feasible next units."""
    done, used, state = frozenset(), frozenset(), ev.problem.start
    total, steps = 0.0, []
    for _ in ev.slot_names:
        legal = ev.moves(done, used)
        if not legal:
            return None
        i = choose(legal)
        u = ev.units[i]
        total += ev.conn(state, i) + u.cost
        steps.append(i)
        done, used, state = done | {u.option.slot}, used | u.option.consumes, u.option.exit
    return Solution(steps, total, method, 1, len(steps))


def first_feasible(ev: EvaluatedProblem) -> Solution | None:
    """Slots in canonical order, the first feasible unit each time (no cost used)."""
    return rollout(ev, lambda legal: legal[0], "first-feasible")


def seeded_random(ev: EvaluatedProblem, seed: int) -> Solution | None:
    """A uniformly random feasible unit at each step (seeded; no cost used)."""
    rng = random.Random(seed)
    return rollout(ev, lambda legal: rng.choice(legal), f"random(seed={seed})")


def brute_force(ev: EvaluatedProblem) -> Solution | None:
    """Every slot order (respecting precedence) x every assignment, by plain enumeration."""
    best: Solution | None = None
    count = 0
    resources = ev.problem.resources
    for slots in itertools.permutations(ev.slot_names):
        if not _respects_precedence(ev, slots):
            continue
        for res in itertools.permutations(resources, len(slots)):
            result = order_cost(ev, [(s, r, None) for s, r in zip(slots, res)])
            count += 1
            if result is not None and (best is None or result[0] < best.cost - 1e-12):
                best = Solution(result[1], result[0], "brute-force")
    if best is not None:
        best.candidates = count
    return best


def _respects_precedence(ev: EvaluatedProblem, slots: tuple[str, ...]) -> bool:
    done: set[str] = set()
    for s in slots:
        if not ev.requires[s] <= done:
            return False
        done.add(s)
    return True


def exhaustive(ev: EvaluatedProblem) -> Solution | None:
    """The cheapest complete sequence of units found by trying every legal next unit from
    every state (depth first, pruned by the best so far): a reference for the DP on small
    problems, with tokens, needs and requirements as `moves` defines them."""
    best: tuple[float, list[int]] = (math.inf, [])
    count = 0

    def extend(done: frozenset[str], used: frozenset[str], state, cost: float, steps: list[int]) -> None:
        nonlocal best, count
        if len(done) == len(ev.slot_names):
            count += 1
            if cost < best[0] - 1e-12:
                best = (cost, list(steps))
            return
        for i in ev.moves(done, used):
            u = ev.units[i]
            total = cost + ev.conn(state, i) + u.cost
            if total < best[0]:
                extend(done | {u.option.slot}, used | u.option.consumes, u.option.exit, total, [*steps, i])

    extend(frozenset(), frozenset(), ev.problem.start, 0.0, [])
    return Solution(best[1], best[0], "exhaustive", count) if best[1] or not ev.slot_names else None

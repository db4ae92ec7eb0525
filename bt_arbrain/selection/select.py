"""Prefrontal cortex: rank candidates by J and pick a* = argmin J among the feasible ones.

    best, report = select(problems)                        # composition's plan problems
    best, report = select(sequences, start=hand_state)     # or explicit ActionSequences

Modes: "cost" (the method), "first" and "random" (the no-cost-selection ablation: first
feasible candidate, or a seeded random feasible one). Exact DP up to `exact_limit`
resources, beam search + 2-opt beyond, with a bound on the optimality gap.
"""
from __future__ import annotations

import math
import random
import time
from dataclasses import asdict, dataclass, field, replace
from typing import Any, Sequence

import numpy as np

from bt_arbrain.composition import Option, PlanProblem
from bt_arbrain.errors import ArbrainError
from bt_arbrain.hand import HandState
from bt_arbrain.types import ActionSequence, ObjectDescriptor

from . import search
from .cost import PAPER_COST, CostModel, sequence_cost
from .evaluate import EvaluatedProblem
from .feasibility import Feasibility, Obstacles, pose_key, trace

MODES = ("cost", "first", "random")
MAX_IK_ROUNDS = 20


class SelectionError(ArbrainError, RuntimeError):
    """No candidate is feasible; `report` says why each was rejected."""

    def __init__(self, reason: str, report: "SelectionReport") -> None:
        super().__init__(reason)
        self.report = report


@dataclass
class SelectionReport:
    """What selection did: the chosen candidate, the ranking of the plan problems, every
    rejection with its reason, the search's size and (for bounded search) its gap bound."""

    mode: str
    chosen: str = ""
    method: str = ""
    cost: float = math.nan
    terms: dict[str, float] = field(default_factory=dict)
    candidates: int = 0
    transitions: int = 0
    lower_bound: float = math.nan
    gap_bound: float = math.nan  # (J - lower bound) / lower bound; 0 when exact
    ranking: list[dict[str, Any]] = field(default_factory=list)
    rejected: list[dict[str, str]] = field(default_factory=list)
    latency_ms: float = 0.0

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)


def select(
    candidates: PlanProblem | Sequence[PlanProblem] | Sequence[ActionSequence],
    *,
    mode: str = "cost",
    model: CostModel = PAPER_COST,
    feasibility: Feasibility | None = None,
    seed: int = 0,
    exact_limit: int = 8,
    time_budget_s: float = 0.8,
    start: HandState | None = None,
    obstacles: Sequence[ObjectDescriptor] = (),
) -> tuple[ActionSequence, SelectionReport]:
    """The selected ActionSequence (cost J in s, terms d/theta/g) and the report.
    Raises SelectionError when nothing is feasible, ValueError on a bad mode."""
    if mode not in MODES:
        raise ValueError(f"unknown selection mode {mode!r} (known: {', '.join(MODES)})")
    t0 = time.perf_counter()
    feasibility = feasibility or Feasibility()
    items = [candidates] if isinstance(candidates, PlanProblem) else list(candidates)
    if items and isinstance(items[0], ActionSequence):
        if start is None:
            raise ValueError("explicit candidates need the start hand state")
        report, best = _rank_sequences(items, start, obstacles, model, feasibility, mode, seed)  # type: ignore[arg-type]
    else:
        report, best = _rank_problems(items, model, feasibility, mode, seed, exact_limit, time_budget_s)  # type: ignore[arg-type]
    report.latency_ms = (time.perf_counter() - t0) * 1000.0
    if best is None:
        reasons = "; ".join(f"{r['candidate']}: {r['rejected']}" for r in report.ranking) or "no candidates"
        raise SelectionError(f"no feasible candidate ({reasons})", report)
    report.chosen, report.cost = best.label, best.cost
    report.terms = dict(best.terms)
    return best, report


def _choose(items: list, cost, mode: str, rng: random.Random):
    """argmin cost, the first, or a seeded random item, by mode (None when empty)."""
    if not items:
        return None
    return min(items, key=cost) if mode == "cost" else items[0] if mode == "first" else rng.choice(items)


# ---- plan problems ------------------------------------------------------------------
@dataclass
class _ProblemSearch:
    """One plan problem under search: its evaluation, current solution, why it is out."""

    ev: EvaluatedProblem
    sol: search.Solution | None = None
    rejected: str = ""
    ik_checked: bool = False

    @property
    def cost(self) -> float:
        """J (s) of the problem's plan: its prefix plus the searched units."""
        problem = self.ev.problem
        prefix, _ = sequence_cost(self.ev.model, problem.initial or problem.start, problem.prefix)
        return prefix + (self.sol.cost if self.sol is not None else math.inf)


def _rank_problems(problems: list[PlanProblem], model: CostModel, feasibility: Feasibility, mode: str, seed: int,
                   exact_limit: int, budget: float) -> tuple[SelectionReport, ActionSequence | None]:
    """Solve every plan problem without IK, then IK-check the winner only; a failing pose
    bans every unit through it and that problem is solved again (lazy reachability)."""
    deadline = time.perf_counter() + budget
    shared: dict[tuple, Obstacles] = {}  # problems over the same objects share the swept-hand cache
    searches = [_ProblemSearch(EvaluatedProblem(p, model, feasibility, _obstacles(p, shared))) for p in problems]
    for v in searches:
        v.rejected = v.ev.feasibility.outside_workspace(_prefix_poses(v.ev.problem))
        if not v.rejected:
            _solve(v, mode, seed, exact_limit, deadline)
    rng = random.Random(seed)
    chosen: _ProblemSearch | None = None
    for _ in range(MAX_IK_ROUNDS):
        open_ = [v for v in searches if not v.rejected]
        best_rank = min((v.ev.problem.rank for v in open_), default=0)
        chosen = _choose([v for v in open_ if v.ev.problem.rank == best_rank], lambda v: v.cost, mode, rng)
        if chosen is None or _ik_ok(chosen):
            break
        if not chosen.rejected:
            _solve(chosen, mode, seed, exact_limit, deadline)
    else:
        chosen = None
        for v in searches:
            v.rejected = v.rejected or "IK keeps rejecting the best candidates"
    report = SelectionReport(mode)
    ranked = [_sequence(v) for v in searches]
    for v, seq in zip(searches, ranked):
        report.rejected += v.ev.rejections()
        row = _row(v)
        report.ranking.append({"candidate": seq.label, "cost": seq.cost, "rejected": seq.rejected, **row})
        report.candidates += row["candidates"]
        report.transitions += row["transitions"]
    best = None
    if chosen is not None and chosen.ik_checked:
        k = searches.index(chosen)
        best, row = ranked[k], report.ranking[k]
        report.method, report.lower_bound, report.gap_bound = row["method"], row["lower_bound"], row["gap_bound"]
    report.ranking.sort(key=lambda r: (bool(r["rejected"]), r["cost"]))
    return report, best


def _obstacles(problem: PlanProblem, shared: dict[tuple, Obstacles]) -> Obstacles:
    """The problem's obstacles, built once for every problem whose objects stand alike."""
    key = tuple((o.id, o.pose.tobytes(), np.asarray(o.extent).tobytes()) for o in problem.obstacles)
    if key not in shared:
        shared[key] = Obstacles(problem.obstacles)
    return shared[key]


def _solve(v: _ProblemSearch, mode: str, seed: int, exact_limit: int, deadline: float) -> None:
    v.sol = _search(v.ev, mode, seed, exact_limit, lambda: time.perf_counter() > deadline)
    if v.sol is None:
        v.rejected = "no complete feasible candidate"


def _prefix_poses(problem: PlanProblem) -> list:
    return trace(problem.initial or problem.start, problem.prefix).poses if problem.prefix else []


def _ik_ok(v: _ProblemSearch) -> bool:
    """IK-check the problem's prefix and solution; ban every unit through a failing pose."""
    ev = v.ev
    failing = ev.feasibility.not_reachable(_prefix_poses(ev.problem))
    if failing:
        v.rejected = "prefix: " + next(iter(failing.values()))
        return False
    for i in v.sol.steps:  # type: ignore[union-attr]
        failing.update(ev.feasibility.not_reachable(ev.units[i].poses))
    if not failing:
        v.ik_checked = True
        return True
    hits = {i: next((failing[k] for k in map(pose_key, u.poses) if k in failing), "") for i, u in enumerate(ev.units)
            if not u.rejected}
    ev.ban({i: why for i, why in hits.items() if why})
    return False


def _sequence(v: _ProblemSearch) -> ActionSequence:
    """The problem's plan as one ActionSequence: prefix, then approach + body per unit,
    costed by chaining the whole sequence (J, s)."""
    problem = v.ev.problem
    label = f"{problem.family}: {problem.label}"
    if v.rejected or v.sol is None:
        return ActionSequence([], math.inf, label=label, rejected=v.rejected)
    actions = list(problem.prefix)
    state = problem.start
    options = [v.ev.units[i].option for i in v.sol.steps]
    for option in options:
        actions.append(problem.connect(state, option))
        actions += [a if a.goal else replace(a, goal=option.goal) for a in option.body]
        state = option.exit
    cost, terms = sequence_cost(v.ev.model, problem.initial or problem.start, actions)
    return ActionSequence(actions, cost, {"d": terms.d, "theta": terms.theta, "g": float(terms.g)},
                          label=f"{label} [{v.sol.method}]", bindings=bindings_of(options))


def bindings_of(options: list[Option]) -> dict[str, dict[str, str]]:
    """Per goal, the values the chosen options give its open roles (a role taken from
    another slot gets the resource that slot was filled with)."""
    filled = {o.slot: o.resource for o in options}
    out: dict[str, dict[str, str]] = {}
    for o in options:
        if o.goal and (o.binding or o.binding_from):
            out[o.goal] = {**dict(o.binding), **{role: filled[slot] for role, slot in o.binding_from}}
    return out


def _row(v: _ProblemSearch) -> dict[str, Any]:
    """Search statistics of a problem for the report."""
    if v.sol is None:
        return {"method": "-", "candidates": 0, "transitions": 0, "lower_bound": math.nan, "gap_bound": math.nan}
    exact = v.sol.method in ("exact-dp", "brute-force")
    bound = v.sol.cost if exact else search.lower_bound(v.ev)
    gap = 0.0 if exact else (v.sol.cost - bound) / bound if bound > 0 else math.nan
    return {"method": v.sol.method, "candidates": v.sol.candidates, "transitions": v.sol.transitions,
            "lower_bound": bound, "gap_bound": gap}


def _search(ev: EvaluatedProblem, mode: str, seed: int, exact_limit: int, deadline) -> search.Solution | None:
    if not ev.slot_names:
        return search.Solution([], 0.0, "exact-dp", 1)
    if mode == "first":
        return search.first_feasible(ev)
    if mode == "random":
        return search.seeded_random(ev, seed)
    if len(ev.problem.resources) <= exact_limit:
        sol = search.exact(ev)
        return search.realise(ev, sol) if sol is not None else None
    sol = search.beam(ev)
    return search.two_opt(ev, search.realise(ev, sol), deadline) if sol is not None else None


# ---- explicit candidates --------------------------------------------------------------
def _rank_sequences(seqs: list[ActionSequence], start: HandState, obstacles: Sequence[ObjectDescriptor],
                    model: CostModel, feasibility: Feasibility, mode: str,
                    seed: int) -> tuple[SelectionReport, ActionSequence | None]:
    """Cost and filter explicit candidates: workspace, IK, and collisions with `obstacles`
    other than the objects the sequence itself acts on."""
    report = SelectionReport(mode, method="explicit", candidates=len(seqs))
    boxes = Obstacles(obstacles)
    ranked = []
    for k, seq in enumerate(seqs):
        cost, terms = sequence_cost(model, start, seq.actions)
        walk = trace(start, seq.actions)
        poses, segments = walk.poses, walk.segments
        own = {a.target for a in seq.actions}
        hits = boxes.hits(segments) - own
        why = (feasibility.outside_workspace(poses) or next(iter(feasibility.not_reachable(poses).values()), "")
               or (f"collides with {', '.join(sorted(hits))}" if hits else ""))
        label = seq.label or f"candidate {k}"
        out = ActionSequence(list(seq.actions), cost, {"d": terms.d, "theta": terms.theta, "g": float(terms.g)},
                             label, why)
        ranked.append(out)
        report.ranking.append({"candidate": label, "cost": cost, "rejected": why})
        if why:
            report.rejected.append({"candidate": label, "reason": why})
    report.ranking.sort(key=lambda r: (bool(r["rejected"]), r["cost"]))
    return report, _choose([r for r in ranked if not r.rejected], lambda r: r.cost, mode, random.Random(seed))



"""Towers in a task: the `on` goals linked into chains, from each base up.

A goal on(a, b) links two terms: an object id, "$x" for a role left open with var x
(the unnamed middle of "stack the blocks with the blue one on top"), or "$goal/role" for an
open role without a var (no other goal shares it, so it can only be a base: "a tower of the
four blocks, red on top" leaves open which block carries the rest). A chain starts at
its base — a term that holds something up but that no `on` goal puts anywhere — and
climbs one goal per level. What makes towers composable is that a level's pose depends
only on the base (where it stands, its top) and the heights below, not on which block
fills a level; so the levels are slots of one plan problem and selection assigns the
blocks, while only a free base (a var no goal places) is a choice composition enumerates.
"""
from __future__ import annotations

from dataclasses import dataclass, field

from bt_arbrain.types import GroundedGoal

from .common import CompositionError


def term(goal: GroundedGoal, role: str) -> str | None:
    """The term a role holds: its id, "$var" for a var choice, "$<goal id>/<role>" for a
    choice without a var (a term of its own)."""
    choice = goal.choices.get(role)
    if choice is None:
        return goal.target if role == "object" else goal.params.get("support" if role == "support" else role)
    return f"${choice.var}" if choice.var else f"${goal.id}/{role}"


@dataclass
class Chain:
    """One tower: its base term, the `on` goals bottom-up (levels[0] rests on the base),
    and the goal that places the base itself (an `at` or `in`), if any."""

    base: str
    levels: list[GroundedGoal] = field(default_factory=list)
    base_goal: GroundedGoal | None = None

    @property
    def free_base(self) -> bool:
        """A base no goal names or places: composition picks it among its candidates."""
        return self.base.startswith("$") and self.base_goal is None

    @property
    def label(self) -> str:
        """The base term as a person reads it: the object id, the var, or "base"."""
        return base_label(self.base)


def base_label(base: str) -> str:
    """A term as a person reads it: "$x" -> "x", a term of its own -> "base"."""
    return "base" if "/" in base else base.lstrip("$")


def chains(goals: list[GroundedGoal]) -> list[Chain]:
    """The chains of the task's `on` goals with a termed support (CompositionError for a
    term holding two objects up, or a loop)."""
    ons = [g for g in goals if g.relation == "on" and term(g, "support") is not None]
    by_support: dict[str, GroundedGoal] = {}
    for goal in ons:
        support = term(goal, "support")
        assert support is not None
        if support in by_support:
            raise CompositionError(f"{base_label(support)} would hold both {by_support[support].id} and {goal.id}")
        by_support[support] = goal
    placed = {term(g, "object") for g in ons}
    placers = {term(g, "object"): g for g in goals if g.relation in ("at", "in")}
    out = []
    for base in by_support:
        if base in placed:
            continue
        chain = Chain(base, base_goal=placers.get(base))
        level: str | None = base
        seen = {base}
        while level in by_support:
            goal = by_support[level]
            chain.levels.append(goal)
            level = term(goal, "object")
            if level is None or level in seen:
                raise CompositionError(f"the stack on {base_label(base)} loops or has an unnamed level")
            seen.add(level)
        out.append(chain)
    if sum(len(c.levels) for c in out) != len(ons):
        raise CompositionError("a stack loops: every tower needs a base that rests on the table")
    return out

"""When two tasks in the goal language ask for the same thing.

Goals are a conjunction (their order does not matter), a var or a distinct group is only
a name (renaming them changes nothing), a var used by one term only and a group of one
member say nothing, and an open term with one candidate is that constant. `same_task`
compares tasks up to all of that; `normal_form` applies the last three rules. The rules
grounder uses it to tell whether two readings of a command mean the same, the language
benchmark to compare a grounding with the corpus's expectation.
"""
from __future__ import annotations

from typing import Iterator

from bt_arbrain.goal_language import GoalSpec, LinePlace, NamedPlace, PointPlace, RelativePlace, TaskSpec, Term, Value
from bt_arbrain.places import place_label

#: Points and distances equal to this (m) are the same.
_DIGITS = 3


def value_key(value: Value) -> tuple:
    """A hashable key of a role value (points rounded to the millimetre)."""
    if isinstance(value, str):
        return ("id", value)
    if isinstance(value, NamedPlace):
        return ("named", value.name)
    if isinstance(value, PointPlace):
        return ("point", round(value.x, _DIGITS), round(value.y, _DIGITS))
    if isinstance(value, RelativePlace):
        distance = round(value.distance, _DIGITS) if isinstance(value.distance, float) else value.distance
        return ("beside", value.of, value.direction, distance)
    assert isinstance(value, LinePlace)
    return ("line", value.along, value.index, value.count)


def normal_form(spec: TaskSpec) -> TaskSpec:
    """The task with single-use vars and one-member groups dropped, one-candidate open
    terms made constants, and identical goals merged."""
    uses: dict[str, int] = {}
    for goal in spec.goals:
        for term in goal.roles.values():
            if term.var:
                uses[term.var] = uses.get(term.var, 0) + 1
    members: dict[str, set[str]] = {}
    for gi, goal in enumerate(spec.goals):
        for role, term in goal.roles.items():
            if term.distinct:
                members.setdefault(term.distinct, set()).add(term.var or f"{gi}.{role}")
    goals: list[GoalSpec] = []
    seen: set[tuple] = set()
    for goal in spec.goals:
        roles = {}
        for role, term in goal.roles.items():
            var = term.var if uses.get(term.var, 0) > 1 else ""
            distinct = term.distinct if len(members.get(term.distinct, ())) > 1 else ""
            if len(term.options) == 1 and not distinct:
                var = ""
            roles[role] = Term(term.options, var, distinct)
        normal = GoalSpec(goal.relation, roles, goal.tolerance, goal.path)
        key = _goal_key(normal)
        if key not in seen or any(t.distinct for t in roles.values()):
            seen.add(key)
            goals.append(normal)
    return TaskSpec(tuple(goals))


def _goal_key(goal: GoalSpec) -> tuple:
    return (goal.relation, tuple(sorted((role, _term_shape(t), t.var, t.distinct) for role, t in goal.roles.items())))


def _term_shape(term: Term) -> tuple:
    return tuple(sorted(value_key(v) for v in term.options))


def _signature(goal: GoalSpec) -> tuple:
    """A goal's key with var and group names left out (what any renaming keeps)."""
    return (goal.relation, tuple(sorted((role, _term_shape(t), bool(t.var), bool(t.distinct))
                                        for role, t in goal.roles.items())), tuple(sorted(goal.tolerance.items())))


def same_task(a: TaskSpec, b: TaskSpec) -> bool:
    """Whether a and b ask for the same (see the module docstring)."""
    a, b = normal_form(a), normal_form(b)
    if len(a.goals) != len(b.goals):
        return False
    if sorted(map(_signature, a.goals)) != sorted(map(_signature, b.goals)):
        return False
    return _match(list(a.goals), list(b.goals), {}, {}, {}, {})


def _match(left: list[GoalSpec], right: list[GoalSpec], vars_ab: dict, vars_ba: dict, groups_ab: dict,
           groups_ba: dict) -> bool:
    """Backtracking: pair left[0] with some right goal under consistent renamings."""
    if not left:
        return True
    goal = left[0]
    sig = _signature(goal)
    for k, other in enumerate(right):
        if _signature(other) != sig:
            continue
        maps = (dict(vars_ab), dict(vars_ba), dict(groups_ab), dict(groups_ba))
        if _bind(goal, other, *maps) and _match(left[1:], right[:k] + right[k + 1:], *maps):
            return True
    return False


def _bind(a: GoalSpec, b: GoalSpec, vars_ab: dict, vars_ba: dict, groups_ab: dict, groups_ba: dict) -> bool:
    for role, ta in a.roles.items():
        tb = b.roles.get(role)
        if tb is None or _term_shape(ta) != _term_shape(tb):
            return False
        for x, y, ab, ba in ((ta.var, tb.var, vars_ab, vars_ba), (ta.distinct, tb.distinct, groups_ab, groups_ba)):
            if bool(x) != bool(y):
                return False
            if x and (ab.setdefault(x, y) != y or ba.setdefault(y, x) != x):
                return False
    return True


def describe(spec: TaskSpec) -> str:
    """A short line for messages: "in(red_block, bowl), on(blue_block, {a|b})"."""
    parts = []
    for goal in spec.goals:
        args = ", ".join(_term_text(t) for t in goal.roles.values())
        parts.append(f"{goal.relation}({args})")
    return ", ".join(parts)


def _term_text(term: Term) -> str:
    texts = [_value_text(v) for v in term.options]
    return texts[0] if len(texts) == 1 else "{" + "|".join(texts) + "}"


def _value_text(value: Value) -> str:
    return value if isinstance(value, str) else place_label(value)


def iter_terms(spec: TaskSpec) -> Iterator[tuple[GoalSpec, str, Term]]:
    for goal in spec.goals:
        for role, term in goal.roles.items():
            yield goal, role, term


__all__ = ["describe", "normal_form", "same_task", "value_key", "iter_terms"]

"""The goal language: what a task asks for, as plain data (docs/goal-language.md).

A task is a conjunction of goals; each goal is a relation with named roles:

    in(object, container)    on(object, support)    at(object, place)
    at_slot(object, slot)    clean(object, tool)

Every role holds a *term*: a constant (an object id, a place) or an open choice over
candidates (`{"one_of": [...]}`) that selection decides. `var` names a choice shared by
several goals (a tower's middle block is the object of one `on` and the support of the
next); `distinct` names a group whose choices must all differ ("the blocks in different
corners"). Places are the nine named points of the workspace, explicit points, points
relative to an object, or points along a side (a line).

This module only reads and writes the format: syntax, shapes and the names of the
convention. It knows nothing of a scene. What a goal *means* is decided twice and apart:
by the brain's grounding (`grounding/goals.py`, which resolves ids and places against the
perceived scene) and by the simulator's referee (`sim/`, from ground truth), so a misread
command cannot grade itself. The same format serves `arbrain run --goals` (a task to
execute), `--expect` (what the referee expects), the family command sets and the LLM
grounders' replies.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Mapping, Union

from .errors import ArbrainError

#: The nine named places (docs/goal-language.md): 5 cm inside the workspace's edges, with
#: top = away from the robot (+x), left = the robot's left (+y), as in the overhead image.
PLACE_NAMES = ("top left corner", "top side", "top right corner",
               "left side", "middle", "right side",
               "bottom left corner", "bottom side", "bottom right corner")
#: Directions of a relative place, as the overhead image shows them: left +y, right -y,
#: above (behind, further from the robot) +x, below (in front, towards the robot) -x.
DIRECTIONS = ("left", "right", "above", "below")
#: The sides a line of objects may run along.
LINE_SIDES = ("top side", "bottom side", "left side", "right side")
#: Distance words of a relative place; a number is metres.
DISTANCE_WORDS = ("a bit", "a lot")
#: The most points a line of objects may have.
MAX_LINE_COUNT = 6

#: Roles per relation: (name, kind, required). Kinds: "object" (an object id), "place"
#: (a place), "slot" (a pyramid slot name).
RELATION_ROLES: dict[str, tuple[tuple[str, str, bool], ...]] = {
    "in": (("object", "object", True), ("container", "object", True)),
    "on": (("object", "object", True), ("support", "object", True)),
    "at": (("object", "object", True), ("place", "place", True)),
    "at_slot": (("object", "object", False), ("slot", "slot", True)),
    "clean": (("object", "object", True), ("tool", "object", False)),
}
RELATIONS = tuple(RELATION_ROLES)


class GoalLanguageError(ArbrainError, ValueError):
    """A task that does not follow the goal language: "path: reason", the path in JSON
    notation ($.goals[2].place)."""

    def __init__(self, path: str, reason: str) -> None:
        super().__init__(f"{path}: {reason}")
        self.path = path
        self.reason = reason


@dataclass(frozen=True)
class NamedPlace:
    """One of PLACE_NAMES."""

    name: str


@dataclass(frozen=True)
class PointPlace:
    """An explicit point (m, base frame)."""

    x: float
    y: float


@dataclass(frozen=True)
class RelativePlace:
    """A point beside an object: `distance` beyond the object's edge in `direction`
    (distance in m, a DISTANCE_WORDS word, or None for the default gap)."""

    of: str
    direction: str
    distance: float | str | None = None


@dataclass(frozen=True)
class LinePlace:
    """Point `index` of `count` evenly spaced along a side (LINE_SIDES), from its
    bottom/right end (docs/goal-language.md)."""

    along: str
    index: int
    count: int


Place = Union[NamedPlace, PointPlace, RelativePlace, LinePlace]
Value = Union[str, Place]


@dataclass(frozen=True)
class Term:
    """What fills one role: one of `options` (a single option and no var: a constant).

    var: choices with the same var take the same value; distinct: choices in the same
    group take pairwise different values."""

    options: tuple[Value, ...]
    var: str = ""
    distinct: str = ""

    @property
    def fixed(self) -> bool:
        """A constant: nothing to choose."""
        return len(self.options) == 1

    @property
    def value(self) -> Value:
        """The constant's value (only for fixed terms)."""
        if not self.fixed:
            raise ValueError("an open term has no single value")
        return self.options[0]


@dataclass(frozen=True)
class GoalSpec:
    """One goal: its relation, a term per role, optional tolerances (the brain's, m / rad)
    and where it stands in the document ($.goals[k])."""

    relation: str
    roles: Mapping[str, Term]
    tolerance: Mapping[str, float] = field(default_factory=dict)
    path: str = ""

    def term(self, role: str) -> Term | None:
        return self.roles.get(role)


@dataclass(frozen=True)
class TaskSpec:
    """A conjunction of goals."""

    goals: tuple[GoalSpec, ...]

    def objects(self) -> set[str]:
        """Every object id the task mentions in any role or candidate list (places
        relative to an object included): the objects "in the command"."""
        out: set[str] = set()
        for goal in self.goals:
            kinds = {name: kind for name, kind, _ in RELATION_ROLES[goal.relation]}
            for role, term in goal.roles.items():
                for value in term.options:
                    if isinstance(value, str) and kinds[role] == "object":
                        out.add(value)
                    elif isinstance(value, RelativePlace):
                        out.add(value.of)
        return out


# ---- reading -------------------------------------------------------------------------
def parse_task(data: Any) -> TaskSpec:
    """A TaskSpec from JSON data ({"goals": [...]}); GoalLanguageError names the first
    problem with its path."""
    if not isinstance(data, dict):
        raise GoalLanguageError("$", f"a task is an object with a 'goals' list, got {type(data).__name__}")
    unknown = sorted(set(data) - {"goals"})
    if unknown:
        raise GoalLanguageError("$", f"unexpected property {unknown[0]!r} (a task has only 'goals')")
    goals = data.get("goals")
    if not isinstance(goals, list) or not goals:
        raise GoalLanguageError("$.goals", "expected a non-empty list of goals")
    spec = TaskSpec(tuple(_goal(g, f"$.goals[{i}]") for i, g in enumerate(goals)))
    _check_vars(spec)
    return spec


def _goal(data: Any, path: str) -> GoalSpec:
    if not isinstance(data, dict):
        raise GoalLanguageError(path, f"a goal is an object, got {type(data).__name__}")
    relation = data.get("relation")
    if relation not in RELATION_ROLES:
        raise GoalLanguageError(f"{path}.relation", f"{relation!r} is not one of {', '.join(RELATIONS)}")
    roles = RELATION_ROLES[relation]
    allowed = {name for name, _, _ in roles} | {"relation", "tolerance"}
    extra = sorted(set(data) - allowed)
    if extra:
        raise GoalLanguageError(f"{path}", f"unexpected property {extra[0]!r} for {relation} "
                                           f"(roles: {', '.join(n for n, _, _ in roles)})")
    terms: dict[str, Term] = {}
    for name, kind, required in roles:
        if name not in data:
            if required:
                raise GoalLanguageError(path, f"{relation} needs its {name!r}")
            continue
        terms[name] = _term(data[name], kind, f"{path}.{name}")
    return GoalSpec(relation, terms, _tolerance(data.get("tolerance", {}), f"{path}.tolerance"), path)


def _term(data: Any, kind: str, path: str) -> Term:
    if isinstance(data, dict) and "one_of" in data:
        extra = sorted(set(data) - {"one_of", "var", "distinct"})
        if extra:
            raise GoalLanguageError(path, f"unexpected property {extra[0]!r} of an open term")
        options = data["one_of"]
        if not isinstance(options, list) or not options:
            raise GoalLanguageError(f"{path}.one_of", "expected a non-empty list of candidates")
        values = tuple(_value(v, kind, f"{path}.one_of[{i}]") for i, v in enumerate(options))
        if len(set(values)) != len(values):
            raise GoalLanguageError(f"{path}.one_of", "a candidate is listed twice")
        var, distinct = data.get("var", ""), data.get("distinct", "")
        for key, value in (("var", var), ("distinct", distinct)):
            if not isinstance(value, str):
                raise GoalLanguageError(f"{path}.{key}", f"expected a name, got {value!r}")
        return Term(values, var, distinct)
    return Term((_value(data, kind, path),))


def _value(data: Any, kind: str, path: str) -> Value:
    if kind in ("object", "slot"):
        if not isinstance(data, str) or not data.strip():
            what = "an object id" if kind == "object" else "a slot name"
            raise GoalLanguageError(path, f"expected {what}, got {data!r}")
        return data
    return _place(data, path)


def _place(data: Any, path: str) -> Place:
    if isinstance(data, str):
        if data not in PLACE_NAMES:
            raise GoalLanguageError(path, f"unknown place {data!r} (places: {', '.join(PLACE_NAMES)})")
        return NamedPlace(data)
    if isinstance(data, list):
        if len(data) != 2 or not all(_finite(v) for v in data):
            raise GoalLanguageError(path, f"a point is [x, y] in metres, got {data!r}")
        return PointPlace(float(data[0]), float(data[1]))
    if isinstance(data, dict) and "of" in data:
        extra = sorted(set(data) - {"of", "direction", "distance"})
        if extra:
            raise GoalLanguageError(path, f"unexpected property {extra[0]!r} of a relative place")
        of, direction, distance = data["of"], data.get("direction"), data.get("distance")
        if not isinstance(of, str) or not of:
            raise GoalLanguageError(f"{path}.of", f"expected an object id, got {of!r}")
        if direction not in DIRECTIONS:
            raise GoalLanguageError(f"{path}.direction", f"{direction!r} is not one of {', '.join(DIRECTIONS)}")
        if distance is not None and distance not in DISTANCE_WORDS and not (_finite(distance) and distance >= 0):
            raise GoalLanguageError(f"{path}.distance", f"expected metres >= 0 or one of {DISTANCE_WORDS}, "
                                                        f"got {distance!r}")
        return RelativePlace(of, direction, float(distance) if _finite(distance) else distance)
    if isinstance(data, dict) and "along" in data:
        extra = sorted(set(data) - {"along", "index", "count"})
        if extra:
            raise GoalLanguageError(path, f"unexpected property {extra[0]!r} of a line place")
        along, index, count = data["along"], data.get("index"), data.get("count")
        if along not in LINE_SIDES:
            raise GoalLanguageError(f"{path}.along", f"{along!r} is not one of {', '.join(LINE_SIDES)}")
        if not _integer(count) or not 1 <= count <= MAX_LINE_COUNT:
            raise GoalLanguageError(f"{path}.count", f"expected 1 to {MAX_LINE_COUNT} points, got {count!r}")
        if not _integer(index) or not 0 <= index < count:
            raise GoalLanguageError(f"{path}.index", f"expected 0 to {count - 1}, got {index!r}")
        return LinePlace(along, index, count)
    raise GoalLanguageError(path, f"a place is a name, [x, y], {{'of': ..., 'direction': ...}} or "
                                  f"{{'along': ..., 'index': ..., 'count': ...}}, got {data!r}")


def _tolerance(data: Any, path: str) -> dict[str, float]:
    if not isinstance(data, dict):
        raise GoalLanguageError(path, "expected an object of named tolerances")
    for key, value in data.items():
        if not (_finite(value) and value > 0):
            raise GoalLanguageError(f"{path}.{key}", f"a tolerance is a positive number, got {value!r}")
    return {str(k): float(v) for k, v in data.items()}


def _check_vars(spec: TaskSpec) -> None:
    """A var means the same choice everywhere: every occurrence lists the same candidates
    and the same distinct group."""
    seen: dict[str, tuple[Term, str]] = {}
    for goal in spec.goals:
        for role, term in goal.roles.items():
            if not term.var:
                continue
            first = seen.setdefault(term.var, (term, f"{goal.path}.{role}"))
            if set(first[0].options) != set(term.options) or first[0].distinct != term.distinct:
                raise GoalLanguageError(f"{goal.path}.{role}", f"var {term.var!r} has other candidates or "
                                                               f"group than at {first[1]}")


def _finite(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)


def _integer(value: Any) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)


# ---- writing -------------------------------------------------------------------------
def place_to_json(place: Place) -> Any:
    """A place in its JSON form (the inverse of the reader)."""
    if isinstance(place, NamedPlace):
        return place.name
    if isinstance(place, PointPlace):
        return [place.x, place.y]
    if isinstance(place, RelativePlace):
        out: dict[str, Any] = {"of": place.of, "direction": place.direction}
        if place.distance is not None:
            out["distance"] = place.distance
        return out
    return {"along": place.along, "index": place.index, "count": place.count}


def term_to_json(term: Term) -> Any:
    values = [v if isinstance(v, str) else place_to_json(v) for v in term.options]
    if term.fixed and not term.var and not term.distinct:
        return values[0]
    out: dict[str, Any] = {"one_of": values}
    if term.var:
        out["var"] = term.var
    if term.distinct:
        out["distinct"] = term.distinct
    return out


def task_to_json(spec: TaskSpec) -> dict[str, Any]:
    """{"goals": [...]}: parse_task(task_to_json(s)) == s (paths aside)."""
    goals = []
    for goal in spec.goals:
        item: dict[str, Any] = {"relation": goal.relation}
        item.update({role: term_to_json(term) for role, term in goal.roles.items()})
        if goal.tolerance:
            item["tolerance"] = dict(goal.tolerance)
        goals.append(item)
    return {"goals": goals}


# ---- the JSON Schema (LLM tool use) -----------------------------------------------------
_PLACE_SCHEMA: dict[str, Any] = {
    "description": "a named place, [x, y] in metres, a point beside an object or a point of a line",
    "anyOf": [
        {"type": "string", "enum": list(PLACE_NAMES)},
        {"type": "array", "items": {"type": "number"}, "minItems": 2, "maxItems": 2},
        {"type": "object", "required": ["of", "direction"], "additionalProperties": False,
         "properties": {"of": {"type": "string", "description": "object id"},
                        "direction": {"type": "string", "enum": list(DIRECTIONS)},
                        "distance": {"description": "metres beyond the object's edge, or a word",
                                     "anyOf": [{"type": "number", "minimum": 0},
                                               {"type": "string", "enum": list(DISTANCE_WORDS)}]}}},
        {"type": "object", "required": ["along", "index", "count"], "additionalProperties": False,
         "properties": {"along": {"type": "string", "enum": list(LINE_SIDES)},
                        "index": {"type": "integer", "minimum": 0},
                        "count": {"type": "integer", "minimum": 1, "maximum": MAX_LINE_COUNT}}},
    ],
}


def _open(schema: dict[str, Any]) -> dict[str, Any]:
    """A role's schema: a constant or an open choice over constants."""
    return {"anyOf": [schema, {"type": "object", "required": ["one_of"], "additionalProperties": False,
                               "properties": {"one_of": {"type": "array", "items": schema, "minItems": 1},
                                              "var": {"type": "string"},
                                              "distinct": {"type": "string"}}}]}


def json_schema() -> dict[str, Any]:
    """The JSON Schema of a task in the goal language (what LLM grounders fill in)."""
    ident = {"type": "string", "minLength": 1}
    kinds = {"object": ident, "slot": ident, "place": _PLACE_SCHEMA}
    goals = []
    for relation, roles in RELATION_ROLES.items():
        props: dict[str, Any] = {"relation": {"type": "string", "enum": [relation]},
                                 "tolerance": {"type": "object",
                                               "additionalProperties": {"type": "number", "exclusiveMinimum": 0}}}
        props.update({name: _open(kinds[kind]) for name, kind, _ in roles})
        goals.append({"type": "object", "additionalProperties": False, "properties": props,
                      "required": ["relation", *(name for name, _, req in roles if req)]})
    return {"type": "object", "required": ["goals"], "additionalProperties": False,
            "properties": {"goals": {"type": "array", "minItems": 1, "items": {"anyOf": goals}}}}

"""The grounded task as JSON: the schema an LLM fills in, the conversion of a reply into
grounded goals and back, and a small validator for JSON Schema subsets (the single-call
planner's action schema uses it too).

An LLM replies in the goal language (`bt_arbrain.goal_language`, docs/goal-language.md):
relations with their roles, open roles for selection to decide, places. Three checks
stand between a reply and composition, each in one place:

1. syntax and shapes: `goal_language.parse_task` (errors name the path, "$.goals[0].container: ...");
2. the scene: `resolve.resolve_task` (ids exist and fit their roles, places lie in the
   workspace, nothing rests on itself);
3. consistency: `validate.validate_task` (ids match content, arrangements that no world
   can meet at once, pyramid and board preconditions).

Ids, default tolerances, slot poses and verification conditions are derived by the
grounding, so a model cannot get them inconsistent. `task_to_json` writes grounded goals
back in the language (prompts, logs, `--goals` files): grounding what it writes gives the
same goals again.
"""
from __future__ import annotations

import math
from typing import Any, Callable, Mapping

from bt_arbrain.goal_language import (
    DISTANCE_WORDS,
    LINE_SIDES,
    MAX_LINE_COUNT,
    PLACE_NAMES,
    RELATION_ROLES,
    GoalLanguageError,
    LinePlace,
    NamedPlace,
    Place,
    PointPlace,
    RelativePlace,
    json_schema,
    parse_task,
    place_to_json,
)
from bt_arbrain.places import WORKSPACE, Workspace, fixed_point, place_label
from bt_arbrain.types import Choice, GroundedGoal, GroundedTask, SceneState

from .base import GroundingError
from .goals import DEFAULT_TOLERANCE, ROLE_PARAM
from .resolve import resolve_task

REFUSAL = "refusal"


def _reply_schema() -> dict[str, Any]:
    """The goal language's schema with a refusal: a model that cannot ground the command
    says why instead of inventing goals (and may then leave "goals" empty)."""
    schema = json_schema()
    goals = {**schema["properties"]["goals"], "minItems": 0}
    return {"type": "object", "required": ["goals"], "additionalProperties": False,
            "description": "The goals of one command in the goal language (a conjunction; open roles "
                           "{\"one_of\": [...]} are decided by the planner).",
            "properties": {"goals": goals,
                           REFUSAL: {"type": "string",
                                     "description": "Non-empty when the command cannot be grounded in this "
                                                    "scene: the reason, in one line."}}}


TASK_SCHEMA: dict[str, Any] = _reply_schema()


class Refusal(GroundingError):
    """The model itself declared the command ungroundable (not retried)."""


# ---- a JSON Schema subset validator ------------------------------------------------------
_TYPES: dict[str, type | tuple[type, ...]] = {"object": dict, "array": list, "string": str, "boolean": bool}


def _is_number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)


def schema_errors(value: Any, schema: Mapping[str, Any], path: str = "$") -> list[str]:
    """Every violation of `schema` by `value`, as 'path: reason' strings (empty when valid).

    The subset TASK_SCHEMA and the action-sequence schema use: type (object, array, string,
    number, integer, boolean), enum, anyOf, required, properties, additionalProperties,
    items, minItems, maxItems, minLength, minimum, exclusiveMinimum, maximum. A value that
    fits no alternative of an anyOf is reported once, with the closest alternative's errors."""
    if "anyOf" in schema:
        options = [schema_errors(value, option, path) for option in schema["anyOf"]]
        if all(options):
            closest = min(options, key=len)
            return [f"{path}: fits none of {len(options)} allowed forms (closest: {'; '.join(closest[:2])})"]
    kind = schema.get("type")
    if kind in ("number", "integer"):
        if not _is_number(value) or (kind == "integer" and not isinstance(value, int)):
            return [f"{path}: expected {'a number' if kind == 'number' else 'an integer'}, got {value!r}"]
    elif kind is not None and not isinstance(value, _TYPES[kind]):
        return [f"{path}: expected {kind}, got {type(value).__name__}"]
    errors: list[str] = []
    if "enum" in schema and value not in schema["enum"]:
        errors.append(f"{path}: {value!r} is not one of {schema['enum']}")
    if _is_number(value):
        if "minimum" in schema and value < schema["minimum"]:
            errors.append(f"{path}: {value} must be >= {schema['minimum']}")
        if "exclusiveMinimum" in schema and value <= schema["exclusiveMinimum"]:
            errors.append(f"{path}: {value} must be > {schema['exclusiveMinimum']}")
        if "maximum" in schema and value > schema["maximum"]:
            errors.append(f"{path}: {value} must be <= {schema['maximum']}")
    if isinstance(value, str) and len(value) < schema.get("minLength", 0):
        errors.append(f"{path}: {value!r} is shorter than {schema['minLength']} characters")
    if isinstance(value, list):
        if not schema.get("minItems", 0) <= len(value) <= schema.get("maxItems", math.inf):
            errors.append(f"{path}: {len(value)} items, expected {schema.get('minItems', 0)}.."
                          f"{schema.get('maxItems', 'any')}")
        for i, item in enumerate(value):
            errors += schema_errors(item, schema.get("items", {}), f"{path}[{i}]")
    if isinstance(value, dict):
        props = schema.get("properties", {})
        errors += [f"{path}: missing {key!r}" for key in schema.get("required", []) if key not in value]
        extra = schema.get("additionalProperties", True)
        for key, item in value.items():
            if key in props:
                errors += schema_errors(item, props[key], f"{path}.{key}")
            elif extra is False:
                errors.append(f"{path}: unexpected property {key!r}")
            elif isinstance(extra, dict):
                errors += schema_errors(item, extra, f"{path}.{key}")
    return errors


# ---- reading a reply -------------------------------------------------------------------
def task_from_json(data: Any, command: str, scene: SceneState) -> GroundedTask:
    """A GroundedTask from a reply in the goal language: parsed by `parse_task`, resolved
    against `scene` (GroundingError naming the path of the first problem otherwise). A
    non-empty "refusal" is raised as the failure it reports (a `Refusal`, not retried);
    an empty one is dropped. Anything else beside "goals" is an error the model is shown,
    not silently ignored: a reply in an older format should be corrected, not guessed at."""
    if isinstance(data, dict) and REFUSAL in data:
        if data[REFUSAL]:
            raise Refusal(f"refused: {data[REFUSAL]}")
        data = {k: v for k, v in data.items() if k != REFUSAL}
    try:
        spec = parse_task(data)
    except GoalLanguageError as exc:
        raise GroundingError(f"reply does not follow the goal language: {exc}") from None
    return resolve_task(spec, command, scene)


# ---- writing grounded goals back -----------------------------------------------------------
#: The line sizes the goal language accepts ({"along", "index", "count"}: 1 to 6 points).
_LINE_COUNTS = range(1, MAX_LINE_COUNT + 1)


def _fixed_places() -> list[Place]:
    """Every named and line place: the finite set a grounded point may have come from."""
    lines = [LinePlace(side, index, count) for side in LINE_SIDES for count in _LINE_COUNTS for index in range(count)]
    return [*(NamedPlace(name) for name in PLACE_NAMES), *lines]


def _place_of(label: str, spec: Mapping[str, Any], workspace: Workspace = WORKSPACE) -> Place:
    """The goal-language place a grounded place came from: the one with the grounded label
    that grounds to the same point (or reference, direction and gap). Grounding keeps only
    the label and the geometry, so this search is what makes task_to_json round-trip ("a
    bit" stays "a bit", a line's point stays point k of n); a place no form reproduces
    (grounded with another workspace) is written as its geometry."""
    if "ref" in spec:
        gap = float(spec["gap"])
        for distance in (None, *DISTANCE_WORDS, gap):
            place = RelativePlace(str(spec["ref"]), str(spec["direction"]), distance)
            if place_label(place) == label and math.isclose(workspace.gap(place.direction, distance), gap):
                return place
        return RelativePlace(str(spec["ref"]), str(spec["direction"]), gap)
    x, y = (float(v) for v in spec["point"])
    for place in (*_fixed_places(), PointPlace(x, y)):
        if place_label(place) == label:
            point = fixed_point(place, workspace)
            if point is not None and math.dist(point, (x, y)) < 1e-9:
                return place
    return PointPlace(x, y)


def _term(value: str, choice: Choice | None, write: Callable[[str], Any] | None = None) -> Any:
    """A role's term: the constant, or {"one_of", "var"?, "distinct"?} for an open role;
    `write` turns one value into its JSON (places), identity otherwise."""
    write = write or (lambda v: v)
    if choice is None:
        return write(value)
    out: dict[str, Any] = {"one_of": [write(v) for v in choice.options]}
    if choice.var:
        out["var"] = choice.var
    if choice.distinct:
        out["distinct"] = choice.distinct
    return out


def goal_to_json(goal: GroundedGoal, workspace: Workspace = WORKSPACE) -> dict[str, Any]:
    """A grounded goal in the goal language (prompts' examples, logs, --goals files).

    Roles come from the relation's role table: the object from the target, the others from
    the params entry that grounding filled (goals.ROLE_PARAM: container -> "region", ...);
    an open role from its Choice. Tolerances are written where they differ from the
    relation's defaults. What grounding derives (slot poses, min_progress, verification)
    is not part of the language and is derived again."""
    out: dict[str, Any] = {"relation": goal.relation}
    for role, kind, required in RELATION_ROLES[goal.relation]:
        choice = goal.choices.get(role)
        value = goal.target if role == "object" else str(goal.params.get(ROLE_PARAM.get(role, role), ""))
        if choice is None and not value and not required:
            continue  # an optional role left out (at_slot without a named brick)
        if kind == "place":
            points = goal.params.get("points") or {value: goal.params}
            out[role] = _term(value, choice, lambda label: place_to_json(_place_of(label, points[label], workspace)))
        else:
            out[role] = _term(value, choice)
    defaults = DEFAULT_TOLERANCE.get(goal.relation, {})
    tolerance = {k: v for k, v in goal.tolerance.items() if defaults.get(k) != v}
    if tolerance:
        out["tolerance"] = tolerance
    return out


def task_to_json(task: GroundedTask, workspace: Workspace = WORKSPACE) -> dict[str, Any]:
    """A task in the goal language: task_from_json(task_to_json(t)) grounds the same goals
    (ids, params, tolerances, choices and verification conditions)."""
    return {"goals": [goal_to_json(g, workspace) for g in task.goals]}

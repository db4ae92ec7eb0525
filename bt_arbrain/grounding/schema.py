"""The grounded task as JSON: the schema an LLM fills in, and a small validator for it.

The schema asks only for the essentials of each goal (target, relation, params the model
decides); ids, default tolerances, slot poses and verification conditions are derived by
`goals.make_goal`, so a model cannot get them inconsistent. The validator implements the
JSON Schema subset this schema uses (type, enum, required, properties,
additionalProperties, items, minItems, minLength, exclusiveMinimum) — no extra dependency.
"""
from __future__ import annotations

import math
from typing import Any

from bt_arbrain.types import GroundedGoal, GroundedTask, SceneState

from .base import GroundingError
from .goals import FAMILY_RELATION, RELATIONS, make_goal

_POSE = {"type": "array", "items": {"type": "number"}, "minItems": 4, "maxItems": 4,
         "description": "[x, y, z, yaw] in the robot base frame (m, rad)"}

TASK_SCHEMA: dict[str, Any] = {
    "type": "object",
    "description": "The grounded task G = {g_k = (target, relation, params, tolerance)} of one command.",
    "required": ["family", "goals"],
    "additionalProperties": False,
    "properties": {
        "family": {"type": "string", "enum": list(FAMILY_RELATION)},
        "refusal": {"type": "string",
                    "description": "Non-empty when the command cannot be grounded in this scene: the reason."},
        "goals": {
            "type": "array",
            "items": {
                "type": "object",
                "required": ["target", "relation", "params"],
                "additionalProperties": False,
                "properties": {
                    "target": {"type": "string",
                               "description": "object id from the scene; for at_slot a brick id or '' (assigned later)"},
                    "relation": {"type": "string", "enum": list(RELATIONS)},
                    "params": {
                        "type": "object",
                        "additionalProperties": False,
                        "properties": {
                            "region": {"type": "string", "description": "in: destination region id, e.g. 'bowl'"},
                            "slot": {"type": "string", "description": "at_slot: slot name, e.g. 'L1_0'"},
                            "pose": _POSE,
                            "supports": {"type": "array", "items": {"type": "string"}},
                            "tool": {"type": "string", "description": "clean: tool object id, e.g. 'eraser'"},
                            "min_progress": {"type": "number", "exclusiveMinimum": 0, "maximum": 1},
                        },
                    },
                    "tolerance": {"type": "object", "additionalProperties": {"type": "number", "exclusiveMinimum": 0}},
                },
            },
        },
    },
}

class Refusal(GroundingError):
    """The model itself declared the command ungroundable (not retried)."""


_TYPES = {"object": dict, "array": list, "string": str, "boolean": bool}


def schema_errors(value: Any, schema: dict[str, Any], path: str = "$") -> list[str]:
    """Every violation of `schema` by `value`, as 'path: reason' strings (empty when valid)."""
    kind = schema.get("type")
    if kind == "number":
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            return [f"{path}: expected a number, got {value!r}"]
    elif kind is not None and not isinstance(value, _TYPES[kind]):
        return [f"{path}: expected {kind}, got {type(value).__name__}"]
    errors: list[str] = []
    if "enum" in schema and value not in schema["enum"]:
        errors.append(f"{path}: {value!r} is not one of {schema['enum']}")
    if "exclusiveMinimum" in schema and value <= schema["exclusiveMinimum"]:
        errors.append(f"{path}: {value} must be > {schema['exclusiveMinimum']}")
    if "maximum" in schema and value > schema["maximum"]:
        errors.append(f"{path}: {value} must be <= {schema['maximum']}")
    if kind == "array":
        if not schema.get("minItems", 0) <= len(value) <= schema.get("maxItems", math.inf):
            errors.append(f"{path}: {len(value)} items, expected {schema.get('minItems', 0)}..{schema.get('maxItems', 'any')}")
        for i, item in enumerate(value):
            errors += schema_errors(item, schema.get("items", {}), f"{path}[{i}]")
    if kind == "object":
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


def task_from_json(data: Any, command: str, scene: SceneState) -> GroundedTask:
    """A GroundedTask from a reply that follows TASK_SCHEMA (GroundingError otherwise).
    A non-empty "refusal" is raised as the grounding failure it reports."""
    errors = schema_errors(data, TASK_SCHEMA)
    if errors:
        raise GroundingError("reply does not follow the task schema: " + "; ".join(errors[:5]))
    if data.get("refusal"):
        raise Refusal(f"refused: {data['refusal']}")
    goals = [make_goal(g["target"], g["relation"], g["params"], scene, g.get("tolerance")) for g in data["goals"]]
    return GroundedTask(command, data["family"], goals)


def goal_to_json(goal: GroundedGoal) -> dict[str, Any]:
    """A goal in the schema's shape (for prompts' worked examples and logs)."""
    out: dict[str, Any] = {"target": goal.target, "relation": goal.relation,
                           "params": {k: v for k, v in goal.params.items() if k != "initial_residual_area"}}
    if goal.tolerance:
        out["tolerance"] = dict(goal.tolerance)
    return out


def task_to_json(task: GroundedTask) -> dict[str, Any]:
    """A task in the schema's shape: task_from_json(task_to_json(t)) rebuilds t."""
    return {"family": task.family, "goals": [goal_to_json(g) for g in task.goals]}

"""A whole action sequence as JSON: the schema a single LLM call fills in (the paper's
"Single LLM" ablation) and its conversion into a validated ActionSequence.

The schema's action kinds come from the skill registry, so a newly registered skill joins
without a change here. A reply is data: it must follow the schema, every action must pass
its skill's `validate` (parameter names, types, units, bounds) and every reference must
exist in the scene. Poses are [x, y, z, yaw] of the grasp frame, base frame, m / rad.
"""
from __future__ import annotations

from typing import Any

from bt_arbrain import skills
from bt_arbrain.types import ActionSequence, AtomicAction, SceneState

from .base import GroundingError
from .schema import schema_errors


def sequence_schema() -> dict[str, Any]:
    """JSON Schema of {"actions": [{"kind", "target", "xi", "kappa"}, ...]} over the
    skills registered now."""
    action = {
        "type": "object",
        "required": ["kind", "target", "xi", "kappa"],
        "additionalProperties": False,
        "properties": {
            "kind": {"type": "string", "enum": list(skills.names()), "description": "atomic action (skill) name"},
            "target": {"type": "string", "description": "id of the scene object acted on, or '' for none"},
            "xi": {"type": "object", "description": "geometric parameters of the skill (m, rad, base frame)"},
            "kappa": {"type": "object", "description": "gripper / contact parameters of the skill (m, N)"},
        },
    }
    return {
        "type": "object",
        "description": "The complete action sequence for the command, in execution order ([] if already done).",
        "required": ["actions"],
        "additionalProperties": False,
        "properties": {"actions": {"type": "array", "items": action}},
    }


def scene_reference_error(action: AtomicAction, scene: SceneState) -> str:
    """Why the action names something the scene lacks ("" when it does not): its target
    must be a scene object id or "", a region parameter a scene region."""
    if action.target and action.target not in scene.objects:
        return f"unknown object id {action.target!r} (scene objects: {', '.join(sorted(scene.objects))})"
    region = action.xi.get("region", "")
    if region and region not in scene.regions:
        return f"unknown region {region!r} (scene regions: {', '.join(sorted(scene.regions))})"
    return ""


def action_from_json(item: dict[str, Any], scene: SceneState) -> AtomicAction:
    """One schema-valid action item as a validated AtomicAction with its skill's verification
    conditions filled in (GroundingError on a bad parameter or scene reference)."""
    action = AtomicAction(item["kind"], item["target"], dict(item["xi"]), dict(item["kappa"]))
    skill = skills.get(action.kind)
    try:
        skill.validate(action)
    except skills.SkillParameterError as exc:
        raise GroundingError(str(exc)) from None
    reason = scene_reference_error(action, scene)
    if reason:
        raise GroundingError(reason)
    action.verify = skill.verification(action)
    return action


def sequence_from_json(data: Any, scene: SceneState) -> ActionSequence:
    """An ActionSequence from a reply that follows `sequence_schema()`; GroundingError with a
    one-line reason (naming the action's index and kind) otherwise."""
    errors = schema_errors(data, sequence_schema())
    if errors:
        raise GroundingError("reply does not follow the action-sequence schema: " + "; ".join(errors[:5]))
    actions = []
    for i, item in enumerate(data["actions"]):
        try:
            actions.append(action_from_json(item, scene))
        except GroundingError as exc:
            raise GroundingError(f"action {i} ({item['kind']}): {exc}") from None
    return ActionSequence(actions)

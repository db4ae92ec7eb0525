"""Plan compiler: a selected ActionSequence a* -> a NodeSpec subtree.

Each atomic action becomes a Skill node followed by its verification conditions as Guard
nodes (an Observe first when a condition needs a refreshed scene). The actions serving
one grounded goal are wrapped by the family's goal template from `trees/` (preconditions
such as verified supports, then the actions, then Observe + VerifyGoal).
"""
from __future__ import annotations

import itertools
import os
from pathlib import Path
from typing import Any

from bt_arbrain import skills, trees, verification
from bt_arbrain.geometry import wrap_angle
from bt_arbrain.grounding.goals import bind_goal
from bt_arbrain.types import ActionSequence, AtomicAction, GroundedGoal, GroundedTask

from .spec import NodeSpec
from .yaml_io import load_tree

FAMILY_TEMPLATES = {"pick-place": "pick-place.yaml", "tabletop": "tabletop.yaml", "pyramid": "pyramid.yaml",
                    "clean-board": "clean-board.yaml"}


def trees_dir() -> Path:
    """The folder of shipped tree files (ARBRAIN_TREES overrides)."""
    override = os.environ.get("ARBRAIN_TREES")
    return Path(override) if override else Path(trees.__file__).resolve().parent


def action_spec(action: AtomicAction, index: int) -> NodeSpec:
    """The Skill node of one atomic action."""
    params: dict[str, Any] = {"kind": action.kind}
    if action.target:
        params["target"] = action.target
    if action.xi:
        params["xi"] = yaml_safe(action.xi)
    if action.kappa:
        params["kappa"] = yaml_safe(action.kappa)
    if action.goal:
        params["goal"] = action.goal
    return NodeSpec("Skill", f"{index:02d} {_label(action)}", params)


def guarded_action(action: AtomicAction, index: int) -> list[NodeSpec]:
    """Skill node, then one Guard per verification condition (Observe before the first
    condition that needs a refreshed scene)."""
    out = [action_spec(action, index)]
    observed = False
    for cond in skills.get(action.kind).verification(action):
        if verification.needs_scene(cond) and not observed:
            out.append(NodeSpec("Observe", f"observe after {index:02d}"))
            observed = True
        params: dict[str, Any] = {"condition": cond.name}
        if cond.args:
            params["args"] = yaml_safe(cond.args)
        out.append(NodeSpec("Guard", f"{cond.name}?", params))
    return out


VERIFICATION_TYPES = ("Guard", "Observe", "VerifyGoal", "GoalsStillHold")


def without_verification(spec: NodeSpec) -> NodeSpec:
    """The open-loop ablation: the same tree with every guard, observation and goal check
    removed (and no replanning budget)."""
    kids = [without_verification(c) for c in spec.children if c.type not in VERIFICATION_TYPES]
    params = {**spec.params, "max_replans": 0} if spec.type == "Replan" else dict(spec.params)
    return NodeSpec(spec.type, spec.name, params, kids, spec.source, spec.ports)


def compile_plan(sequence: ActionSequence, task: GroundedTask, templates: Path | None = None,
                 verify: bool = True) -> NodeSpec:
    """The plan subtree: a memory sequence of goal blocks in plan order (`verify=False`
    gives the open-loop ablation)."""
    folder = templates or trees_dir()
    # Goals whose roles selection decided are compiled as decided (their checks name the objects).
    goals = {g.id: bind_goal(g, sequence.bindings[g.id]) if g.id in sequence.bindings else g for g in task.goals}
    template = load_tree(folder / FAMILY_TEMPLATES[task.family]) if goals else None
    blocks: list[NodeSpec] = []
    counter = itertools.count(1)
    for goal_id, group in itertools.groupby(sequence.actions, key=lambda a: a.goal):
        nodes = [n for a in group for n in guarded_action(a, next(counter))]
        if template is not None and goal_id in goals:
            blocks.append(_one_observation(_instantiate(template, nodes, _template_vars(goals[goal_id]))))
        else:
            blocks.append(NodeSpec("Sequence", "prepare", {"memory": True}, nodes))
    acted_on = {a.goal for a in sequence.actions}
    # A goal that needs no action (already true in the scene) is still verified from observation.
    blocks += [NodeSpec("Sequence", f"{goal_id} already?", {"memory": True},
                        [NodeSpec("Observe", f"observe {goal_id}"),
                         NodeSpec("VerifyGoal", f"{goal_id}?", {"goal": goal_id})])
               for goal_id in goals if goal_id not in acted_on]
    if not blocks:
        blocks.append(NodeSpec("TaskComplete", "nothing left to do"))
    else:  # what was verified early may have been undone since: the last observation decides
        blocks.append(NodeSpec("GoalsStillHold", "goals still hold?"))
    plan = NodeSpec("Sequence", "Plan", {"memory": True}, blocks)
    return plan if verify else without_verification(plan)


def _one_observation(block: NodeSpec) -> NodeSpec:
    """Drop an Observe that follows another with no action in between: the scene the
    first one perceived is still fresh (e.g. the template's goal check right after a
    Release guard that already looked)."""
    kept: list[NodeSpec] = []
    fresh = False
    for node in block.children:
        if node.type == "Observe" and fresh:
            continue
        fresh = (fresh or node.type == "Observe") and node.type != "Skill"
        kept.append(node)
    return NodeSpec(block.type, block.name, block.params, kept, block.source)


def _template_vars(goal: GroundedGoal) -> dict[str, str]:
    where = goal.params.get({"in": "region", "on": "support", "at": "place"}.get(goal.relation, ""), "")
    values = {"goal": goal.id, "target": goal.target or "?", "relation": goal.relation, "where": str(where)}
    values.update({k: v for k, v in goal.params.items() if isinstance(v, str)})
    return values


def _instantiate(template: NodeSpec, actions: list[NodeSpec], values: dict[str, str]) -> NodeSpec:
    """Copy a goal template, putting `actions` where GoalActions stands and ${var} values."""
    children: list[NodeSpec] = []
    for child in template.children:
        if child.type == "GoalActions":
            children.extend(actions)
        else:
            children.append(_instantiate(child, actions, values))
    return NodeSpec(template.type, _substitute(template.name, values),
                    {k: _substitute(v, values) for k, v in template.params.items()}, children)


def _substitute(value: Any, values: dict[str, str]) -> Any:
    if isinstance(value, str):
        for key, val in values.items():
            value = value.replace("${" + key + "}", val)
        return value
    if isinstance(value, dict):
        return {k: _substitute(v, values) for k, v in value.items()}
    if isinstance(value, list):
        return [_substitute(v, values) for v in value]
    return value


def _label(action: AtomicAction) -> str:
    """A short human name, e.g. "move above red_block" or "descend z=0.020"."""
    xi = action.xi
    if action.kind == "move" and "pose" in xi:
        x, y, z, yaw = xi["pose"]
        where = f" {action.target}" if action.target else ""
        mode = " (contact)" if action.kappa.get("mode") == "contact" else ""
        return f"move{where} to ({x:.3f}, {y:.3f}, {z:.3f}, {wrap_angle(yaw):+.2f}){mode}"
    if "path" in xi:
        return f"{action.kind} {action.target} along {len(xi['path'])} waypoints".replace("  ", " ")
    details = " ".join(f"{k}={_short(v)}" for k, v in {**xi, **action.kappa}.items())
    return " ".join(p for p in (action.kind, action.target, details) if p)


def _short(value: Any) -> str:
    """A parameter value for a node name: floats to 3 decimals (mm / mrad)."""
    if isinstance(value, float):
        return f"{value:.3f}"
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_short(v) for v in value) + "]"
    return str(value)


def yaml_safe(value: Any) -> Any:
    """Plain YAML-safe data (numpy scalars and arrays become floats and lists)."""
    if isinstance(value, dict):
        return {str(k): yaml_safe(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [yaml_safe(v) for v in value]
    if hasattr(value, "tolist"):
        return yaml_safe(value.tolist())
    if isinstance(value, float):
        return round(value, 6)
    return value

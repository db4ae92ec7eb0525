"""A task in the goal language, resolved against the perceived scene into grounded goals.

Every way of writing a task ends here: `--goals TASK.json`, an LLM grounder's reply, the
rules grounder. Ids must name objects the scene holds (objects to move must be movable,
containers bowls, supports blocks, bricks or bowls), places become points in the base
frame (`bt_arbrain.places`), open roles become `Choice`s for selection. What cannot hold
is refused with the goal's path: a GroundingError, before anything moves.
"""
from __future__ import annotations

from typing import Any

from bt_arbrain.catalog import NOT_GRASPABLE
from bt_arbrain.goal_language import GoalSpec, RelativePlace, TaskSpec, Term
from bt_arbrain.places import WORKSPACE, Workspace, fixed_point, place_label
from bt_arbrain.types import Choice, GroundedGoal, GroundedTask, SceneState

from .base import GroundingError
from .goals import make_goal

#: What an object role may name.
SUPPORT_CONCEPTS = ("block", "brick", "bowl")


def resolve_task(spec: TaskSpec, command: str, scene: SceneState, workspace: Workspace = WORKSPACE) -> GroundedTask:
    """The grounded task of `spec` in `scene` (GroundingError "path: reason" otherwise)."""
    goals = [_goal(g, scene, workspace) for g in spec.goals]
    relations = {g.relation for g in goals}
    if relations <= {"at_slot"}:
        family = "pyramid"
    elif relations <= {"clean"}:
        family = "clean-board"
    elif (relations == {"in"} and not any(g.choices for g in goals) and len({g.params["region"] for g in goals}) == 1
          and not any(scene.related("on", obj=g.target) for g in goals)):
        # The paper's family: named objects, nothing resting on them, into one container.
        # (Its composer does not clear stacks; the tabletop one does.)
        family = "pick-place"
    elif relations <= {"in", "on", "at"}:
        family = "tabletop"
    else:
        raise GroundingError("one kind of task per command: the pyramid, cleaning the board, or placing objects "
                             f"(found {', '.join(sorted(relations))})")
    return GroundedTask(command, family, _unique_ids(goals))


def _unique_ids(goals: list[GroundedGoal]) -> list[GroundedGoal]:
    """Identical goals ("any two blocks in the bowl") get "#2", "#3" ... after the first."""
    seen: dict[str, int] = {}
    for goal in goals:
        n = seen[goal.id] = seen.get(goal.id, 0) + 1
        if n > 1:
            goal.id = f"{goal.id}#{n}"
    return goals


def _goal(spec: GoalSpec, scene: SceneState, workspace: Workspace) -> GroundedGoal:
    relation = spec.relation
    tolerance = dict(spec.tolerance)
    choices: dict[str, Choice] = {}
    params: dict[str, Any] = {}
    target = ""
    obj = spec.term("object")
    if relation in ("in", "on", "at"):
        target = _objects(obj, f"{spec.path}.object", scene, _movable, choices, "object")  # type: ignore[arg-type]
    if relation == "in":
        params["region"] = _objects(spec.roles["container"], f"{spec.path}.container", scene, _container,
                                    choices, "container")
    elif relation == "on":
        params["support"] = _objects(spec.roles["support"], f"{spec.path}.support", scene, _support,
                                     choices, "support")
        support = spec.roles["support"]
        if target and params["support"] == target or obj is not None and obj.var and obj.var == support.var:
            raise GroundingError(f"{spec.path}: {target or obj.var} cannot be on itself")
    elif relation == "at":
        _places(spec.roles["place"], f"{spec.path}.place", scene, workspace, params, choices)
    elif relation == "at_slot":
        if obj is not None and not obj.fixed:
            raise GroundingError(f"{spec.path}.object: a slot's brick is either named or left out (any brick)")
        target = str(obj.value) if obj is not None else ""
        if target:
            _check(scene, target, f"{spec.path}.object", lambda o: f"a {o.concept}, not a brick" if o.concept != "brick"
                   else "")
        params["slot"] = str(spec.roles["slot"].value)
    else:  # clean
        target = str(obj.value) if obj is not None else ""
        if target not in scene.regions or "residual" not in scene.regions[target]:
            raise GroundingError(f"{spec.path}.object: {target!r} is not a surface to clean in the scene")
        tool = spec.term("tool")
        params["tool"] = str(tool.value) if tool is not None else next((o.id for o in scene.of_concept("eraser")), "")
        if params["tool"] not in scene.objects:
            tool_name = params["tool"] or "eraser"
            raise GroundingError(f"{spec.path}.tool: there is no {tool_name} in the scene to clean with")
    return make_goal(target, relation, params, scene, tolerance or None, choices)


def _movable(obj: Any) -> str:
    return f"a {obj.concept}, which cannot be moved" if obj.concept in NOT_GRASPABLE else ""


def _container(obj: Any) -> str:
    return "" if obj.concept == "bowl" else f"a {obj.concept}, not a container"


def _support(obj: Any) -> str:
    return "" if obj.concept in SUPPORT_CONCEPTS else f"a {obj.concept}, which cannot hold an object on top"


def _check(scene: SceneState, obj_id: str, path: str, fits) -> None:
    obj = scene.objects.get(obj_id)
    if obj is None:
        raise GroundingError(f"{path}: there is no {obj_id!r} in the scene")
    why = fits(obj)
    if why:
        raise GroundingError(f"{path}: {obj_id} is {why}")


def _objects(term: Term, path: str, scene: SceneState, fits, choices: dict[str, Choice], role: str) -> str:
    """The constant id of an object role, or "" with its Choice recorded."""
    for value in term.options:
        _check(scene, str(value), path, fits)
    if term.fixed and not term.var:
        return str(term.value)
    choices[role] = Choice(tuple(str(v) for v in term.options), term.var, term.distinct)
    return ""


def _places(term: Term, path: str, scene: SceneState, workspace: Workspace, params: dict[str, Any],
            choices: dict[str, Choice]) -> None:
    """A place role: its label and point (params), or the candidates' points and a Choice."""
    points: dict[str, dict[str, Any]] = {}
    for value in term.options:
        label = place_label(value)  # type: ignore[arg-type]
        if isinstance(value, RelativePlace):
            _check(scene, value.of, path, lambda o: "")
            points[label] = {"place": label, "ref": value.of, "direction": value.direction,
                             "gap": workspace.gap(value.direction, value.distance)}
        else:
            xy = fixed_point(value, workspace)  # type: ignore[arg-type]
            assert xy is not None
            if not workspace.contains(xy):
                raise GroundingError(f"{path}: the point ({xy[0]:.2f}, {xy[1]:.2f}) is outside the workspace "
                                     f"(x {list(workspace.x_range)}, y {list(workspace.y_range)})")
            points[label] = {"place": label, "point": [float(xy[0]), float(xy[1])]}
    if term.fixed and not term.var:
        params.update(next(iter(points.values())))
    else:
        params["points"] = points
        choices["place"] = Choice(tuple(points), term.var, term.distinct)

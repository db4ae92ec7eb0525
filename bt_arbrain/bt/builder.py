"""NodeSpec -> live py_trees behaviours bound to a Brain."""
from __future__ import annotations

from typing import Any, Callable

import py_trees

from bt_arbrain.types import AtomicAction

from . import nodes
from .brain import Brain
from .registry import TreeError
from .spec import NodeSpec

Installer = Callable[[Any], None]


def build(spec: NodeSpec, brain: Brain, install: Installer | None = None) -> py_trees.behaviour.Behaviour:
    """Instantiate a validated spec. `install` receives new plans from Replan nodes."""
    name = spec.name or spec.type
    p = spec.params
    kids = [build(c, brain, install) for c in spec.children]
    t = spec.type
    if t == "Sequence":
        return py_trees.composites.Sequence(name, memory=p["memory"], children=kids)
    if t == "Selector":
        return py_trees.composites.Selector(name, memory=p["memory"], children=kids)
    if t == "Parallel":
        policy = (py_trees.common.ParallelPolicy.SuccessOnAll() if p.get("policy", "all") == "all"
                  else py_trees.common.ParallelPolicy.SuccessOnOne())
        return py_trees.composites.Parallel(name, policy=policy, children=kids)
    if t == "Timeout":
        return nodes.RobotClockTimeout(name, kids[0], brain, float(p["seconds"]))
    if t == "Retry":
        return py_trees.decorators.Retry(name, kids[0], num_failures=p["attempts"])
    if t == "Inverter":
        return py_trees.decorators.Inverter(name, kids[0])
    if t == "Skill":
        action = AtomicAction(p["kind"], p.get("target", ""), dict(p.get("xi") or {}), dict(p.get("kappa") or {}),
                              goal=p.get("goal", ""))
        return nodes.SkillNode(name, brain, action)
    if t == "Guard":
        return nodes.Guard(name, brain, p["condition"], dict(p.get("args") or {}))
    if t == "Observe":
        return observe(name, brain, p.get("pose"))
    if t == "VerifyGoal":
        return nodes.VerifyGoal(name, brain, p["goal"])
    if t == "TaskComplete":
        return nodes.TaskComplete(name, brain)
    if t == "Replan":
        if install is None:
            raise TreeError(f"{spec.source or '<compiled>'}: type: Replan needs a runner to install plans")
        return nodes.Replan(name, brain, int(p.get("max_replans", 8)), install, lambda: recovery(brain))
    if t == "PlanSlot":
        return py_trees.behaviours.Success(name)  # replaced by the compiled plan before the first tick
    raise TreeError(f"{spec.source or '<compiled>'}: type: {t} cannot be instantiated here")


def rise_to_clearance(action: AtomicAction, brain: Brain) -> AtomicAction:
    """Lift to the clearance height, or stay at the current height when already above it."""
    z_now = float(brain.kinematics.fk(brain.robot.joint_positions())[2, 3])
    return AtomicAction("lift", action.target, {**action.xi, "z": max(brain.config.clear_height, z_now)},
                        dict(action.kappa), list(action.verify), action.goal)


#: Force bound (N) of the rises before observing and replanning: they move away from
#: whatever the hand touches, and may start jammed against it after a failed action.
RISE_MAX_FORCE = 120.0


def _rise(name: str, brain: Brain) -> nodes.SkillNode:
    action = AtomicAction("lift", xi={"z": brain.config.clear_height}, kappa={"max_force": RISE_MAX_FORCE})
    return nodes.SkillNode(name, brain, action, adapt=rise_to_clearance)


def recovery(brain: Brain) -> py_trees.behaviour.Behaviour:
    """Before replanning: open the hand (whatever it holds is no longer trusted), rise and
    move out of the camera's view."""
    release = nodes.SkillNode("recover: open", brain, AtomicAction("release", kappa={"width": 0.08}))
    rise = _rise("recover: rise", brain)
    move = nodes.SkillNode("recover: clear view", brain, AtomicAction("move", xi={"pose": list(brain.config.observe_pose)}))
    return py_trees.composites.Sequence("recover", memory=True, children=[release, rise, move])


def observe(name: str, brain: Brain, pose: list[float] | None) -> py_trees.behaviour.Behaviour:
    """Rise straight up clear of the objects, move out of the camera's view, then perceive."""
    target = list(pose) if pose is not None else list(brain.config.observe_pose)
    rise = _rise(f"{name}: rise", brain)
    move = nodes.SkillNode(f"{name}: clear view", brain, AtomicAction("move", xi={"pose": target}))
    steps = [rise, move, nodes.Perceive(f"{name}: perceive", brain)]
    return py_trees.composites.Sequence(name, memory=True, children=steps)

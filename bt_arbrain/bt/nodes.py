"""The brain's own py_trees behaviours: skill wrapper, guards, observation, goal check,
task-complete check, replanning and a robot-clock timeout.

Every node reports why it failed in `feedback_message`; the run's failure reason is the
feedback of the node that ended it.
"""
from __future__ import annotations

from typing import Any, Callable

import py_trees
from py_trees.common import Status

from bt_arbrain.types import ActionResult, AtomicAction

from .brain import Brain, PlanningFailed
from .registry import PORT


def resolve_ports(value: Any, blackboard: dict[str, Any]) -> Any:
    """Replace "{key}" strings by blackboard values (recursively)."""
    if isinstance(value, str):
        m = PORT.match(value)
        if m:
            if m.group(1) not in blackboard:
                raise KeyError(f"blackboard has no key {m.group(1)!r}")
            return blackboard[m.group(1)]
        return value
    if isinstance(value, dict):
        return {k: resolve_ports(v, blackboard) for k, v in value.items()}
    if isinstance(value, list):
        return [resolve_ports(v, blackboard) for v in value]
    return value


class SkillNode(py_trees.behaviour.Behaviour):
    """An atomic action as an action node: builds the skill's behaviour when it starts
    (ports resolved then), delegates ticks, and stops the motion when preempted."""

    def __init__(self, name: str, brain: Brain, action: AtomicAction,
                 adapt: Callable[[AtomicAction, Brain], AtomicAction] | None = None) -> None:
        super().__init__(name)
        self.brain = brain
        self.action = action
        self.adapt = adapt  # fills parameters that depend on the state when the node starts
        self._inner: py_trees.behaviour.Behaviour | None = None
        self._t0 = 0.0
        self._terms: dict[str, float] = {}

    def initialise(self) -> None:
        from bt_arbrain import skills

        action = AtomicAction(
            self.action.kind,
            resolve_ports(self.action.target, self.brain.blackboard),
            resolve_ports(self.action.xi, self.brain.blackboard),
            resolve_ports(self.action.kappa, self.brain.blackboard),
            list(self.action.verify),
            self.action.goal,
        )
        if self.adapt is not None:
            action = self.adapt(action, self.brain)
        if action.target:
            self.brain.touched.add(action.target)
        skill = skills.get(action.kind)
        terms = skill.cost_terms(self.brain.skill_ctx.hand, action)
        self._terms = {"d": terms.d, "theta": terms.theta, "g": terms.g}
        self._inner = skill.behaviour(action, self.brain.skill_ctx, name=self.name)
        self._t0 = self.brain.robot.time()

    def update(self) -> Status:
        assert self._inner is not None
        status = self._inner.tick_once() or self._inner.status
        self.feedback_message = self._inner.feedback_message
        if status == Status.FAILURE:
            self.brain.note_failure(f"{self.name}: {self.feedback_message}")
            self.brain.yield_arm()
        if status in (Status.SUCCESS, Status.FAILURE):
            self.brain.record.actions.append(
                ActionResult(self.action.kind, self.action.target, status.name,
                             sim_time_s=self.brain.robot.time() - self._t0, terms=self._terms,
                             message=self.feedback_message)
            )
        return status

    def terminate(self, new_status: Status) -> None:
        if self._inner is not None and self._inner.status == Status.RUNNING:
            self._inner.stop(Status.INVALID)  # preempted: the skill holds the arm still
        self._inner = None


class Guard(py_trees.behaviour.Behaviour):
    """A verification condition nu as a condition node (never RUNNING)."""

    def __init__(self, name: str, brain: Brain, condition: str, args: dict[str, Any]) -> None:
        super().__init__(name)
        self.brain = brain
        self.condition = condition
        self.args = args

    def update(self) -> Status:
        ok, reason = self.brain.check(self.condition, resolve_ports(self.args, self.brain.blackboard))
        self.feedback_message = reason
        return Status.SUCCESS if ok else Status.FAILURE


class Perceive(py_trees.behaviour.Behaviour):
    """Capture a frame and refresh S_t (one tick)."""

    def __init__(self, name: str, brain: Brain) -> None:
        super().__init__(name)
        self.brain = brain

    def update(self) -> Status:
        try:
            scene = self.brain.perceive_scene()
        except ValueError as exc:
            self.feedback_message = f"perception failed: {exc}"
            return Status.FAILURE
        self.feedback_message = f"{len(scene.objects)} objects"
        return Status.SUCCESS


class VerifyGoal(py_trees.behaviour.Behaviour):
    """Check one grounded goal's verification condition v on the refreshed scene and add
    it to the verified record M_t."""

    def __init__(self, name: str, brain: Brain, goal: str) -> None:
        super().__init__(name)
        self.brain = brain
        self.goal = goal

    def update(self) -> Status:
        ok, reason = self.brain.verify_goal(self.goal)
        self.feedback_message = reason
        return Status.SUCCESS if ok else Status.FAILURE


class TaskComplete(py_trees.behaviour.Behaviour):
    """SUCCESS once every goal of G_t is in the verified record."""

    def __init__(self, name: str, brain: Brain) -> None:
        super().__init__(name)
        self.brain = brain

    def update(self) -> Status:
        done = self.brain.task_complete()
        verified = len(self.brain.record.verified_goals)
        total = len(self.brain.task.goals) if self.brain.task else 0
        self.feedback_message = f"{verified}/{total} goals verified"
        return Status.SUCCESS if done else Status.FAILURE


class Replan(py_trees.behaviour.Behaviour):
    """The replanning subtree's worker: recover the hand, move out of view, perceive,
    re-ground from the verified record, compose, select, and ask the runner to swap the
    new plan in after this tick. Fails once `max_replans` are spent."""

    def __init__(self, name: str, brain: Brain, max_replans: int, install: Callable[[Any], None],
                 recovery: Callable[[], py_trees.behaviour.Behaviour]) -> None:
        super().__init__(name)
        self.brain = brain
        self.max_replans = max_replans
        self.install = install
        self.make_recovery = recovery
        self._recovery: py_trees.behaviour.Behaviour | None = None

    def initialise(self) -> None:
        self._recovery = None

    def update(self) -> Status:
        brain = self.brain
        if brain.record.replans >= self.max_replans:
            why = brain.record.failure_reason or "a verification failed"
            self.feedback_message = f"replanning budget of {self.max_replans} spent; last failure: {why}"
            return Status.FAILURE
        if self._recovery is None:
            brain.record.failure_reason = brain.last_failure()
            self._recovery = self.make_recovery()
        status = self._recovery.tick_once() or self._recovery.status
        if status == Status.RUNNING:
            self.feedback_message = "moving out of view to re-observe"
            return Status.RUNNING
        if status == Status.FAILURE:
            # Not fatal: the arm stopped safely somewhere; perceive from where it is and plan
            # from the measured state (the next plan starts from the measured pose).
            why = next((n.feedback_message for n in self._recovery.iterate()
                        if n.status == Status.FAILURE and n.feedback_message), "")
            brain.note_failure(f"recovery motion incomplete: {why}")
        brain.record.replans += 1
        try:
            brain.perceive_scene()
            result = brain.make_plan()
        except (PlanningFailed, ValueError) as exc:
            self.feedback_message = f"replanning failed: {exc}"
            return Status.FAILURE
        self.install(result)
        self.feedback_message = f"replan {brain.record.replans}: {len(result.sequence.actions)} actions"
        self._recovery = None
        return Status.RUNNING  # the new plan is swapped in after this tick and takes over


class RobotClockTimeout(py_trees.decorators.Decorator):
    """Fail the child when it has run longer than `seconds` on the robot's clock."""

    def __init__(self, name: str, child: py_trees.behaviour.Behaviour, brain: Brain, seconds: float) -> None:
        super().__init__(name=name, child=child)
        self.brain = brain
        self.seconds = seconds
        self._start = 0.0

    def initialise(self) -> None:
        self._start = self.brain.robot.time()

    def update(self) -> Status:
        if self.decorated.status == Status.RUNNING and self.brain.robot.time() - self._start > self.seconds:
            self.feedback_message = f"timed out after {self.seconds:.1f} s"
            self.decorated.stop(Status.INVALID)
            return Status.FAILURE
        self.feedback_message = self.decorated.feedback_message
        return self.decorated.status

"""Tick the root tree until the task is verified complete, the replanning budget is spent
or the time limit passes. New plans are swapped in between ticks (a post-tick handler);
observers (the live view, the transition log, a video recorder, fault injection) attach
to the same py_trees tree as post-tick handlers and visitors."""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import py_trees
from py_trees.common import Status

from bt_arbrain.selection import PlanResult

from .brain import Brain
from .builder import build
from .compiler import compile_plan, trees_dir, without_verification
from .context import BuildContext
from .nodes import PlanSlot, Replan
from .ports import Ports
from .run_tree import RunTree
from .spec import NodeSpec, TreeError
from .validation import check_flow, validate
from .yaml_io import load_tree

#: A post-tick handler: called with the tree after every tick.
Observer = Callable[[py_trees.trees.BehaviourTree], None]


@dataclass
class RunOutcome:
    """How a run ended: success is the brain's own verdict (the referee judges apart)."""

    success: bool
    reason: str
    ticks: int
    plan_spec: NodeSpec


class Runner:
    """Owns the py_trees BehaviourTree of one run.

    root_file: the root tree (default trees/root.yaml); plan_spec: run this spec as the
    first plan instead of compiling `first_plan` (`arbrain exec`). Raises TreeError for a
    root tree that does not fit (no PlanSlot, a key read that nothing writes) before the
    first tick.
    """

    def __init__(self, brain: Brain, first_plan: PlanResult, root_file: Path | None = None,
                 plan_spec: NodeSpec | None = None, observers: tuple[Observer, ...] = ()) -> None:
        self.brain = brain
        self._pending: PlanResult | None = None
        self.verify = brain.config.ablation != "open-loop"
        root_spec = load_tree(root_file or trees_dir() / "root.yaml")
        check_flow(root_spec)  # a file's declared input ports are unbound when it is the root
        root_spec = root_spec if self.verify else without_verification(root_spec)
        self.ctx = BuildContext.for_run(brain, install=self._request_install)
        self.root = build(root_spec, self.ctx)
        slots = [n for n in self.root.iterate() if isinstance(n, PlanSlot)]
        if len(slots) != 1:
            raise TreeError(f"{root_spec.where}: PlanSlot: a root tree has exactly one PlanSlot, found {len(slots)}")
        self.slot: py_trees.behaviour.Behaviour = slots[0]
        self.guarded = self.slot.parent
        self.tree = RunTree(self.root)
        self.tree.add_post_tick_handler(self._swap_pending)
        for observer in observers:
            self.observe(observer)
        self.plan_spec = self._install(first_plan, plan_spec)

    def observe(self, observer: Observer) -> None:
        """Call `observer(tree)` after every tick (after a pending plan is swapped in); an
        observer with a `visitor` (a py_trees visitor) has it visit every tick too."""
        visitor = getattr(observer, "visitor", None)
        if visitor is not None:
            self.tree.add_visitor(visitor)
        self.tree.add_post_tick_handler(observer)

    def status_line(self) -> str:
        """Robot time, goals verified and replans: the live view's header."""
        brain = self.brain
        total = len(brain.task.goals) if brain.task else 0
        return (f"t={brain.robot.time():7.2f} s  goals {len(brain.record.verified_goals)}/{total}  "
                f"replans {brain.record.replans}")

    def _request_install(self, plan_result: PlanResult) -> None:
        self._pending = plan_result

    def _install(self, plan_result: PlanResult, spec: NodeSpec | None = None) -> NodeSpec:
        """Put a plan into the slot: compiled from `plan_result`, or a given spec (exec)."""
        spec = spec or compile_plan(plan_result.sequence, plan_result.task, verify=self.verify)
        validate(spec)
        check_flow(spec)
        subtree = build(spec, self.ctx)
        self.tree.replace_subtree(self.slot.id, subtree)
        self._close_ports(self.slot)
        self.slot = subtree
        self.plan = plan_result  # the plan now running (observers compare it by identity)
        self.brain.plan_installed(plan_result.sequence.bindings)
        return spec

    def _swap_pending(self, _tree: py_trees.trees.BehaviourTree) -> None:
        """Post-tick: latch a failed plan, then swap in a pending new plan (which clears it)."""
        if self.guarded is not None and self.guarded.status == Status.FAILURE:
            self.brain.state.plan_failed = True
        if self._pending is not None:
            self.plan_spec = self._install(self._pending)
            self._pending = None
            # The replanning subtree is done once its plan is in: reset it, so the next
            # failure (even of a plan that fails on its first tick) starts it from the top
            # and spends a replan from the budget, never re-planning in a loop for free.
            for node in self.root.iterate():
                if isinstance(node, Replan) and node.status == Status.RUNNING:
                    node.stop(Status.INVALID)

    def run(self) -> RunOutcome:
        """Tick until the root succeeds or fails, or the robot-clock time limit passes."""
        ticks = 0
        limit = self.brain.robot.time() + self.brain.config.time_limit_s
        try:
            while True:
                self.tree.tick()
                ticks += 1
                status = self.root.status
                if status == Status.SUCCESS:
                    done = self.brain.task_complete()
                    return RunOutcome(done, "" if done else "plan finished without verified goals", ticks,
                                      self.plan_spec)
                if status == Status.FAILURE:
                    return RunOutcome(False, self._failure_reason(), ticks, self.plan_spec)
                if self.brain.robot.time() > limit:
                    self.root.stop(Status.INVALID)
                    reason = f"time limit of {self.brain.config.time_limit_s:.0f} s reached"
                    return RunOutcome(False, reason, ticks, self.plan_spec)
        finally:
            self._close_ports(self.root)

    def _failure_reason(self) -> str:
        failed = [n for n in self.root.iterate() if n.status == Status.FAILURE and n.feedback_message]
        replan = next((n for n in failed if n.name == "Replan"), None)
        node = replan or (failed[-1] if failed else None)
        return node.feedback_message if node else "the tree failed"

    @staticmethod
    def _close_ports(root: py_trees.behaviour.Behaviour) -> None:
        """Unregister the blackboard clients of a subtree that leaves the tree."""
        for node in root.iterate():
            ports = getattr(node, "ports", None)
            if isinstance(ports, Ports):
                ports.close()

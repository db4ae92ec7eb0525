"""Tick the root tree until the task is verified complete, the replanning budget is spent
or the time limit passes. New plans are swapped in between ticks (post-tick handler)."""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable

import py_trees
from py_trees.common import Status

from . import builder
from .brain import Brain
from .compiler import compile_plan, trees_dir, without_verification
from .spec import NodeSpec
from .view import TransitionLog, TreeView
from .yaml_io import load_tree


@dataclass
class RunOutcome:
    """How a run ended: success is the brain's own verdict (the referee judges apart)."""

    success: bool
    reason: str
    ticks: int
    plan_spec: NodeSpec


class Runner:
    """Owns the py_trees BehaviourTree of one run."""

    def __init__(self, brain: Brain, first_plan: Any, root_file: Path | None = None,
                 view: TreeView | None = None, log: TransitionLog | None = None,
                 on_tick: Callable[[], None] | None = None, plan_spec: NodeSpec | None = None) -> None:
        self.brain = brain
        self.view = view
        self.log = log
        self.on_tick = on_tick
        self._pending: Any = None
        self.verify = brain.config.variant != "open-loop"
        root_spec = load_tree(root_file or trees_dir() / "root.yaml")
        root_spec = root_spec if self.verify else without_verification(root_spec)
        self.max_replans = next((n.params.get("max_replans", 8) for n in root_spec.walk() if n.type == "Replan"), 8)
        brain.config.max_replans = self.max_replans
        self.root = builder.build(root_spec, brain, install=self._request_install)
        self.slot = next(n for n in self.root.iterate() if n.name == _slot_name(root_spec))
        self.guarded = self.slot.parent
        self.tree = py_trees.trees.BehaviourTree(self.root)
        self.tree.add_post_tick_handler(self._swap_pending)
        self.plan_spec = self._install(first_plan, plan_spec)

    def _request_install(self, plan_result: Any) -> None:
        self._pending = plan_result

    def _install(self, plan_result: Any, spec: NodeSpec | None = None) -> NodeSpec:
        """Put a plan into the slot: compiled from `plan_result`, or a given spec (exec)."""
        spec = spec or compile_plan(plan_result.sequence, plan_result.task, verify=self.verify)
        subtree = builder.build(spec, self.brain)
        self.tree.replace_subtree(self.slot.id, subtree)
        self.slot = subtree
        self.brain.plan_installed()
        return spec

    def _swap_pending(self, _tree: py_trees.trees.BehaviourTree) -> None:
        """Post-tick: latch a failed plan, then swap in a pending new plan (which clears it)."""
        if self.guarded is not None and self.guarded.status == Status.FAILURE:
            self.brain.plan_failed = True
        if self._pending is not None:
            self.plan_spec = self._install(self._pending)
            self.brain.plan_failed = False
            self._pending = None

    def run(self) -> RunOutcome:
        ticks = 0
        limit = self.brain.robot.time() + self.brain.config.time_limit_s
        while True:
            self.tree.tick()
            ticks += 1
            self._observe()
            status = self.root.status
            if status == Status.SUCCESS:
                done = self.brain.task_complete()
                return RunOutcome(done, "" if done else "plan finished without verified goals", ticks, self.plan_spec)
            if status == Status.FAILURE:
                return RunOutcome(False, self._failure_reason(), ticks, self.plan_spec)
            if self.brain.robot.time() > limit:
                self.root.stop(Status.INVALID)
                reason = f"time limit of {self.brain.config.time_limit_s:.0f} s reached"
                return RunOutcome(False, reason, ticks, self.plan_spec)

    def _observe(self) -> None:
        if self.view is not None:
            verified = len(self.brain.record.verified_goals)
            total = len(self.brain.task.goals) if self.brain.task else 0
            self.view.update(self.root, header=f"t={self.brain.robot.time():7.2f} s  goals {verified}/{total}  "
                                               f"replans {self.brain.record.replans}")
        if self.log is not None:
            self.log.update(self.root, self.brain.robot.time())
        if self.on_tick is not None:
            self.on_tick()

    def _failure_reason(self) -> str:
        failed = [n for n in self.root.iterate() if n.status == Status.FAILURE and n.feedback_message]
        replan = next((n for n in failed if n.name == "Replan"), None)
        node = replan or (failed[-1] if failed else None)
        return node.feedback_message if node else "the tree failed"


def _slot_name(root_spec: NodeSpec) -> str:
    slot = next((n for n in root_spec.walk() if n.type == "PlanSlot"), None)
    if slot is None:
        raise ValueError("the root tree has no PlanSlot for the plan")
    return slot.name or "PlanSlot"

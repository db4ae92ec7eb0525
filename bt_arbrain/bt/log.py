"""The status-transition log, an observer of the run's tree: one JSON line per node
status change (robot time, node, old -> new, feedback), for replay and analysis. Every
node is logged, a skill's inner steps and the replanning subtree's included."""
from __future__ import annotations

import json
from typing import IO, Any, Callable

import py_trees
from py_trees.common import Status

from .view import snapshot_changed


def statuses(root: py_trees.behaviour.Behaviour) -> dict[str, tuple[str, str, str]]:
    """Every node's (name, status, feedback), keyed by its unique id."""
    return {str(n.id): (n.name, n.status.name, n.feedback_message) for n in root.iterate()}


class Transitions:
    """The status transitions of a tree since the last call: `visitor` (a SnapshotVisitor,
    added to the tree's visitors) tells whether a tick changed anything, `changed(tree)`
    lists what did, as {"node", "id", "from", "to", "feedback"}."""

    def __init__(self) -> None:
        self.visitor = py_trees.visitors.SnapshotVisitor()
        self._last: dict[str, tuple[str, str, str]] = {}

    def changed(self, tree: py_trees.trees.BehaviourTree) -> list[dict[str, str]]:
        if not snapshot_changed(self.visitor):
            return []
        now = statuses(tree.root)
        out = []
        for key, (name, status, feedback) in now.items():
            old = self._last.get(key, (name, Status.INVALID.name, ""))[1]
            if old != status:
                out.append({"node": name, "id": key, "from": old, "to": status, "feedback": feedback})
        self._last = now
        return out


class TransitionLog:
    """Writes a line per status transition after each tick that changed one (a py_trees
    post-tick handler with a SnapshotVisitor); `clock()` gives the robot time (s)."""

    def __init__(self, stream: IO[str], clock: Callable[[], float]) -> None:
        self.stream = stream
        self.clock = clock
        self.transitions = Transitions()
        self.visitor = self.transitions.visitor
        self.count = 0

    def __call__(self, tree: py_trees.trees.BehaviourTree, extra: dict[str, Any] | None = None) -> None:
        """Post-tick: log what changed since the last logged tick."""
        changes = self.transitions.changed(tree)
        if not changes:
            return
        t = round(self.clock(), 4)
        for change in changes:
            rec = {"t": t, **change}
            if extra:
                rec.update(extra)
            self.stream.write(json.dumps(rec) + "\n")
            self.count += 1

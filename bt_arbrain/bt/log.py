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


class TransitionLog:
    """Writes a line per status transition after each tick that changed one (a py_trees
    post-tick handler with a SnapshotVisitor); `clock()` gives the robot time (s)."""

    def __init__(self, stream: IO[str], clock: Callable[[], float]) -> None:
        self.stream = stream
        self.clock = clock
        self.visitor = py_trees.visitors.SnapshotVisitor()
        self._last: dict[str, tuple[str, str, str]] = {}
        self.count = 0

    def __call__(self, tree: py_trees.trees.BehaviourTree, extra: dict[str, Any] | None = None) -> None:
        """Post-tick: log what changed since the last logged tick."""
        if not snapshot_changed(self.visitor):
            return
        now = statuses(tree.root)
        t = round(self.clock(), 4)
        for key, (name, status, feedback) in now.items():
            old = self._last.get(key, (name, Status.INVALID.name, ""))[1]
            if old != status:
                rec = {"t": t, "node": name, "id": key, "from": old, "to": status, "feedback": feedback}
                if extra:
                    rec.update(extra)
                self.stream.write(json.dumps(rec) + "\n")
                self.count += 1
        self._last = now

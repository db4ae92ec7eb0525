"""Live tree view and the status-transition log.

`TreeView` redraws the tree with node statuses whenever a status changes: in place on a
terminal (unicode where the terminal's encoding allows, ASCII otherwise), as a snapshot
per change when stdout is not a terminal. `TransitionLog` writes one JSON line per node
status change (robot time, node, old -> new, feedback) for replay.
"""
from __future__ import annotations

import json
import sys
from typing import IO, Any

import py_trees
from py_trees.common import Status


def statuses(root: py_trees.behaviour.Behaviour) -> dict[str, tuple[str, str, str]]:
    """Every node's (name, status, feedback), keyed by its unique id."""
    return {str(n.id): (n.name, n.status.name, n.feedback_message) for n in root.iterate()}


def _kind(node: py_trees.behaviour.Behaviour) -> str:
    if isinstance(node, py_trees.composites.Parallel):
        return "parallel"
    if isinstance(node, py_trees.decorators.Decorator):
        return "decorator"
    if isinstance(node, py_trees.composites.Composite):
        shape = "sequence" if isinstance(node, py_trees.composites.Sequence) else "selector"
        return f"{shape}_with_memory" if getattr(node, "memory", False) else f"{shape}_without_memory"
    return "behaviour"


def render(root: py_trees.behaviour.Behaviour, unicode: bool, collapse_depth: int = 3) -> str:
    """The tree with statuses in py_trees' notation. Composites deeper than
    `collapse_depth` that are finished or not yet started fold to one line (with their
    size), so a long plan stays readable; running and failed ones stay open."""
    symbols = py_trees.display.unicode_symbols if unicode else py_trees.display.ascii_symbols
    lines: list[str] = []

    def visit(node: py_trees.behaviour.Behaviour, depth: int) -> None:
        kids = list(node.children)
        folded = bool(kids) and depth >= collapse_depth and node.status in (Status.SUCCESS, Status.INVALID)
        extra = f" ({sum(1 for _ in node.iterate()) - 1} nodes)" if folded else ""
        feedback = f" -- {node.feedback_message}" if node.feedback_message and node.status != Status.INVALID else ""
        lines.append(f"{'    ' * depth}{symbols[_kind(node)]} {node.name}{extra} [{symbols[node.status]}]{feedback}")
        if not folded:
            for child in kids:
                visit(child, depth + 1)

    visit(root, 0)
    return "\n".join(lines)


def _terminal_unicode(stream: IO[str]) -> bool:
    encoding = (getattr(stream, "encoding", None) or "").lower()
    return "utf" in encoding


class TreeView:
    """Redraw on status change (statuses only, not feedback, so it does not flicker)."""

    def __init__(self, stream: IO[str] | None = None, unicode: bool | None = None) -> None:
        self.stream = stream or sys.stdout
        self.tty = self.stream.isatty()
        self.unicode = _terminal_unicode(self.stream) if unicode is None else unicode
        self._last: dict[str, str] = {}
        self.snapshots = 0

    def update(self, root: py_trees.behaviour.Behaviour, header: str = "") -> None:
        now = {k: v[1] for k, v in statuses(root).items()}
        if now == self._last:
            return
        self._last = now
        text = render(root, self.unicode)
        if self.tty:
            self.stream.write("\x1b[H\x1b[2J")  # home + clear: redraw in place
        self.stream.write((header + "\n" if header else "") + text + "\n")
        self.stream.flush()
        self.snapshots += 1


class TransitionLog:
    """JSON-lines log of every status transition."""

    def __init__(self, stream: IO[str]) -> None:
        self.stream = stream
        self._last: dict[str, tuple[str, str, str]] = {}
        self.count = 0

    def update(self, root: py_trees.behaviour.Behaviour, time_s: float, extra: dict[str, Any] | None = None) -> None:
        now = statuses(root)
        for key, (name, status, feedback) in now.items():
            old = self._last.get(key, (name, Status.INVALID.name, ""))[1]
            if old != status:
                rec = {"t": round(time_s, 4), "node": name, "id": key, "from": old, "to": status, "feedback": feedback}
                if extra:
                    rec.update(extra)
                self.stream.write(json.dumps(rec) + "\n")
                self.count += 1
        self._last = now

"""The live tree view, an observer of the run's tree.

`TreeView` redraws the tree with node statuses whenever a status changes: in place on a
terminal (unicode where the terminal's encoding allows, ASCII otherwise), as one snapshot
per change when the stream is not a terminal. It is a py_trees post-tick handler with a
`SnapshotVisitor` that says when something changed; `render` draws with py_trees' display
symbols and adds what a long plan needs: finished and pending blocks below a depth fold to
one line with their size, and a Skill node whose behaviour is a single step shows as one
leaf (its step's feedback), while a multi-step skill shows its steps.
"""
from __future__ import annotations

import sys
from typing import IO, Callable

import py_trees
from py_trees.common import Status

from .nodes.skill import SkillNode


def snapshot_changed(snapshot: py_trees.visitors.SnapshotVisitor) -> bool:
    """Whether the last tick changed any status on the ticked path, or the path itself."""
    return snapshot.changed or snapshot.visited.keys() != snapshot.previously_visited.keys()


def _kind(node: py_trees.behaviour.Behaviour) -> str:
    if isinstance(node, SkillNode) and _single_step(node):
        return "behaviour"
    if isinstance(node, py_trees.composites.Parallel):
        return "parallel"
    if isinstance(node, py_trees.decorators.Decorator):
        return "decorator"
    if isinstance(node, py_trees.composites.Composite):
        shape = "sequence" if isinstance(node, py_trees.composites.Sequence) else "selector"
        return f"{shape}_with_memory" if getattr(node, "memory", False) else f"{shape}_without_memory"
    return "behaviour"


def _single_step(node: SkillNode) -> bool:
    return not node.decorated.children


def render(root: py_trees.behaviour.Behaviour, unicode: bool, collapse_depth: int = 3) -> str:
    """The tree with statuses in py_trees' notation (see the module docstring for what is
    folded)."""
    symbols = py_trees.display.unicode_symbols if unicode else py_trees.display.ascii_symbols
    lines: list[str] = []

    def visit(node: py_trees.behaviour.Behaviour, depth: int) -> None:
        kids = [] if isinstance(node, SkillNode) and _single_step(node) else list(node.children)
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
    """Redraws the tree after a tick that changed a status (statuses only, not feedback,
    so it does not flicker). Attach it to a runner (`Runner.observe`)."""

    def __init__(self, stream: IO[str] | None = None, unicode: bool | None = None,
                 status_line: Callable[[], str] = lambda: "") -> None:
        self.stream = stream or sys.stdout
        self.tty = self.stream.isatty()
        self.unicode = _terminal_unicode(self.stream) if unicode is None else unicode
        self.status_line = status_line
        self.visitor = py_trees.visitors.SnapshotVisitor()
        self.snapshots = 0

    def __call__(self, tree: py_trees.trees.BehaviourTree) -> None:
        """Post-tick: redraw when the snapshot changed."""
        if not snapshot_changed(self.visitor):
            return
        header = self.status_line()
        text = render(tree.root, self.unicode)
        if self.tty:
            self.stream.write("\x1b[H\x1b[2J")  # home + clear: redraw in place
        self.stream.write((header + "\n" if header else "") + text + "\n")
        self.stream.flush()
        self.snapshots += 1

"""The py_trees tree a run ticks: py_trees' BehaviourTree, ticked without a whole-tree pass
that nothing uses.

`BehaviourTree.tick` ticks the root and then walks every node of the tree once more for
the visitors that ask for all nodes (`visitor.full`), whether or not there are any. A run's
tree holds a compiled plan (about 230 nodes for a pyramid) and is ticked a few thousand
times, each tick doing only a few physics steps of work, so that idle walk was a tenth of
the brain's time in a pyramid trial (profile, pyramid-flat seed 3). Here the walk happens
only when a full visitor is attached; everything else is py_trees' own tick, in its order.
"""
from __future__ import annotations

from typing import Callable

import py_trees


class RunTree(py_trees.trees.BehaviourTree):
    """A BehaviourTree whose tick skips the full-tree visitor pass when no visitor is full."""

    def tick(self, pre_tick_handler: Callable[[py_trees.trees.BehaviourTree], None] | None = None,
             post_tick_handler: Callable[[py_trees.trees.BehaviourTree], None] | None = None) -> None:
        """Tick once: pre-tick handlers, visitors' initialise, the root's tick (visited by
        the partial visitors), the full visitors' pass over every node when there are any,
        visitors' finalise, post-tick handlers; then count the tick."""
        if not any(v.full for v in self.visitors):
            return self._tick_partial(pre_tick_handler, post_tick_handler)
        return super().tick(pre_tick_handler, post_tick_handler)

    def _tick_partial(self, pre_tick_handler, post_tick_handler) -> None:
        if pre_tick_handler is not None:
            pre_tick_handler(self)
        for handler in self.pre_tick_handlers:
            handler(self)
        for visitor in self.visitors:
            visitor.initialise()
        visitors = list(self.visitors)
        for node in self.root.tick():
            for visitor in visitors:
                node.visit(visitor)
        for visitor in self.visitors:
            visitor.finalise()
        for handler in self.post_tick_handlers:
            handler(self)
        if post_tick_handler is not None:
            post_tick_handler(self)
        self.count += 1

"""RunTree ticks as py_trees' BehaviourTree does, minus the idle whole-tree pass."""
from __future__ import annotations

import py_trees
from py_trees.common import Status

from bt_arbrain.bt.run_tree import RunTree


class Counting(py_trees.visitors.VisitorBase):
    def __init__(self, full: bool) -> None:
        super().__init__(full=full)
        self.seen: list[str] = []

    def run(self, behaviour: py_trees.behaviour.Behaviour) -> None:
        self.seen.append(behaviour.name)


def _tree() -> tuple[py_trees.trees.BehaviourTree, RunTree]:
    def root() -> py_trees.composites.Selector:
        sel = py_trees.composites.Selector("root", memory=False)
        sel.add_children([py_trees.behaviours.Success("first"), py_trees.behaviours.Running("never ticked")])
        return sel
    return py_trees.trees.BehaviourTree(root()), RunTree(root())


def test_a_partial_visitor_sees_what_py_trees_shows_it():
    reference, ours = _tree()
    for tree in (reference, ours):
        tree.visitor = Counting(full=False)
        tree.add_visitor(tree.visitor)
        calls: list[int] = []
        tree.add_pre_tick_handler(lambda t, calls=calls: calls.append(t.count))
        tree.add_post_tick_handler(lambda t, calls=calls: calls.append(-t.count))
        tree.tick()
        tree.tick()
        tree.calls = calls
    assert ours.visitor.seen == reference.visitor.seen == ["first", "root"] * 2
    assert ours.calls == reference.calls == [0, 0, 1, -1]
    assert ours.count == reference.count == 2
    assert ours.root.status == reference.root.status == Status.SUCCESS


def test_a_full_visitor_still_visits_every_node():
    reference, ours = _tree()
    for tree in (reference, ours):
        tree.visitor = Counting(full=True)
        tree.add_visitor(tree.visitor)
        tree.tick()
    assert ours.visitor.seen == reference.visitor.seen == ["first", "never ticked", "root"]

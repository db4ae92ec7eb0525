"""Shared builders for the behaviour-tree tests: a small hand-built plan."""
from __future__ import annotations

import pytest

from bt_arbrain.types import ActionSequence, AtomicAction, Condition, GroundedGoal, GroundedTask


def one_block_plan() -> tuple[ActionSequence, GroundedTask]:
    """Pick red_block and drop it in the bowl: the paper's 7-action sequence."""
    goal = GroundedGoal("red_block_in_bowl", "red_block", "in", {"region": "bowl"}, {"pos": 0.02},
                        Condition("in_region", {"object": "red_block", "region": "bowl"}))
    task = GroundedTask("put the red block in the bowl", "pick-place", [goal])
    g = goal.id
    actions = [
        AtomicAction("move", "red_block", {"pose": [0.5, 0.1, 0.12, 0.0]}, goal=g),
        AtomicAction("descend", "red_block", {"z": 0.02}, goal=g),
        AtomicAction("close", "red_block", kappa={"width": 0.04}, goal=g),
        AtomicAction("lift", "red_block", {"z": 0.15}, goal=g),
        AtomicAction("move", "bowl", {"pose": [0.45, -0.15, 0.15, 0.0]}, goal=g),
        AtomicAction("descend", "bowl", {"z": 0.07}, goal=g),
        AtomicAction("release", "red_block", kappa={"width": 0.08}, goal=g),
    ]
    return ActionSequence(actions, cost=10.0), task


@pytest.fixture
def small_plan() -> tuple[ActionSequence, GroundedTask]:
    return one_block_plan()

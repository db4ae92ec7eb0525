"""The swept-hand collision model: shut fingers fill the space open fingers straddle.

A push, a roll or a slide lowers the hand with its fingers shut; a neighbour a centimetre
beside the grasp point is then under a finger, though an open hand would straddle it.
"""
from __future__ import annotations

import numpy as np

from bt_arbrain import skills
from bt_arbrain.catalog import BRICK
from bt_arbrain.geometry import object_pose
from bt_arbrain.hand import HandState
from bt_arbrain.selection.feasibility import Obstacles, trace
from bt_arbrain.types import AtomicAction, ObjectDescriptor


def _brick(oid: str, x: float, y: float, yaw: float = 0.0) -> ObjectDescriptor:
    return ObjectDescriptor(oid, "brick", object_pose((x, y, BRICK.size[2] / 2.0), yaw), np.asarray(BRICK.extent),
                            "flat")


def _descent(pregrasp_width: float | None) -> list:
    kappa = {"stop_on_contact": False} | ({} if pregrasp_width is None else {"pregrasp_width": pregrasp_width})
    return [AtomicAction("descend", "target", {"z": 0.022}, kappa)]


START = HandState((0.5, 0.0, 0.17, 0.0), "open", "")
#: A brick whose end lies 5 mm ahead of the grasp point along the hand's x (yaw 0), in the
#: closing plane: open fingers (3.4 cm either side of it) miss it, shut ones (9 mm deep) land on it.
BESIDE = _brick("beside", 0.5 + 0.005 + BRICK.size[0] / 2.0, 0.0)


def test_skills_say_when_the_fingers_are_shut():
    push = AtomicAction("push", "b", {"path": [[0.5, 0.0, 0.02, 0.0], [0.55, 0.0, 0.02, 0.0]]})
    assert skills.get("push").fingers_shut(START, push)
    assert skills.get("descend").fingers_shut(START, _descent(0.0)[0])
    assert not skills.get("descend").fingers_shut(START, _descent(0.064)[0])
    assert not skills.get("descend").fingers_shut(START, _descent(None)[0])
    # Closed on a held object the fingers are around it, not shut.
    holding = HandState(START.pose, "closed", "b")
    assert not skills.get("move").fingers_shut(holding, AtomicAction("move", "b", {"pose": [0.5, 0.1, 0.17, 0.0]}))
    assert skills.get("move").fingers_shut(HandState(START.pose, "closed", ""),
                                           AtomicAction("move", "", {"pose": [0.5, 0.1, 0.17, 0.0]}))


def test_a_shut_descent_beside_a_brick_hits_it_and_an_open_one_straddles_it():
    obstacles = Obstacles([BESIDE])
    shut = trace(START, _descent(0.0)).segments
    opened = trace(START, _descent(0.064)).segments
    assert all(s.shut for s in shut) and not any(s.shut for s in opened)
    assert obstacles.hits(shut) == {"beside"}
    assert obstacles.hits(opened) == frozenset()


def test_a_shut_descent_clear_of_the_fingers_hits_nothing():
    far = _brick("far", 0.5 + 0.015 + BRICK.size[0] / 2.0, 0.0)  # its end 15 mm ahead
    assert Obstacles([far]).hits(trace(START, _descent(0.0)).segments) == frozenset()

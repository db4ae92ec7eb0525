"""clean-board: a whiteboard with seeded marker strokes and an eraser beside it.

The board (catalog.BOARD, static) lies near the workspace centre with a small seeded yaw;
the eraser (catalog.ERASER) rests on the table on a seeded side of the board. Option:
strokes=N (1-8, default 3) marker strokes.
"""
from __future__ import annotations

from typing import Any

import numpy as np

from bt_arbrain.catalog import BOARD, ERASER

from .. import bodies
from ..ink import InkBoard
from ..referee import CleanBoardReferee
from ..robot import SimRobot
from ..world import SimObject, SimWorld
from . import layout
from .options import integer

BOARD_X = (0.53, 0.57)
BOARD_Y = (-0.06, 0.06)
BOARD_YAW = (-0.1, 0.1)
ERASER_FRICTION = 1.0

SPEC = {"strokes": (integer(1, 8), 3)}
SETTLE_S = 0.2


def resolve(opts: dict[str, Any]) -> dict[str, Any]:
    return opts


def build(world: SimWorld, robot: SimRobot, rng: np.random.Generator, opts: dict[str, Any]) -> CleanBoardReferee:
    cid = world.cid
    fp = layout.Footprint(float(rng.uniform(*BOARD_X)), float(rng.uniform(*BOARD_Y)), float(rng.uniform(*BOARD_YAW)),
                          BOARD.size[0], BOARD.size[1])
    board_uid, quad = bodies.board(cid, BOARD.size, bodies.COLORS["white"], (fp.x, fp.y, BOARD.size[2] / 2.0),
                                   bodies.yaw_quat(fp.yaw))
    world.add(SimObject("board", board_uid, "board", np.array(BOARD.size),
                        "white"))
    # The eraser goes on the side of the board that the seed picks, clear of it.
    side = 1.0 if rng.random() < 0.5 else -1.0
    y_range = (fp.y + 0.10, layout.WORKSPACE_Y[1]) if side > 0 else (layout.WORKSPACE_Y[0], fp.y - 0.10)
    e = layout.place(rng, ERASER.size[:2], [fp], x_range=(0.40, 0.66), y_range=y_range)
    eraser_uid = bodies.box(cid, ERASER.size, ERASER.mass, bodies.COLORS["dark"], (e.x, e.y, ERASER.size[2] / 2.0),
                            bodies.yaw_quat(e.yaw), friction=ERASER_FRICTION)
    world.add(SimObject("eraser", eraser_uid, "eraser", ERASER.extent, "dark"))
    ink = InkBoard(world, board_uid, quad, eraser_uid)
    ink.draw_strokes(rng, opts["strokes"])
    return CleanBoardReferee(world, robot, ink)

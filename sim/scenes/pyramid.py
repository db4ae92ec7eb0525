"""pyramid-flat / pyramid-irregular: six bricks and a marked 3-2-1 target area.

The target area (catalog.PYRAMID.area_size, its x along the row) lies on one side of the
workspace (seeded side, position and a small yaw); the bricks are scattered over the rest
of it. In pyramid-irregular, `irregular=N` bricks (default 2) start side-oriented (on a
long 8x3 face), vertical (on an end) or stacked flat on another brick; the scene is
settled so every brick is at rest before it is handed over.
"""
from __future__ import annotations

from typing import Any

import numpy as np

from bt_arbrain.catalog import BRICK, PYRAMID
from bt_arbrain.geometry import object_pose, rot_z

from .. import bodies
from ..referee import PyramidReferee
from ..robot import SimRobot
from ..truth import PyramidArea
from ..world import SimObject, SimWorld, quat_from_matrix
from . import layout
from .options import integer

N_BRICKS = sum(PYRAMID.levels)
BRICK_COLOR = "tan"
AREA_COLOR = "lightblue"
#: Area centre ranges (m, rad): slots stay within top-down reach.
AREA_X = (0.50, 0.56)
AREA_SIDE_Y = (0.17, 0.20)
AREA_YAW = (-0.15, 0.15)
IRREGULAR_STATES = ("side", "vertical", "stacked")

FLAT_SPEC: dict[str, Any] = {}
IRREGULAR_SPEC = {"irregular": (integer(1, N_BRICKS), 2)}
SETTLE_S = 1.0

# Orientation of each initial state relative to the brick's yaw, its centre height (m)
# and its footprint on the table (m, along the yawed x and y).
_RX90 = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]])  # brick y -> up
_RYM90 = np.array([[0.0, 0.0, -1.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]])  # brick x -> up
_L, _W, _T = BRICK.size
_STATES = {
    "flat": (np.eye(3), _T / 2.0, (_L, _W)),
    "side": (_RX90, _W / 2.0, (_L, _T)),
    "vertical": (_RYM90, _L / 2.0, (_T, _W)),
}


def resolve(opts: dict[str, Any]) -> dict[str, Any]:
    return opts


def _initial_states(rng: np.random.Generator, n_irregular: int) -> list[str]:
    """One state per brick index: n_irregular seeded irregular ones, at least one stack
    base left flat for every stacked brick."""
    states = ["flat"] * N_BRICKS
    for k in rng.choice(N_BRICKS, size=n_irregular, replace=False):
        states[int(k)] = str(rng.choice(IRREGULAR_STATES))
    while states.count("stacked") > states.count("flat"):
        states[states.index("stacked")] = "side"
    return states


def build(world: SimWorld, robot: SimRobot, rng: np.random.Generator, opts: dict[str, Any]) -> PyramidReferee:
    cid = world.cid
    side = 1.0 if rng.random() < 0.5 else -1.0
    area_fp = layout.Footprint(float(rng.uniform(*AREA_X)), side * float(rng.uniform(*AREA_SIDE_Y)),
                               float(rng.uniform(*AREA_YAW)), *PYRAMID.area_size)
    area = PyramidArea(object_pose((area_fp.x, area_fp.y, 0.0), area_fp.yaw), PYRAMID.area_size)
    bodies.marker(cid, PYRAMID.area_size, bodies.COLORS[AREA_COLOR], (area_fp.x, area_fp.y, 0.0),
                  bodies.yaw_quat(area_fp.yaw))
    taken = [area_fp]
    states = _initial_states(rng, opts.get("irregular", 0))
    poses: dict[int, np.ndarray] = {}
    bases: set[int] = set()
    # Table-standing bricks first, so each stacked one can take a placed flat base.
    for k in sorted(range(N_BRICKS), key=lambda k: states[k] == "stacked"):
        if states[k] == "stacked":
            base = next(b for b in sorted(poses) if states[b] == "flat" and b not in bases)
            bases.add(base)
            T = poses[base].copy()
            T[:3, :3] = rot_z(float(rng.uniform(-0.4, 0.4))) @ T[:3, :3]
            T[:3, 3] += (float(rng.uniform(-0.01, 0.01)), float(rng.uniform(-0.01, 0.01)), _T)
        else:
            R, z, size = _STATES[states[k]]
            f = layout.place(rng, size, taken)
            T = object_pose((f.x, f.y, z), f.yaw)
            T[:3, :3] = T[:3, :3] @ R
        poses[k] = T
    for k in range(N_BRICKS):
        T = poses[k]
        uid = bodies.box(cid, BRICK.size, BRICK.mass, bodies.COLORS[BRICK_COLOR], T[:3, 3], quat_from_matrix(T[:3, :3]),
                         anchored=True)
        world.add(SimObject(f"brick_{k}", uid, "brick", BRICK.extent, BRICK_COLOR, {"initial_state": states[k]}))
    return PyramidReferee(world, robot, area)

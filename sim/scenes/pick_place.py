"""pick-place: coloured 4 cm blocks, optional distractors and a bowl, seeded positions.

Options: blocks=N (1-6, default 3), colors=red,green,... (sets the blocks and their
number), distractors=N (0-4), bowl=x,y (bowl centre, m).
"""
from __future__ import annotations

from typing import Any

import numpy as np

from bt_arbrain.catalog import BLOCK, BOWL

from .. import bodies
from ..referee import PickPlaceReferee
from ..robot import SimRobot
from ..world import SimObject, SimWorld
from . import layout
from .options import SceneOptionError, integer, point, words

BLOCK_COLORS = ("red", "green", "blue", "yellow", "orange", "purple")
#: Distractors in the order they are added: (colour, concept, extent m).
DISTRACTORS = (("yellow", "cylinder", (0.04, 0.04, 0.05)), ("purple", "sphere", (0.04, 0.04, 0.04)),
               ("cyan", "cylinder", (0.04, 0.04, 0.05)), ("orange", "sphere", (0.04, 0.04, 0.04)))
BOWL_MASS = 0.4
DISTRACTOR_MASS = 0.05
#: The bowl stays wholly inside the workspace.
_BOWL_OUTER = BOWL.inner_radius + BOWL.wall_thickness
BOWL_X = (layout.WORKSPACE_X[0] + _BOWL_OUTER, layout.WORKSPACE_X[1] - _BOWL_OUTER)
BOWL_Y = (layout.WORKSPACE_Y[0] + _BOWL_OUTER, layout.WORKSPACE_Y[1] - _BOWL_OUTER)

SPEC = {
    "blocks": (integer(1, 6), None),
    "colors": (words(BLOCK_COLORS, 1, 6), None),
    "distractors": (integer(0, len(DISTRACTORS)), 0),
    "bowl": (point(BOWL_X, BOWL_Y), None),
}
SETTLE_S = 0.2


def resolve(opts: dict[str, Any]) -> dict[str, Any]:
    """Cross-check blocks/colors and fill in the block colours."""
    colors, n = opts["colors"], opts["blocks"]
    if colors is not None and n is not None and len(colors) != n:
        raise SceneOptionError(f"options blocks={n} and colors={','.join(colors)} disagree")
    opts["colors"] = colors if colors is not None else list(BLOCK_COLORS[: n or 3])
    opts["blocks"] = len(opts["colors"])
    return opts


def block_ids(colors: list[str]) -> list[str]:
    """"red_block", and "red_block_2", ... for repeats of a colour."""
    seen: dict[str, int] = {}
    ids = []
    for c in colors:
        seen[c] = seen.get(c, 0) + 1
        ids.append(f"{c}_block" if seen[c] == 1 else f"{c}_block_{seen[c]}")
    return ids


def build(world: SimWorld, robot: SimRobot, rng: np.random.Generator, opts: dict[str, Any]) -> PickPlaceReferee:
    """Bowl first (it needs the most room), then blocks, then distractors."""
    cid = world.cid
    taken: list[layout.Footprint] = []
    d = 2.0 * _BOWL_OUTER
    if opts["bowl"] is not None:
        taken.append(layout.Footprint(opts["bowl"][0], opts["bowl"][1], 0.0, d, d))
    else:
        layout.place(rng, (d, d), taken, BOWL_X, BOWL_Y, yaw_range=(0.0, 0.0))
    bowl = taken[0]
    uid = bodies.bowl(cid, BOWL, BOWL_MASS, bodies.COLORS["white"], (bowl.x, bowl.y, BOWL.wall_height / 2.0))
    world.add(SimObject("bowl", uid, "bowl", np.array([d, d, BOWL.wall_height]), "white"))
    for obj_id, color in zip(block_ids(opts["colors"]), opts["colors"]):
        f = layout.place(rng, BLOCK.size[:2], taken)
        uid = bodies.box(cid, BLOCK.size, BLOCK.mass, bodies.COLORS[color], (f.x, f.y, BLOCK.size[2] / 2.0),
                         bodies.yaw_quat(f.yaw))
        world.add(SimObject(obj_id, uid, "block", BLOCK.extent, color))
    for color, concept, extent in DISTRACTORS[: opts["distractors"]]:
        f = layout.place(rng, extent[:2], taken)
        pos = (f.x, f.y, extent[2] / 2.0)
        if concept == "cylinder":
            uid = bodies.cylinder(cid, extent[0] / 2.0, extent[2], DISTRACTOR_MASS, bodies.COLORS[color], pos)
        else:
            uid = bodies.sphere(cid, extent[0] / 2.0, DISTRACTOR_MASS, bodies.COLORS[color], pos)
        world.add(SimObject(f"{color}_{concept}", uid, concept, np.array(extent), color))
    return PickPlaceReferee(world, robot)


"""The scene registry and `make_scene` (docs/contracts.md, "Simulator").

Options common to every scene:
sticky_grasp=0|1, camera=WxH, renderer=tiny|opengl, depth_noise=SIGMA_M,
color_noise=SIGMA (0-255), actuation_noise=SIGMA_RAD, control_substeps=N (physics steps per
control period: 1 = 240 Hz control, 2 = 120 Hz).
"""
from __future__ import annotations

from dataclasses import dataclass
from types import ModuleType
from typing import Any, Mapping

import numpy as np

from ..camera import DEFAULT_HEIGHT, DEFAULT_WIDTH, RENDERERS, SimCamera
from ..faults import Faults
from ..robot import CONTROL_SUBSTEPS, SimRobot
from ..scene import Scene
from ..world import SimWorld
from . import clean_board, pick_place, pyramid, tabletop
from .options import SceneOptionError, boolean, choice, integer, parse_options, real, resolution

COMMON_SPEC = {
    "sticky_grasp": (boolean, False),
    "camera": (resolution, (DEFAULT_WIDTH, DEFAULT_HEIGHT)),
    "renderer": (choice(*RENDERERS), "tiny"),
    "depth_noise": (real(0.0, 0.05), 0.0),
    "color_noise": (real(0.0, 64.0), 0.0),
    "actuation_noise": (real(0.0, 0.05), 0.0),
    "control_substeps": (integer(1, 4), CONTROL_SUBSTEPS),
}


@dataclass(frozen=True)
class SceneKind:
    """A scene name's task family, its builder module and its own options."""

    family: str
    module: ModuleType
    spec: Mapping[str, Any]


SCENES: dict[str, SceneKind] = {
    "pick-place": SceneKind("pick-place", pick_place, pick_place.SPEC),
    "pyramid-flat": SceneKind("pyramid", pyramid, pyramid.FLAT_SPEC),
    "pyramid-irregular": SceneKind("pyramid", pyramid, pyramid.IRREGULAR_SPEC),
    "clean-board": SceneKind("clean-board", clean_board, clean_board.SPEC),
    "tabletop": SceneKind("tabletop", tabletop, tabletop.SPEC),
}


def scene_options(name: str, options: Mapping[str, str] | None = None) -> dict[str, Any]:
    """Validate and type a scene's options (raises SceneOptionError); builds nothing."""
    if name not in SCENES:
        raise SceneOptionError(f"unknown scene {name!r} (known: {', '.join(SCENES)})")
    kind = SCENES[name]
    return kind.module.resolve(parse_options(name, options, {**COMMON_SPEC, **kind.spec}))


def make_scene(name: str, seed: int = 0, options: Mapping[str, str] | None = None, gui: bool = False) -> Scene:
    """Build a seeded scene: same name, seed and options give the same world bit for bit.

    Options are strings as given on the command line; bad ones raise SceneOptionError
    before any world exists. The scene is settled (objects at rest) and its clock reset
    to 0 before it is returned, with the arm at home (out of the camera's view); the
    referee records that world as the trial's start.
    """
    opts = scene_options(name, options)
    kind = SCENES[name]
    layout_rng, camera_rng, robot_rng = (np.random.default_rng(s) for s in np.random.SeedSequence(seed).spawn(3))
    world = SimWorld(gui=gui)
    try:
        robot = SimRobot(world, sticky_grasp=opts["sticky_grasp"], rng=robot_rng,
                         control_substeps=opts["control_substeps"])
        robot.actuation_noise = opts["actuation_noise"]
        camera = SimCamera(world, *opts["camera"], renderer=opts["renderer"], rng=camera_rng)
        camera.set_noise(opts["depth_noise"], opts["color_noise"])
        referee = kind.module.build(world, robot, layout_rng, opts)
        world.settle(kind.module.SETTLE_S)
        world.reset_clock()
        referee.mark_start()  # what "outside the command ... ended in a bowl" compares with
        faults = Faults(world, robot, camera)
    except BaseException:
        world.close()
        raise
    return Scene(name, kind.family, seed, world, robot, camera, referee, faults, opts)

"""The pybullet world of bt_arbrain: Panda on a table, overhead RGB-D camera, seeded
scenes of the three task families, fault hooks and the referee (docs/sim.md).

The brain never imports this package.
"""
from .camera import SimCamera
from .referee import CleanBoardReferee, PickPlaceReferee, PyramidReferee, Referee
from .robot import HOME_Q, SimRobot
from .scene import Scene
from .scenes import SCENES, make_scene, scene_options
from .scenes.options import SceneOptionError
from .scripted import hold, ik, move_hand
from .world import DT, SimWorld

__all__ = [
    "DT", "HOME_Q", "SCENES", "CleanBoardReferee", "PickPlaceReferee", "PyramidReferee", "Referee", "Scene",
    "SceneOptionError", "SimCamera", "SimRobot", "SimWorld", "hold", "ik", "make_scene", "move_hand",
    "scene_options",
]

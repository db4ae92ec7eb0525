"""The pybullet world of bt_arbrain: Panda on a table, overhead RGB-D camera, seeded
scenes of the three task families and the tabletop, fault hooks, the referees (the
family ones and the goal-language one) and the family command sets (docs/sim.md).

The brain never imports this package.
"""
from ._quiet import quiet_import_pybullet

quiet_import_pybullet()  # before any submodule imports it: its banner would break one-line errors

from .camera import SimCamera  # noqa: E402
from .goal_referee import GoalReferee, default_goals, goal_referee  # noqa: E402
from .referee import CleanBoardReferee, PickPlaceReferee, PyramidReferee, Referee  # noqa: E402
from .robot import HOME_Q, SimRobot  # noqa: E402
from .scene import Scene  # noqa: E402
from .scenes import SCENES, make_scene, scene_options  # noqa: E402
from .scenes.options import SceneOptionError  # noqa: E402
from .scripted import hold, ik, move_hand  # noqa: E402
from .spectator import Spectator, SpectatorView  # noqa: E402
from .tasks import TabletopTrial, tabletop_trial, tabletop_trials  # noqa: E402
from .world import DT, SimWorld  # noqa: E402

__all__ = [
    "DT", "HOME_Q", "SCENES", "CleanBoardReferee", "GoalReferee", "PickPlaceReferee", "PyramidReferee", "Referee",
    "Scene", "SceneOptionError", "SimCamera", "SimRobot", "SimWorld", "Spectator", "SpectatorView", "TabletopTrial",
    "default_goals",
    "goal_referee", "hold", "ik", "make_scene", "move_hand", "scene_options", "tabletop_trial", "tabletop_trials",
]

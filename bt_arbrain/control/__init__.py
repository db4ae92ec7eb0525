"""The brain's motion controller: kinematics, differential-IK QP, trajectories, contact mode.

No simulator imports here: kinematics come from the URDF that `Robot.urdf_path()` names.
"""
from .errors import ControlError
from .kinematics import PandaKinematics, pose_error
from .limits import JointLimits
from .qp_controller import CartesianQPController, QPGains

__all__ = ["CartesianQPController", "ControlError", "JointLimits", "PandaKinematics", "QPGains", "pose_error"]

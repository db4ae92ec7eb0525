"""The brain's motion controller: kinematics, differential-IK QP, trajectories, contact mode.

No simulator imports here: kinematics come from the URDF that `Robot.urdf_path()` names.
"""
from .contact import ContactController, ContactParams
from .errors import ControlError
from .executor import MotionExecutor, MotionResult, Tolerances, execute
from .kinematics import PandaKinematics, pose_error
from .limits import JointLimits
from .qp_controller import CartesianQPController, QPGains
from .trajectory import LinearTrajectory, PathTrajectory

__all__ = [
    "CartesianQPController",
    "ContactController",
    "ContactParams",
    "ControlError",
    "JointLimits",
    "LinearTrajectory",
    "MotionExecutor",
    "MotionResult",
    "PandaKinematics",
    "PathTrajectory",
    "QPGains",
    "Tolerances",
    "execute",
    "pose_error",
]

"""The Franka Research 3 as the hardware layer needs it: its kinematic model (a URDF in this
package) and the bounds a streamed joint command must keep.

Sources: Franka's "Robot and interface specifications" (FR3): position and velocity limits
(in `control.limits`), joint acceleration 10 rad/s^2 and jerk 5000 rad/s^3. Joint 2 is held
to the Panda's 7.5 rad/s^2 and 3750 rad/s^3, the smallest either arm publishes, so a
stream that holds here holds on both.
"""
from __future__ import annotations

from importlib import resources

import numpy as np

from ..control.limits import FR3_LOWER, FR3_UPPER, FR3_VELOCITY
from .shaping import StreamBounds

#: Joint names of the FR3 URDF, in command order.
JOINT_NAMES = tuple(f"fr3_joint{i}" for i in range(1, 8))
#: The grasp frame (between the fingertips of the Franka Hand, 0.1034 m beyond the flange).
EE_FRAME = "fr3_hand_tcp"
#: libfranka's control period (s): the arm expects a command every millisecond.
PERIOD = 1e-3
FR3_ACCELERATION = np.array([10.0, 7.5, 10.0, 10.0, 10.0, 10.0, 10.0])
FR3_JERK = np.array([5000.0, 3750.0, 5000.0, 5000.0, 5000.0, 5000.0, 5000.0])
#: Keep streamed positions this far (rad) inside the position limits: the arm's own
#: reflex fires at the limit itself.
POSITION_MARGIN = 0.01


def urdf_path() -> str:
    """Path of the FR3 + Franka Hand kinematics URDF shipped with the package."""
    return str(resources.files("bt_arbrain.hardware").joinpath("fr3.urdf"))


def stream_bounds(fraction: float = 0.5) -> StreamBounds:
    """The FR3's streamed-command bounds, velocity/acceleration/jerk scaled by `fraction`
    (a first run on a new set-up should use less than the default half)."""
    full = StreamBounds(FR3_LOWER + POSITION_MARGIN, FR3_UPPER - POSITION_MARGIN, FR3_VELOCITY.copy(),
                        FR3_ACCELERATION.copy(), FR3_JERK.copy())
    return full.scaled(fraction)

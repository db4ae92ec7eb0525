"""Frames that show the world as it is now, not as it was.

A real camera delivers each frame some tens of milliseconds after its exposure, and a
stream may hand over the previous frame again when one is dropped. A frame that shows
the moment before the arm came to rest, or a released object before it landed, would
be believed as the present. `fresh_frame` asks for a frame, and while the one it gets
was taken before the moment of asking, holds the arm still for as long as the frame's
age says and asks again.
"""
from __future__ import annotations

import math

import numpy as np

from ..robot import Camera, Robot
from ..types import RGBD
from .errors import PerceptionError

#: Stamps this close (s) to the moment of asking count as taken then (clock rounding).
STAMP_SLACK = 1e-6
#: Captures before giving up on a camera that only returns old frames.
MAX_TRIES = 6


def fresh_frame(camera: Camera, robot: Robot, q_hold: np.ndarray, tries: int = MAX_TRIES) -> RGBD:
    """A frame whose stamp (s, robot clock) is not before now; meanwhile the arm holds at
    `q_hold` (rad). Raises PerceptionError naming the age when none comes in `tries`."""
    asked = robot.time()
    frame = camera.capture()
    for _ in range(tries - 1):
        age = asked - frame.stamp
        if age <= STAMP_SLACK:
            return frame
        # Wait one frame age (at least one control period): a frame taken now arrives then.
        for _ in range(max(1, math.ceil(age / robot.control_period))):
            robot.command(q_hold)
        frame = camera.capture()
    age = asked - frame.stamp
    if age > STAMP_SLACK:
        raise PerceptionError(f"the camera's frames stay {age * 1e3:.0f} ms older than the moment of asking")
    return frame

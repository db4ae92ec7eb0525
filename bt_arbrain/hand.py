"""The planner's model of the hand between actions, and how it is read off a scene.

Skills predict it (`Skill.predict`), composition chains it through candidate sequences,
selection costs from it, and the run-level guards compare it with what the gripper
measures. Poses are [x, y, z, yaw] of the grasp frame in the base frame (m, rad).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Sequence

import numpy as np

from .catalog import GRIPPER_MAX_WIDTH
from .geometry import yaw_of
from .types import SceneState

Pose = tuple[float, float, float, float]

#: Sample points of the Panda hand in the grasp frame's yaw-aligned axes (x along yaw, y
#: the closing axis, z up; m), from its URDF collision shapes: the fingers at every opening
#: from shut to the 64 mm pre-grasp, and the palm's underside (3.5 cm above the grasp
#: frame, 7.2 x 21 cm), sampled finer than the smallest object (3 cm). A tall neighbour
#: under the palm blocks a grasp as surely as one under a finger.
_FINGER_Y = (-0.049, -0.034, 0.034, 0.049)
_PALM_X, _PALM_Y, _PALM_Z = (-0.036, -0.012, 0.012, 0.036), tuple(np.linspace(-0.105, 0.105, 11)), 0.035
HAND_POINTS = np.array(
    [(0.0, y, z) for y in _FINGER_Y for z in (-0.008, 0.02)] + [(x, y, _PALM_Z) for x in _PALM_X for y in _PALM_Y]
)
#: The shut fingers in the same axes, from the finger collision mesh (finger.obj: 9 mm
#: either side along x, 14 mm either side of the closing plane at the tips and 20 mm a few
#: centimetres up): shut, they fill the space the open fingers straddle. A push, a roll or
#: a slide lowers them so, and a shut finger beside a neighbour a centimetre off the grasp
#: point lands on it (pyramid-irregular under actuation noise: a slide's descent onto the
#: pyramid, 51 N). SHUT_HAND_POINTS adds them to HAND_POINTS (the palm is the same).
_SHUT_X = (-0.009, 0.009)
SHUT_FINGER_POINTS = np.array(
    [(x, y, -0.008) for x in _SHUT_X for y in (-0.014, 0.0, 0.014)]
    + [(x, y, 0.02) for x in _SHUT_X for y in (-0.02, 0.0, 0.02)]
)
SHUT_HAND_POINTS = np.vstack([HAND_POINTS, SHUT_FINGER_POINTS])
#: Assumed hand pose (m, rad) when a scene carries no robot state (hand-built test scenes).
HOME_POSE: Pose = (0.4, 0.0, 0.35, 0.0)


@dataclass(frozen=True)
class HandState:
    """pose: [x, y, z, yaw] of the grasp frame (m, rad, base frame); gripper: "open" or
    "closed"; holding: id of the held object or ""."""

    pose: Pose
    gripper: str = "open"
    holding: str = ""

    def moved_to(self, pose: Sequence[float]) -> "HandState":
        """The same hand at another pose."""
        # Direct construction: planners call this ~10^4 times per plan, replace() is 5x slower.
        return HandState(tuple(float(v) for v in pose), self.gripper, self.holding)  # type: ignore[arg-type]


def hand_state_of(scene: SceneState) -> HandState:
    """The hand now: pose from proprioception, holding what the scene marks "held" (the
    gripper closed on it); a scene without robot state has the hand at HOME_POSE, open."""
    if scene.robot is None:
        pose, width = HOME_POSE, GRIPPER_MAX_WIDTH
    else:
        T = np.asarray(scene.robot.ee_pose)
        pose = (float(T[0, 3]), float(T[1, 3]), float(T[2, 3]), yaw_of(T))
        width = scene.robot.gripper_width
    held = next((o.id for o in scene.objects.values() if o.state == "held"), "")
    gripper = "closed" if held or width < GRIPPER_MAX_WIDTH - 0.01 else "open"
    return HandState(pose, gripper, held)


def as_pose(value: Any) -> Pose:
    """[x, y, z, yaw] as a tuple of floats."""
    x, y, z, yaw = value
    return (float(x), float(y), float(z), float(yaw))

"""Pure helpers shared by the skill tests (no simulator)."""
from __future__ import annotations

import numpy as np

from bt_arbrain.geometry import pose_from_xyzyaw
from bt_arbrain.hand import HandState
from bt_arbrain.types import AtomicAction, ObjectDescriptor, RobotState, SceneState
from bt_arbrain.verification import ConditionContext

HOME = HandState((0.45, 0.0, 0.30, 0.0))


def act(kind: str, target: str = "", verify=None, **groups) -> AtomicAction:
    """AtomicAction with xi / kappa given as keyword dicts."""
    return AtomicAction(kind, target, xi=groups.get("xi", {}), kappa=groups.get("kappa", {}), verify=verify or [])


def robot_state(pose=(0.45, 0.0, 0.30, 0.0), width: float = 0.08, fz: float = 0.0) -> RobotState:
    return RobotState(q=np.zeros(7), gripper_width=width, ee_pose=pose_from_xyzyaw(pose), force=np.array([0, 0, fz]))


def ctx_of(scene: SceneState | None = None, outcome=None, **robot) -> ConditionContext:
    return ConditionContext(robot=robot_state(**robot), scene=scene, outcome=outcome or {})


def scene_with(obj_id: str, position, state: str = "on_table", R=None, regions=None) -> SceneState:
    pose = np.eye(4)
    pose[:3, 3] = position
    if R is not None:
        pose[:3, :3] = R
    obj = ObjectDescriptor(obj_id, "block", pose, np.array([0.04, 0.04, 0.04]), state=state)
    return SceneState(objects={obj_id: obj}, regions=regions or {})


HOVER = 0.12  # m: grasp-frame height above an object before descending


def grasp_yaw(T_obj: np.ndarray) -> float:
    """Top-down hand yaw closing the fingers across the object's y axis, chosen among the
    equivalent ones to keep the wrist joint mid-range."""
    from bt_arbrain.control.kinematics import wrist_friendly_yaw
    from bt_arbrain.geometry import yaw_of

    return wrist_friendly_yaw(yaw_of(T_obj), T_obj[0, 3], T_obj[1, 3])


def pick(obj_id: str, T_obj: np.ndarray, width: float, lift_z: float = 0.15) -> list[AtomicAction]:
    """MoveAbove -> Descend -> Close -> Lift for an object lying on its face."""
    x, y, z = T_obj[:3, 3]
    yaw = grasp_yaw(T_obj)
    return [
        act("move", obj_id, xi={"pose": [x, y, z + HOVER, yaw]}),
        act("descend", obj_id, xi={"z": float(z)}),
        act("close", obj_id, kappa={"width": width}),
        act("lift", obj_id, xi={"z": lift_z}, kappa={"width": width}),
    ]

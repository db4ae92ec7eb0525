"""Forward kinematics, Jacobian and a fast bounded IK for the Panda arm (pinocchio).

Frames: every pose is the grasp frame in the robot base frame (4x4, metres). Jacobians and
pose errors are LOCAL_WORLD_ALIGNED: the twist of the grasp frame's origin with linear and
angular parts expressed in base-frame axes, which pairs with the error
[p* - p; log3(R* R^T)] (MEASURED.md).
"""
from __future__ import annotations

import math
from typing import TYPE_CHECKING, Sequence

import numpy as np
import pinocchio as pin

from bt_arbrain.geometry import wrap_angle, yaw_of

from .limits import FER_READY, JointLimits

if TYPE_CHECKING:
    from bt_arbrain.robot import Robot

ARM_JOINTS = tuple(f"panda_joint{i}" for i in range(1, 8))
_LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED


def pose_error(T_target: np.ndarray, T: np.ndarray) -> np.ndarray:
    """6-vector [p* - p; log3(R* R^T)] (m, rad), base-frame axes."""
    e = np.empty(6)
    e[:3] = T_target[:3, 3] - T[:3, 3]
    e[3:] = pin.log3(T_target[:3, :3] @ T[:3, :3].T)
    return e


#: |q7| (rad) a planned top-down hand pose may need; the real FER's joint 7 stops at +-2.90.
WRIST_MAX = 2.5


def wrist_angle(x: float, y: float, yaw: float) -> float:
    """Joint 7 (rad) a top-down hand at (x, y) with this yaw needs, approximately:
    q7 = pi/4 + azimuth - yaw (see wrist_friendly_yaw)."""
    return math.pi / 4 + math.atan2(y, x) - yaw


def wrist_friendly_yaw(yaw: float, x: float, y: float, period: float = math.pi) -> float:
    """Of the yaws yaw + k * period (equivalent for a symmetric grasp), the one that keeps
    joint 7 nearest the middle of its range for a top-down hand at (x, y).

    Joint 7 spans only ~5.8 rad and, pointing down, yaw = q1 - (q7 - pi/4) with q1 about
    the target's azimuth, so a yaw far from the azimuth drives joint 7 into its limit.
    """
    azimuth = math.atan2(y, x)
    # q7 = pi/4 + azimuth - yaw, and the middle of q7's range is 0: aim for yaw = azimuth + pi/4.
    k = round((azimuth + math.pi / 4 - yaw) / period)
    return yaw + k * period


class PandaKinematics:
    """Pinocchio model of the 7 arm joints (fingers locked) with FK, Jacobian and IK.

    q vectors are (7,) in the order `arm_joints`, which must follow the URDF's joint order.
    `limits` defaults to the real FER limits with a 0.02 rad margin (`JointLimits.fer()`).
    """

    def __init__(
        self,
        urdf_path: str,
        ee_frame: str = "panda_grasptarget_hand",
        arm_joints: Sequence[str] = ARM_JOINTS,
        limits: JointLimits | None = None,
    ) -> None:
        full = pin.buildModelFromUrdf(urdf_path)
        keep = set(arm_joints)
        locked = [j for j in range(1, full.njoints) if full.names[j] not in keep]
        # Locked joints (the fingers) sit at their neutral value; they do not move the grasp frame.
        self.model = pin.buildReducedModel(full, locked, pin.neutral(full))
        names = tuple(self.model.names[1:])
        if names != tuple(arm_joints) or self.model.nq != len(arm_joints):
            raise ValueError(f"arm joints {tuple(arm_joints)} do not match the URDF's order {names}")
        if not self.model.existFrame(ee_frame):
            raise ValueError(f"no frame {ee_frame!r} in {urdf_path}")
        self.data = self.model.createData()
        self.frame_id = self.model.getFrameId(ee_frame)
        self.ee_frame = ee_frame
        self.joint_names = names
        self.limits = limits if limits is not None else JointLimits.fer()
        self.nominal = np.clip(FER_READY, self.limits.lower, self.limits.upper)

    @classmethod
    def for_robot(cls, robot: "Robot") -> "PandaKinematics":
        """The model of `robot`'s arm: its URDF, grasp frame, joint order and datasheet limits."""
        return cls(robot.urdf_path(), ee_frame=robot.ee_frame, arm_joints=robot.joint_names,
                   limits=JointLimits.of(robot.arm_model))

    @property
    def nq(self) -> int:
        return self.model.nq

    def fk(self, q: np.ndarray) -> np.ndarray:
        """Grasp-frame pose (4x4, base frame) at joint positions q (rad)."""
        pin.framesForwardKinematics(self.model, self.data, q)
        return self.data.oMf[self.frame_id].homogeneous

    def jacobian(self, q: np.ndarray) -> np.ndarray:
        """6x7 LOCAL_WORLD_ALIGNED Jacobian of the grasp frame (rows: v (m/s), w (rad/s))."""
        return self.fk_jacobian(q)[1]

    def fk_jacobian(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Pose and Jacobian from one kinematics pass (what a control step needs)."""
        # computeJointJacobians runs the forward kinematics; the frame placement must be
        # refreshed before the frame Jacobian is read, or it is built from a stale pose.
        pin.computeJointJacobians(self.model, self.data, q)
        pin.updateFramePlacement(self.model, self.data, self.frame_id)
        J = pin.getFrameJacobian(self.model, self.data, self.frame_id, _LWA)
        return self.data.oMf[self.frame_id].homogeneous, J

    def ik(
        self,
        T_target: np.ndarray,
        q0: np.ndarray | None = None,
        tol_pos: float = 1e-3,
        tol_rot: float = 1e-2,
        max_iter: int = 100,
    ) -> np.ndarray | None:
        """Joint positions within the controller's limits that reach T_target, or None.

        Damped least squares, clamped to the limits every iteration, from q0 (default the
        nominal posture) and, if that fails, once more from the nominal posture with the
        shoulder turned towards the target and the wrist turned to its yaw. Tolerances:
        position (m) and rotation angle (rad). Typically well under 1 ms, a few ms at most.
        """
        starts = [self.nominal if q0 is None else np.asarray(q0, dtype=float), self.seed(T_target)]
        for q_start in starts:
            q = self._dls(T_target, q_start, tol_pos, tol_rot, max_iter)
            if q is not None:
                return q
        return None

    def ik_local(self, T_target: np.ndarray, q0: np.ndarray, tol_pos: float = 1e-3, tol_rot: float = 1e-2,
                 max_iter: int = 100) -> np.ndarray | None:
        """The solution `ik` converges to from q0 alone (no restart from the nominal
        posture), or None: the posture a motion from q0 ends in, turning the short way."""
        return self._dls(T_target, np.asarray(q0, dtype=float), tol_pos, tol_rot, max_iter)

    def seed(self, T_target: np.ndarray) -> np.ndarray:
        """Nominal posture turned towards a (top-down) target: joint 1 to its azimuth, joint 7
        to its yaw (for the Panda's hand pointing down, yaw = q1 - (q7 - pi/4))."""
        q = self.nominal.copy()
        q[0] = np.arctan2(T_target[1, 3], T_target[0, 3])
        q[6] = wrap_angle(self.nominal[6] + q[0] - yaw_of(T_target))
        return np.clip(q, self.limits.lower, self.limits.upper)

    def _dls(
        self, T_target: np.ndarray, q0: np.ndarray, tol_pos: float, tol_rot: float, max_iter: int
    ) -> np.ndarray | None:
        lo, hi = self.limits.lower, self.limits.upper
        q = np.clip(q0, lo, hi)
        damping2 = 1e-4  # (0.01)^2: keeps steps finite near singularities, barely slows convergence
        for _ in range(max_iter):
            T, J = self.fk_jacobian(q)
            e = pose_error(T_target, T)
            if np.linalg.norm(e[:3]) <= tol_pos and np.linalg.norm(e[3:]) <= tol_rot:
                return q
            dq = J.T @ np.linalg.solve(J @ J.T + damping2 * np.eye(6), e)
            # Long steps far from the target overshoot the linearisation; cap at 0.5 rad.
            scale = min(1.0, 0.5 / max(np.max(np.abs(dq)), 1e-12))
            q = np.clip(q + scale * dq, lo, hi)
        return None

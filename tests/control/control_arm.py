"""A minimal pybullet Panda behind the Robot protocol, for the controller's own tests.

Same physics settings as the project's SimRobot (fixed base at the origin, 240 Hz, the
Franka's rated joint torques, position gain 0.6): the controller is tested against the
plant it will drive, without depending on the scene builder.
"""
from __future__ import annotations

import os

import numpy as np
import pybullet as p
import pybullet_data

URDF = os.path.join(pybullet_data.getDataPath(), "franka_panda", "panda.urdf")
ARM = tuple(range(7))
HAND_LINKS = (8, 9, 10)
FORCES = (87.0, 87.0, 87.0, 87.0, 12.0, 12.0, 12.0)


class PybulletArm:
    joint_names = tuple(f"panda_joint{i}" for i in range(1, 8))
    ee_frame = "panda_grasptarget_hand"
    control_period = 1.0 / 240.0

    def __init__(self, q0: np.ndarray) -> None:
        self.cid = p.connect(p.DIRECT)
        p.setGravity(0, 0, -9.81, physicsClientId=self.cid)
        p.setTimeStep(self.control_period, physicsClientId=self.cid)
        self.uid = p.loadURDF(URDF, [0, 0, 0], useFixedBase=True, flags=p.URDF_USE_INERTIA_FROM_FILE,
                              physicsClientId=self.cid)
        self._t = 0.0
        self.reset(q0)

    def reset(self, q: np.ndarray) -> None:
        for j, v in zip(ARM, q):
            p.resetJointState(self.uid, j, float(v), 0.0, physicsClientId=self.cid)
        for j in (9, 10):
            p.resetJointState(self.uid, j, 0.0, 0.0, physicsClientId=self.cid)
            p.setJointMotorControl2(self.uid, j, p.POSITION_CONTROL, targetPosition=0.0, force=20,
                                    physicsClientId=self.cid)

    def add_box(self, center, half_extents) -> int:
        shape = p.createCollisionShape(p.GEOM_BOX, halfExtents=half_extents, physicsClientId=self.cid)
        return p.createMultiBody(0, shape, basePosition=center, physicsClientId=self.cid)

    def close(self) -> None:
        p.disconnect(self.cid)

    # -- Robot protocol -------------------------------------------------------------------
    def urdf_path(self) -> str:
        return URDF

    def joint_positions(self) -> np.ndarray:
        return np.array([s[0] for s in p.getJointStates(self.uid, ARM, physicsClientId=self.cid)])

    def joint_velocities(self) -> np.ndarray:
        return np.array([s[1] for s in p.getJointStates(self.uid, ARM, physicsClientId=self.cid)])

    def command(self, q_target: np.ndarray) -> None:
        p.setJointMotorControlArray(self.uid, ARM, p.POSITION_CONTROL, targetPositions=list(q_target),
                                    forces=FORCES, positionGains=[0.6] * 7, velocityGains=[1.0] * 7,
                                    physicsClientId=self.cid)
        p.stepSimulation(physicsClientId=self.cid)
        self._t += self.control_period

    def gripper_open(self, width: float = 0.08, speed: float = 0.1) -> None:
        raise NotImplementedError

    def gripper_grasp(self, width: float = 0.0, force: float = 40.0) -> None:
        raise NotImplementedError

    def gripper_width(self) -> float:
        return 0.0

    def contact_force(self) -> np.ndarray:
        """Sum of contact forces other bodies exert on the hand and fingers (N, base frame)."""
        f = np.zeros(3)
        for c in p.getContactPoints(bodyA=self.uid, physicsClientId=self.cid):
            if c[3] in HAND_LINKS and c[2] != self.uid:
                f += c[9] * np.asarray(c[7])  # normal on B points from B to A
        return f

    def time(self) -> float:
        return self._t

    # -- ground truth for the tests --------------------------------------------------------
    def link_pose(self, q: np.ndarray, link: int = 11) -> np.ndarray:
        """URDF frame of `link` at q (resets the joints)."""
        self.reset(q)
        s = p.getLinkState(self.uid, link, computeForwardKinematics=True, physicsClientId=self.cid)
        T = np.eye(4)
        T[:3, :3] = np.array(p.getMatrixFromQuaternion(s[5])).reshape(3, 3)
        T[:3, 3] = s[4]
        return T

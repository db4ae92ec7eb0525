"""SimRobot: the Franka Panda of pybullet_data behind the `bt_arbrain.robot.Robot` protocol.

Base frame = world frame (fixed base at the origin, table top z = 0). One `command` call is
one control period of `control_substeps` 240 Hz physics steps (default 1), the target
ramped linearly across them as a real arm's joint interpolator ramps a slower external
command. The gripper grasps physically by friction (finger lateral
friction 1.5, a gear constraint keeps the fingers symmetric, force-limited position
control); an optional `sticky_grasp` adds a fixed constraint once both fingers touch an
object, for experiments that want to take grasp physics out of the picture.
"""
from __future__ import annotations

import os
from typing import Any, Callable

import numpy as np
import pybullet as p
import pybullet_data

from bt_arbrain.catalog import GRIPPER_MAX_WIDTH

from .world import DT, SimWorld, matrix_from_pose

URDF = os.path.join(pybullet_data.getDataPath(), "franka_panda", "panda.urdf")
ARM_JOINTS = tuple(range(7))
FINGERS = (9, 10)
HAND_LINK = 8
GRASP_LINK = 11
#: Links whose contacts the wrist "sensor" feels: hand and both fingers.
HAND_LINKS = (HAND_LINK, *FINGERS)
#: |z| of a contact normal above which a finger contact is a press, not a pinch.
PINCH_MAX_NORMAL_Z = 0.7
#: Franka's "ready" configuration (rad): the grasp frame points down at (0.307, 0, 0.485) m
#: with yaw 0. It is also the observe pose: out of the overhead camera's view.
HOME_Q = np.array([0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785])
#: Per-joint motor force limits (N m), the Franka's rated torques.
ARM_FORCES = (87.0, 87.0, 87.0, 87.0, 12.0, 12.0, 12.0)
#: Position-loop gain of pybullet's motor (dimensionless, 1 = reach the target in one
#: step if the force allows). High because the brain streams a new target every step.
POSITION_GAIN = 0.6
VELOCITY_GAIN = 1.0
_POSITION_GAINS, _VELOCITY_GAINS = (POSITION_GAIN,) * 7, (VELOCITY_GAIN,) * 7
FINGER_FRICTION = 1.5
#: Force (N per finger) used to drive the fingers open; closing uses the grasp force.
OPEN_FORCE = 20.0
#: Physics steps per control period by default: the brain controls at 240 Hz, as every
#: figure in docs/ was measured. The scene option `control_substeps=2` makes it 120 Hz,
#: for throughput (docs/evaluation.md, "The brain's share of a trial").
CONTROL_SUBSTEPS = 1


class SimRobot:
    """The simulated Panda. Units: rad, m, s, N; frames: base frame."""

    joint_names: tuple[str, ...] = tuple(f"panda_joint{i}" for i in range(1, 8))
    ee_frame: str = "panda_grasptarget_hand"
    arm_model: str = "fer"

    def __init__(self, world: SimWorld, q0: np.ndarray = HOME_Q, sticky_grasp: bool = False,
                 rng: np.random.Generator | None = None, control_substeps: int = CONTROL_SUBSTEPS) -> None:
        if control_substeps < 1:
            raise ValueError(f"control_substeps must be at least 1, got {control_substeps}")
        self.world = world
        self.cid = world.cid
        self.control_substeps = int(control_substeps)
        #: Seconds between the brain's commands (the `Robot` protocol's control period).
        self.control_period = DT * self.control_substeps
        # Inertias come from the collision shapes, not the URDF: the URDF gives the massless
        # grasp-target link an inertia of 0.1 kg m^2, which makes the wrist ring for seconds.
        self.uid = p.loadURDF(URDF, [0.0, 0.0, 0.0], useFixedBase=True, physicsClientId=self.cid)
        world.robot_uid = self.uid
        #: True when grasps are made kinematic (reports must say so).
        self.sticky_grasp = bool(sticky_grasp)
        #: Standard deviation (rad) of the Gaussian joint error added to every command.
        self.actuation_noise = 0.0
        #: Its correlation time (s): 0 draws it afresh every step (white); > 0 makes it a
        #: smooth random wander of the same stationary deviation, the slowly varying servo
        #: error of a real arm (see `_next_noise`).
        self.actuation_noise_tau = 0.0
        self._noise_state = np.zeros((2, 7))
        self._noise_started = False
        self._rng = rng if rng is not None else np.random.default_rng(0)
        for j in FINGERS:
            p.changeDynamics(self.uid, j, lateralFriction=FINGER_FRICTION, physicsClientId=self.cid)
        # The gear keeps the two prismatic fingers centred about the hand (ratio -1 because
        # their axes are opposite in the URDF), as the real Franka hand's mechanism does.
        gear = p.createConstraint(self.uid, FINGERS[0], self.uid, FINGERS[1], p.JOINT_GEAR, [1, 0, 0],
                                  [0, 0, 0], [0, 0, 0], physicsClientId=self.cid)
        p.changeConstraint(gear, gearRatio=-1, erp=0.1, maxForce=50, physicsClientId=self.cid)
        self._attach: int | None = None  # sticky constraint id
        # Contact queries of this physics step and attachment (`_this_step`).
        self._step_key: tuple[int, int | None] | None = None
        self._step_values: dict[str, Any] = {}
        self._closing = False
        self.reset(q0)

    # -- protocol ---------------------------------------------------------------------
    def urdf_path(self) -> str:
        return URDF

    def joint_positions(self) -> np.ndarray:
        return np.array([s[0] for s in p.getJointStates(self.uid, ARM_JOINTS, physicsClientId=self.cid)])

    def joint_velocities(self) -> np.ndarray:
        return np.array([s[1] for s in p.getJointStates(self.uid, ARM_JOINTS, physicsClientId=self.cid)])

    def command(self, q_target: np.ndarray) -> None:
        """Position-control the arm towards q_target (rad) for one control period: the
        motor target moves from the last command to q_target in equal parts, one per
        physics step, so the arm sees the same smooth stream at any control rate."""
        q = np.asarray(q_target, dtype=float)
        if self.actuation_noise > 0.0:
            q = q + self._next_noise()
        q_last, self._q_cmd = self._q_cmd, q
        n = self.control_substeps
        for k in range(1, n):
            self._drive_arm(q_last + (q - q_last) * (k / n))
            self.world.step()
        self._drive_arm(q)
        self.world.step()
        if self.sticky_grasp and self._closing and self._attach is None:
            self._try_attach()

    def _drive_arm(self, q: np.ndarray) -> None:
        """Set the arm's position motors' targets (rad) for the next physics step."""
        self._q_motor = q
        p.setJointMotorControlArray(self.uid, ARM_JOINTS, p.POSITION_CONTROL, targetPositions=q.tolist(),
                                    forces=ARM_FORCES, positionGains=_POSITION_GAINS,
                                    velocityGains=_VELOCITY_GAINS, physicsClientId=self.cid)

    def _next_noise(self) -> np.ndarray:
        """The joint error (rad) of this step.

        White noise redrawn every control period through a stiff position servo shakes the hand
        at hundreds of m/s^2, far past what any arm can do, and so does a first-order
        (Ornstein-Uhlenbeck) error, whose increments are white. With tau > 0 the error is
        white noise through two first-order low-passes of time constant tau,
        x1' = a x1 + sqrt(1 - a^2) w and x2' = a x2 + (1 - a) x1 with a = exp(-dt / tau),
        scaled to the stationary deviation sigma (var x2 = var x1 (1 + a^2) / (1 + a)^2):
        a smooth wander at a real servo's bandwidth.
        """
        sigma, tau = self.actuation_noise, self.actuation_noise_tau
        w = self._rng.normal(0.0, sigma, 7)
        if tau <= 0.0:
            return w
        a = float(np.exp(-self.control_period / tau))
        if not self._noise_started:
            # Start in the stationary distribution: x1 ~ N(0, sigma), x2 from its own.
            self._noise_state = np.stack([w, self._rng.normal(0.0, sigma, 7) * np.sqrt((1 + a * a) / (1 + a) ** 2)])
            self._noise_started = True
        x1, x2 = self._noise_state
        x1 = a * x1 + np.sqrt(1.0 - a * a) * w
        x2 = a * x2 + (1.0 - a) * x1
        self._noise_state = np.stack([x1, x2])
        return x2 * ((1.0 + a) / np.sqrt(1.0 + a * a))

    def gripper_open(self, width: float = GRIPPER_MAX_WIDTH, speed: float = 0.1) -> None:
        """Start opening to `width` (m) at `speed` (m/s, both fingers together)."""
        self._release_attach()
        self._closing = False
        self._drive_fingers(width, OPEN_FORCE, speed)

    def gripper_grasp(self, width: float = 0.0, force: float = 40.0) -> None:
        """Start closing towards `width` (m) squeezing with at most `force` (N per finger)."""
        self._closing = True
        # Aim a little inside the expected width so the fingers press with the full force.
        self._drive_fingers(max(0.0, width - 0.01), force, 0.1)

    def gripper_width(self) -> float:
        return float(sum(s[0] for s in p.getJointStates(self.uid, FINGERS, physicsClientId=self.cid)))

    def gripper_busy(self) -> bool:
        """Never: a command sets the finger motors' targets, which act from the next step."""
        return False

    def contact_force(self) -> np.ndarray:
        """External force (N, base frame) on hand + fingers + a held object from other bodies:
        the sum of contact normal forces (no gravity, no self-contact); +z pushes the hand up.
        Contacts change only with a physics step, so it is computed once per step (the
        controller and the running skill both ask every step)."""
        return self._this_step("force", self._contact_force).copy()

    def _contact_force(self) -> np.ndarray:
        held = self.held_body()
        # Plain floats: a handful of contacts per step, where numpy's per-call overhead
        # would cost more than the sums (the same additions in the same order).
        fx = fy = fz = 0.0
        for c in self._hand_contacts():
            if c[3] in HAND_LINKS and c[2] != self.uid and c[2] != held:
                # contactNormalOnB points from B towards A: the force B exerts on A.
                n, f = c[7], c[9]
                fx, fy, fz = fx + f * n[0], fy + f * n[1], fz + f * n[2]
        if held is not None:
            for c in p.getContactPoints(bodyA=held, physicsClientId=self.cid):
                if c[2] != self.uid:
                    n, f = c[7], c[9]
                    fx, fy, fz = fx + f * n[0], fy + f * n[1], fz + f * n[2]
        return np.array([fx, fy, fz])

    def _hand_contacts(self) -> tuple:
        """The arm's contact points of the last physics step (pybullet's tuples), fetched
        once per step for the force and the pinch test."""
        return self._this_step("hand", lambda: tuple(p.getContactPoints(bodyA=self.uid, physicsClientId=self.cid)))

    def time(self) -> float:
        return self.world.time

    # -- simulator extras -------------------------------------------------------------
    def reset(self, q: np.ndarray, width: float = GRIPPER_MAX_WIDTH) -> None:
        """Teleport the arm to q (rad) and the fingers to `width` (m), at rest, holding."""
        for j, v in zip(ARM_JOINTS, q):
            p.resetJointState(self.uid, j, float(v), 0.0, physicsClientId=self.cid)
        for j in FINGERS:
            p.resetJointState(self.uid, j, width / 2.0, 0.0, physicsClientId=self.cid)
        self._q_cmd = np.asarray(q, dtype=float).copy()
        self._q_motor = self._q_cmd  # the motors' target of the current physics step (rad)
        p.setJointMotorControlArray(self.uid, ARM_JOINTS, p.POSITION_CONTROL, targetPositions=self._q_cmd.tolist(),
                                    forces=ARM_FORCES, physicsClientId=self.cid)
        self.gripper_open(width)

    def hold(self, steps: int) -> None:
        """Keep the arm at the last target as sent (noise included) for `steps` physics
        steps; the gripper moves on. (Commanding it again each step would add fresh
        actuation noise to noise already in it: a random walk, not a held arm.)"""
        self._drive_arm(self._q_cmd)
        for _ in range(steps):
            self.world.step()
            if self.sticky_grasp and self._closing and self._attach is None:
                self._try_attach()

    def last_command(self) -> np.ndarray:
        """The last joint target sent (rad), noise included."""
        return self._q_cmd.copy()

    def ee_pose(self) -> np.ndarray:
        """4x4 pose of the grasp frame (URDF link frame of panda_grasptarget), base frame."""
        s = p.getLinkState(self.uid, GRASP_LINK, computeForwardKinematics=True, physicsClientId=self.cid)
        return matrix_from_pose(s[4], s[5], self.cid)

    def held_body(self) -> int | None:
        """The body between the fingers: sticky-attached, or touched by both fingers (once
        per physics step and attachment, as contact_force)."""
        return self._this_step("held", self._held_body)

    def _this_step(self, name: str, compute: Callable[[], Any]) -> Any:
        """compute()'s value, computed once per physics step (`SimWorld.generation`) and
        sticky attachment: contacts change only when the world steps."""
        key = (self.world.generation, self._attach)
        if key != self._step_key:
            self._step_key, self._step_values = key, {}
        if name not in self._step_values:
            self._step_values[name] = compute()
        return self._step_values[name]

    def _held_body(self) -> int | None:
        if self._attach is not None:
            return p.getConstraintInfo(self._attach, physicsClientId=self.cid)[2]
        left, right = self._pad_normals()
        pinched = sorted(b for b in set(left) & set(right) - {self.uid, self.world.table_uid}
                         if _mean_normals_oppose(left[b], right[b]))
        return pinched[0] if pinched else None

    def _pad_normals(self) -> tuple[dict[int, tuple[float, float, float, int]], ...]:
        """For each finger (left, right), per body touching its pad sideways, the sum of
        the contact normals and their number, from one pass over this step's contacts. A
        grasp presses the two fingers from opposite sides (opposite normals); closed
        fingers pushing a brick touch it from the same side, and a fingertip pressing down
        touches with a near-vertical normal - neither is a grasp."""
        sums: tuple[dict[int, tuple[float, float, float, int]], ...] = ({}, {})
        for c in self._hand_contacts():
            link, n = c[3], c[7]
            if (link == FINGERS[0] or link == FINGERS[1]) and abs(n[2]) < PINCH_MAX_NORMAL_Z:
                pad = sums[link != FINGERS[0]]
                x, y, z, k = pad.get(c[2], (0.0, 0.0, 0.0, 0))
                pad[c[2]] = (x + n[0], y + n[1], z + n[2], k + 1)
        return sums

    def _drive_fingers(self, width: float, force: float, speed: float) -> None:
        half = float(np.clip(width, 0.0, GRIPPER_MAX_WIDTH)) / 2.0
        for j in FINGERS:
            p.setJointMotorControl2(self.uid, j, p.POSITION_CONTROL, targetPosition=half, force=force,
                                    maxVelocity=speed / 2.0, physicsClientId=self.cid)

    def _try_attach(self) -> None:
        body = self.held_body()
        if body is None:
            return
        # Constraint frames are relative to centres of mass: use the hand's COM frame ([0], [1]).
        hand = p.getLinkState(self.uid, HAND_LINK, computeForwardKinematics=True, physicsClientId=self.cid)
        pos, quat = p.getBasePositionAndOrientation(body, physicsClientId=self.cid)
        inv_pos, inv_quat = p.invertTransform(hand[0], hand[1])
        rel_pos, rel_quat = p.multiplyTransforms(inv_pos, inv_quat, pos, quat)
        self._attach = p.createConstraint(self.uid, HAND_LINK, body, -1, p.JOINT_FIXED, [0, 0, 0], rel_pos,
                                          [0, 0, 0], parentFrameOrientation=rel_quat, physicsClientId=self.cid)
        p.changeConstraint(self._attach, maxForce=200, physicsClientId=self.cid)

    def _release_attach(self) -> None:
        if self._attach is not None:
            p.removeConstraint(self._attach, physicsClientId=self.cid)
            self._attach = None



def _mean_normals_oppose(a: tuple[float, float, float, int], b: tuple[float, float, float, int]) -> bool:
    """Whether two pads' mean contact normals (each given as the sum of its normals and
    their count) point at each other: their dot product is below -0.5."""
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2] < -0.5 * a[3] * b[3]

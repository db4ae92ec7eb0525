"""SkillContext: what a running skill needs from the brain, and what it leaves behind.

Frames and units: base frame, metres, radians, seconds, newtons.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Callable

import numpy as np

from bt_arbrain.catalog import GRIPPER_FULLY_CLOSED
from bt_arbrain.control import CartesianQPController, PandaKinematics
from bt_arbrain.control.contact import ContactParams
from bt_arbrain.control.jitter import Spread, TrackingJitter
from bt_arbrain.geometry import xyzyaw_of
from bt_arbrain.hand import HandState, as_pose
from bt_arbrain.robot import Robot
from bt_arbrain.types import RobotState, SceneState
from bt_arbrain.verification import ConditionContext

STALE_COMMAND = 0.02  # rad: a remembered command this far from the joints is not ours any more


@dataclass
class SkillContext:
    """Shared by every skill behaviour of one run.

    robot / kinematics / controller: the arm, its pinocchio model and the QP controller
    (dt = robot.control_period); steps_per_tick: control periods a behaviour advances per
    tick; perceive: returns a refreshed SceneState (or None without a camera);
    contact: admittance parameters for contact-mode motions (their force is set per action);
    v_max (m/s), w_max (rad/s): default peak speeds; timeout_margin (s, robot clock): slack
    beyond a motion's planned duration before it fails.

    Tracked state: hand (the planner's HandState, updated as actions finish), outcome (what
    the last action reported, e.g. {"contact": True}), q_command (the last joint command,
    which the gripper skills hold so the arm does not sag between motions), jitter and
    force_noise (the spread of the measured grasp frame while holding still and of the
    contact force while pressing, measured across the run's motions; control.jitter).
    """

    robot: Robot
    kinematics: PandaKinematics
    controller: CartesianQPController
    hand: HandState
    steps_per_tick: int = 8
    perceive: Callable[[], SceneState | None] = lambda: None
    scene: Callable[[], SceneState | None] = lambda: None
    contact: ContactParams = field(default_factory=ContactParams)
    v_max: float = 0.25
    w_max: float = 1.0
    timeout_margin: float = 2.0
    outcome: dict[str, Any] = field(default_factory=dict)
    q_command: np.ndarray | None = None
    jitter: TrackingJitter | None = None
    force_noise: Spread | None = None

    def __post_init__(self) -> None:
        dt = self.robot.control_period
        if self.jitter is None:
            self.jitter = TrackingJitter(dt)
        if self.force_noise is None:
            self.force_noise = Spread(dt, 0.25)

    @classmethod
    def create(
        cls, robot: Robot, kinematics: PandaKinematics | None = None, **settings: Any
    ) -> SkillContext:
        """A context for `robot`; the hand state starts from what the robot measures."""
        kin = kinematics or PandaKinematics.for_robot(robot)
        ctrl = CartesianQPController(kin, dt=robot.control_period)
        pose = as_pose(xyzyaw_of(kin.fk(robot.joint_positions())))
        gripper = "open" if robot.gripper_width() > GRIPPER_FULLY_CLOSED else "closed"
        return cls(robot, kin, ctrl, HandState(pose, gripper), **settings)

    def ee_pose(self) -> np.ndarray:
        """Measured grasp-frame pose (4x4, base frame)."""
        return self.kinematics.fk(self.robot.joint_positions())

    def robot_state(self) -> RobotState:
        q = self.robot.joint_positions()
        return RobotState(q=q, gripper_width=self.robot.gripper_width(), ee_pose=self.kinematics.fk(q),
                          force=np.asarray(self.robot.contact_force(), dtype=float), stamp=self.robot.time())

    def condition_context(self, refresh: bool = False, scene: SceneState | None = None) -> ConditionContext:
        """What verification predicates see now; `refresh` takes a new perception first."""
        if refresh:
            scene = self.perceive()
        return ConditionContext(robot=self.robot_state(), scene=scene, hand=self.hand, outcome=dict(self.outcome))

    def hold_command(self) -> np.ndarray:
        """The joint command that keeps the arm where it is: the last one sent, unless the
        arm has since been moved by something else (then where it is measured)."""
        q = self.robot.joint_positions()
        if self.q_command is not None and float(np.max(np.abs(self.q_command - q))) < STALE_COMMAND:
            return self.q_command
        return q

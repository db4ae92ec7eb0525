"""The py_trees behaviours every skill executes with: an arm motion and a gripper motion.

One tick advances the robot by `ctx.steps_per_tick` control periods and returns RUNNING
until the action is over, so a tree stays responsive (guards, preemption) while the arm
moves. Preempting a running behaviour (terminate with INVALID) holds the arm where it was
last commanded. Timeouts run on the robot clock (simulated seconds in simulation).
"""
from __future__ import annotations

import abc
import math
from dataclasses import dataclass, replace
from typing import Callable, Iterator

import numpy as np
import py_trees
from py_trees.common import Status

from bt_arbrain.control import ControlError
from bt_arbrain.control.contact import ContactController
from bt_arbrain.control.executor import MotionExecutor, Tolerances
from bt_arbrain.control.trajectory import PathTrajectory
from bt_arbrain.control.wrist import choose_wrist_turns
from bt_arbrain.geometry import pose_from_xyzyaw, xyzyaw_of
from bt_arbrain.robot import Robot
from bt_arbrain.types import AtomicAction

from .base import Skill
from .context import SkillContext

#: Convergence of a free motion on the measured pose: tighter than every verification
#: tolerance, loose enough that gravity and a held load do not stall the settle phase.
MOTION_TOLERANCES = Tolerances(pos=1e-3, rot=math.radians(0.5), settle_steps=5, settle_timeout=1.0)
#: The gripper has settled when its width changed less than this (m) over GRIPPER_SETTLE_S.
GRIPPER_STILL = 2e-4
GRIPPER_SETTLE_S = 0.1
GRIPPER_TIMEOUT_S = 3.0


@dataclass(frozen=True)
class MotionSpec:
    """How an arm skill moves: peak speed (m/s) and yaw rate (rad/s), None for the context's
    defaults; stop_force (N): stop early once the upward contact force reaches it;
    contact_force (N): follow the path in contact, regulating this normal force;
    max_force (N): safety bound on the contact force in free motion (None: the default);
    gripper_width (m): move the fingers to this opening as the motion starts (pre-shaping;
    the fingers finish long before the arm)."""

    speed: float | None = None
    yaw_speed: float | None = None
    stop_force: float | None = None
    contact_force: float | None = None
    max_force: float | None = None
    gripper_width: float | None = None


class SkillBehaviour(py_trees.behaviour.Behaviour, metaclass=abc.ABCMeta):
    """Common life cycle: start, advance a few control periods per tick, finish with the
    hand state updated, fail with a clear message, halt when preempted."""

    def __init__(self, name: str, skill: type[Skill], action: AtomicAction, ctx: SkillContext) -> None:
        super().__init__(name)
        self.skill, self.action, self.ctx = skill, action, ctx
        self._deadline = math.inf
        self._start_error = ""

    # -- what subclasses define -----------------------------------------------------
    @abc.abstractmethod
    def start(self) -> float:
        """Begin the action; return its expected duration (s)."""

    @abc.abstractmethod
    def advance(self) -> Status:
        """One control period: RUNNING, or the action's end status."""

    def halt(self) -> None:
        """Stop moving now and hold the arm."""

    # -- py_trees life cycle --------------------------------------------------------
    def initialise(self) -> None:
        """Start the action and set its deadline (expected duration + margin, robot clock)."""
        self.feedback_message = ""
        self.ctx.outcome = {"skill": self.skill.name}
        try:
            expected = self.start()
            self._start_error = ""
        except (ControlError, ValueError) as exc:
            expected, self._start_error = 0.0, f"cannot start: {exc}"
        self._deadline = self.ctx.robot.time() + expected + self.ctx.timeout_margin

    def update(self) -> Status:
        """Advance `steps_per_tick` control periods: SUCCESS / FAILURE when the action ends
        (or its deadline passes, or the controller refuses), RUNNING otherwise."""
        if self._start_error:
            return self._fail(self._start_error)
        try:
            for _ in range(self.ctx.steps_per_tick):
                status = self.advance()
                if status == Status.SUCCESS:
                    self._track_hand(succeeded=True)
                    return status
                if status == Status.FAILURE:
                    return self._fail(self.feedback_message)
                if self.ctx.robot.time() > self._deadline:
                    self.halt()
                    return self._fail(f"timed out after {self.ctx.timeout_margin:.1f} s beyond the planned duration")
        except ControlError as exc:
            self.halt()
            return self._fail(f"control error: {exc}")
        return Status.RUNNING

    def terminate(self, new_status: Status) -> None:
        """Preempted while running: halt and hold the arm, and forget the predicted end state."""
        if new_status == Status.INVALID and self.status == Status.RUNNING:
            self.halt()
            self.ctx.outcome["preempted"] = True
            self._track_hand(succeeded=False)

    def _fail(self, message: str) -> Status:
        self.feedback_message = f"{self.skill.name}: {message}"
        self.ctx.outcome["failure"] = message
        self._track_hand(succeeded=False)
        return Status.FAILURE

    def _track_hand(self, succeeded: bool) -> None:
        """Success: the predicted gripper/holding state at the measured pose. Otherwise
        only the pose is known to have changed."""
        pose = tuple(xyzyaw_of(self.ctx.ee_pose()))
        hand = self.skill.predict(self.ctx.hand, self.action) if succeeded else self.ctx.hand
        self.ctx.hand = replace(hand, pose=pose)


class ArmMotion(SkillBehaviour):
    """Moves the grasp frame through the skill's waypoints (computed from the hand pose
    measured when the behaviour starts) with the QP controller, optionally in contact or
    stopping on contact."""

    def __init__(self, name: str, skill: type[Skill], action: AtomicAction, ctx: SkillContext,
                 spec: MotionSpec = MotionSpec()) -> None:
        super().__init__(name, skill, action, ctx)
        self.spec = spec
        self.executor: MotionExecutor | None = None

    def start(self) -> float:
        """Plan the path from the last joint command's pose and start the executor."""
        ctx, spec = self.ctx, self.spec
        # Continue the previous command exactly (no step in the joint targets); the path
        # starts where that command puts the hand.
        q_start = ctx.hold_command()
        T_now = ctx.kinematics.fk(q_start)
        hand = ctx.hand.moved_to(xyzyaw_of(T_now))
        # The half-turn twin of a yaw where the short way would run a joint into its limit.
        wrist = choose_wrist_turns(ctx.kinematics, q_start, self.skill.waypoints(hand, self.action))
        waypoints = wrist.waypoints
        if wrist.turned:
            self.ctx.outcome["wrist_turned"] = wrist.turned
        traj = PathTrajectory([T_now, *(pose_from_xyzyaw(w) for w in waypoints)],
                              v_max=spec.speed or ctx.v_max, w_max=spec.yaw_speed or ctx.w_max)
        contact = None
        if spec.contact_force is not None:
            params = replace(ctx.contact, force=spec.contact_force)
            contact = ContactController(ctx.controller, z_contact=waypoints[-1][2], params=params,
                                        force_noise=ctx.force_noise)
        tol = MOTION_TOLERANCES if spec.max_force is None else replace(MOTION_TOLERANCES, max_force=spec.max_force)
        self.executor = MotionExecutor(ctx.robot, ctx.controller, traj, contact, tol, q_start=q_start,
                                       jitter=ctx.jitter)
        if spec.gripper_width is not None:
            ctx.robot.gripper_open(spec.gripper_width)
        return traj.duration + MOTION_TOLERANCES.settle_timeout

    def advance(self) -> Status:
        """One control period; stop early on contact when asked; judge convergence at the end."""
        ex = self.executor
        done = ex.step()
        self.ctx.q_command = ex.q_command
        if self.spec.stop_force is not None and float(self.ctx.robot.contact_force()[2]) >= self.spec.stop_force:
            ex.stop()
            self.ctx.outcome["contact"] = True
            self.feedback_message = "stopped on contact"
            return Status.SUCCESS
        if not done:
            return Status.RUNNING
        r = ex.result
        self.ctx.outcome.update(pos_err=r.pos_err, rot_err=r.rot_err)
        if ex.contact is not None:
            # The regulated force, low-passed: what the in_contact guard judges (one raw
            # sample of a noisy arm's force may read anything).
            self.ctx.outcome["contact_force"] = ex.contact.force
        if r.converged:
            self.feedback_message = f"reached ({r.pos_err * 1000:.1f} mm)"
            return Status.SUCCESS
        self.feedback_message = (f"did not reach the target: {r.pos_err * 1000:.1f} mm, "
                                 f"{math.degrees(r.rot_err):.1f} deg off after {r.time:.1f} s")
        return Status.FAILURE

    def halt(self) -> None:
        """Stop the executor where it is and keep its last command."""
        if self.executor is not None and not self.executor.done:
            self.executor.stop()
            self.ctx.q_command = self.executor.q_command


class GripperMotion(SkillBehaviour):
    """Sends one gripper command, keeps commanding the arm's current pose while the fingers
    move, and finishes when the opening has settled (on the object or at the target)."""

    def __init__(self, name: str, skill: type[Skill], action: AtomicAction, ctx: SkillContext,
                 command: Callable[[Robot], None]) -> None:
        super().__init__(name, skill, action, ctx)
        self.command = command
        self._q_hold = np.zeros(7)
        self._ref_width = 0.0
        self._ref_time = 0.0

    def start(self) -> float:
        """Send the gripper command, holding the arm at its current command."""
        robot = self.ctx.robot
        self._q_hold = self.ctx.hold_command()
        self.ctx.q_command = self._q_hold
        self.command(robot)
        self._ref_width, self._ref_time = robot.gripper_width(), robot.time()
        return GRIPPER_TIMEOUT_S

    def advance(self) -> Status:
        """Hold the arm; SUCCESS once the opening has not changed for GRIPPER_SETTLE_S."""
        robot = self.ctx.robot
        robot.command(self._q_hold)
        width, now = robot.gripper_width(), robot.time()
        if abs(width - self._ref_width) > GRIPPER_STILL:
            self._ref_width, self._ref_time = width, now
        elif now - self._ref_time >= GRIPPER_SETTLE_S and not robot.gripper_busy():
            self.ctx.outcome["width"] = width
            self.feedback_message = f"gripper settled at {width * 1000:.1f} mm"
            return Status.SUCCESS
        return Status.RUNNING


class Steps(py_trees.composites.Sequence):
    """A skill made of several behaviours run in order (memory sequence) that reports the
    running or failing step's feedback message as its own."""

    def __init__(self, name: str, children: list[py_trees.behaviour.Behaviour]) -> None:
        super().__init__(name, memory=True, children=children)

    def tick(self) -> Iterator[py_trees.behaviour.Behaviour]:
        """py_trees' memory sequence, then the current step's feedback as this node's."""
        yield from super().tick()
        if self.current_child is not None:
            self.feedback_message = self.current_child.feedback_message

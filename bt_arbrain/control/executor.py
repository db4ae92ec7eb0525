"""Running a trajectory on a Robot, one control period at a time.

The executor integrates the *commanded* joint positions (q_cmd <- QP step from q_cmd) and
sends them to the robot's joint position controller; the measured joints are used to judge
convergence and to detect a tracking fault (the arm blocked or pushed away from its
command). It starts from the measured joints, so nothing jumps at the start.

Non-blocking use (a py_trees behaviour ticks it):

    ex = MotionExecutor(robot, ctrl, LinearTrajectory(kin.fk(q), T_goal))
    ... each tick: done = ex.step()          # exactly one robot.command per call until done
    ... on abort:  ex.stop()                 # holds the last commanded q
    ex.result                                # MotionResult once done
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Protocol

import numpy as np

from bt_arbrain.geometry import rotation_angle
from bt_arbrain.robot import Robot

from .contact import ContactController
from .errors import ControlError
from .jitter import MAX_POS_TOL, MAX_ROT_TOL, TrackingJitter, widened
from .qp_controller import CartesianQPController


class Trajectory(Protocol):
    duration: float
    T_goal: np.ndarray

    def sample(self, t: float) -> tuple[np.ndarray, np.ndarray]: ...


@dataclass(frozen=True)
class MotionResult:
    """converged: the goal was held within tolerance; pos_err (m) / rot_err (rad) of the
    measured grasp frame from the goal (in contact mode: in-plane x, y only); time: robot
    seconds spent; q_command: the last joint command (rad), the q_start of a next motion;
    stopped: ended by stop()."""

    converged: bool
    pos_err: float
    rot_err: float
    time: float
    q_command: np.ndarray
    stopped: bool = False


@dataclass(frozen=True)
class Tolerances:
    """pos (m), rot (rad): convergence bounds on the measured pose; settle_steps: consecutive
    periods within them after the trajectory ends; settle_timeout (s): give up after that long;
    max_tracking: largest |q_cmd - q_measured| (rad) the arm may lag its command;
    tracking_grace: how long (s of robot time) the lag may stay above max_tracking before
    the tracking-fault stop: an arm blocked or pushed away stays away, while a stream that
    was late for a few periods (a loaded host in front of franky-sim) catches up; a lag
    above twice max_tracking stops at once;
    max_force: bound on |contact force| (N) in free motion (None: unchecked)."""

    pos: float = 5e-4
    rot: float = math.radians(0.1)
    settle_steps: int = 5
    settle_timeout: float = 1.0
    max_tracking: float = 0.1
    tracking_grace: float = 0.05
    max_force: float | None = 50.0

    def widened_for(self, jitter: TrackingJitter | None) -> "Tolerances":
        """These tolerances with pos and rot widened to JITTER_SIGMAS x the measured jitter
        (never below their own values, never above control.jitter's caps)."""
        if jitter is None:
            return self
        return replace(self, pos=widened(self.pos, jitter.pos_sigma, MAX_POS_TOL).value,
                       rot=widened(self.rot, jitter.rot_sigma, MAX_ROT_TOL).value)


class MotionExecutor:
    """Steps `trajectory` on `robot` through `controller` (or through `contact`, whose
    controller then must be `controller`), integrating the command from `q_start`.

    `jitter`, when given, is fed the measured and commanded grasp frames of every settle
    period and widens the convergence tolerances to the spread it has measured (shared
    across the motions of a run, so each motion starts from what the arm has shown so far).
    """

    def __init__(
        self,
        robot: Robot,
        controller: CartesianQPController,
        trajectory: Trajectory,
        contact: ContactController | None = None,
        tolerances: Tolerances = Tolerances(),
        q_start: np.ndarray | None = None,
        jitter: TrackingJitter | None = None,
    ) -> None:
        if not math.isclose(controller.dt, robot.control_period, rel_tol=1e-6):
            raise ValueError(f"controller dt {controller.dt} s != robot control period {robot.control_period} s")
        if contact is not None and contact.controller is not controller:
            raise ValueError("the contact controller must wrap the executor's controller")
        self.robot = robot
        self.controller = controller
        self.trajectory = trajectory
        self.contact = contact
        self.tol = tolerances
        self.jitter = jitter
        #: Last joint command (rad): what stop() holds, and what the next motion passes as
        #: q_start to continue the command signal exactly (default: the measured joints).
        start = robot.joint_positions() if q_start is None else q_start
        self.q_command = np.array(start, dtype=float)
        self._steps = 0
        self._settled = 0
        self._lagging = 0  # consecutive periods the arm has been beyond max_tracking
        self.result: MotionResult | None = None

    @property
    def done(self) -> bool:
        return self.result is not None

    @property
    def time(self) -> float:
        """Seconds of this motion so far (control periods x dt)."""
        return self._steps * self.controller.dt

    def step(self) -> bool:
        """Advance one control period; True once the motion is over (then sends nothing).

        Raises ControlError on any unsafe step; nothing was commanded for it, and the caller
        should call stop().
        """
        if self.result is not None:
            return True
        q_meas = self.robot.joint_positions()
        lag = float(np.abs(self.q_command - q_meas).max())
        self._lagging = self._lagging + 1 if lag > self.tol.max_tracking else 0
        # far beyond the bound (a collision, the arm pushed) there is no grace
        if self._lagging * self.controller.dt > self.tol.tracking_grace or lag > 2.0 * self.tol.max_tracking:
            raise ControlError(f"tracking fault: the arm is {lag:.3f} rad from its command")
        T, twist = self.trajectory.sample(self.time)
        force = self.robot.contact_force()
        if self.contact is not None:
            q_next = self.contact.step(self.q_command, T, twist, force)
        else:
            if self.tol.max_force is not None and float(force @ force) > self.tol.max_force ** 2:
                # Yield: from now on hold where the arm is, not the command that was pressing
                # into the obstacle (holding that would keep the force on).
                self.q_command = q_meas.copy()
                raise ControlError(f"contact force {np.linalg.norm(force):.1f} N in free motion")
            q_next = self.controller.step(self.q_command, T, twist)
        self.robot.command(q_next)
        self.q_command = q_next
        self._steps += 1
        if self.time >= self.trajectory.duration:
            self._settle()
        return self.result is not None

    def stop(self) -> None:
        """End the motion now and hold the last commanded joints for one period (the
        command stays continuous, so nothing jumps; after a force stop the last command is
        where the arm was measured, so it yields instead of pressing on)."""
        self.robot.command(self.q_command)
        if self.result is None:
            pos, rot = self.errors()
            self.result = MotionResult(False, pos, rot, self.time, self.q_command.copy(), stopped=True)

    def errors(self, T: np.ndarray | None = None) -> tuple[float, float]:
        """(position m, rotation rad) error of the measured grasp frame (T, measured now when
        None) from the goal; in contact mode the goal's height is the admittance reference
        and only x, y count."""
        if T is None:
            T = self.controller.kin.fk(self.robot.joint_positions())
        goal = self.trajectory.T_goal
        d = goal[:3, 3] - T[:3, 3]
        pos = math.hypot(d[0], d[1]) if self.contact is not None else float(np.linalg.norm(d))
        return pos, rotation_angle(goal[:3, :3], T[:3, :3])

    def _settle(self) -> None:
        kin = self.controller.kin
        T = kin.fk(self.robot.joint_positions())
        if self.jitter is not None and self.contact is None:
            # Holding still (the trajectory has ended): what the measured frame does about
            # the command now is the arm's jitter, not its tracking lag.
            self.jitter.add(T, kin.fk(self.q_command))
        tol = self.tol.widened_for(self.jitter)
        pos, rot = self.errors(T)
        self._settled = self._settled + 1 if pos <= tol.pos and rot <= tol.rot else 0
        if self._settled >= self.tol.settle_steps:
            self.result = MotionResult(True, pos, rot, self.time, self.q_command.copy())
        elif self.time >= self.trajectory.duration + self.tol.settle_timeout:
            self.result = MotionResult(False, pos, rot, self.time, self.q_command.copy())


def execute(
    robot: Robot,
    controller: CartesianQPController,
    trajectory: Trajectory,
    contact: ContactController | None = None,
    tolerances: Tolerances = Tolerances(),
    q_start: np.ndarray | None = None,
    jitter: TrackingJitter | None = None,
) -> MotionResult:
    """Run a trajectory to completion (blocking). On ControlError the arm is held at its
    last command and the error is re-raised."""
    ex = MotionExecutor(robot, controller, trajectory, contact, tolerances, q_start, jitter)
    try:
        while not ex.step():
            pass
    except ControlError:
        ex.stop()
        raise
    return ex.result

"""`FrankaRobot`: the `Robot` protocol on a Franka Research 3 through pylibfranka.

Threads, and why:
- the *stream* runs libfranka's 1 kHz loop (`readOnce` -> next command -> `writeOnce`).
  The brain's controller cannot promise a command every millisecond from Python, so it
  sends targets at its own `control_period` and `JerkLimitedFollower` turns them into a
  stream continuous in velocity, acceleration and jerk (libfranka aborts on anything else);
- the Franka Hand lives in a *child process*: pylibfranka's blocking move/grasp calls
  hold Python's interpreter lock for the whole motion (measured against franky-sim: no
  other thread ran for 0.7-1 s), which would starve the stream. The child runs the calls,
  reads the opening about every 10 ms in between, and shares width and "busy" with us, so
  `gripper_open` and `gripper_grasp` start a motion and return, as the protocol says.

`command(q)` waits until `control_period` of robot time has streamed since the last call,
so the brain's clock is the arm's. Anything the arm refuses (a reflex, a communication
violation) stops the stream; the next call raises `FrankaFault` with libfranka's reason on
one line. Needs the optional extra: `pip install bt_arbrain[franka]`.
"""
from __future__ import annotations

import multiprocessing
import socket
import subprocess
import sys
import threading
from dataclasses import dataclass
from typing import Any

import numpy as np

from . import fr3
from .shaping import JerkLimitedFollower, StreamMonitor, hold_reference

#: libfranka's TCP ports: the arm's command server and the Franka Hand's.
ROBOT_PORT = 1337
GRIPPER_PORT = 1338
#: How long the stream may go without a cycle before the arm counts as gone (s).
STREAM_STALL_S = 1.0
#: The Franka Hand's closing speed for a grasp (m/s) and its tolerance on the grasped width
#: (m): a full close (width 0) counts as a grasp on anything up to the hand's opening.
GRASP_SPEED = 0.05
GRASP_EPSILON_OUTER = 0.08
GRIPPER_POLL_S = 0.01
#: What starting the probe's Python and importing pylibfranka may take on top (s).
PROBE_START_S = 1.5
#: Interpreter thread switch interval while streaming (s; Python's default is 5 ms): the
#: stream must get the interpreter back within its 1 ms period.
SWITCH_INTERVAL_S = 1e-4


class FrankaUnavailable(ValueError):
    """The arm cannot be used at all (pylibfranka missing, address unreachable): bad input."""


class FrankaFault(RuntimeError):
    """The arm stopped a motion (reflex, communication violation, lost connection)."""


@dataclass(frozen=True)
class FrankaSettings:
    """How the brain drives the arm.

    control_period: s between the brain's targets (a multiple of the arm's 1 ms);
    speed_fraction: fraction of the FR3's velocity/acceleration/jerk bounds the stream uses;
    force_sign: +1 reports libfranka's O_F_ext_hat_K force as is, -1 negated. The protocol
      wants the force the environment exerts on the hand (+z pushes the hand up); which sign
      libfranka's estimate has on a real FR3 is **not verified on hardware** (franky-sim
      reports zero force), so check it with a hand pressed down before trusting a wipe;
    realtime: require a real-time kernel (libfranka's kEnforce), as on a real set-up;
    recover: run libfranka's automatic error recovery once on connecting;
    connect_timeout: s to wait for the arm's TCP port (and, plus PROBE_START_S, for
      libfranka's handshake) before giving up.
    """

    control_period: float = 0.004
    speed_fraction: float = 0.5
    force_sign: float = 1.0
    realtime: bool = False
    recover: bool = False
    connect_timeout: float = 1.5

    def __post_init__(self) -> None:
        steps = self.control_period / fr3.PERIOD
        if self.control_period <= 0.0 or abs(steps - round(steps)) > 1e-6:
            raise ValueError(f"control_period must be a positive multiple of {fr3.PERIOD} s, got {self.control_period}")
        if self.force_sign not in (1.0, -1.0):
            raise ValueError(f"force_sign must be +1 or -1, got {self.force_sign}")


def check_reachable(address: str, port: int, timeout: float) -> None:
    """Raise FrankaUnavailable unless a TCP connection to address:port opens within timeout
    (s): libfranka itself waits a minute on an address that does not answer."""
    try:
        with socket.create_connection((address, port), timeout=timeout):
            pass
    except OSError as e:
        raise FrankaUnavailable(f"no Franka answers at {address}:{port} ({e.strerror or e})") from None


#: What the probe runs: libfranka's own connection (its handshake), then nothing.
_PROBE = "import sys, pylibfranka; pylibfranka.Robot(sys.argv[1], pylibfranka.RealtimeConfig.kIgnore)"


def probe_libfranka(address: str, timeout: float) -> None:
    """Raise FrankaUnavailable unless libfranka's handshake with `address` completes
    within `timeout` s. It runs in a child process: pylibfranka's connect holds Python's
    interpreter lock until libfranka gives up (a minute) when something accepts the TCP
    connection but does not answer, as a firewall or a wrong host may."""
    try:
        done = subprocess.run([sys.executable, "-c", _PROBE, address], capture_output=True, text=True,
                              timeout=timeout)
    except subprocess.TimeoutExpired:
        raise FrankaUnavailable(f"no Franka answers at {address}: the connection opened but libfranka's "
                                f"handshake had no reply within {timeout:g} s") from None
    if done.returncode != 0:
        lines = [line for line in done.stderr.strip().splitlines() if line.strip()]
        raise FrankaUnavailable(f"franka at {address}: {lines[-1] if lines else 'the handshake failed'}")


def _one_line(e: BaseException) -> str:
    text = str(e).strip().splitlines()
    return text[0] if text else type(e).__name__


def _libfranka() -> Any:
    try:
        import pylibfranka
    except ImportError as e:
        raise FrankaUnavailable(f"--robot franka needs pylibfranka: pip install 'bt_arbrain[franka]' ({e})") from None
    return pylibfranka


class FrankaRobot:
    """A Franka FR3 with the Franka Hand at `address`, streamed in joint positions at 1 kHz.

    Use as a context manager, or call `close()`: it brings the arm to rest, ends the
    motion and the threads.
    """

    joint_names: tuple[str, ...] = fr3.JOINT_NAMES
    ee_frame: str = fr3.EE_FRAME
    arm_model: str = "fr3"

    def __init__(self, address: str, settings: FrankaSettings = FrankaSettings()) -> None:
        lf = _libfranka()
        check_reachable(address, ROBOT_PORT, settings.connect_timeout)
        check_reachable(address, GRIPPER_PORT, settings.connect_timeout)
        probe_libfranka(address, settings.connect_timeout + PROBE_START_S)
        self.settings = settings
        self.control_period = settings.control_period
        self._lf = lf
        self._steps = int(round(settings.control_period / fr3.PERIOD))
        try:
            mode = lf.RealtimeConfig.kEnforce if settings.realtime else lf.RealtimeConfig.kIgnore
            self._robot = lf.Robot(address, mode)
            if settings.recover:
                self._robot.automatic_error_recovery()
            self._state = self._robot.read_once()
        except Exception as e:  # libfranka's exceptions share no base we can name here
            raise FrankaUnavailable(f"franka at {address}: {_one_line(e)}") from None
        self._hand = _HandProcess(address)
        q0 = np.array(self._state.q, float)
        self.bounds = fr3.stream_bounds(settings.speed_fraction)
        self._follower = JerkLimitedFollower(self.bounds, fr3.PERIOD, q0)
        self._cond = threading.Condition()
        self._previous = q0.copy()
        self._latest = q0.copy()
        self._latest_cycle = 0
        self._cycle = 0
        self._brain_cycle = 0
        self._fault: str | None = None
        self._stopping = False
        #: What was streamed: periods, missed periods, the largest fraction of each bound used.
        self.monitor = StreamMonitor(self.bounds, fr3.PERIOD, q0)
        self._control = self._robot.start_joint_position_control(lf.ControllerMode.JointImpedance)
        self._switch_interval = sys.getswitchinterval()
        sys.setswitchinterval(SWITCH_INTERVAL_S)
        self._thread = threading.Thread(target=self._stream, name="franka-stream", daemon=True)
        self._thread.start()

    # -- the 1 kHz stream ------------------------------------------------------------
    def _stream(self) -> None:
        """libfranka's loop: read the state, step the follower towards the held reference,
        write the command; ends at rest once stopping."""
        lf = self._lf
        try:
            while True:
                state, duration = self._control.readOnce()
                periods = int(round(duration.to_sec() / fr3.PERIOD))
                with self._cond:
                    self._state = state
                    self._cycle += periods
                    if periods:
                        # One follower step per packet, however late: the arm checks each
                        # command against the last one it executed, 1 ms before.
                        since = (self._cycle - self._latest_cycle) * fr3.PERIOD
                        ref, ref_v = hold_reference(self._previous, self._latest, since, self.control_period)
                        self._follower.step(ref, ref_v)
                    self.monitor.add(self._follower.q, periods)
                    finish = self._stopping and self._follower.at_rest
                    if self._cycle >= self._brain_cycle:
                        # Wake the brain only when its period is up: a wake-up every
                        # millisecond makes it contend for the interpreter with this loop.
                        self._cond.notify_all()
                command = lf.JointPositions(self._follower.q.tolist())
                if finish:
                    command.motion_finished = True
                self._control.writeOnce(command)
                if finish:
                    return
        except Exception as e:
            with self._cond:
                self._fault = f"franka stopped the motion: {_one_line(e)}"
                self._cond.notify_all()

    def _reference_now(self) -> np.ndarray:
        since = (self._cycle - self._latest_cycle) * fr3.PERIOD
        return hold_reference(self._previous, self._latest, since, self.control_period)[0]

    def _raise_if_faulted(self) -> None:
        if self._fault is None:
            self._fault = self._hand.fault()
        if self._fault is not None:
            raise FrankaFault(self._fault)

    # -- Robot protocol --------------------------------------------------------------
    def urdf_path(self) -> str:
        return fr3.urdf_path()

    def joint_positions(self) -> np.ndarray:
        return np.array(self._state.q, float)

    def joint_velocities(self) -> np.ndarray:
        return np.array(self._state.dq, float)

    def command(self, q_target: np.ndarray) -> None:
        """Hold `q_target` (rad, (7,)) as the stream's next target and return once
        control_period of robot time has streamed since the last call."""
        q = np.asarray(q_target, float)
        if q.shape != (7,) or not np.all(np.isfinite(q)):
            raise ValueError(f"q_target must be 7 finite joint positions, got {q_target!r}")
        with self._cond:
            self._raise_if_faulted()
            self._previous = self._reference_now()
            self._latest = q.copy()
            self._latest_cycle = self._cycle
            # A brain slower than real time resynchronises instead of bursting to catch up.
            self._brain_cycle = max(self._brain_cycle + self._steps, self._cycle)
            target = self._brain_cycle
            if not self._cond.wait_for(lambda: self._cycle >= target or self._fault is not None, STREAM_STALL_S):
                self._fault = "franka stopped streaming: no control cycle for 1 s"
            self._raise_if_faulted()

    def commanded(self) -> np.ndarray:
        """The joint positions last streamed (rad): what the arm was told, for tests and logs."""
        with self._cond:
            return self._follower.q.copy()

    def gripper_open(self, width: float = 0.08, speed: float = 0.1) -> None:
        self._raise_if_faulted()
        self._hand.send(("move", float(width), float(speed)))

    def gripper_grasp(self, width: float = 0.0, force: float = 40.0) -> None:
        self._raise_if_faulted()
        self._hand.send(("grasp", float(width), float(force)))

    def gripper_width(self) -> float:
        return self._hand.width()

    def gripper_busy(self) -> bool:
        """Whether a gripper command is queued or running (the Franka Hand's calls block)."""
        return self._hand.busy()

    def contact_force(self) -> np.ndarray:
        """External force on the hand (N, base frame): libfranka's O_F_ext_hat_K times
        `settings.force_sign` (sign unverified on hardware, see FrankaSettings)."""
        return self.settings.force_sign * np.array(self._state.O_F_ext_hat_K[:3], float)

    def time(self) -> float:
        """The arm's own clock (s since the connection), from its state."""
        return float(self._state.time.to_sec())

    # -- shutdown ----------------------------------------------------------------------
    def close(self) -> None:
        """Bring the arm to rest at its current reference, end the motion and the threads."""
        with self._cond:
            self._previous = self._latest = self._reference_now()
            self._latest_cycle = self._cycle
            self._stopping = True
        self._thread.join(timeout=5.0)
        self._hand.close()
        sys.setswitchinterval(self._switch_interval)
        # Dropping libfranka's objects closes the connection now rather than at garbage
        # collection: the arm serves one client at a time.
        self._control = self._robot = None

    def __enter__(self) -> "FrankaRobot":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


class _HandProcess:
    """The Franka Hand in a child process (spawned, so it shares nothing it should not):
    commands go down a pipe; the opening (m) and whether a command is pending come back
    through shared values, a failure as one line on the pipe."""

    def __init__(self, address: str) -> None:
        ctx = multiprocessing.get_context("spawn")
        self._width = ctx.Value("d", float("nan"))
        self._busy = ctx.Value("i", 0)
        self._conn, child = ctx.Pipe()
        self._proc = ctx.Process(target=_hand_main, args=(address, child, self._width, self._busy),
                                 name="franka-hand", daemon=True)
        self._proc.start()
        # The child answers once it has connected (or why it could not).
        if not self._conn.poll(15.0):
            self._proc.kill()
            raise FrankaUnavailable(f"franka hand at {address}: no answer")
        ready = self._conn.recv()
        if ready != "ready":
            self._proc.join(timeout=2.0)
            raise FrankaUnavailable(f"franka hand at {address}: {ready}")
        self._fault: str | None = None

    def send(self, job: tuple) -> None:
        with self._busy.get_lock():
            self._busy.value += 1
        self._conn.send(job)

    def width(self) -> float:
        return float(self._width.value)

    def busy(self) -> bool:
        return self._busy.value > 0

    def fault(self) -> str | None:
        while self._fault is None and self._conn.poll():
            self._fault = f"franka gripper: {self._conn.recv()}"
        if self._fault is None and not self._proc.is_alive():
            self._fault = "franka gripper: its process ended"
        return self._fault

    def close(self) -> None:
        if self._proc.is_alive():
            self._conn.send(None)
            self._proc.join(timeout=5.0)
        if self._proc.is_alive():
            self._proc.kill()


def _hand_main(address: str, conn: Any, width: Any, busy: Any) -> None:
    """Child process: own the Franka Hand's connection, run commands, poll the opening."""
    try:
        gripper = _libfranka().Gripper(address)
        width.value = float(gripper.read_once().width)
    except Exception as e:
        conn.send(_one_line(e))
        return
    conn.send("ready")
    while True:
        if conn.poll(GRIPPER_POLL_S):
            job = conn.recv()
            if job is None:
                return
            kind, target, value = job
            try:
                if kind == "move":
                    gripper.move(target, value)
                else:
                    gripper.grasp(target, GRASP_SPEED, value, 0.005, GRASP_EPSILON_OUTER)
            except Exception as e:
                conn.send(_one_line(e))
                return
            try:
                width.value = float(gripper.read_once().width)
            finally:
                with busy.get_lock():
                    busy.value -= 1
            continue
        try:
            width.value = float(gripper.read_once().width)
        except Exception:
            continue  # a missed read; the next poll will do

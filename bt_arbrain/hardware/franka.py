"""`FrankaRobot`: the `Robot` protocol on a Franka Research 3 through pylibfranka.

Processes, and why:
- the *stream* runs libfranka's 1 kHz loop (`readOnce` -> next command -> `writeOnce`) in a
  child process of its own. The brain cannot promise a command every millisecond from
  Python, so it sends targets at its own `control_period` and `JerkLimitedFollower` turns
  them into a stream continuous in velocity, acceleration and jerk (libfranka aborts on
  anything else). In a thread of the brain's process the loop would share the interpreter
  lock with perception and planning: measured against franky-sim, 3-12 late commands per
  10 000 periods that way. Target, state and the stream's record cross in shared memory;
- the Franka Hand runs in another child: pylibfranka's blocking move/grasp calls hold the
  interpreter lock for the whole motion (no other thread ran for 0.7-1 s). The child runs
  the calls, reads the opening about every 10 ms in between, and shares width and "busy",
  so `gripper_open` and `gripper_grasp` start a motion and return, as the protocol says.

`command(q)` waits until `control_period` of robot time has streamed since the last call,
so the brain's clock is the arm's. Anything the arm refuses (a reflex, a communication
violation) stops the stream; the next call raises `FrankaFault` with libfranka's reason on
one line. Needs the optional extra: `pip install bt_arbrain[franka]`.
"""
from __future__ import annotations

import gc
import multiprocessing
import signal
import socket
import time
from dataclasses import dataclass
from typing import Any

import numpy as np

from . import fr3
from .shaping import JerkLimitedFollower, StreamMonitor, StreamStats, hold_reference
from .shared_block import SharedBlock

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
#: What starting a child process and its imports may take (s), and libfranka's handshake
#: on top of the connect timeout (s).
CHILD_START_S = 15.0
HANDSHAKE_S = 1.0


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
    connect_timeout: s to wait for the arm's TCP port, and (plus HANDSHAKE_S) for
      libfranka's handshake in the stream's process, before giving up.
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


#: The Franka Hand's range: opening (m), speed (m/s) and continuous grasp force (N).
HAND_MAX_WIDTH = 0.08
HAND_MAX_SPEED = 0.1
HAND_MAX_FORCE = 70.0


def _check_gripper(width: float, speed: float = HAND_MAX_SPEED, force: float = 1.0) -> None:
    """Refuse (ValueError) a gripper command outside the Franka Hand's range."""
    if not 0.0 <= width <= HAND_MAX_WIDTH:
        raise ValueError(f"gripper width {width} m outside [0, {HAND_MAX_WIDTH}]")
    if not 0.0 < speed <= HAND_MAX_SPEED:
        raise ValueError(f"gripper speed {speed} m/s outside (0, {HAND_MAX_SPEED}]")
    if not 0.0 < force <= HAND_MAX_FORCE:
        raise ValueError(f"grasp force {force} N outside (0, {HAND_MAX_FORCE}]")


def _recv(conn: Any, proc: Any) -> str:
    """The next message from a child, or why there is none: a child that died (killed,
    crashed) closes its end, and that is a message too, not an EOFError traceback."""
    try:
        return str(conn.recv())
    except (EOFError, OSError):
        proc.join(timeout=1.0)
        return f"its process ended (exit code {proc.exitcode})"


def _ignore_interrupts() -> None:
    """In a child: Ctrl-C reaches the whole process group, but only the brain's process may
    act on it (its close() brings the arm to rest); a child dying of it would stop the arm
    by reflex instead."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)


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
    motion and the child processes.
    """

    joint_names: tuple[str, ...] = fr3.JOINT_NAMES
    ee_frame: str = fr3.EE_FRAME
    arm_model: str = "fr3"

    def __init__(self, address: str, settings: FrankaSettings = FrankaSettings()) -> None:
        _libfranka()
        check_reachable(address, ROBOT_PORT, settings.connect_timeout)
        check_reachable(address, GRIPPER_PORT, settings.connect_timeout)
        self.settings = settings
        self.control_period = settings.control_period
        self.bounds = fr3.stream_bounds(settings.speed_fraction)
        self._steps = int(round(settings.control_period / fr3.PERIOD))
        self._fault: str | None = None
        self._stream = _StreamProcess(address, settings)
        try:
            self._hand = _HandProcess(address)
        except BaseException:
            self._stream.close()
            raise
        self._brain_cycle = 0

    def _raise_if_faulted(self) -> None:
        if self._fault is None:
            self._fault = self._stream.fault() or self._hand.fault()
        if self._fault is not None:
            raise FrankaFault(self._fault)

    @property
    def monitor(self) -> "_MonitorView":
        """What was streamed so far: `.stats()` is a StreamStats."""
        return _MonitorView(self._stream)

    # -- Robot protocol --------------------------------------------------------------
    def urdf_path(self) -> str:
        return fr3.urdf_path()

    def joint_positions(self) -> np.ndarray:
        return self._stream.read(_Q)

    def joint_velocities(self) -> np.ndarray:
        return self._stream.read(_DQ)

    def command(self, q_target: np.ndarray) -> None:
        """Hold `q_target` (rad, (7,)) as the stream's next target and return once
        control_period of robot time has streamed since the last call."""
        q = np.asarray(q_target, float)
        if q.shape != (7,) or not np.all(np.isfinite(q)):
            raise ValueError(f"q_target must be 7 finite joint positions, got {q_target!r}")
        self._raise_if_faulted()
        cycle = self._stream.set_target(q)
        # A brain slower than real time resynchronises instead of bursting to catch up.
        self._brain_cycle = max(self._brain_cycle + self._steps, cycle)
        if not self._stream.wait_cycle(self._brain_cycle, STREAM_STALL_S):
            self._fault = self._stream.fault() or "franka stopped streaming: no control cycle for 1 s"
        self._raise_if_faulted()

    def go_to(self, q: np.ndarray, seconds: float = 3.0) -> None:
        """A joint-space move to q (rad) through the stream's shaping: q commanded until the
        streamed command is there (at most `seconds` of robot time), then held 0.2 s."""
        for _ in range(int(seconds / self.control_period)):
            self.command(q)
            if np.max(np.abs(self.commanded() - q)) < 1e-6:
                break
        for _ in range(int(round(0.2 / self.control_period))):
            self.command(q)

    def commanded(self) -> np.ndarray:
        """The joint positions last streamed (rad): what the arm was told, for tests and logs."""
        return self._stream.read(_CMD)

    def gripper_open(self, width: float = 0.08, speed: float = 0.1) -> None:
        _check_gripper(width, speed=speed)
        self._raise_if_faulted()
        self._hand.send(("move", float(width), float(speed)))

    def gripper_grasp(self, width: float = 0.0, force: float = 40.0) -> None:
        _check_gripper(width, force=force)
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
        return self.settings.force_sign * self._stream.read(_FORCE)

    def time(self) -> float:
        """The arm's own clock (s since the connection), from its state."""
        return float(self._stream.read(_TIME)[0])

    # -- shutdown ----------------------------------------------------------------------
    def close(self) -> None:
        """Bring the arm to rest at its current reference, end the motion and the children."""
        self._stream.close()
        self._hand.close()

    def __enter__(self) -> "FrankaRobot":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


#: The stream's block (written by the stream process), by field: measured joints (rad),
#: velocities (rad/s), external force (N), robot time (s), cycles streamed, the last command
#: (rad), and the monitor's record (periods, missed, velocity/acceleration/jerk fractions,
#: outside).
_Q, _DQ, _FORCE, _TIME, _CYCLE, _CMD, _RECORD = (slice(0, 7), slice(7, 14), slice(14, 17), slice(17, 18),
                                                 slice(18, 19), slice(19, 26), slice(26, 32))
_STATE_SIZE = 32
#: The brain's block (written by the brain): the hold's previous and latest target (rad),
#: the cycle the latest arrived at, the cycle the brain waits for, the stop request.
_PREVIOUS, _LATEST, _LATEST_CYCLE, _WAKE_AT, _STOP = slice(0, 7), slice(7, 14), 14, 15, 16
_TARGET_SIZE = 17
#: The stream publishes its record every this many cycles (and when the brain is woken):
#: the less it does each millisecond, the less often it is late.
RECORD_EVERY = 10


class _MonitorView:
    """`FrankaRobot.monitor`: the stream process's record, read from shared memory."""

    def __init__(self, stream: "_StreamProcess") -> None:
        self._stream = stream

    def stats(self) -> StreamStats:
        periods, missed, v, a, j, outside = self._stream.read(_RECORD)
        return StreamStats(int(periods), int(missed), float(v), float(a), float(j), float(outside))


class _StreamProcess:
    """The 1 kHz loop in a child process (spawned). State and targets cross in two
    lock-free `SharedBlock`s, one written by each side; the stream wakes the brain with a
    byte down a pipe when the cycle the brain waits for has streamed. (No lock and no
    multiprocessing Condition: the stream must never wait for the brain's process.)"""

    def __init__(self, address: str, settings: FrankaSettings) -> None:
        ctx = multiprocessing.get_context("spawn")
        self._control_period = settings.control_period
        self._state = SharedBlock.create(ctx, _STATE_SIZE)
        self._target = SharedBlock.create(ctx, _TARGET_SIZE)
        self._last = np.zeros(_STATE_SIZE)
        self._ticks, ticks = ctx.Pipe(duplex=False)
        self._conn, child = ctx.Pipe()
        self._proc = ctx.Process(target=_stream_main, name="franka-stream", daemon=True,
                                 args=(address, settings, self._state.raw, self._target.raw, ticks, child))
        self._proc.start()
        # The child says when it has started, then once libfranka's handshake is done (or
        # why it failed); a host that accepts the connection and never answers makes
        # libfranka wait a minute.
        if not self._conn.poll(CHILD_START_S) or _recv(self._conn, self._proc) != "started":
            self._proc.kill()
            raise FrankaUnavailable("the Franka stream's process did not start")
        wait = settings.connect_timeout + HANDSHAKE_S
        if not self._conn.poll(wait):
            self._proc.kill()
            raise FrankaUnavailable(f"no Franka answers at {address}: the connection opened but libfranka's "
                                    f"handshake had no reply within {wait:g} s")
        ready = _recv(self._conn, self._proc)
        if ready != "ready":
            self._proc.join(timeout=2.0)
            raise FrankaUnavailable(f"franka at {address}: {ready}")
        self._fault: str | None = None
        self._stopped = False

    def read(self, field: slice) -> np.ndarray:
        """A field of the stream's latest state (a consistent copy)."""
        snap = self._state.snapshot()
        while snap is None:  # the stream was descheduled mid-write: it will finish shortly
            if not self._proc.is_alive():  # ... unless it died there: its last whole state
                snap = self._last
                break
            time.sleep(1e-5)
            snap = self._state.snapshot()
        self._last = snap
        return np.array(snap[field], float)

    def _reference(self, cycle: float) -> np.ndarray:
        """Where the hold is at `cycle` (this side writes the targets, so reads them as is)."""
        t = self._target.snapshot()
        return hold_reference(t[_PREVIOUS], t[_LATEST], (cycle - t[_LATEST_CYCLE]) * fr3.PERIOD,
                              self._control_period)[0]

    def set_target(self, q: np.ndarray) -> int:
        """Hold q next (the hold restarts from where the reference is now); returns the
        cycle it took effect at."""
        cycle = float(self.read(_CYCLE)[0])
        previous = self._reference(cycle)
        with self._target.writing() as t:
            t[_PREVIOUS], t[_LATEST], t[_LATEST_CYCLE] = previous, q, cycle
        return int(cycle)

    def wait_cycle(self, cycle: int, timeout: float) -> bool:
        """Block until `cycle` has streamed (True) or the stream failed or stalled (False)."""
        try:
            while self._ticks.poll():  # wake-ups of periods already past, unread
                self._ticks.recv_bytes()
            with self._target.writing() as t:
                t[_WAKE_AT] = float(cycle)
            deadline = time.monotonic() + timeout
            while self.read(_CYCLE)[0] < cycle:
                if self._conn.poll() or not self._proc.is_alive():
                    return False
                left = deadline - time.monotonic()
                if left <= 0.0:
                    return False
                if self._ticks.poll(min(left, 0.05)):
                    self._ticks.recv_bytes()
        except (EOFError, OSError):
            return False  # the stream's process is gone (its end of the wake-up pipe closed): fault() says why
        return True

    def fault(self) -> str | None:
        while self._fault is None and self._conn.poll():
            message = _recv(self._conn, self._proc)
            self._fault = message if message.startswith("franka") else f"franka stream: {message}"
        if self._fault is None and not self._stopped and not self._proc.is_alive():
            self._fault = "franka stopped the motion: the stream's process ended"
        return self._fault

    def close(self) -> None:
        if self._proc.is_alive():
            cycle = float(self.read(_CYCLE)[0])
            here = self._reference(cycle)
            with self._target.writing() as t:  # hold where the reference is, then stop at rest
                t[_PREVIOUS], t[_LATEST], t[_LATEST_CYCLE], t[_STOP] = here, here, cycle, 1.0
            self._stopped = True
            self._proc.join(timeout=5.0)
        if self._proc.is_alive():
            self._proc.kill()


def _stream_main(address: str, settings: FrankaSettings, state_raw: Any, target_raw: Any, ticks: Any,
                 conn: Any) -> None:
    """The stream's process: connect, then each millisecond read the state, step the
    follower towards the held reference, write the command, publish; ends at rest once
    the brain asks it to stop."""
    _ignore_interrupts()
    lf = _libfranka()
    conn.send("started")
    try:
        mode = lf.RealtimeConfig.kEnforce if settings.realtime else lf.RealtimeConfig.kIgnore
        robot = lf.Robot(address, mode)
        if settings.recover:
            robot.automatic_error_recovery()
        state = robot.read_once()
    except Exception as e:  # libfranka's exceptions share no base we can name here
        conn.send(_one_line(e))
        return
    shared, targets = SharedBlock(state_raw), SharedBlock(target_raw)
    q0 = np.array(state.q, float)
    bounds = fr3.stream_bounds(settings.speed_fraction)
    follower = JerkLimitedFollower(bounds, fr3.PERIOD, q0)
    monitor = StreamMonitor(bounds, fr3.PERIOD, q0)
    with targets.writing() as t:  # the brain has written nothing yet: hold where the arm is
        t[_PREVIOUS], t[_LATEST] = q0, q0
    with shared.writing() as out:
        out[_Q], out[_CMD], out[_TIME] = q0, q0, state.time.to_sec()
    target = targets.snapshot()
    cycle, woken = 0, -1.0
    # The loop makes no reference cycles, and a collection of the interpreter's garbage
    # takes milliseconds: measured against franky-sim, 13 late commands in 10 000 periods
    # with the collector on (pauses up to 4.7 ms), 0-1 with it off.
    gc.freeze()
    gc.disable()
    try:
        control = robot.start_joint_position_control(lf.ControllerMode.JointImpedance)
        conn.send("ready")
        while True:
            state, duration = control.readOnce()
            periods = int(round(duration.to_sec() / fr3.PERIOD))
            cycle += periods
            snap = targets.snapshot(tries=3)
            if snap is not None:  # else the brain is mid-write: go on with the last target read
                target = snap
            if periods:
                # One follower step per packet, however late: the arm checks each command
                # against the last one it executed, 1 ms before.
                ref, ref_v = hold_reference(target[_PREVIOUS], target[_LATEST],
                                            (cycle - target[_LATEST_CYCLE]) * fr3.PERIOD, settings.control_period)
                follower.step(ref, ref_v)
            finish = target[_STOP] > 0.0 and follower.at_rest
            command = lf.JointPositions(follower.q.tolist())
            command.motion_finished = finish
            control.writeOnce(command)
            monitor.add(follower.q, periods)
            with shared.writing() as out:
                out[_Q], out[_DQ], out[_FORCE] = state.q, state.dq, state.O_F_ext_hat_K[:3]
                out[_TIME], out[_CYCLE], out[_CMD] = state.time.to_sec(), cycle, follower.q
                waking = cycle >= target[_WAKE_AT] != woken
                if cycle % RECORD_EVERY == 0 or finish or waking:
                    stats = monitor.stats()
                    out[_RECORD] = (stats.periods, stats.missed, stats.velocity, stats.acceleration, stats.jerk,
                                    stats.outside)
            if waking:
                # Wake the brain once per period it waits for.
                ticks.send_bytes(b"t")
                woken = target[_WAKE_AT]
            if finish:
                return
    except Exception as e:
        conn.send(f"franka stopped the motion: {_one_line(e)}")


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
        ready = _recv(self._conn, self._proc)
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
            self._fault = f"franka gripper: {_recv(self._conn, self._proc)}"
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
    _ignore_interrupts()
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

"""The command line's hardware half: `--robot franka` on run / exec / session, `arbrain
skill run`, and `arbrain calibrate-camera`.

Like `cli.py`, it imports what a subcommand needs only when that subcommand runs, so
`arbrain --help` never loads pylibfranka, librealsense or pybullet. Errors keep the
command line's contract: bad input (no arm at the address, no camera, a bad calibration
file) is one line on stderr and exit 2, before anything moves; an arm that stops a
motion is one line and exit 1.
"""
from __future__ import annotations

import argparse
import json
import sys
from contextlib import ExitStack
from pathlib import Path
from typing import Any, Callable, Iterable

from bt_arbrain.errors import ArbrainError

#: Flags that only make sense in simulation (with their defaults), refused with --robot franka.
SIM_ONLY = {"fault": "none", "record": None, "rerun": None, "rerun_connect": None, "gui": False, "expect": None,
            "goals": None, "variant": "full", "save_tree": None, "scene_opt": []}


class HardwareCliError(ArbrainError):
    """Bad input for a hardware run: exit 2, nothing moved."""


def add_robot_args(p: argparse.ArgumentParser) -> None:
    """--robot and what a real arm and camera need (docs/hardware.md)."""
    g = p.add_argument_group("hardware (docs/hardware.md)")
    g.add_argument("--robot", default="sim", choices=("sim", "franka"),
                   help="sim: the simulated scene (default); franka: a Franka FR3 through libfranka (franka extra)")
    g.add_argument("--robot-ip", metavar="ADDR", help="--robot franka: the arm's address (its control unit)")
    g.add_argument("--camera", metavar="SPEC", default="sim",
                   help="sim (default), realsense (the first connected) or realsense:FILE (a recording, played "
                        "frame by frame; realsense extra)")
    g.add_argument("--camera-calibration", metavar="FILE.json",
                   help="the camera's pose in the base frame (from arbrain calibrate-camera)")
    g.add_argument("--control-period", type=float, default=0.004, metavar="S",
                   help="--robot franka: seconds between the brain's targets (a multiple of the arm's 1 ms)")
    g.add_argument("--speed-fraction", type=float, default=0.5, metavar="F",
                   help="--robot franka: fraction of the FR3's velocity/acceleration/jerk limits to stream within "
                        "(use 0.1-0.2 on a first run)")
    g.add_argument("--force-sign", type=float, default=1.0, choices=(1.0, -1.0),
                   help="--robot franka: sign applied to libfranka's force estimate (unverified on hardware)")
    g.add_argument("--realtime", action="store_true", help="--robot franka: require a real-time kernel")
    g.add_argument("--recover", action="store_true",
                   help="--robot franka: run libfranka's automatic error recovery once on connecting")


def on_hardware(args: argparse.Namespace) -> bool:
    return getattr(args, "robot", "sim") != "sim"


def _check_args(args: argparse.Namespace, need_camera: bool) -> None:
    if not args.robot_ip:
        raise HardwareCliError("--robot franka needs --robot-ip ADDR (the arm's control unit)")
    given = [f"--{name.replace('_', '-')}" for name, default in SIM_ONLY.items()
             if getattr(args, name, default) != default]
    if given:
        raise HardwareCliError(f"{', '.join(given)}: only in simulation, not with --robot franka")
    if need_camera and (args.camera == "sim" or not args.camera_calibration):
        raise HardwareCliError("--robot franka needs a camera: --camera realsense[:FILE] and --camera-calibration "
                               "FILE.json (from arbrain calibrate-camera)")


def _open_robot(args: argparse.Namespace, stack: ExitStack) -> Any:
    from bt_arbrain.hardware.franka import FrankaRobot, FrankaSettings, FrankaUnavailable

    try:
        settings = FrankaSettings(control_period=args.control_period, speed_fraction=args.speed_fraction,
                                  force_sign=args.force_sign, realtime=args.realtime, recover=args.recover)
        return stack.enter_context(FrankaRobot(args.robot_ip, settings))
    except (FrankaUnavailable, ValueError) as exc:
        raise HardwareCliError(str(exc)) from None


def _open_camera(args: argparse.Namespace, stack: ExitStack, calibration: Any = None) -> Any:
    from bt_arbrain.hardware.realsense import CameraUnavailable, RealSenseCamera, camera_spec, load_calibration

    try:
        kind, recording = camera_spec(args.camera)
        T = load_calibration(args.camera_calibration) if calibration is None else calibration
        return stack.enter_context(RealSenseCamera(T, recording=recording))
    except (CameraUnavailable, ValueError) as exc:
        raise HardwareCliError(str(exc)) from None


def _sim_scene(args: argparse.Namespace, stack: ExitStack) -> Any:
    """--robot sim: the scene named by --scene / --seed, closed with the stack."""
    from bt_arbrain.sim import make_scene

    try:
        scene = make_scene(args.scene, args.seed, {})
    except ValueError as exc:
        raise HardwareCliError(str(exc)) from None
    stack.callback(scene.close)
    return scene


def _guarded(body: Callable[[], int]) -> int:
    """Run `body`; a motion the arm stopped ends with its reason on one line, exit 1."""
    from bt_arbrain.hardware.franka import FrankaFault

    try:
        return body()
    except FrankaFault as exc:
        print(f"arbrain: {exc}", file=sys.stderr)
        return 1


def _print(record: dict[str, Any], as_json: bool) -> None:
    if as_json:
        print(json.dumps(record))
    elif "refused" in record:
        print(f"REFUSED: {record['command']}: {record['refused']}")
    else:
        verdict = "SUCCESS" if record["success"] else "FAILED"
        print(f"{verdict} (the brain's own verification; no referee on hardware): {record['robot_time_s']:.1f} s, "
              f"{record['actions_executed']} actions, {record['replans']} replans")
        if record["failure_reason"]:
            print(f"reason: {record['failure_reason']}")


def run_on_hardware(args: argparse.Namespace, command: str, tree_file: str | None = None) -> int:
    """`arbrain run/exec --robot franka`: the command on the arm and camera."""
    from bt_arbrain.hardware.run import HardwareRunOptions, RefusedOnHardware, run_command

    _check_args(args, need_camera=True)
    options = HardwareRunOptions(planner=args.planner, cost=args.cost, tree_file=tree_file,
                                 show_tree=args.show_tree, log_path=args.log,
                                 tree_stream=sys.stderr if args.json else sys.stdout)
    with ExitStack() as stack:
        camera, robot = _open_camera(args, stack), _open_robot(args, stack)

        def body() -> int:
            try:
                record = run_command(robot, camera, command, options)
            except RefusedOnHardware as exc:
                raise HardwareCliError(str(exc)) from None
            _print(record, args.json)
            return 0 if record["success"] else 1

        return _guarded(body)


def session_on_hardware(args: argparse.Namespace, lines: Iterable[str]) -> int:
    """`arbrain session --robot franka`: commands one after another on the arm."""
    from bt_arbrain.hardware.run import HardwareRunOptions, run_session

    _check_args(args, need_camera=True)
    with ExitStack() as stack:
        camera, robot = _open_camera(args, stack), _open_robot(args, stack)

        def body() -> int:
            records = run_session(robot, camera, lines, HardwareRunOptions(planner=args.planner),
                                  on_record=lambda r: _print(r, args.json))
            return 0 if records and all(r["success"] for r in records) else 1

        return _guarded(body)


# -- arbrain skill run --------------------------------------------------------------------

def add_skill_parser(sub: Any) -> None:
    sk = sub.add_parser("skill", help="run one atomic action alone, on the simulator or on a real arm",
                        description="skill run NAME: the skill's behaviour ticked until it ends, then its "
                                    "verification conditions checked on what the robot measures. Parameters as "
                                    "KEY=VALUE, VALUE in JSON (see `arbrain skills`).",
                        epilog="examples:\n  arbrain skill run move --xi 'pose=[0.5,0.1,0.3,0.0]'\n"
                               "  arbrain skill run lift --xi z=0.35 --robot franka --robot-ip 172.16.0.2\n"
                               "  arbrain skill run close --kappa width=0.04 --json",
                        formatter_class=argparse.RawDescriptionHelpFormatter)
    sk.add_argument("action", choices=("run",))
    sk.add_argument("name", help="skill name (move, descend, rotate, close, lift, release, push)")
    sk.add_argument("--target", default="", help="the object the action is about (its id), if any")
    sk.add_argument("--xi", action="append", default=[], metavar="KEY=VALUE", help="a where/how parameter")
    sk.add_argument("--kappa", action="append", default=[], metavar="KEY=VALUE", help="a gripper/force parameter")
    sk.add_argument("--scene", default="pick-place", help="--robot sim: the scene (default pick-place)")
    sk.add_argument("--seed", type=int, default=0, help="--robot sim: the scene's seed")
    sk.add_argument("--max-seconds", type=float, default=30.0, help="robot seconds before the action is stopped")
    sk.add_argument("--json", action="store_true", help="print the result as one JSON object")
    add_robot_args(sk)


def _params(pairs: Iterable[str], flag: str) -> dict[str, Any]:
    out = {}
    for pair in pairs:
        key, sep, value = pair.partition("=")
        if not sep or not key:
            raise HardwareCliError(f"{flag} expects KEY=VALUE, got {pair!r}")
        try:
            out[key] = json.loads(value)
        except json.JSONDecodeError:
            out[key] = value  # a bare word: a string parameter
    return out


def cmd_skill(args: argparse.Namespace) -> int:
    from bt_arbrain import skills
    from bt_arbrain.skills.alone import run_alone
    from bt_arbrain.skills.context import SkillContext
    from bt_arbrain.types import AtomicAction

    action = AtomicAction(args.name, args.target, xi=_params(args.xi, "--xi"), kappa=_params(args.kappa, "--kappa"))
    try:
        skills.get(args.name).validate(action)
    except (KeyError, ValueError) as exc:
        raise HardwareCliError(str(exc).strip("'\"")) from None
    with ExitStack() as stack:
        if on_hardware(args):
            _check_args(args, need_camera=False)
            robot = _open_robot(args, stack)
        else:
            robot = _sim_scene(args, stack).robot

        def body() -> int:
            run = run_alone(action, SkillContext.create(robot), max_seconds=args.max_seconds)
            result = {"skill": args.name, "status": run.status.name, "seconds": round(run.seconds, 3),
                      "message": run.message, "verified": run.verified,
                      "checks": [{"condition": c, "held": ok, "reason": why} for c, ok, why in run.checks]}
            if args.json:
                print(json.dumps(result))
            else:
                print(f"{args.name}: {run.status.name} in {run.seconds:.2f} s ({run.message})")
                for c, ok, why in run.checks:
                    print(f"  {'held' if ok else 'FAILED'}: {c}{': ' + why if why else ''}")
            return 0 if run.verified else 1

        return _guarded(body) if on_hardware(args) else body()


# -- arbrain calibrate-camera ---------------------------------------------------------------

def add_calibrate_camera_parser(sub: Any) -> None:
    cc = sub.add_parser("calibrate-camera", help="find the fixed camera in the base frame (eye-to-hand, ChArUco)",
                        description="Carry a ChArUco board held by the hand through N planned poses (spread, in "
                                    "reach, in view), detect it in each frame, solve the eye-to-hand calibration "
                                    "(OpenCV's calibrateHandEye, refined on every corner's reprojection) and write "
                                    "the camera's pose with the residual in mm. In simulation the board is "
                                    "fixed to the simulated hand and the true error is reported too.",
                        epilog="examples:\n  arbrain calibrate-camera --out cam.json\n"
                               "  arbrain calibrate-camera --robot franka --robot-ip 172.16.0.2 --camera realsense "
                               "--camera-calibration guess.json --out cam.json",
                        formatter_class=argparse.RawDescriptionHelpFormatter)
    cc.add_argument("--out", required=True, metavar="FILE.json", help="the calibration file to write")
    cc.add_argument("--poses", type=int, default=20, help="arm poses (default 20)")
    cc.add_argument("--method", default="park", help="OpenCV's hand-eye method: tsai, park, horaud, andreff, "
                                                      "daniilidis (default park)")
    cc.add_argument("--board", default="5x4:0.04:0.03", metavar="COLSxROWS:SQUARE:MARKER",
                    help="the ChArUco board (squares, square and marker side in m; DICT_4X4_50)")
    cc.add_argument("--board-offset", default="0.17,0,-0.11", metavar="X,Y,Z",
                    help="where the board's middle is in the hand's grasp frame (m), roughly: keeps it in view")
    cc.add_argument("--scene", default="pick-place", help="--robot sim: the scene (default pick-place)")
    cc.add_argument("--seed", type=int, default=0, help="--robot sim: the scene's seed; also the pose plan's")
    cc.add_argument("--json", action="store_true", help="print the result as one JSON object")
    add_robot_args(cc)


def _board(text: str) -> Any:
    from bt_arbrain.hardware.hand_eye import CharucoSpec

    try:
        squares, square, marker = text.split(":")
        cols, rows = (int(n) for n in squares.lower().split("x"))
        spec = CharucoSpec(squares=(cols, rows), square=float(square), marker=float(marker))
    except ValueError:
        raise HardwareCliError(f"--board expects COLSxROWS:SQUARE:MARKER, e.g. 5x4:0.04:0.03, got {text!r}") from None
    if cols < 3 or rows < 3 or not 0.0 < spec.marker < spec.square <= 0.2:
        raise HardwareCliError(f"--board {text!r}: at least 3x3 squares, and 0 < marker < square <= 0.2 m")
    return spec


def _offset(text: str, spec: Any) -> Any:
    import numpy as np

    try:
        xyz = np.array([float(v) for v in text.split(",")])
        if xyz.shape != (3,):
            raise ValueError
    except ValueError:
        raise HardwareCliError(f"--board-offset expects X,Y,Z in m, got {text!r}") from None
    T = np.eye(4)
    T[:3, 3] = xyz - spec.center()
    return T


def _nothing() -> None:
    """On hardware the board is carried by the hand itself: nothing to do on arrival."""


def cmd_calibrate_camera(args: argparse.Namespace) -> int:
    import cv2
    import numpy as np

    from bt_arbrain.eval.progress import terminal_bar
    from bt_arbrain.hardware.hand_eye import METHODS, CalibrationSettings, calibrate, write_calibration

    if args.method not in METHODS:
        raise HardwareCliError(f"--method: unknown {args.method!r} (choose from {', '.join(METHODS)})")
    if args.poses < 3:
        raise HardwareCliError("--poses: at least 3")
    spec = _board(args.board)
    mount = _offset(args.board_offset, spec)
    out = Path(args.out)
    if not out.parent.is_dir():
        raise HardwareCliError(f"--out {args.out}: no folder {out.parent} to write the calibration into")
    settings = CalibrationSettings(poses=args.poses, method=args.method, seed=args.seed)
    bar = terminal_bar(args.poses)
    with ExitStack() as stack:
        truth = None
        if on_hardware(args):
            _check_args(args, need_camera=True)
            from bt_arbrain.hardware.realsense import load_calibration

            try:
                guess = load_calibration(args.camera_calibration)
            except ValueError as exc:
                raise HardwareCliError(str(exc)) from None
            camera = _open_camera(args, stack, calibration=guess)
            robot = _open_robot(args, stack)
            on_arrival: Callable[[], None] = _nothing
        else:
            from bt_arbrain.sim.calibration_board import BoardOnHand

            scene = _sim_scene(args, stack)
            robot, camera = scene.robot, scene.camera
            truth = camera.T_base_cam.copy()
            guess = truth.copy()
            guess[:3, 3] += (0.02, -0.02, 0.02)  # as a camera mounted by hand is known: to a few cm
            on_arrival = BoardOnHand(scene.world, robot, spec, mount).follow

        def body() -> int:
            from bt_arbrain.control import ControlError

            try:
                result = calibrate(robot, camera, spec, mount, guess, settings, on_arrival=on_arrival,
                                   progress=lambda _done, _total: bar.advance())
            except (ValueError, ControlError, cv2.error) as exc:
                # The arm has moved: a failure now is the run's, not the input's (exit 1).
                print(f"arbrain: calibrate-camera: {str(exc).strip().splitlines()[-1]}", file=sys.stderr)
                return 1
            extra: dict[str, Any] = {"board": args.board}
            if truth is not None:
                cos = (np.trace(result.T_base_cam[:3, :3].T @ truth[:3, :3]) - 1.0) / 2.0
                extra["simulator_true_error_mm"] = round(float(np.linalg.norm(result.T_base_cam[:3, 3] - truth[:3, 3])
                                                               * 1000.0), 3)
                extra["simulator_true_error_deg"] = round(float(np.degrees(np.arccos(np.clip(cos, -1, 1)))), 4)
            write_calibration(out, result, **extra)
            if args.json:
                print(json.dumps({**result.to_json(), **extra}))
            else:
                print(f"camera calibrated from {result.views} views ({result.method}): residual "
                      f"{result.residual_mm:.2f} mm; written to {args.out}")
                for why in result.skipped:
                    print(f"  skipped {why}")
                if truth is not None:
                    print(f"  simulator: true error {extra['simulator_true_error_mm']:.2f} mm, "
                          f"{extra['simulator_true_error_deg']:.3f} deg")
            return 0

        return _guarded(body) if on_hardware(args) else body()

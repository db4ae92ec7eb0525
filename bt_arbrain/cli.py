"""The `arbrain` command (contract: ARCHITECTURE.md, "The command line").

Exit status: 0 success (by the simulator's referee); 1 ran but the task failed; 2 bad
input (ungroundable command, unknown scene or option, invalid tree file, unreachable
target) with a one-line reason on stderr and no robot motion.
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any, Sequence

from bt_arbrain import cli_hardware
from bt_arbrain.cli_hardware import HardwareCliError
from bt_arbrain.errors import ArbrainError

EXAMPLES = """\
examples:
  arbrain run "put all blocks in the bowl" --scene pick-place --seed 3 --json
  arbrain run "put the red and blue blocks in the bowl" --scene pick-place --scene-opt blocks=5
  arbrain run "build a pyramid" --scene pyramid-irregular --show-tree --log run.jsonl
  arbrain run "clean the whiteboard" --scene clean-board --record clean.mp4
  arbrain run "put the yellow block on the green block" --scene tabletop --scene-opt blocks=yellow,green,red
  arbrain run --goals task.json --scene tabletop --scene-opt blocks=red,green,blue --scene-opt bowls=yellow
  arbrain run "build a pyramid" --scene pyramid-flat --save-tree plan.yaml
  arbrain exec plan.yaml --scene pyramid-flat
  arbrain tree show trees/root.yaml
  arbrain tree nodes
  arbrain skills
  arbrain eval --scene pick-place --trials 10 --workers 2 --out runs/pp
  arbrain eval --soak 20 --scene tabletop --seed 3 --fault actuation-noise --out runs/soak
  arbrain bench controller --json
  arbrain bench language --json
  arbrain session --scene tabletop --scene-opt blocks=red,green,blue --scene-opt bowls=red,blue
  arbrain session --scene tabletop --script commands.txt --json
  arbrain skill run lift --xi z=0.35 --robot franka --robot-ip 172.16.0.2
  arbrain calibrate-camera --out cam.json
  arbrain run "put all blocks in the bowl" --robot franka --robot-ip 172.16.0.2 --camera realsense \
      --camera-calibration cam.json
"""


class CliError(ArbrainError):
    """Bad input at the command line: one line on stderr, exit 2."""


def _scene_opts(pairs: Sequence[str]) -> tuple[tuple[str, str], ...]:
    out = []
    for pair in pairs:
        if "=" not in pair:
            raise CliError(f"--scene-opt expects KEY=VALUE, got {pair!r}")
        key, value = pair.split("=", 1)
        out.append((key.strip(), value.strip()))
    return tuple(out)


def _trial_args(p: argparse.ArgumentParser) -> None:
    from bt_arbrain.eval.trial import FAULTS, PLANNERS, SCENES, VARIANTS

    p.add_argument("--scene", default="pick-place", help=f"one of {', '.join(SCENES)} (default pick-place)")
    p.add_argument("--seed", type=int, default=0, help="scene seed: same seed, same scene (default 0)")
    p.add_argument("--scene-opt", action="append", default=[], metavar="KEY=VALUE",
                   help="scene option, e.g. blocks=5, colors=red,blue, irregular=3 (docs/sim.md)")
    p.add_argument("--planner", default="rules",
                   help=f"grounding backend: {', '.join(PLANNERS)} (default rules, offline)")
    p.add_argument("--variant", default="full", help=f"ablation: {', '.join(VARIANTS)}")
    p.add_argument("--fault", default="none", help=f"injected disturbance: {', '.join(FAULTS)}")
    p.add_argument("--show-tree", action="store_true", help="draw the behaviour tree live as statuses change")
    p.add_argument("--gui", action="store_true", help="open the pybullet GUI (needs a display)")
    p.add_argument("--record", metavar="FILE.mp4",
                   help="write a captioned video of the run (robot time, goals verified, replans, running action)")
    p.add_argument("--record-view", default="perspective", choices=("perspective", "overhead"),
                   help="--record films the arm and table in perspective (default) or the brain's overhead camera")
    p.add_argument("--log", metavar="FILE.jsonl", help="record every node status transition")
    p.add_argument("--rerun", metavar="FILE.rrd",
                   help="write a Rerun recording: frames, segments, objects, plans, the hand's path, forces, joints "
                        "and the tree's transitions on the robot clock (open with `rerun FILE.rrd`; needs the "
                        "rerun extra)")
    p.add_argument("--rerun-connect", metavar="ADDR",
                   help="stream the recording live to a running Rerun viewer, e.g. "
                        "rerun+http://127.0.0.1:9876/proxy")
    p.add_argument("--goals", metavar="TASK.json",
                   help="carry out a task written in the goal language (docs/goal-language.md) instead of "
                        "grounding the command")
    p.add_argument("--expect", metavar="GOALS.json",
                   help="what the referee expects, in the goal language; without it a command other than the "
                        "scene's default is judged against the brain's own grounding (and says so)")
    p.add_argument("--cost", default="paper", metavar="MODEL",
                   help="what selection minimises: paper (the paper's α_d, α_θ, α_g), calibrated (per-skill "
                        "times fitted on this simulator) or a file from calibrate --per-skill --out")
    p.add_argument("--json", action="store_true", help="print the result as one JSON object (last line)")
    cli_hardware.add_robot_args(p)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="arbrain",
        description="Language commands to verified robot actions: perceive, ground, compose, select by cost, "
                    "execute as a behaviour tree with verification guards and replanning (ActionReasoning 2.0).",
        epilog=EXAMPLES, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="cmd", required=True, metavar="COMMAND")

    run = sub.add_parser("run", help="carry out a language command in a simulated scene",
                         description="Perceive the scene, ground COMMAND, plan, and execute with verification.")
    run.add_argument("command", nargs="?", help='e.g. "put all blocks in the bowl" (may be left out with --goals)')
    _trial_args(run)
    run.add_argument("--save-tree", metavar="FILE.yaml", help="save the first compiled plan as a tree file")

    ex = sub.add_parser("exec", help="run a saved tree file",
                        description="Execute TREE.yaml (e.g. from run --save-tree).")
    ex.add_argument("tree", help="tree YAML file")
    ex.add_argument("--command", dest="command_text", default="", help="command to ground (default: the file's)")
    _trial_args(ex)

    tree = sub.add_parser("tree", help="show or validate a tree file, or list the node types",
                          description="show FILE: the tree as an outline; validate FILE: every node against its "
                                      "type's manifest and the blackboard data flow, errors as file:line: key: reason; "
                                      "nodes: every node type with its parameters and ports.")
    tree.add_argument("action", choices=("show", "validate", "nodes"))
    tree.add_argument("file", nargs="?", help="tree YAML file (show, validate)")

    sub.add_parser("skills", help="list the atomic action library")

    ev = sub.add_parser("eval", help="run the paper's evaluation protocol (SR, TP, time)")
    ev.add_argument("--scene", action="append", default=[],
                    help="scene (repeatable; default the paper's four; tabletop runs its command set: seed s is "
                         "category s mod 13; tabletop:CATEGORY one category of it, e.g. tabletop:swap, extras "
                         "included: sim/tasks/tabletop.py, docs/sim.md)")
    ev.add_argument("--variant", action="append", default=[], help="variant (repeatable; default full)")
    ev.add_argument("--fault", action="append", default=[], help="fault (repeatable; default none)")
    ev.add_argument("--planner", default="rules")
    ev.add_argument("--trials", type=int, default=None, help="trials per condition (default: the paper's 10 / 5)")
    ev.add_argument("--first-seed", type=int, default=0,
                    help="seeds run from here (default 0); e.g. 20 with --trials 20 for held-out scenes 20-39")
    ev.add_argument("--workers", type=int, default=1, help="parallel worker processes")
    ev.add_argument("--out", required=True, help="output folder (trials.jsonl, summary.md/csv/json, plots)")
    ev.add_argument("--append", action="store_true",
                    help="add to a folder holding records of other code or trial definitions (they stay as they are)")
    ev.add_argument("--retry-errors", action="store_true", help="run again the trials whose record is a crash")
    ev.add_argument("--cost", default="paper", metavar="MODEL",
                    help="cost model selection minimises: paper, calibrated or a calibrate --per-skill file")
    ev.add_argument("--ray", nargs="?", const="", default=None, metavar="ADDRESS",
                    help="run the trials as Ray tasks (one per trial, each in a fresh worker process): on a local "
                         "instance with --workers CPUs, or on the cluster at ADDRESS (needs the ray extra)")
    ev.add_argument("--soak", type=int, metavar="N",
                    help="instead of a campaign: N commands in a row on one world never reset (one --scene, "
                         "default tabletop; --seed picks the world; a person scatters the pieces between "
                         "commands); writes soak.jsonl and summary.md/json to --out")
    ev.add_argument("--seed", type=int, default=0, help="--soak: the world's seed (default 0)")

    bench = sub.add_parser("bench", help="speed and accuracy benchmarks")
    bench.add_argument("which", choices=("controller", "perception", "planning", "language", "trial", "franka"))
    bench.add_argument("--json", action="store_true", help="print one JSON object")
    bench.add_argument("--planner", default="rules",
                       help="language: the grounder over the corpus (rules; anthropic / openai live when configured)")
    bench.add_argument("--replay", action="store_true",
                       help="language: an LLM planner answers from the recorded replies (no network)")
    bench.add_argument("--corpus", metavar="FILE.yaml",
                       help="language: another corpus (default tests/language/corpus.yaml)")
    bench.add_argument("--robot-ip", metavar="ADDR",
                       help="franka: the arm, or a running franky-sim (`franky-sim` prints its address)")
    bench.add_argument("--scene-opt", action="append", default=[], metavar="KEY=VALUE",
                       help="trial: a scene option for every timed trial, e.g. control_substeps=2 (docs/sim.md)")

    ses = sub.add_parser("session", help="commands one after another on the same simulated world",
                         description="Read commands one per line (a prompt on a terminal, stdin otherwise, or "
                                     "--script FILE) and carry out each on the same world, never reset; print each "
                                     "command's verdict (grounded goals, success by the referee, time).")
    ses.add_argument("--scene", default="tabletop", help="scene (default tabletop)")
    ses.add_argument("--seed", type=int, default=0, help="scene seed (default 0)")
    ses.add_argument("--scene-opt", action="append", default=[], metavar="KEY=VALUE", help="scene option (docs/sim.md)")
    ses.add_argument("--planner", default="rules", help="grounding backend: rules, anthropic, openai (default rules)")
    ses.add_argument("--script", metavar="FILE", help="commands from a file (one per line; '#' comments; a JSON line "
                                                      "{\"command\", \"expect\"} carries an expectation)")
    ses.add_argument("--gui", action="store_true", help="open the pybullet GUI (needs a display)")
    ses.add_argument("--json", action="store_true", help="one JSON record per command")
    ses.add_argument("--rerun", metavar="FILE.rrd", help="log every command to one Rerun recording (rerun extra)")
    ses.add_argument("--rerun-connect", metavar="ADDR", help="stream the recording to a running Rerun viewer")
    cli_hardware.add_robot_args(ses)
    cli_hardware.add_skill_parser(sub)
    cli_hardware.add_calibrate_camera_parser(sub)

    cal = sub.add_parser("calibrate", help="fit the cost coefficients from logged executions",
                         description="Fit the paper's cost form t = α_d d + α_θ θ + α_g g to executed actions "
                                     "(one set of α for all), or with --per-skill a time model per skill kind with "
                                     "its fit quality (R² per action, plan-level error, cross-validated) that "
                                     "--cost FILE selects with.")
    cal.add_argument("files", nargs="+", help="trials.jsonl files from arbrain eval")
    cal.add_argument("--intercept", action="store_true",
                     help="also fit a constant time per action (the paper's model has none)")
    cal.add_argument("--per-skill", action="store_true",
                     help="fit t = c0 + α_d d + α_θ θ + α_g g per skill kind (a model --cost can use)")
    cal.add_argument("--out", metavar="FILE.json", help="--per-skill: write the model here (for --cost FILE.json)")
    cal.add_argument("--json", action="store_true")
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return COMMANDS[args.cmd](args)
    except (CliError, HardwareCliError) as exc:
        print(f"arbrain: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("arbrain: interrupted", file=sys.stderr)
        return 130


def _print_result(result: dict[str, Any], as_json: bool) -> int:
    if as_json:
        print(json.dumps(result))
    else:
        verdict = "SUCCESS" if result["success"] else "FAILED"
        print(f"{verdict}: task progress {result['task_progress']:.1f}% (referee), {result['sim_time_s']:.1f} s "
              f"simulated, {result['wall_time_s']:.1f} s wall, {result['actions_executed']} actions, "
              f"{result['replans']} replans, predicted plan cost {result['plan_cost_s']:.1f} s")
        if result["failure_reason"]:
            print(f"reason: {result['failure_reason']}")
    return 0 if result["success"] else 1


def _task_file(path: str | None, what: str) -> str:
    """The goal-language JSON of a --goals / --expect file, checked ("file: path: reason")."""
    if not path:
        return ""
    from bt_arbrain.goal_language import GoalLanguageError, parse_task

    try:
        text = Path(path).read_text()
        parse_task(json.loads(text))
    except OSError as exc:
        raise CliError(f"{path}: cannot read the {what} file ({exc.strerror})") from None
    except json.JSONDecodeError as exc:
        raise CliError(f"{path}: not JSON (line {exc.lineno}: {exc.msg})") from None
    except GoalLanguageError as exc:
        raise CliError(f"{path}: {exc}") from None
    return text


def _run_trial(args: argparse.Namespace, command: str, tree_file: str | None = None) -> int:
    if cli_hardware.on_hardware(args):
        return cli_hardware.run_on_hardware(args, command, tree_file)
    from bt_arbrain.eval.trial import BadInput, RunOptions, TrialSpec, run_trial

    spec = TrialSpec(scene=args.scene, seed=args.seed, variant=args.variant, planner=args.planner,
                     fault=args.fault, command=command, scene_opts=_scene_opts(args.scene_opt),
                     goals=_task_file(args.goals, "task"), expect=_task_file(args.expect, "expectation"),
                     cost=args.cost)
    _check_rerun(args)
    options = RunOptions(show_tree=args.show_tree, log_path=args.log, record_path=args.record,
                         record_view=args.record_view, gui=args.gui,
                         rerun_path=args.rerun, rerun_connect=args.rerun_connect,
                         save_tree=getattr(args, "save_tree", None), tree_file=tree_file,
                         tree_stream=sys.stderr if args.json else sys.stdout)
    try:
        result = run_trial(spec, options)
    except BadInput as exc:
        raise CliError(str(exc)) from None
    return _print_result(result, args.json)


def _check_rerun(args: argparse.Namespace) -> None:
    """A recording needs the rerun extra: say so before anything runs."""
    if not (getattr(args, "rerun", None) or getattr(args, "rerun_connect", None)):
        return
    _need_extra("rerun", "--rerun", "the Rerun SDK", "rerun")


def _need_extra(module: str, flag: str, what: str, extra: str) -> None:
    """An optional extra a flag needs: say so before anything runs (exit 2)."""
    import importlib.util

    if importlib.util.find_spec(module) is None:
        raise CliError(f"{flag} needs {what}: pip install 'bt_arbrain[{extra}]'")


def cmd_run(args: argparse.Namespace) -> int:
    if args.command is None and not args.goals:
        raise CliError('say what to do: a command, e.g. "put all blocks in the bowl", or --goals TASK.json')
    if args.command is not None and not args.command.strip():
        raise CliError('the command is empty: say what to do, e.g. "put all blocks in the bowl"')
    return _run_trial(args, args.command or "")


def cmd_exec(args: argparse.Namespace) -> int:
    from bt_arbrain.bt import TreeError, load_tree
    from bt_arbrain.bt.yaml_io import read_command

    try:
        load_tree(args.tree)
        command = args.command_text or read_command(args.tree)
    except TreeError as exc:
        raise CliError(str(exc)) from None
    if not command:
        raise CliError(f"{args.tree}: command: the file names no command; pass --command")
    return _run_trial(args, command, tree_file=args.tree)


def cmd_tree(args: argparse.Namespace) -> int:
    from bt_arbrain.bt import TreeError, load_tree, node_types, outline

    if args.action == "nodes":
        print("\n\n".join(cls.manifest.describe() for cls in sorted(node_types(), key=lambda c: c.manifest.name)))
        return 0
    if not args.file:
        raise CliError(f"tree {args.action}: name the tree file, e.g. arbrain tree {args.action} trees/root.yaml")
    try:
        spec = load_tree(args.file)
    except TreeError as exc:
        raise CliError(str(exc)) from None
    if args.action == "show":
        print(outline(spec))
    else:
        inputs = f"; input ports: {', '.join(spec.ports)}" if spec.ports else ""
        print(f"{args.file}: valid ({sum(1 for _ in spec.walk())} nodes{inputs})")
    return 0


def cmd_skills(_args: argparse.Namespace) -> int:
    from bt_arbrain import skills

    print(skills.describe())
    return 0


def cmd_eval(args: argparse.Namespace) -> int:
    if args.soak is not None:
        return _soak(args)
    if args.ray is not None:
        _need_extra("ray", "--ray", "Ray", "ray")
    from bt_arbrain.eval.campaign import run_campaign
    from bt_arbrain.eval.protocol import PAPER_SCENES
    from bt_arbrain.eval.report import write_reports

    try:
        result = run_campaign(scenes=args.scene or list(PAPER_SCENES), variants=args.variant or ["full"],
                              faults=args.fault or ["none"], planner=args.planner, trials=args.trials,
                              out_dir=args.out, workers=args.workers, first_seed=args.first_seed,
                              append=args.append, retry_errors=args.retry_errors, cost=args.cost, ray=args.ray)
    except ValueError as exc:
        raise CliError(str(exc)) from None
    paths = write_reports(args.out)
    ok = sum(1 for r in result.records if r.get("success"))
    print(f"{len(result.records)} trials ({result.ran} run, {result.skipped} already stored) in "
          f"{result.wall_time_s:.0f} s wall: {ok} succeeded (referee). Report: {paths['markdown']}")
    return 0


def _soak(args: argparse.Namespace) -> int:
    from bt_arbrain.eval.soak import run_soak
    from bt_arbrain.eval.trial import BadInput

    if len(args.scene) > 1 or len(args.fault) > 1 or args.variant:
        raise CliError("--soak runs one world: give at most one --scene and one --fault, and no --variant")
    scene = args.scene[0] if args.scene else "tabletop"
    try:
        summary = run_soak(scene, args.soak, seed=args.seed, fault=args.fault[0] if args.fault else "none",
                           planner=args.planner, out=args.out)
    except BadInput as exc:
        raise CliError(str(exc)) from None
    margin = summary["joint_margin_rad"]
    print(f"soak: {summary['succeeded']}/{summary['commands']} commands succeeded (referee) on one {scene} world, "
          f"smallest joint margin {margin if margin is not None else '-'} rad, {summary['replans']} replans, "
          f"{summary['wall_time_s']:.0f} s wall. Report: {Path(args.out) / 'summary.md'}")
    return 0 if summary["succeeded"] == summary["commands"] else 1


def cmd_bench(args: argparse.Namespace) -> int:
    import importlib

    module = importlib.import_module(f"bt_arbrain.eval.bench_{args.which}")
    if args.which == "language":
        try:
            result = module.run(planner=args.planner, corpus=args.corpus, replay=args.replay)
        except (OSError, ValueError) as exc:
            raise CliError(str(exc)) from None
        if "skipped" in result:
            print(f"arbrain: bench language: {result['skipped']}", file=sys.stderr)
    elif args.which == "franka":
        if not args.robot_ip:
            raise CliError("bench franka needs --robot-ip ADDR (an arm, or a running franky-sim)")
        try:
            result = module.run(args.robot_ip)
        except ValueError as exc:  # FrankaUnavailable
            raise CliError(str(exc)) from None
    elif args.which == "trial":
        result = module.run(scene_opts=_scene_opts(args.scene_opt))
    else:
        if args.scene_opt:
            raise CliError(f"--scene-opt is for bench trial, not bench {args.which}")
        result = module.run()
    print(json.dumps(result) if args.json else json.dumps(result, indent=2))
    return 0


def cmd_session(args: argparse.Namespace) -> int:
    from bt_arbrain.eval.session import interactive_lines, run_session
    from bt_arbrain.eval.trial import BadInput

    try:
        if args.script:
            try:
                lines = Path(args.script).read_text().splitlines()
            except OSError as exc:
                raise CliError(f"{args.script}: cannot read the script ({exc.strerror})") from None
        else:
            lines = interactive_lines(sys.stdin)
        if cli_hardware.on_hardware(args):
            return cli_hardware.session_on_hardware(args, lines)
        _check_rerun(args)
        records = run_session(args.scene, args.seed, _scene_opts(args.scene_opt), lines, planner=args.planner,
                              as_json=args.json, gui=args.gui, rerun_path=args.rerun,
                              rerun_connect=args.rerun_connect)
    except BadInput as exc:
        raise CliError(str(exc)) from None
    ran = [r for r in records if r["grounded"] is not None]
    return 0 if all(r["success"] for r in ran) else 1


def cmd_calibrate(args: argparse.Namespace) -> int:
    from bt_arbrain.eval.calibrate import calibrate_from_files, calibrate_per_skill_from_files

    if args.out and not args.per_skill:
        raise CliError("--out writes a per-skill model: add --per-skill")
    try:
        result = calibrate_per_skill_from_files(args.files) if args.per_skill else \
            calibrate_from_files(args.files, fit_intercept=args.intercept)
        if args.out:
            Path(args.out).write_text(json.dumps(result, indent=2) + "\n")
    except (OSError, ValueError) as exc:
        raise CliError(str(exc)) from None
    print(json.dumps(result) if args.json else json.dumps(result, indent=2))
    return 0


COMMANDS = {"run": cmd_run, "exec": cmd_exec, "tree": cmd_tree, "skills": cmd_skills, "eval": cmd_eval,
            "bench": cmd_bench, "session": cmd_session, "calibrate": cmd_calibrate,
            "skill": cli_hardware.cmd_skill, "calibrate-camera": cli_hardware.cmd_calibrate_camera}

if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())

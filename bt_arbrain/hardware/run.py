"""A command carried out on hardware: the same brain, tree and guards as in simulation,
on a `Robot` and a `Camera` that are real.

There is no referee on hardware: the record says so (`"judged_against": "none"`), and
`success` is the brain's own verdict, the goals verified from its refreshed observations.
A request that cannot run (no plan, a bad tree) is refused before anything moves; an arm
that stops a motion (`FrankaFault`) ends the run with its one-line reason.
"""
from __future__ import annotations

import time
from dataclasses import dataclass
from typing import IO, Any, Callable, Iterable

from ..bt import Brain, BrainConfig, PlanningFailed, Runner, TransitionLog, TreeError, TreeView
from ..bt.tree_file import prepare_tree_file
from ..control.margin import MarginWatch
from ..errors import ArbrainError
from ..grounding import make_grounder
from ..robot import Camera, Robot
from ..selection import cost_model


class RefusedOnHardware(ArbrainError, ValueError):
    """The command cannot be run (nothing was moved): exit 2."""


@dataclass(frozen=True)
class HardwareRunOptions:
    """planner: grounding backend; cost: selection's cost model name; tree_file: a saved
    tree to execute (`exec`); show_tree: draw the tree live on `tree_stream`; log_path:
    transition log (JSONL)."""

    planner: str = "rules"
    tree_file: str | None = None
    cost: str = "paper"
    show_tree: bool = False
    log_path: str | None = None
    tree_stream: IO[str] | None = None


def run_command(robot: Robot, camera: Camera, command: str, options: HardwareRunOptions = HardwareRunOptions()
                ) -> dict[str, Any]:
    """Perceive, ground `command`, plan, and execute with verification on robot + camera.
    Returns the run's record (the simulator's fields that need a referee are absent)."""
    try:
        log = open(options.log_path, "w") if options.log_path else None
    except OSError as exc:
        raise RefusedOnHardware(f"{options.log_path}: cannot write the log ({exc.strerror})") from None
    try:
        config = BrainConfig(planner=options.planner, cost_model=cost_model(options.cost))
        brain = Brain(robot, camera, command, config, make_grounder(options.planner))
        brain.perceive_scene()
        first = brain.make_plan()
        root_file, plan_spec = prepare_tree_file(options.tree_file, brain) if options.tree_file else (None, None)
        runner = Runner(brain, first, root_file=root_file, plan_spec=plan_spec)
    except (PlanningFailed, TreeError, ValueError) as exc:
        if log is not None:
            log.close()
        raise RefusedOnHardware(str(exc)) from None
    wall0, t0 = time.perf_counter(), robot.time()
    margins = MarginWatch(brain.kinematics.limits)
    runner.observe(lambda _tree: margins.add(robot.joint_positions()))
    if options.show_tree and options.tree_stream is not None:
        runner.observe(TreeView(options.tree_stream, status_line=runner.status_line))
    try:
        if log is not None:
            runner.observe(TransitionLog(log, clock=robot.time))
        outcome = runner.run()
    finally:
        if log is not None:
            log.close()
    return {
        "command": command,
        "planner": options.planner,
        "cost": options.cost,
        "success": outcome.success,
        "judged_against": "none",
        "robot_time_s": round(robot.time() - t0, 3),
        "wall_time_s": round(time.perf_counter() - wall0, 3),
        "replans": brain.record.replans,
        "actions_executed": len(brain.record.actions),
        "plan_cost_s": round(float(first.sequence.cost), 3),
        "failure_reason": "" if outcome.success else outcome.reason,
        "joint_margin_rad": round(margins.worst.margin, 4) if margins.worst else None,
        "actions": [{"kind": a.kind, "target": a.target, "status": a.status} for a in brain.record.actions],
    }


def run_session(robot: Robot, camera: Camera, lines: Iterable[str], options: HardwareRunOptions = HardwareRunOptions(),
                on_record: Callable[[dict[str, Any]], None] = lambda record: None) -> list[dict[str, Any]]:
    """Commands one after another on the same arm and camera (blank lines and # comments
    skipped); a refused command is recorded with its reason and the session goes on.
    `on_record` sees each record as its command ends."""
    records: list[dict[str, Any]] = []
    for line in lines:
        command = line.strip()
        if not command or command.startswith("#"):
            continue
        try:
            records.append(run_command(robot, camera, command, options))
        except RefusedOnHardware as exc:
            records.append({"command": command, "success": False, "refused": str(exc), "judged_against": "none"})
        on_record(records[-1])
    return records

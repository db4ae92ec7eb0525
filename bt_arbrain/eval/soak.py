"""A long-run soak: N commands in a row on one world that is never reset.

    arbrain eval --soak 20 --scene tabletop --seed 3 --out runs/soak
    arbrain eval --soak 20 --scene pyramid-flat --fault actuation-noise --out runs/soak-pyr

A campaign trial starts from a fresh world; a robot in a lab does not. The soak runs one
command after another as an interactive session does (`eval.session.Session`): the arm
starts each command where the last one left it, and nothing the brain learnt or drifted
into is cleared. Between two commands a person undoes the result (`faults.undo`): takes
whatever is in the hand, scatters the pieces over the table, writes on the board again.

The command is the scene's: a paper scene's default command, judged by its own referee on
the first command and then against the scene's default goals (`default_goals`, read from
the scene, never from the grounding); a tabletop seed's command-set entry, judged against
the set's expectation. A trial fault (`--fault`) is injected once on the world and ticked
through every command, as in a trial.

Records (`soak.jsonl`, one per command): the session's command record (success, progress,
replans, sim and wall time, joint-limit margin) with "scene", "seed", "fault", "undone"
(the person's moves before it) and "faults_injected" (the fault's records during it).
`summary.json` / `summary.md`: per-command success, the smallest joint margin of the run,
replans and time.
"""
from __future__ import annotations

import json
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable

import numpy as np

from bt_arbrain.eval.faults import FaultSchedule
from bt_arbrain.eval.faults.undo import undo_result
from bt_arbrain.eval.progress import Progress, format_duration
from bt_arbrain.eval.session import Line, Session
from bt_arbrain.eval.trial import DEFAULT_COMMANDS, BadInput, TrialSpec, validate_spec
from bt_arbrain.goal_language import task_to_json
from bt_arbrain.sim.goal_referee import default_goals
from bt_arbrain.sim.tasks import tabletop_trial

#: The person's scatter draws are seeded apart from the scene's and the fault's: seed + this.
UNDO_SEED_OFFSET = 20_000


@dataclass(frozen=True)
class SoakPlan:
    """What a soak repeats: the scene and its options, the command and what the referee
    expects of it (JSON text; "" for the scene's own task on a paper scene)."""

    scene: str
    seed: int
    command: str
    scene_opts: tuple[tuple[str, str], ...] = ()
    category: str = ""


def soak_plan(scene: str, seed: int) -> SoakPlan:
    """The command a soak of `scene` repeats: the paper's default command, or the tabletop
    command-set entry of `seed` (its scene options and command). BadInput for a scene with
    neither."""
    if scene == "tabletop":
        trial = tabletop_trial(seed)
        return SoakPlan(scene, seed, trial.command, tuple(sorted(trial.scene_options.items())), trial.category)
    if scene not in DEFAULT_COMMANDS:
        raise BadInput(f"a soak needs a scene with a default command or a command set, not {scene!r}")
    return SoakPlan(scene, seed, DEFAULT_COMMANDS[scene])


def _expectation(plan: SoakPlan, session: Session) -> dict[str, Any]:
    """What the referee expects of every command: the command set's goals, or the scene's
    default goals (read from the world, not from any grounding)."""
    if plan.scene == "tabletop":
        return tabletop_trial(plan.seed).expected
    spec = default_goals(session.scene)
    if spec is None:
        raise BadInput(f"the {plan.scene} scene has no default goals to judge a soak by")
    return task_to_json(spec)


def summarize(records: list[dict[str, Any]]) -> dict[str, Any]:
    """Per-command success, the smallest joint-limit margin, replans and time of a soak."""
    n = len(records)
    margins = [(r["joint_margin_rad"], r["joint_margin_joint"]) for r in records
               if r.get("joint_margin_rad") is not None]
    worst = min(margins, default=(None, None))
    return {
        "commands": n,
        "succeeded": sum(bool(r["success"]) for r in records),
        "success_rate": sum(bool(r["success"]) for r in records) / n if n else 0.0,
        "mean_task_progress": float(np.mean([r["task_progress"] for r in records])) if n else 0.0,
        "joint_margin_rad": worst[0], "joint_margin_joint": worst[1],
        "replans": sum(int(r["replans"]) for r in records),
        "sim_time_s": round(sum(float(r["sim_time_s"]) for r in records), 3),
        "wall_time_s": round(sum(float(r["wall_time_s"]) for r in records), 3),
        "failures": [{"index": r["index"], "reason": r["failure_reason"]} for r in records if not r["success"]],
    }


def summary_markdown(summary: dict[str, Any], plan: SoakPlan, fault: str) -> str:
    """The summary as a short Markdown report."""
    margin = summary["joint_margin_rad"]
    lines = [f"# Soak: {summary['commands']} commands on one {plan.scene} world (seed {plan.seed}, fault {fault})",
             "", f"Command: \"{plan.command}\"", "",
             "| commands | succeeded | success | mean TP | min joint margin | replans | sim time | wall time |",
             "|---:|---:|---:|---:|---:|---:|---:|---:|",
             f"| {summary['commands']} | {summary['succeeded']} | {100 * summary['success_rate']:.0f} % | "
             f"{summary['mean_task_progress']:.1f} % | "
             + (f"{margin:.3f} rad (joint {summary['joint_margin_joint']})" if margin is not None else "-")
             + f" | {summary['replans']} | {summary['sim_time_s']:.0f} s | {format_duration(summary['wall_time_s'])} |"]
    if summary["failures"]:
        lines += ["", "Failed commands:", ""] + [f"- #{f['index']}: {f['reason']}" for f in summary["failures"]]
    return "\n".join(lines) + "\n"


def _line(record: dict[str, Any]) -> str:
    """One progress line per command."""
    verdict = "success" if record["success"] else f"failure ({record['failure_reason']})"
    margin = record.get("joint_margin_rad")
    return (f"command {record['index']}: {verdict} TP={record['task_progress']:.1f}% replans={record['replans']}"
            f" margin={margin if margin is not None else '-'} wall={record['wall_time_s']:.1f}s")


def run_soak(scene: str, n: int, seed: int = 0, fault: str = "none", planner: str = "rules",
             out: str | Path | None = None, progress: bool = True,
             on_record: Callable[[dict[str, Any]], None] | None = None) -> dict[str, Any]:
    """Run `n` commands on one world with a person undoing each result; the summary (and,
    with `out`, soak.jsonl, summary.json and summary.md written there)."""
    if n < 1:
        raise BadInput("--soak needs at least one command")
    plan = soak_plan(scene, seed)
    validate_spec(TrialSpec(scene=scene, seed=seed, planner=planner, fault=fault, command=plan.command))
    folder = Path(out) if out is not None else None
    if folder is not None:
        folder.mkdir(parents=True, exist_ok=True)
    stream = open(folder / "soak.jsonl", "w") if folder is not None else None
    bar = Progress(n, enabled=progress, describe=_line)
    records: list[dict[str, Any]] = []
    try:
        with Session(scene, seed, plan.scene_opts, planner) as session:
            expected = _expectation(plan, session)
            faults = FaultSchedule(TrialSpec(scene=scene, seed=seed, fault=fault), session.scene)
            session.observers.append(lambda _tree: faults.tick())
            rng = np.random.default_rng(UNDO_SEED_OFFSET + seed)
            for i in range(n):
                wall0 = time.perf_counter()
                undone = undo_result(session.scene, rng) if i else []
                seen = len(faults.injected)
                record = session.run(Line(plan.command, expected))
                record.update(scene=scene, seed=seed, fault=fault, category=plan.category, undone=undone,
                              faults_injected=faults.injected[seen:] if i else faults.injected,
                              wall_time_s=round(time.perf_counter() - wall0, 3))
                records.append(record)
                if stream is not None:
                    stream.write(json.dumps(record) + "\n")
                    stream.flush()
                if on_record is not None:
                    on_record(record)
                bar.update(record)
    finally:
        bar.close()
        if stream is not None:
            stream.close()
    summary = {"scene": scene, "seed": seed, "fault": fault, "command": plan.command, **summarize(records)}
    if folder is not None:
        (folder / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
        (folder / "summary.md").write_text(summary_markdown(summary, plan, fault))
    return summary


__all__ = ["SoakPlan", "UNDO_SEED_OFFSET", "run_soak", "soak_plan", "summarize", "summary_markdown"]

"""Evaluation campaigns: scenes × variants × faults × N seeded trials, resumable.

Each finished trial is appended to `out_dir/trials.jsonl` at once (see `store`), and a rerun
with the same out_dir skips every trial already stored, so an interrupted campaign loses
nothing. A trial that raises becomes a failed record; it never aborts the campaign.

Trials run one per fresh process (spawn) so no simulator client, py_trees blackboard or other
module state leaks from one trial into the next; `workers=0` runs them in this process instead
(debugging, and trial functions that cannot be pickled).
"""
from __future__ import annotations

import hashlib
import json
import multiprocessing as mp
import multiprocessing.connection
import signal
import time
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any, Callable, Iterable

from bt_arbrain.eval.progress import Progress
from bt_arbrain.eval.protocol import DEFAULT_TRIALS, FAULTS, PLANNERS, SCENES, VARIANTS, check_names
from bt_arbrain.eval.ray_runner import run_in_ray
from bt_arbrain.eval.store import TRIALS_FILE, TrialKey, append_record, load_records
from bt_arbrain.eval.trial import TrialSpec, run_trial, validate_spec
from bt_arbrain.eval.version import code_version
from bt_arbrain.sim.tasks import CATEGORIES, TabletopTrial, tabletop_trial

#: A trial function: takes a TrialSpec-like object (the attributes of `TrialKey`) and returns
#: the trial's --json record.
TrialFn = Callable[[Any], dict[str, Any]]


@dataclass
class CampaignResult:
    """What a campaign ran: its planned trials' records in plan order (stored ones included)."""

    out_dir: Path
    records: list[dict[str, Any]]
    ran: int  # trials run by this call
    skipped: int  # trials found already stored and not rerun
    wall_time_s: float  # wall-clock seconds of this call


#: Trials per condition of one tabletop category ("tabletop:swap") when none are asked for.
CATEGORY_TRIALS = 10


def trials_for(scene: str, trials: int | None) -> int:
    """N for a scene: `trials` when given, else the paper's count (10, or 5 per pyramid
    condition), 26 for the tabletop command set, CATEGORY_TRIALS for one of its categories."""
    if trials is not None:
        return trials
    return CATEGORY_TRIALS if ":" in scene else DEFAULT_TRIALS[scene]


def check_scenes(scenes: list[str]) -> None:
    """ValueError naming the first unknown scene, or unknown tabletop category
    ("tabletop:CATEGORY" runs one category of the command set, extras included)."""
    check_names("scene", [s.partition(":")[0] for s in scenes], SCENES)
    for scene in scenes:
        family, colon, category = scene.partition(":")
        if colon and (family != "tabletop" or category not in CATEGORIES):
            raise ValueError(f"unknown scene {scene!r}: a command-set category is tabletop:NAME, NAME one of "
                             f"{', '.join(CATEGORIES)}")


def plan_trials(scenes: Iterable[str], variants: Iterable[str], trials: int | None,
                faults: Iterable[str] = ("none",), planner: str = "rules", first_seed: int = 0,
                cost: str = "paper") -> list[TrialKey]:
    """The campaign's trials. Seeds first_seed..first_seed+N-1 per condition: every variant
    and fault of a scene sees the same N initial scenes, so their differences are paired
    comparisons (a later first_seed gives held-out scenes)."""
    scenes, variants, faults = list(scenes), list(variants), list(faults)
    check_scenes(scenes)
    check_names("variant", variants, VARIANTS)
    check_names("fault", faults, FAULTS)
    check_names("planner", [planner], PLANNERS)
    if trials is not None and trials < 1:
        raise ValueError(f"trials must be at least 1, got {trials}")
    if first_seed < 0:
        raise ValueError(f"first seed must be >= 0, got {first_seed}")
    return [TrialKey(scene, variant, planner, fault, seed, cost)
            for scene in scenes for variant in variants for fault in faults
            for seed in range(first_seed, first_seed + trials_for(scene, trials))]


def failure_record(key: TrialKey, reason: str, wall_time_s: float) -> dict[str, Any]:
    """The record of a trial that produced none (it raised, or its process died)."""
    return {**key.fields(), "command": "", "success": False, "task_progress": 0.0,
            "sim_time_s": None, "wall_time_s": wall_time_s, "replans": 0, "actions_executed": 0,
            "plan_cost_s": None, "failure_reason": reason, "sticky_grasp": None, "actions": [],
            "error": True}


def execute_trial(run_trial: TrialFn, key: TrialKey, stamp: dict[str, str] | None = None) -> dict[str, Any]:
    """Run one trial; an exception becomes a failed record. The key's fields overwrite the
    record's so that the store always keys it as planned; `stamp` (the trial's definition
    and the code version) is added to it."""
    start = time.monotonic()
    try:
        record = dict(run_trial(key))
    except Exception as exc:  # a crashing trial is a result (a failure), not a campaign error
        record = failure_record(key, f"error: {type(exc).__name__}: {exc}", time.monotonic() - start)
    record.setdefault("wall_time_s", time.monotonic() - start)
    record.update(key.fields())
    record.update(stamp or {})
    return record


class StoreMismatch(ValueError):
    """The output folder holds records another definition of a trial or another code
    version produced (exit 2): mixing them would make the report mean nothing."""


def definition(key: TrialKey, real: bool) -> str:
    """A digest of everything that defines a trial: for the project's trials the whole
    TrialSpec its key expands to (command, scene options, goals, expectation, planner,
    variant, fault, seed), for another trial function the key itself."""
    fields = asdict(trial_spec(key)) if real else key.fields()
    return hashlib.sha256(json.dumps(fields, sort_keys=True).encode()).hexdigest()[:16]


def _stale(stored: dict[TrialKey, dict[str, Any]], stamps: dict[TrialKey, dict[str, str]]) -> list[str]:
    """Why stored records do not belong with this campaign (empty when all do)."""
    out = []
    for key, record in stored.items():
        stamp = stamps.get(key)
        if stamp is None:
            continue  # another condition of the same folder: kept, not judged here
        if record.get("code_version") != stamp["code_version"]:
            out.append(f"{_label(key)} was run by code version {record.get('code_version', 'unknown')}")
        elif record.get("definition") != stamp["definition"]:
            out.append(f"{_label(key)} was defined differently (command, scene options or expectation)")
    return out


def _label(key: TrialKey) -> str:
    return f"{key.scene} {key.variant} {key.fault} seed {key.seed}"


def _command_set_trial(key: TrialKey) -> TabletopTrial | None:
    """The command-set trial of a tabletop key: scene "tabletop" (seed s: target category
    s mod 13) or "tabletop:CATEGORY" (that category, extras included); None for another
    scene. ValueError for an unknown category."""
    family, _, category = key.scene.partition(":")
    if family != "tabletop":
        return None
    return tabletop_trial(key.seed, category or None)


def trial_spec(key: TrialKey) -> TrialSpec:
    """The trial a campaign key stands for. A tabletop key takes its command, scene and
    expectation from the family's command set (`_command_set_trial`); the offline planner
    runs the set's goals where it cannot ground the command yet."""
    trial = _command_set_trial(key)
    if trial is None:
        return TrialSpec(**key.fields())
    expected = json.dumps(trial.expected)
    return TrialSpec(**{**key.fields(), "scene": "tabletop"}, command=trial.command,
                     scene_opts=tuple(sorted(trial.scene_options.items())),
                     goals=expected, goals_if_refused=True, expect=expected, expect_source="command set")


def run_real_trial(key: TrialKey) -> dict[str, Any]:
    """The project's trial runner."""
    return run_trial(trial_spec(key))


def stamp_of(key: TrialKey, real: bool, version: str) -> dict[str, str]:
    """What every record of the key carries, a crashed trial's included: the trial's
    definition, the code version and, for a tabletop trial of the project, its command-set
    category (so a trial that raised still counts in its category's row)."""
    stamp = {"definition": definition(key, real), "code_version": version}
    trial = _command_set_trial(key) if real else None
    if trial is not None:
        stamp["category"] = trial.category
    return stamp


def validate_real_trials(keys: Iterable[TrialKey]) -> None:
    """Check the planned trials with the trial runner's own rules (e.g. single-call needs an LLM
    planner) before anything runs; raises its BadInput (a ValueError)."""
    for key in keys:
        validate_spec(trial_spec(key))


def _child(conn: mp.connection.Connection, run_trial: TrialFn, key: TrialKey, stamp: dict[str, str]) -> None:
    # Ctrl-C reaches the whole process group: the parent stops the campaign (and terminates
    # this process), so the trial must not die here with a traceback of its own.
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        conn.send(execute_trial(run_trial, key, stamp))
    finally:
        conn.close()


def _run_in_processes(keys: list[TrialKey], run_trial: TrialFn, workers: int,
                      on_record: Callable[[dict[str, Any]], None], stamps: dict[TrialKey, dict[str, str]]) -> None:
    """Run each trial in its own spawned process, at most `workers` at a time."""
    ctx = mp.get_context("spawn")
    pending = list(keys)
    running: dict[mp.connection.Connection, tuple[mp.process.BaseProcess, TrialKey, float]] = {}
    try:
        while pending or running:
            while pending and len(running) < workers:
                key = pending.pop(0)
                receiver, sender = ctx.Pipe(duplex=False)
                proc = ctx.Process(target=_child, args=(sender, run_trial, key, stamps[key]), name=f"trial-{key.seed}")
                # the child inherits "ignore Ctrl-C" from its first instruction on (its imports
                # included); the parent keeps its own handler
                before = signal.signal(signal.SIGINT, signal.SIG_IGN)
                try:
                    proc.start()
                finally:
                    signal.signal(signal.SIGINT, before)
                sender.close()  # the child holds the only write end: its exit makes recv() see EOF
                running[receiver] = (proc, key, time.monotonic())
            for conn in mp.connection.wait(list(running)):
                proc, key, started = running.pop(conn)
                try:
                    record = conn.recv()
                except EOFError:
                    record = None
                conn.close()
                proc.join()
                if record is None:
                    record = {**failure_record(key, f"error: trial process exited with code {proc.exitcode}",
                                               time.monotonic() - started), **stamps[key]}
                on_record(record)
    finally:
        for proc, _, _ in running.values():
            proc.terminate()
            proc.join()


def run_campaign(scenes: Iterable[str], variants: Iterable[str], trials: int | None, out_dir: str | Path,
                 workers: int = 1, faults: Iterable[str] = ("none",),
                 planner: str = "rules", run_trial: TrialFn | None = None,
                 progress: bool = True, first_seed: int = 0, append: bool = False,
                 retry_errors: bool = False, cost: str = "paper", ray: str | None = None) -> CampaignResult:
    """Run (or resume) a campaign into out_dir and return its records.

    scenes/variants/faults: names from `protocol`; trials: N per condition (None: the paper's),
    seeds from first_seed; cost: the cost model selection minimises ("paper", "calibrated"
    or a calibrate --per-skill file);
    workers: trials run at once, each in a fresh process (0: sequentially in this process);
    run_trial: the trial function (default: `bt_arbrain.eval.trial.run_trial`); with workers > 0
    it must be picklable (a module-level function); progress: show progress on stderr;
    ray: run the trials as Ray tasks instead (`ray_runner`): "" for a local instance (with
    `workers` CPUs), or a cluster's address.
    Raises ValueError for unknown names or, with the default run_trial, trials it would refuse
    (before any trial runs); KeyboardInterrupt stops the campaign with every
    finished trial stored.

    Resuming: a stored record stands for its trial when it was made by the same code
    version and the same trial definition (`definition`); a folder holding records of
    another version or definition is refused (StoreMismatch) unless `append` (then those
    records stand as they are, and only trials with no record run). Records of trials that
    crashed (`error`) stand as failures unless `retry_errors`.
    """
    if workers < 0:
        raise ValueError(f"workers must be >= 0, got {workers}")
    keys = plan_trials(scenes, variants, trials, faults, planner, first_seed, cost)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    path = out / TRIALS_FILE
    stored = load_records(path)
    version = code_version()
    stamps = {k: stamp_of(k, run_trial is None, version) for k in keys}
    stale = _stale(stored, stamps)
    if stale and not append:
        raise StoreMismatch(f"{out} holds records of other code or trial definitions ({stale[0]}"
                            + (f", and {len(stale) - 1} more" if len(stale) > 1 else "")
                            + "): use a new --out, or --append to add to them")
    todo = [k for k in keys if k not in stored or (retry_errors and stored[k].get("error"))]
    if run_trial is None:
        validate_real_trials(todo)
    trial_fn = run_trial or run_real_trial
    bar = Progress(len(keys), skipped=len(keys) - len(todo), enabled=progress)
    start = time.monotonic()

    def on_record(record: dict[str, Any]) -> None:
        append_record(path, record)
        stored[TrialKey.of(record)] = record
        bar.update(record)

    try:
        if ray is not None:
            run_in_ray(todo, execute_trial, trial_fn, failure_record, on_record, stamps, address=ray or None,
                       workers=workers or None)
        elif workers == 0:
            for key in todo:
                on_record(execute_trial(trial_fn, key, stamps[key]))
        else:
            _run_in_processes(todo, trial_fn, workers, on_record, stamps)
    finally:
        bar.close()
    return CampaignResult(out, [stored[k] for k in keys], ran=len(todo), skipped=len(keys) - len(todo),
                          wall_time_s=time.monotonic() - start)

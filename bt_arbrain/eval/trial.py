"""One seeded trial: build the scene, plan before any motion, run the tree, ask the referee.

This is what `arbrain run` and every campaign trial execute. Success and task progress
come from the simulator's referee, never from the brain's belief.
"""
from __future__ import annotations

import json
import os
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import IO, Any

import cv2
import numpy as np
import py_trees

from bt_arbrain import sim
from bt_arbrain.bt import Brain, BrainConfig, NodeSpec, PlanningFailed, Runner, TransitionLog, TreeError, TreeView
from bt_arbrain.bt.nodes.skill import SkillNode
from bt_arbrain.bt.runner import Observer
from bt_arbrain.bt.tree_file import prepare_tree_file
from bt_arbrain.bt.yaml_io import save_tree
from bt_arbrain.control.margin import MarginWatch
from bt_arbrain.errors import ArbrainError
from bt_arbrain.goal_language import GoalLanguageError, parse_task
from bt_arbrain.grounding import GivenTaskGrounder, Grounder, make_grounder, task_to_json
from bt_arbrain.selection import CostModel, PlanResult, cost_model
from bt_arbrain.types import GroundedTask

from .faults import FaultSchedule
from .protocol import FAULTS, PLANNERS, SCENES, VARIANTS
from .rerun_recorder import RerunRecorder, close_recording, open_recording

#: The command each scene's family is run with when none is given.
DEFAULT_COMMANDS = {
    "pick-place": "put all blocks in the bowl",
    "pyramid-flat": "build a pyramid",
    "pyramid-irregular": "build a pyramid",
    "clean-board": "clean the board",
}


#: Simulated seconds the world runs (arm holding) after the brain stops, before the referee
#: judges: "at rest" is part of every placement criterion.
REFEREE_SETTLE_S = 1.0


class BadInput(ArbrainError, ValueError):
    """The request cannot be run (unknown scene, bad option, ungroundable command, an
    invalid tree, an unreachable target): exit 2, nothing moved."""


#: Where a trial's expectation comes from (the record's "judged_against"): the paper's
#: default command of the scene, a family command set, an --expect file, a task given in
#: the goal language (--goals), or -- for a command with none of these -- the brain's own
#: grounding, which a campaign does not count.
JUDGED_AGAINST = ("scene", "command set", "expectation", "goals", "grounding")


@dataclass(frozen=True)
class TrialSpec:
    """What defines a trial. goals: a task in the goal language (JSON text) to carry out
    instead of grounding the command (with `goals_if_refused`, only when the planner
    cannot ground the command); expect: what the referee expects (JSON text) and
    expect_source: its JUDGED_AGAINST name; cost: the cost model selection minimises
    ("paper", "calibrated" or a `calibrate --per-skill` file; `selection.cost_model`)."""

    scene: str
    seed: int = 0
    variant: str = "full"
    planner: str = "rules"
    fault: str = "none"
    command: str = ""
    scene_opts: tuple[tuple[str, str], ...] = ()
    goals: str = ""
    goals_if_refused: bool = False
    expect: str = ""
    expect_source: str = "expectation"
    cost: str = "paper"


@dataclass
class RunOptions:
    """Presentation and I/O of a run (not part of the trial's identity)."""

    show_tree: bool = False
    tree_stream: IO[str] | None = None
    log_path: str | None = None
    record_path: str | None = None
    record_view: str = "perspective"  # what --record films (RECORD_VIEWS)
    gui: bool = False
    save_tree: str | None = None
    tree_file: str | None = None  # exec: run this tree instead of compiling a plan
    rerun_path: str | None = None  # write a Rerun recording (.rrd) of the run
    rerun_connect: str | None = None  # stream the recording to a Rerun viewer at this address
    observers: tuple[Observer, ...] = ()  # more observers of the run, called with the tree after every tick
    extra: dict[str, Any] = field(default_factory=dict)


def validate_spec(spec: TrialSpec) -> None:
    for value, allowed, what in ((spec.scene, SCENES, "scene"), (spec.variant, VARIANTS, "variant"),
                                 (spec.fault, FAULTS, "fault"), (spec.planner, PLANNERS, "planner")):
        if value not in allowed:
            raise BadInput(f"unknown {what} {value!r} (choose from: {', '.join(allowed)})")
    if spec.variant == "single-call" and spec.planner == "rules":
        raise BadInput("variant single-call needs an LLM planner (--planner anthropic|openai)")
    if spec.command and not spec.command.strip():
        raise BadInput("the command is empty: say what to do, e.g. \"put all blocks in the bowl\"")
    if not spec.command and not spec.goals and spec.scene not in DEFAULT_COMMANDS:
        raise BadInput(f"the {spec.scene} scene has no default command: give one, or a task with --goals TASK.json")
    if spec.expect_source not in JUDGED_AGAINST:
        raise BadInput(f"unknown expectation source {spec.expect_source!r}")
    _cost_model(spec.cost)


def _cost_model(which: str) -> CostModel:
    try:
        return cost_model(which)
    except ValueError as exc:
        raise BadInput(str(exc)) from None


def run_trial(spec: TrialSpec, options: RunOptions | None = None) -> dict[str, Any]:
    """Run one trial and return the --json record (ARCHITECTURE.md contract)."""
    options = options or RunOptions()
    validate_spec(spec)
    if options.gui and not os.environ.get("DISPLAY"):
        raise BadInput("--gui needs a display (DISPLAY is not set); drop --gui to run headless")
    command = spec.command or DEFAULT_COMMANDS.get(spec.scene, "") or "(the task given as goals)"
    wall0 = time.perf_counter()
    try:
        scene = sim.make_scene(spec.scene, seed=spec.seed, options=dict(spec.scene_opts), gui=options.gui)
    except ValueError as exc:
        raise BadInput(str(exc)) from None
    try:
        faults = FaultSchedule(spec, scene)
        given = _given_task(spec)
        use_given = given is not None and not (spec.goals_if_refused and spec.command)
        config = BrainConfig(planner=spec.planner, ablation=spec.variant, cost_model=_cost_model(spec.cost))
        brain = Brain(scene.robot, scene.camera, command, config, given if use_given else _grounder(spec.planner))
        brain.perceive_scene()
        try:
            first = _plan_or_bad_input(brain)
        except BadInput:
            if given is None or use_given:
                raise
            brain.grounder, use_given = given, True  # the planner cannot read the command yet: the set's goals
            first = _plan_or_bad_input(brain)
        root_file, plan_spec = _tree_file(options.tree_file, brain)
        judged_against = _set_expectation(spec, scene, first.task)
        t_start = scene.robot.time()
        log_file = open(options.log_path, "w") if options.log_path else None
        recorder = VideoRecorder(scene, options.record_path, options.record_view) if options.record_path else None
        rerun = None
        try:
            try:
                runner = Runner(brain, first, root_file=root_file, plan_spec=plan_spec)
            except TreeError as exc:
                raise BadInput(str(exc)) from None
            if options.show_tree:
                runner.observe(TreeView(options.tree_stream, status_line=runner.status_line))
            if log_file is not None:
                runner.observe(TransitionLog(log_file, clock=scene.robot.time))
            runner.observe(lambda _tree: faults.tick())
            margins = MarginWatch(brain.kinematics.limits)
            runner.observe(lambda _tree: margins.add(scene.robot.joint_positions()))
            if recorder is not None:
                recorder.runner = runner
                runner.observe(recorder)
            if options.rerun_path or options.rerun_connect:
                rerun = RerunRecorder(brain, runner, open_recording(options.rerun_path, options.rerun_connect))
                runner.observe(rerun)
            for observer in options.observers:
                runner.observe(observer)
            if options.save_tree:
                save_tree(runner.plan_spec, options.save_tree, command=command)
            outcome = runner.run()
        finally:
            if log_file:
                log_file.close()
            if recorder:
                recorder.close()
            if rerun is not None:
                rerun.finish()
                close_recording(rerun.rec)
        sim_time_s = scene.robot.time() - t_start
        scene.world.settle(REFEREE_SETTLE_S)  # the referee judges a world at rest, not mid-bounce
        report = scene.referee.report()
        record = {
            "command": command,
            "scene": spec.scene,
            "seed": spec.seed,
            "planner": spec.planner,
            "variant": spec.variant,
            "fault": spec.fault,
            "cost": spec.cost,
            "success": bool(report["success"]),
            "task_progress": round(float(report["progress"]), 2),
            "sim_time_s": round(sim_time_s, 3),
            "wall_time_s": round(time.perf_counter() - wall0, 3),
            "replans": brain.record.replans,
            "actions_executed": len(brain.record.actions),
            "plan_cost_s": round(float(first.sequence.cost), 3),
            "failure_reason": "" if report["success"] else (outcome.reason or "the referee judged the task unfinished"),
            "brain_success": outcome.success,
            "judged_against": judged_against,
            "task_from": "goals" if use_given else "command",
            "sticky_grasp": bool(getattr(scene.robot, "sticky_grasp", False)),
            "faults_injected": faults.injected,
            # The closest any joint came to its limit (rad), sampled after every tick.
            "joint_margin_rad": round(margins.worst.margin, 4) if margins.worst else None,
            "joint_margin_joint": margins.worst.joint + 1 if margins.worst else None,
            "actions": [{"kind": a.kind, "target": a.target, "status": a.status, "sim_time_s": round(a.sim_time_s, 4),
                         "terms": a.terms} for a in brain.record.actions],
            "referee": report,
        }
        return record
    finally:
        scene.close()


def _tree_file(path: str | None, brain: Brain) -> tuple[Path | None, NodeSpec | None]:
    """exec: the file as a root tree or as the plan (BadInput when invalid or unreachable)."""
    if path is None:
        return None, None
    try:
        return prepare_tree_file(path, brain)
    except TreeError as exc:
        raise BadInput(str(exc)) from None


def _grounder(name: str) -> Grounder:
    try:
        return make_grounder(name)
    except ValueError as exc:
        raise BadInput(str(exc)) from None


def _plan_or_bad_input(brain: Brain) -> PlanResult:
    """Plan once before any motion: a failure here is bad input, and nothing has moved."""
    try:
        return brain.make_plan()
    except (PlanningFailed, ValueError) as exc:
        raise BadInput(str(exc)) from None


def _given_task(spec: TrialSpec) -> GivenTaskGrounder | None:
    """The grounder of a task given in the goal language (BadInput when it does not read)."""
    if not spec.goals:
        return None
    try:
        return GivenTaskGrounder(parse_task(json.loads(spec.goals)))
    except (ValueError, GoalLanguageError) as exc:
        raise BadInput(f"goals: {exc}") from None


def _set_expectation(spec: TrialSpec, scene: sim.Scene, task: GroundedTask) -> str:
    """Give the referee what it judges against and say where that came from: an explicit
    expectation (--expect, a command set), the given goals, the scene itself for a paper
    scene's default command, or else the brain's own grounding (JUDGED_AGAINST)."""
    if spec.expect:
        expected, source = json.loads(spec.expect), spec.expect_source
    elif spec.goals:
        expected, source = json.loads(spec.goals), "goals"
    elif not spec.command or spec.command == DEFAULT_COMMANDS.get(spec.scene):
        return "scene"  # the family referee judges the paper's task (all blocks, all six slots, the board)
    else:
        expected, source = task_to_json(task), "grounding"
    try:
        scene.expect(expected)
    except ValueError as exc:
        raise BadInput(f"expectation: {exc}") from None
    return source


#: What `--record` films: the spectator's perspective view of arm and table (the default),
#: or the brain's own overhead camera.
RECORD_VIEWS = ("perspective", "overhead")


class VideoRecorder:
    """Writes an MP4 of the run, 5 frames per simulated second, each with a caption line
    (robot time, goals verified, replans, the running action): an observer of the run's
    tree (a post-tick handler). `view`: one of RECORD_VIEWS."""

    PERIOD_S = 0.2
    CAPTION_PX = 32  # a multiple of 8, as video codecs want the frame height

    def __init__(self, scene: sim.Scene, path: str, view: str = "perspective") -> None:
        import imageio.v2 as imageio  # an optional video backend: imported only to record

        if view not in RECORD_VIEWS:
            raise BadInput(f"unknown --record-view {view!r} (choose from: {', '.join(RECORD_VIEWS)})")
        self.scene = scene
        self._capture = sim.Spectator(scene.world).capture if view == "perspective" else \
            (lambda: scene.camera.capture().rgb)
        self.writer = imageio.get_writer(path, fps=int(1 / self.PERIOD_S), macro_block_size=8)
        self.runner: Runner | None = None  # set by run_trial: the caption reads it
        self._next = 0.0

    def __call__(self, tree: py_trees.trees.BehaviourTree) -> None:
        """Post-tick: append a captioned frame when its period has passed."""
        now = self.scene.robot.time()
        if now >= self._next:
            self.writer.append_data(captioned(self._capture(), self.caption(tree), self.CAPTION_PX))
            self._next = now + self.PERIOD_S

    def caption(self, tree: py_trees.trees.BehaviourTree) -> str:
        """"t=  12.30 s  goals 2/6  replans 0  | 03 descend brick_2": the runner's status
        line and the running action (the skill node the deepest running node belongs to;
        that node itself when it is no skill's, e.g. perception)."""
        head = self.runner.status_line() if self.runner is not None else f"t={self.scene.robot.time():7.2f} s"
        node = tip = tree.tip()
        while node is not None and not isinstance(node, SkillNode):
            node = node.parent
        shown = node or tip
        return f"{head}  | {shown.name}" if shown is not None else head

    def close(self) -> None:
        self.writer.close()


def captioned(rgb: np.ndarray, text: str, band_px: int = 28) -> np.ndarray:
    """The frame with a dark band on top holding `text` (white, one line, cut to fit)."""
    h, w = rgb.shape[:2]
    out = np.empty((h + band_px, w, 3), dtype=np.uint8)
    out[:band_px] = 24
    out[band_px:] = rgb
    scale = 0.5 * w / 640
    max_chars = int(w / (11 * scale))
    cv2.putText(out, text[:max_chars], (8, int(band_px * 0.7)), cv2.FONT_HERSHEY_SIMPLEX, scale, (255, 255, 255), 1,
                cv2.LINE_AA)
    return out


__all__ = ["TrialSpec", "RunOptions", "run_trial", "BadInput", "SCENES", "VARIANTS", "FAULTS", "PLANNERS",
           "DEFAULT_COMMANDS"]

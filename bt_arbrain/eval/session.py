"""An interactive session: commands one after another on the same simulated world.

    arbrain session --scene tabletop --scene-opt blocks=red,green,blue --seed 3
    arbrain session --scene tabletop --script commands.txt --json

This is how people try a tabletop system: one command, look, the next command, on the
same table. The world is built once and never reset; each command is perceived afresh,
grounded, planned and executed as by `arbrain run`, and judged by the referee with the
world as it was when that command began as its start ("objects outside the command" are
those the command does not mention, compared with where they were before it). A script
line may carry its own expectation as JSON, `{"command": "...", "expect": {"goals": [...]}}`;
a plain line is judged against the grounding (and says so).

"it", "them" and "the others" may refer to the previous command's objects ("put the red
block in the bowl" ... "now put it on the blue block"). A command that cannot be grounded
is refused with its reason and nothing moves; a "how many" question is answered.

Records (`--json`, one per command): {"index", "command", "grounded" (the goals, in the
goal language), "refused", "answer", "success", "task_progress", "judged_against",
"sim_time_s", "wall_time_s", "replans", "actions_executed", "failure_reason",
"joint_margin_rad", "joint_margin_joint"} (the closest a joint came to its limit, and which).
"""
from __future__ import annotations

import json
import sys
import time
from dataclasses import dataclass
from typing import IO, Any, Callable, Iterable, Iterator

from py_trees.common import Status

from bt_arbrain import sim
from bt_arbrain.bt import Brain, BrainConfig, PlanningFailed, Runner
from bt_arbrain.bt.nodes.perceive import Observe
from bt_arbrain.control.margin import MarginWatch
from bt_arbrain.goal_language import GoalLanguageError, parse_task
from bt_arbrain.grounding import GroundingError, RulesGrounder, make_grounder, task_to_json
from bt_arbrain.grounding.equivalence import describe, same_task
from bt_arbrain.grounding.interpreter import Discourse
from bt_arbrain.grounding.meaning import Answer
from bt_arbrain.grounding.reader import last_put
from bt_arbrain.sim.goal_referee import GoalReferee, default_goals
from bt_arbrain.sim.truth import placements
from bt_arbrain.types import SceneState

from .rerun_recorder import RerunRecorder, close_recording, open_recording
from .trial import REFEREE_SETTLE_S, BadInput

#: Ticks allowed to move the arm out of the camera's view between commands.
CLEAR_VIEW_TICKS = 4000


@dataclass(frozen=True)
class Line:
    """One command of a session, with what the referee expects of it (None: its grounding)."""

    command: str
    expect: dict[str, Any] | None = None


def read_lines(lines: Iterable[str]) -> Iterator[Line]:
    """Commands of a script: one per line, blank lines and '#' comments skipped; a line
    starting with '{' is JSON {"command", "expect"}. BadInput for a JSON line that does
    not read."""
    for number, raw in enumerate(lines, 1):
        text = raw.strip()
        if not text or text.startswith("#"):
            continue
        if text.startswith("{"):
            try:
                data = json.loads(text)
                expect = data.get("expect")
                if expect is not None:
                    parse_task(expect)
                yield Line(str(data["command"]), expect)
            except (json.JSONDecodeError, KeyError, TypeError, GoalLanguageError) as exc:
                raise BadInput(f"script line {number}: not a command record ({exc})") from None
        else:
            yield Line(text)


class Session:
    """One world, commands in turn. `planner`: rules (the default) or an LLM backend."""

    def __init__(self, scene: str, seed: int = 0, scene_opts: Iterable[tuple[str, str]] = (), planner: str = "rules",
                 gui: bool = False) -> None:
        #: Post-tick handlers added to every command's tree (e.g. a fault schedule's tick).
        self.observers: list[Callable[[Any], None]] = []
        #: A Rerun RecordingStream every command is logged to (`rerun_recorder.open_recording`).
        self.recording: Any = None
        try:
            self.scene = sim.make_scene(scene, seed=seed, options=dict(scene_opts), gui=gui)
        except ValueError as exc:
            raise BadInput(str(exc)) from None
        self.name, self.seed, self.planner = scene, seed, planner
        self.discourse = Discourse()
        self.index = 0
        #: The scene's own referee and task (the paper's families): a command asking for
        #: exactly that task, while the world is as handed over, is judged by it.
        self.family_referee = self.scene.referee
        self.default = default_goals(self.scene)
        self.untouched = True

    def close(self) -> None:
        self.scene.close()

    def __enter__(self) -> "Session":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    # ---- one command ---------------------------------------------------------------------
    def _grounder(self) -> Any:
        if self.planner == "rules":
            return RulesGrounder(self.discourse)
        try:
            return make_grounder(self.planner)
        except GroundingError as exc:
            raise BadInput(str(exc)) from None

    def run(self, line: Line) -> dict[str, Any]:
        """Carry out one command on the world as it is now; its record."""
        self.index += 1
        wall0 = time.perf_counter()
        record: dict[str, Any] = {"index": self.index, "command": line.command, "grounded": None, "refused": None,
                                  "answer": None, "success": False, "task_progress": 0.0, "judged_against": None,
                                  "sim_time_s": 0.0, "wall_time_s": 0.0, "replans": 0, "actions_executed": 0,
                                  "failure_reason": "", "joint_margin_rad": None, "joint_margin_joint": None}
        brain = Brain(self.scene.robot, self.scene.camera, line.command, BrainConfig(planner=self.planner),
                      self._grounder())
        self._clear_view(brain)
        brain.perceive_scene()
        before = placements_seen(brain.state.scene)
        try:
            first = brain.make_plan()
        except PlanningFailed as exc:
            reason = str(exc)
            answer = _answer(brain, line.command)
            key = "answer" if answer else "refused"
            record[key] = answer or reason
            record["failure_reason"] = record[key]
            record["wall_time_s"] = round(time.perf_counter() - wall0, 3)
            return record
        record["grounded"] = task_to_json(first.task)
        try:
            record["judged_against"] = self._expect(line, record["grounded"])
        except ValueError as exc:
            record["refused"] = record["failure_reason"] = f"expectation: {exc}"
            return record
        t0 = self.scene.robot.time()
        runner = Runner(brain, first)
        for observer in self.observers:
            runner.observe(observer)
        margins = MarginWatch(brain.kinematics.limits)
        runner.observe(lambda _tree: margins.add(self.scene.robot.joint_positions()))
        recorder = None
        if self.recording is not None:
            recorder = RerunRecorder(brain, runner, self.recording)
            runner.observe(recorder)
            self.recording.log("session/command", recorder.rr.TextLog(f"[{self.index}] {line.command}"))
        outcome = runner.run()
        if recorder is not None:
            recorder.finish()
        record["sim_time_s"] = round(self.scene.robot.time() - t0, 3)
        self.scene.world.settle(REFEREE_SETTLE_S)
        report = self.scene.referee.report()
        record.update(success=bool(report["success"]), task_progress=round(float(report["progress"]), 2),
                      replans=brain.record.replans, actions_executed=len(brain.record.actions),
                      failure_reason="" if report["success"] else (outcome.reason or "the referee judged the task "
                                                                                     "unfinished"),
                      wall_time_s=round(time.perf_counter() - wall0, 3))
        if margins.worst is not None:  # the closest any joint came to its limit (rad), after every tick
            record.update(joint_margin_rad=round(margins.worst.margin, 4), joint_margin_joint=margins.worst.joint + 1)
        self._remember(brain, before)
        return record

    def _clear_view(self, brain: Brain) -> None:
        """Rise and move the arm out of the camera's view (where the last command left it)."""
        node = Observe("session: clear view", brain)
        node.setup_with_descendants()
        for _ in range(CLEAR_VIEW_TICKS):
            node.tick_once()
            if node.status != Status.RUNNING:
                break
        node.stop(Status.INVALID)

    def _expect(self, line: Line, grounded: dict[str, Any]) -> str:
        """Give the referee this command's expectation, with the world now as its start.
        The scene's own task on the world as handed over is judged by the scene's referee
        ("wipe the writing off the board" is the clean-board task), as `arbrain run` judges
        the paper's default commands."""
        expected, source = (line.expect, "expectation") if line.expect is not None else (grounded, "grounding")
        if self.untouched and self.default is not None and not isinstance(self.family_referee, GoalReferee) \
                and same_task(parse_task(expected), self.default):
            self.scene.referee = self.family_referee
            self.untouched = False
            return "scene"
        self.untouched = False
        old = self.scene.referee
        self.scene.referee = GoalReferee(self.scene.world, self.scene.robot, expected, area=old.area, ink=old.ink,
                                         family=self.scene.family, start=placements(self.scene.world))
        return source

    def _remember(self, brain: Brain, before: dict[str, tuple[str, Any]]) -> None:
        """What the next command's "it" / "them" / "the others" refer to: the objects this
        one moved (open roles as selection decided them) and where they were before it (as
        perceived: "put it back", "undo that"); and the command itself, which "now the blue
        one" and "do the same with the green block" repeat."""
        task = brain.task
        if task is None:
            return
        moved: list[str] = []
        for goal in task.goals:
            target = goal.target or brain.record.bindings.get(goal.id, {}).get("object", "")
            if target and target not in moved:
                moved.append(target)
        if moved:
            concept = self.scene.world.objects[moved[0]].concept if moved[0] in self.scene.world.objects else None
            # A follow-up that names no destination ("now the blue one") repeats the command
            # before it, and so will the next one.
            repeated = brain.command if brain.state.scene is None or \
                last_put(brain.command, brain.state.scene) is not None else self.discourse.command
            self.discourse = Discourse(tuple(moved), concept, repeated,
                                       tuple((obj, *before[obj]) for obj in moved if obj in before))


def placements_seen(scene: SceneState | None) -> dict[str, tuple[str, Any]]:
    """Where each object is in a perceived scene: ("in", bowl id), ("on", support id) or
    ("at", (x, y)) (m, base frame), what "put it back" returns it to."""
    if scene is None:
        return {}
    out: dict[str, tuple[str, Any]] = {}
    for relation in scene.relations:
        if relation.kind in ("in", "on") and relation.subject not in out:
            out[relation.subject] = (relation.kind, relation.object)
    for obj_id, obj in scene.objects.items():
        out.setdefault(obj_id, ("at", (round(float(obj.position[0]), 4), round(float(obj.position[1]), 4))))
    return out


def _answer(brain: Brain, command: str) -> str:
    """The answer to a question ("how many ..."), read from the latest scene; '' if the
    command is not one."""
    if brain.state.scene is None or brain.config.planner != "rules":
        return ""
    try:
        RulesGrounder().to_spec(command, brain.state.scene)
    except Answer as exc:
        return str(exc)
    except GroundingError:
        return ""
    return ""


# ---- printing ----------------------------------------------------------------------------------
def verdict_text(record: dict[str, Any]) -> str:
    """A command's verdict in two or three lines."""
    lines = [f"[{record['index']}] {record['command']}"]
    if record["answer"]:
        lines.append(f"    answer: {record['answer']}")
        return "\n".join(lines)
    if record["refused"]:
        lines.append(f"    refused: {record['refused']} (nothing moved)")
        return "\n".join(lines)
    lines.append(f"    grounded: {describe(parse_task(record['grounded']))}")
    verdict = "SUCCESS" if record["success"] else "FAILED"
    lines.append(f"    {verdict} (referee, against the {record['judged_against']}): {record['task_progress']:.0f} % in "
                 f"{record['sim_time_s']:.1f} s simulated, {record['wall_time_s']:.1f} s wall, "
                 f"{record['actions_executed']} actions, {record['replans']} replans")
    if record["failure_reason"]:
        lines.append(f"    reason: {record['failure_reason']}")
    return "\n".join(lines)


def interactive_lines(stream: IO[str], prompt: str = "arbrain> ") -> Iterator[str]:
    """Lines typed at a prompt (a terminal) until end of input or 'quit'."""
    while True:
        try:
            text = input(prompt) if stream.isatty() else stream.readline()
        except EOFError:
            return
        if not stream.isatty() and text == "":
            return
        if text.strip().lower() in ("quit", "exit", "bye"):
            return
        yield text


def run_session(scene: str, seed: int, scene_opts: Iterable[tuple[str, str]], lines: Iterable[str],
                planner: str = "rules", as_json: bool = False, out: IO[str] = sys.stdout,
                gui: bool = False, rerun_path: str | None = None,
                rerun_connect: str | None = None) -> list[dict[str, Any]]:
    """Run every command of `lines` on one world, printing each verdict as it comes; with
    `rerun_path` / `rerun_connect`, every command is logged to one Rerun recording."""
    records = []
    with Session(scene, seed, scene_opts, planner, gui) as session:
        if rerun_path or rerun_connect:
            session.recording = open_recording(rerun_path, rerun_connect)
        try:
            for line in read_lines(lines):
                record = session.run(line)
                records.append(record)
                print(json.dumps(record) if as_json else verdict_text(record), file=out, flush=True)
        finally:
            if session.recording is not None:
                close_recording(session.recording)
    return records


__all__ = ["Line", "Session", "read_lines", "run_session", "verdict_text"]

"""Language benchmark: a grounder over the paraphrase corpus (tests/language/corpus.yaml).

Every corpus entry is a command on a named hand-built scene (`SCENES`, no simulator) with
either the goals a careful person means by it (in the goal language) or the reason it
must be refused. A grounding counts as correct when it asks for the same goals up to
order and naming (`grounding.equivalence.same_task`); a refusal is right when its reason
matches the entry's (a regular expression, case-insensitive).

    arbrain bench language --json                    # the rules grounder (default)
    arbrain bench language --planner anthropic        # live, with ANTHROPIC_API_KEY
    arbrain bench language --planner openai --replay  # recorded replies, no network

Counts: `grounded_correct`, `grounded_wrong` (the robot would do something else than
asked, or act on a command that must be refused: worse than a refusal, counted apart and
listed), `refused_wrongly` (a command that should be grounded), `refused_rightly`,
`refused_other_reason` (refused, for another reason than expected), `n`;
`ms_per_command_p95` over every command (grounding incl. scene resolution and validation,
parser memo as in use), `ms_per_command_p95_cold` with the parser's memo cleared before
each command.

Frames: metres, robot base frame, top (far) = +x, left = +y (docs/goal-language.md).
"""
from __future__ import annotations

import argparse
import json
import math
import os
import re
import statistics
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable

import numpy as np

from bt_arbrain import safe_yaml
from bt_arbrain.catalog import BOWL
from bt_arbrain.eval.progress import terminal_bar
from bt_arbrain.geometry import object_pose, pose_from_xyzyaw
from bt_arbrain.goal_language import GoalLanguageError, TaskSpec, parse_task
from bt_arbrain.goal_language import task_to_json as spec_to_json
from bt_arbrain.grounding import GroundingError, RulesGrounder, grammar, make_grounder
from bt_arbrain.grounding.equivalence import describe, same_task
from bt_arbrain.grounding.replay import replay_grounder
from bt_arbrain.grounding.schema import task_to_json
from bt_arbrain.places import WORKSPACE
from bt_arbrain.sim.goal_referee import default_goals
from bt_arbrain.types import ObjectDescriptor, Relation, RobotState, SceneState

from .bench_planning import block, brick, clean_board, pick_place, pyramid, stacked, tabletop
from .session import Line, Session

#: Where the corpus lives in a checkout (it is test data, not part of the wheel).
CORPUS = Path(__file__).resolve().parents[2] / "tests" / "language" / "corpus.yaml"
#: Recorded LLM replies (the API's JSON), named in the corpus by file.
RECORDED = Path(__file__).resolve().parents[2] / "tests" / "reasoning" / "recorded"
CORNERS = ["top left corner", "top right corner", "bottom left corner", "bottom right corner"]


# ---- the corpus's scenes -------------------------------------------------------------------------
def three_blocks(*extra: ObjectDescriptor) -> SceneState:
    """Red, green and blue blocks (plus `extra`) and a yellow bowl (the LLM tests' scene)."""
    return tabletop([block("red", 0.45, -0.12), block("green", 0.55, 0.08), block("blue", 0.63, -0.05), *extra],
                    [("yellow", 0.45, 0.19)])


def stack_scene() -> SceneState:
    """Yellow and blue blocks, red stacked on green, a blue bowl (the LLM tests' scene)."""
    green = block("green", 0.58, -0.10)
    return tabletop([block("yellow", 0.42, 0.12), green, stacked("red", green), block("blue", 0.45, -0.20)],
                    [("blue", 0.62, 0.18)])


def matching_scene() -> SceneState:
    """Red, green and blue blocks, each away from the bowl of its colour (the LLM tests' scene)."""
    return tabletop([block("red", 0.42, -0.05), block("green", 0.53, 0.03), block("blue", 0.66, -0.02)],
                    [("red", 0.64, 0.19), ("green", 0.60, -0.19), ("blue", 0.42, 0.19)])


def no_bowls() -> SceneState:
    """Red, green, blue and yellow blocks near the middle, no bowl: every place is free."""
    return tabletop([block("red", 0.47, -0.08), block("green", 0.55, 0.06), block("blue", 0.60, -0.10),
                     block("yellow", 0.50, 0.12)])


def in_bowls() -> SceneState:
    """The red block in the red bowl, the blue block in the green bowl, green and yellow
    blocks on the table."""
    scene = tabletop([block("green", 0.55, 0.0), block("yellow", 0.62, -0.08)],
                     [("red", 0.45, 0.18), ("green", 0.45, -0.18)])
    floor = BOWL.floor_thickness + 0.02
    for color, (x, y), where in (("red", (0.45, 0.18), "red_bowl"), ("blue", (0.45, -0.18), "green_bowl")):
        obj = ObjectDescriptor(f"{color}_block", "block", object_pose((x, y, floor), 0.0), np.array([0.04] * 3),
                               "in_bowl", attrs={"color": color})
        scene.objects[obj.id] = obj
        scene.relations.append(Relation("in", obj.id, where))
    return scene


def tower_scene() -> SceneState:
    """A tower of three (red on green on blue), a loose yellow block, a yellow bowl."""
    blue = block("blue", 0.55, -0.05)
    green = stacked("green", blue)
    red = stacked("red", green)
    return tabletop([blue, green, red, block("yellow", 0.48, 0.10)], [("yellow", 0.62, 0.18)])


def mixed_scene() -> SceneState:
    """Red and blue blocks, two flat bricks, a yellow cylinder, a red bowl."""
    cyl = ObjectDescriptor("yellow_cylinder", "cylinder", object_pose((0.62, -0.12, 0.03), 0.0),
                           np.array([0.04, 0.04, 0.06]), "unknown", attrs={"color": "yellow"})
    objects = [block("red", 0.47, -0.04), block("blue", 0.55, 0.08), brick(0, 0.44, -0.18, 0.3),
               brick(1, 0.64, 0.04, -0.4), cyl]
    return tabletop(objects, [("red", 0.45, 0.19)])


def two_greens() -> SceneState:
    """Two green blocks and a red one (the LLM tests' scene)."""
    return tabletop([block("green", 0.45, -0.10), block("green", 0.60, 0.05, suffix="_2"), block("red", 0.50, 0.18)])


def six_blocks(stacked_green: bool = False) -> SceneState:
    """Six blocks and red / green / blue bowls near three corners (the bottom right corner
    and the top side, middle and bottom side are free); with `stacked_green`, the green
    block starts on the red one (a Sussman start for towers of red, blue and green)."""
    red = block("red", 0.40, 0.02)
    blocks = [red, stacked("green", red) if stacked_green else block("green", 0.47, -0.12),
              block("blue", 0.55, 0.04), block("yellow", 0.66, -0.02), block("orange", 0.45, -0.18),
              block("purple", 0.52, -0.04)]
    return tabletop(blocks, [("red", 0.42, 0.20), ("green", 0.62, 0.20), ("blue", 0.62, -0.20)])


def pick_place_five() -> SceneState:
    """Five blocks (red, green, blue, yellow, orange) and the pick-place bowl."""
    return pick_place([block("red", 0.45, -0.05), block("green", 0.55, 0.10), block("blue", 0.62, -0.15),
                       block("yellow", 0.40, -0.20), block("orange", 0.66, 0.02)])


def pick_place_dupes() -> SceneState:
    """Two red blocks and a blue one, the pick-place bowl."""
    return pick_place([block("red", 0.45, 0.0), block("red", 0.6, 0.1, suffix="_2"), block("blue", 0.5, -0.2)])


#: Scene name -> builder. The first six are the paper's families, the rest tabletop worlds.
SCENES: dict[str, Callable[[], SceneState]] = {
    "pick-place": pick_place,
    "pick-place-5": pick_place_five,
    "pick-place-dupes": pick_place_dupes,
    "pyramid-flat": lambda: pyramid("flat"),
    "pyramid-irregular": lambda: pyramid("irregular"),
    "pyramid-few": lambda: pyramid("flat", n_bricks=5),
    "clean-board": clean_board,
    "three": three_blocks,
    "four": lambda: three_blocks(block("yellow", 0.64, 0.20)),
    "matching": matching_scene,
    "stack": stack_scene,
    "six": six_blocks,
    "sussman": lambda: six_blocks(stacked_green=True),
    "no-bowls": no_bowls,
    "in-bowls": in_bowls,
    "tower": tower_scene,
    "mixed": mixed_scene,
    "two-greens": two_greens,
}


def scene_from_truth(scene: Any) -> SceneState:
    """A SceneState from a simulated scene's ground truth (as a perfect perception would
    report it): objects with colours, `on` / `in` relations, regions, the hand at its pose."""
    truth, regions = scene.ground_truth(), scene.regions()
    objects, relations = {}, []
    for oid, t in truth.items():
        attrs = {"color": t["color"]} if t.get("color") else {}
        objects[oid] = ObjectDescriptor(oid, t["concept"], np.asarray(t["pose"]), np.asarray(t["extent"]),
                                        t.get("state", "unknown"), attrs=attrs)
        support = t.get("support")
        if support not in (None, "table"):
            kind = "in" if truth.get(support, {}).get("concept") == "bowl" else "on"
            relations.append(Relation(kind, oid, support))
    ee = scene.robot.ee_pose()
    robot = RobotState(q=np.zeros(7), gripper_width=0.08, ee_pose=np.asarray(ee) if np.shape(ee) == (4, 4)
                       else pose_from_xyzyaw((0.307, 0.0, 0.485, 0.0)))
    return SceneState(objects, relations, robot, regions)


# ---- the corpus ----------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Entry:
    """One corpus command: its scene, the expected task (None for a refusal) or the
    refusal's reason (a regular expression), and recorded LLM replies by backend."""

    scene: str
    command: str
    expected: TaskSpec | None = None
    refusal: str = ""
    group: int = 0
    recorded: dict[str, tuple[str, ...]] = field(default_factory=dict)


def _goal(item: Any, path: str) -> dict[str, Any]:
    """A goal in the corpus's short form: [in, obj, bowl], [on, obj, support],
    [at, obj, place], [at_slot, slot], [clean, board, tool]; or a goal-language dict."""
    if isinstance(item, dict):
        return item
    if not isinstance(item, list) or not item:
        raise ValueError(f"{path}: a goal is a list [relation, ...] or a goal-language object, got {item!r}")
    relation, *args = item
    if relation is True:  # YAML 1.1 reads a bare `on` as true
        relation = "on"
    roles = {"in": ("object", "container"), "on": ("object", "support"), "at": ("object", "place"),
             "at_slot": ("slot",), "clean": ("object", "tool")}[relation]
    if len(args) != len(roles):
        raise ValueError(f"{path}: {relation} takes {len(roles)} roles, got {args!r}")
    return {"relation": relation, **dict(zip(roles, args))}


def _expectation(group: dict[str, Any], path: str) -> TaskSpec:
    goals = group["expect"]
    if goals == "pyramid":
        goals = [["at_slot", f"L{level}_{i}"] for level, n in enumerate((3, 2, 1)) for i in range(n)]
    try:
        return parse_task({"goals": [_goal(g, f"{path}.expect[{k}]") for k, g in enumerate(goals)]})
    except GoalLanguageError as exc:
        raise ValueError(f"{path}: {exc}") from None


def load_corpus(path: Path | str = CORPUS) -> list[Entry]:
    """The corpus's entries. The file is a list of groups, each a scene, `expect` (goals)
    or `refuse` (a reason), and `say` (the phrasings), optionally `recorded`
    ({backend: [reply files]}): an LLM's recorded replies to the group's first phrasing."""
    data = safe_yaml.load(Path(path).read_text())
    out: list[Entry] = []
    for k, group in enumerate(data["groups"]):
        where = f"{Path(path).name}: group {k + 1} ({group.get('scene')})"
        if group.get("scene") not in SCENES:
            raise ValueError(f"{where}: unknown scene (known: {', '.join(SCENES)})")
        if ("expect" in group) == ("refuse" in group):
            raise ValueError(f"{where}: give either expect or refuse")
        expected = _expectation(group, where) if "expect" in group else None
        recorded = {b: tuple(files if isinstance(files, list) else [files])
                    for b, files in (group.get("recorded") or {}).items()}
        for n, command in enumerate(group["say"]):  # a recording answers the group's first phrasing
            out.append(Entry(group["scene"], str(command), expected, str(group.get("refuse", "")), k,
                             recorded if n == 0 else {}))
    return out


# ---- running a grounder over it --------------------------------------------------------------------------
@dataclass
class Outcome:
    entry: Entry
    verdict: str  # grounded_correct | grounded_wrong | refused_wrongly | refused_rightly | refused_other_reason
    got: str
    ms: float


def judge(entry: Entry, scene: SceneState, ground: Callable[[str, SceneState], Any]) -> tuple[str, str]:
    """(verdict, what the grounder did) for one entry."""
    try:
        task = ground(entry.command, scene)
    except GroundingError as exc:
        reason = str(exc)
        if entry.expected is not None:
            return "refused_wrongly", reason
        ok = re.search(entry.refusal, reason, re.IGNORECASE) is not None
        return ("refused_rightly" if ok else "refused_other_reason"), reason
    got = parse_task(task_to_json(task)) if task.goals else TaskSpec(())
    text = describe(got) if got.goals else "(no goals)"
    if entry.expected is not None and got.goals and same_task(got, entry.expected):
        return "grounded_correct", text
    return "grounded_wrong", text


def _grounder(planner: str, replay: bool) -> tuple[Callable[[Entry], Callable[[str, SceneState], Any]] | None, str]:
    """A function entry -> ground(command, scene) for the planner, or (None, why not)."""
    if planner == "rules":
        grounder = RulesGrounder()
        return (lambda entry: grounder.ground), ""
    if replay:
        replay_grounder(planner, [])  # the SDK imported once, outside the timings

        def for_entry(entry: Entry) -> Callable[[str, SceneState], Any]:
            return replay_grounder(planner, [RECORDED / f for f in entry.recorded[planner]]).ground
        return for_entry, ""
    configured = {"anthropic": bool(os.environ.get("ANTHROPIC_API_KEY")),
                  "openai": bool(os.environ.get("ARBRAIN_OPENAI_BASE_URL") or os.environ.get("OPENAI_BASE_URL"))}
    if planner not in configured:
        return None, f"unknown planner {planner!r} (known: rules, anthropic, openai)"
    if not configured[planner]:
        need = "ANTHROPIC_API_KEY" if planner == "anthropic" else "ARBRAIN_OPENAI_BASE_URL and ARBRAIN_OPENAI_MODEL"
        return None, (f"skipped: the {planner} grounder is not configured (set {need} to run the corpus live; "
                      f"--replay runs the recorded replies offline)")
    live = make_grounder(planner)
    return (lambda entry: live.ground), ""


def run(planner: str = "rules", corpus: Path | str | None = None, replay: bool = False) -> dict[str, Any]:
    """The benchmark's figures (module docstring); with an LLM planner, live or (replay)
    over the entries with recorded replies only; {"skipped": why} when it cannot run."""
    entries = load_corpus(corpus or CORPUS)
    if planner != "rules" and replay:
        entries = [e for e in entries if planner in e.recorded]
    make, why = _grounder(planner, replay)
    if make is None:
        return {"planner": planner, "skipped": why}
    scenes: dict[str, SceneState] = {}
    outcomes: list[Outcome] = []
    cold: list[float] = []
    if planner == "rules":
        grammar.clear_cache()
        _warm_up(make)
    bar = terminal_bar(len(entries) * (2 if planner == "rules" else 1))
    for entry in entries:
        scene = scenes.setdefault(entry.scene, SCENES[entry.scene]())
        ground = make(entry)
        t0 = time.perf_counter()
        verdict, got = judge(entry, scene, ground)
        ms = (time.perf_counter() - t0) * 1000.0
        outcomes.append(Outcome(entry, verdict, got, ms))
        bar.advance()
    if planner == "rules":  # every command again, its parse not remembered from the run above
        for entry in entries:
            grammar.clear_cache()
            t0 = time.perf_counter()
            judge(entry, scenes[entry.scene], make(entry))
            cold.append((time.perf_counter() - t0) * 1000.0)
            bar.advance()
    bar.close()
    return summary(outcomes, planner, cold, replay)


def _warm_up(make: Callable[[Entry], Callable[[str, SceneState], Any]]) -> None:
    """Build the parser and its lookahead tables once, outside the timings (what a running
    brain pays once at its first command)."""
    for command in ("put the red block in the bowl", "stack the blocks with the blue one on top",
                    "put each block in the bowl of the same colour", "wipe the writing off the board"):
        try:
            make(Entry("three", command))(command, SCENES["three"]())
        except GroundingError:
            pass
    grammar.clear_cache()


def _p95(values: list[float]) -> float | None:
    if not values:
        return None
    ordered = sorted(values)
    return round(ordered[min(len(ordered) - 1, math.ceil(0.95 * len(ordered)) - 1)], 2)


def summary(outcomes: list[Outcome], planner: str, cold: list[float] | None = None,
            replay: bool = False) -> dict[str, Any]:
    """The figures, with the wrong groundings and wrong refusals listed."""
    counts = {k: 0 for k in ("grounded_correct", "grounded_wrong", "refused_wrongly", "refused_rightly",
                             "refused_other_reason")}
    for o in outcomes:
        counts[o.verdict] += 1
    groundable = sum(1 for o in outcomes if o.entry.expected is not None)
    refusals = len(outcomes) - groundable

    def listed(verdict: str) -> list[dict[str, Any]]:
        return [{"scene": o.entry.scene, "command": o.entry.command, "got": o.got,
                 "expected": describe(o.entry.expected) if o.entry.expected is not None else
                 f"refusal: {o.entry.refusal}"} for o in outcomes if o.verdict == verdict]

    out: dict[str, Any] = {
        "planner": planner + (" (recorded replies)" if replay else ""),
        **{k: counts[k] for k in ("grounded_correct", "grounded_wrong", "refused_wrongly", "refused_rightly")},
        "refused_other_reason": counts["refused_other_reason"],
        "n": len(outcomes), "groundable": groundable, "refusals": refusals,
        "correct_share": round(counts["grounded_correct"] / groundable, 4) if groundable else None,
        "refused_share": round((counts["refused_rightly"] + counts["refused_other_reason"]) / refusals, 4)
        if refusals else None,
        "ms_per_command_p95": _p95([o.ms for o in outcomes]),
        "ms_per_command_median": round(statistics.median(o.ms for o in outcomes), 2) if outcomes else None,
        "wrong": listed("grounded_wrong"),
        "refused_wrongly_list": listed("refused_wrongly"),
        "refused_other_reason_list": listed("refused_other_reason"),
    }
    if cold:
        out["ms_per_command_p95_cold"] = _p95(cold)
    return out


# ---- end to end: the issue's commands and a session, in the simulator ---------------------------
#: The commands issue 14 quotes, refused by the grounder it replaced: (command, scene, what the
#: referee expects: "scene" for the scene's own task, else goals, or a function of ground truth).
ISSUE_COMMANDS: list[tuple[str, str, Any]] = [
    ("put the red one in the bowl", "pick-place", [["in", "red_block", "bowl"]]),
    ("put everything in the bowl", "pick-place", "scene"),
    ("put the remaining blocks into the bowl", "pick-place", "scene"),
    ("fill the bowl with the blocks", "pick-place", "scene"),
    ("I want all blocks in the bowl", "pick-place", "scene"),
    ("move the green block into the white bowl", "pick-place", [["in", "green_block", "bowl"]]),
    ("place the block closest to you in the bowl", "pick-place",
     lambda truth: [["in", min((k for k, v in truth.items() if v["concept"] == "block"),
                               key=lambda k: float(np.hypot(*truth[k]["pose"][:2, 3]))), "bowl"]]),
    ("put the red block in the bowl and then the blue block", "pick-place",
     [["in", "red_block", "bowl"], ["in", "blue_block", "bowl"]]),
    ("put the blocks in the bowl except the red one", "pick-place",
     [["in", "green_block", "bowl"], ["in", "blue_block", "bowl"]]),
    ("build the pyramid in the pyramid area", "pyramid-flat", "scene"),
    ("wipe the writing off the board", "clean-board", "scene"),
    ("erase the drawing on the whiteboard", "clean-board", "scene"),
    ("use the eraser to clean the board", "clean-board", "scene"),
    ("remove the ink from the board", "clean-board", "scene"),
]

#: The session check: one tabletop world, stacking, corners, matching bowls, then undoing them.
SESSION_OPTIONS = (("blocks", "red,green,blue,yellow"), ("bowls", "red,blue"),
                   ("free", "0.65,0.23+0.4,-0.23+0.525,0"))  # the two corners and the middle the script uses
SESSION: list[tuple[str, Any]] = [
    ("put the red block on the green block", [["on", "red_block", "green_block"]]),
    ("put the blue block in the top left corner", [["at", "blue_block", "top left corner"]]),
    ("put the yellow block in the bottom right corner", [["at", "yellow_block", "bottom right corner"]]),
    ("put the red and blue blocks in the bowls of their colour", [["in", "red_block", "red_bowl"],
                                                                  ["in", "blue_block", "blue_bowl"]]),
    ("stack the green block on the yellow block", [["on", "green_block", "yellow_block"]]),
    ("take the blocks out of the bowls", lambda truth, regions: _on_table(["red_block", "blue_block"], regions)),
    ("take the green block off the yellow block", lambda truth, regions: _on_table(["green_block"], regions)),
    ("move the yellow block to the middle", [["at", "yellow_block", "middle"]]),
    ("put the red block on top of the blue block", [["on", "red_block", "blue_block"]]),
    ("unstack the blocks", lambda truth, regions: _on_table(["red_block"], regions)),
]


def _on_table(objects: list[str], regions: dict[str, Any]) -> list[Any]:
    """The referee's "on the table" (from ground truth): each object at a different named
    place that no bowl covers (farther than its outer rim and a block's half side, 1 cm
    spare)."""
    outer = BOWL.inner_radius + BOWL.wall_thickness
    bowls = [np.asarray(r["center"][:2]) for r in regions.values() if "radius" in r]
    free = [n for n, xy in WORKSPACE.named().items()
            if all(np.linalg.norm(np.asarray(xy) - c) >= outer + 0.03 for c in bowls)]
    return [["at", o, {"one_of": free, "distinct": "table"}] for o in objects]


def _expected(spec: Any, scene: Any) -> dict[str, Any] | None:
    """An expectation in the goal language from the forms above ("scene": the scene's task)."""
    if spec == "scene":
        default = default_goals(scene)
        return spec_to_json(default) if default is not None else None
    if callable(spec):
        spec = spec(scene.ground_truth()) if spec.__code__.co_argcount == 1 else spec(scene.ground_truth(),
                                                                                      scene.regions())
    return {"goals": [_goal(g, "expect") for g in spec]}


def issue_commands(seed: int = 0) -> dict[str, Any]:
    """Each command of ISSUE_COMMANDS on a fresh world of its scene (seed), carried out and
    judged by the referee: {"commands": [record...], "succeeded", "n"}."""
    out = []
    for command, scene_name, spec in ISSUE_COMMANDS:
        with Session(scene_name, seed) as session:
            record = session.run(Line(command, _expected(spec, session.scene)))
        out.append({k: record[k] for k in ("command", "grounded", "refused", "success", "task_progress",
                                           "judged_against", "sim_time_s", "wall_time_s", "failure_reason")}
                   | {"scene": scene_name, "seed": seed})
    return {"commands": out, "succeeded": sum(r["success"] for r in out), "n": len(out)}


def session_runs(seeds: list[int]) -> dict[str, Any]:
    """The SESSION script on one tabletop world per seed, command by command, each judged
    against its expectation: {"seeds": [{"seed", "succeeded", "failed": [...]}],
    "seeds_all_succeeded", "n_seeds"}."""
    rows = []
    for seed in seeds:
        failed, records = [], []
        with Session("tabletop", seed, SESSION_OPTIONS) as session:
            for command, spec in SESSION:
                record = session.run(Line(command, _expected(spec, session.scene)))
                records.append(record)
                if not record["success"]:
                    failed.append({"index": record["index"], "command": command,
                                   "reason": record["refused"] or record["failure_reason"]})
        rows.append({"seed": seed, "succeeded": sum(r["success"] for r in records), "n": len(records),
                     "failed": failed, "sim_time_s": round(sum(r["sim_time_s"] for r in records), 1),
                     "wall_time_s": round(sum(r["wall_time_s"] for r in records), 1)})
    return {"seeds": rows, "seeds_all_succeeded": sum(not r["failed"] for r in rows), "n_seeds": len(rows)}


def main(argv: list[str] | None = None) -> None:
    """python -m bt_arbrain.eval.bench_language [--e2e [--seed N]] [--session SEEDS]"""
    parser = argparse.ArgumentParser(prog="python -m bt_arbrain.eval.bench_language")
    parser.add_argument("--e2e", action="store_true", help="the issue's 14 commands in the simulator")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--session", type=int, metavar="N", help="the 10-command session on seeds 0..N-1")
    args = parser.parse_args(argv)
    if args.e2e:
        print(json.dumps(issue_commands(args.seed)))
    elif args.session:
        print(json.dumps(session_runs(list(range(args.session)))))
    else:
        print(json.dumps(run(), indent=2))


if __name__ == "__main__":
    main()

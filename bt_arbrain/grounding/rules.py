"""The offline rules grounder (the default planner): language as people say it, read by a
declared grammar into the goal language.

    words   = lexicon.tokenize(command)           # word classes; unknown words refused by name
    trees   = grammar.parse(words)                 # every reading (lark's Earley parser)
    meaning = reader.Reader(words).transform(t)    # per reading: steps, phrases, destinations
    spec    = interpreter.Interpreter(scene).task()  # per reading: goals against the scene
    task    = resolve_task(spec) -> validate_task -> drop_verified

Readings that fail are dropped; readings that succeed must agree (same goals up to order
and naming, `equivalence.same_task`), else the command is ambiguous and refused. A
refusal is one line (GroundingError): an unknown word, an object or place the scene
lacks, an ambiguous reference, an impossible or contradictory request. A question ("how
many blocks are there?") is answered from the scene as a refusal (`Answer`): nothing moves.
docs/reasoning.md, "The rules grounder", has the grammar, the lexicon and how to extend them.
"""
from __future__ import annotations

import numpy as np
from lark.exceptions import VisitError

from bt_arbrain.goal_language import GoalLanguageError, TaskSpec, parse_task
from bt_arbrain.types import ExecutionRecord, GroundedTask, SceneState

from . import grammar
from . import lexicon as lx
from .base import GroundingError, drop_verified
from .equivalence import describe, same_task
from .goals import pyramid_slots
from .interpreter import Discourse, Interpreter
from .meaning import Answer, Incomplete
from .reader import Reader
from .resolve import resolve_task
from .validate import validate_task

#: How the grammar says it could not read a command (grammar._unexpected and the parts'
#: parser): a refusal a misspelt word's correction may be behind.
_UNREAD = ("cannot read", "the command stops too early", "cannot start a command")
#: Words that open a question ("how many" is answered; the others are refused).
_QUESTION_WORDS = frozenset(("what", "where", "which", "who", "whose", "why", "when", "how", "is", "are", "does",
                             "do", "did", "can", "could", "will", "would", "has", "have", "am", "whats"))


#: How many readings a command is read in at most, when none of the simplest makes sense.
WIDER_READINGS = 8 * grammar.MAX_READINGS


class RulesGrounder:
    """Deterministic grounder; no model, no network. `discourse` is what "it", "them" and
    "the others" may refer to from before the command (a session sets it after each
    command); None for a command on its own."""

    name = "rules"

    def __init__(self, discourse: Discourse | None = None) -> None:
        self.discourse = discourse

    def to_spec(self, command: str, scene: SceneState, first: SceneState | None = None) -> TaskSpec:
        """The command in the goal language, against the scene (GroundingError otherwise);
        `first`: the scene the command was first grounded in, when this is a replan."""
        words = lx.tokenize(command, {o.concept for o in scene.objects.values()})
        try:
            return self._spec(words, command, scene, first)
        except Answer:
            raise
        except GroundingError as exc:
            typo = next((w for w in words if w.typo), None)
            if typo is None or not str(exc).startswith(_UNREAD) and typo is not words[0]:
                raise  # a refusal about the scene says more than the word corrected (not the verb's)
            # the correction did not make sense ("crate" read as "create"): refuse the word as written
            raise lx.UnknownWord(typo.typo, first=False, like=typo.text) from None

    def _spec(self, words: list[lx.Word], command: str, scene: SceneState, first: SceneState | None) -> TaskSpec:
        question = bool(words) and words[0].text in _QUESTION_WORDS and words[0].terminal != "HOWMANY"
        if question and words[-1].terminal == "QMARK" or question and words[0].terminal == "QWORD":
            raise _question(command)
        found: list[tuple[int, TaskSpec]] = []
        failure: tuple[tuple[bool, int, int], GroundingError] | None = None
        try:
            readings = grammar.readings(words)
        except GroundingError:
            # "is the red block in the bowl", "have the red and blue blocks trade places": a
            # question word first is a question unless the command reads as one to carry out
            if question:
                raise _question(command) from None
            raise
        if len(readings) == grammar.MAX_READINGS and sum(w.terminal in ("_COMMA", "_AND") for w in words) >= 2:
            # Cut at the simplest readings: when none of them makes sense, the meant one may
            # lie beyond them in a long list of steps whose short places also read as nouns
            # ("..., the blue block to the bottom left and ..."), so look further then.
            readings = readings + [None] + grammar.readings(words, WIDER_READINGS)[grammar.MAX_READINGS:]
        for reading in readings:
            if reading is None:
                if found:
                    break
                continue
            cost, tree = reading
            interpreter = Interpreter(scene, self.discourse, first)
            try:
                meaning = _read(words, tree)
                spec = parse_task(interpreter.task(meaning))
            except Answer:
                raise
            except GroundingError as exc:
                # a reading that got further, then the simplest (fewest steps, phrases attached to the verb)
                rank = (not isinstance(exc, Incomplete), interpreter.progress, -cost)
                if failure is None or rank > failure[0]:
                    failure = (rank, exc)
                continue
            except GoalLanguageError as exc:  # pragma: no cover - the interpreter writes valid goals
                raise GroundingError(f"internal: the reading is not valid goal language ({exc})") from None
            if not any(same_task(spec, other) for _, other in found):
                found.append((cost, spec))
        if not found:
            assert failure is not None
            if question:
                raise _question(command)
            raise failure[1]
        # Of the readings that make sense, the simplest (minimal attachment, fewest steps)
        # is meant; two equally simple readings that differ make the command ambiguous.
        best = min(c for c, _ in found)
        simplest = [spec for c, spec in found if c == best]
        if len(simplest) > 1:
            meanings = " or ".join(describe(s) for s in simplest[:2])
            raise GroundingError(f"ambiguous: '{command.strip()}' could mean {meanings}; say it another way")
        return simplest[0]

    def ground(self, command: str, scene: SceneState, record: ExecutionRecord | None = None) -> GroundedTask:
        spec = self.to_spec(command, scene, record.first_scene if record is not None else None)
        task = resolve_task(spec, command, scene)  # resolve decides the family (the paper's pick-place, ...)
        if task.family == "pick-place" and _carries_others(task, scene):
            task = GroundedTask(task.command, "tabletop", task.goals)
        validate_task(task, scene)
        task = drop_verified(task, record)
        if task.family == "pyramid":
            _check_free_bricks(task, scene)
        return task


def _question(command: str) -> GroundingError:
    return GroundingError(f"'{command.strip()}' is a question: I answer 'how many ...?' questions, "
                          f"and carry out commands")


def _read(words: list[lx.Word], tree) -> object:
    """The meaning of one reading; a refusal raised while reading it comes out as raised
    (lark wraps exceptions from transformer callbacks in a VisitError)."""
    try:
        return Reader(words).transform(tree)
    except VisitError as exc:
        if isinstance(exc.orig_exc, GroundingError):
            raise exc.orig_exc from None
        raise


def _carries_others(task: GroundedTask, scene: SceneState) -> bool:
    """Whether an object the task moves has another on top: only the tabletop composer sets
    that one aside first, so such a task is composed as a tabletop task."""
    targets = {g.target for g in task.goals}
    return any(r.kind == "on" and r.object in targets for r in scene.relations)


#: A brick this close (m) to a slot already verified is part of the structure.
_IN_STRUCTURE = 0.02


def _check_free_bricks(task: GroundedTask, scene: SceneState) -> None:
    """Enough bricks outside the verified part of the structure for the slots still open.
    Bricks inside the structure may be hidden from the camera, so they are not counted."""
    open_slots = {g.params["slot"] for g in task.goals}
    built = [np.asarray(spec.pose[:3]) for name, spec in pyramid_slots(scene).items() if name not in open_slots]
    free = [b for b in scene.of_concept("brick")
            if all(np.linalg.norm(b.position - p) > _IN_STRUCTURE for p in built)]
    if len(free) < len(open_slots):
        raise GroundingError(f"the pyramid needs {len(open_slots)} more bricks, the scene has {len(free)} free")

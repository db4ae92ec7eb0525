"""The offline rules grounder (the default): the command language of the three families.

    verb  object-phrase  [except object-phrase]  into region      (pick-place)
    verb  [the bricks]  [into] a [3-2-1] pyramid                  (pyramid)
    verb  the board  [with the eraser]                            (clean-board)

It refuses (GroundingError) rather than guesses: unknown words, objects or regions not in
the scene, ambiguous definite references, a pyramid without enough bricks.
"""
from __future__ import annotations

import numpy as np

from bt_arbrain.catalog import NOT_GRASPABLE, PYRAMID
from bt_arbrain.types import ExecutionRecord, GroundedGoal, GroundedTask, SceneState

from . import lexicon as lx
from .base import GroundingError, drop_verified
from .goals import make_goal, pyramid_slots
from .phrases import Selector, parse_phrase, resolve
from .validate import validate_task


class RulesGrounder:
    """Deterministic grounder; no model, no network."""

    name = "rules"

    def ground(self, command: str, scene: SceneState, record: ExecutionRecord | None = None) -> GroundedTask:
        tokens = lx.tokenize(command)
        family = _family(tokens)
        rest = [t for t in tokens if t not in lx.VERBS]
        goals = _FAMILIES[family](rest, scene)
        task = GroundedTask(command, family, goals)
        validate_task(task, scene)
        task = drop_verified(task, record)
        if family == "pyramid":
            _check_free_bricks(task, scene)
        return task


def _family(tokens: list[str]) -> str:
    """The task family of the command's verbs; "pyramid" makes any verb a build."""
    families = {lx.VERBS[t] for t in tokens if t in lx.VERBS}
    if not families:
        raise GroundingError("no action verb I know (e.g. put, build, clean)")
    if lx.STRUCTURE in tokens:
        families = (families - {"pick-place"}) | {"pyramid"}
    if len(families) > 1:
        raise GroundingError("one task per command, please (found " + " and ".join(sorted(families)) + ")")
    return families.pop()


def _nouns(scene: SceneState) -> dict[str, str]:
    """Nouns the scene makes meaningful: the lexicon's plus every concept present."""
    return {**lx.NOUNS, **{o.concept: o.concept for o in scene.objects.values()}}


def _hand_xy(scene: SceneState) -> np.ndarray:
    """Where 'nearest' is measured from: the hand, else the robot base (m, base frame)."""
    return np.asarray(scene.robot.ee_pose)[:2, 3] if scene.robot is not None else np.zeros(2)


# ---- pick-place ------------------------------------------------------------------------
def _pick_place(tokens: list[str], scene: SceneState) -> list[GroundedGoal]:
    at = max((i for i, t in enumerate(tokens) if t in lx.DESTINATION), default=None)
    if at is None:
        raise GroundingError("where to? name a destination, e.g. 'into the bowl'")
    region = _region(tokens[at + 1:], scene)
    source = tokens[:at]
    cut = source.index(lx.EXCEPT) if lx.EXCEPT in source else len(source)
    nouns, origin = _nouns(scene), _hand_xy(scene)
    included = parse_phrase(source[:cut], nouns)
    chosen = _union(resolve(sel, scene, origin) for sel in included)
    if cut < len(source):
        default = Selector(included[-1].concept, plural=included[-1].plural)
        excluded = _union(resolve(sel, scene, origin) for sel in parse_phrase(source[cut + 1:], nouns, default))
        chosen = [c for c in chosen if c not in excluded]
    if not chosen:
        raise GroundingError("nothing is left to move")
    for obj_id in chosen:
        if scene.objects[obj_id].concept in NOT_GRASPABLE:
            raise GroundingError(f"{obj_id} cannot be carried")
    return [make_goal(obj_id, "in", {"region": region}, scene) for obj_id in chosen]


def _region(tokens: list[str], scene: SceneState) -> str:
    words = [t for t in tokens if t not in lx.DEFINITE | lx.INDEFINITE | lx.FILLER]
    if len(words) != 1:
        raise GroundingError(f"cannot read the destination '{' '.join(tokens)}'")
    if words[0] not in scene.regions or words[0] in (lx.STRUCTURE, "board"):
        raise GroundingError(f"there is no {words[0]!r} to put things in")
    return words[0]


def _union(groups) -> list[str]:
    out: list[str] = []
    for ids in groups:
        out += [i for i in ids if i not in out]
    return out


# ---- pyramid ---------------------------------------------------------------------------
_PYRAMID_WORDS = lx.DEFINITE | lx.INDEFINITE | lx.FILLER | lx.DESTINATION | lx.TOOL | {lx.STRUCTURE, lx.AND}


def _pyramid(tokens: list[str], scene: SceneState) -> list[GroundedGoal]:
    levels = "-".join(str(n) for n in PYRAMID.levels)
    n_slots = sum(PYRAMID.levels)
    for t in tokens:
        noun = lx.singular(t, set(_nouns(scene)))
        if "-" in t and t != levels:
            raise GroundingError(f"only the {levels} pyramid can be built, not {t}")
        if noun is not None and noun[0] not in ("brick", lx.STRUCTURE):
            raise GroundingError(f"a pyramid is built from bricks, not {t}")
        if lx.number(t) not in (None, n_slots) and t != "one":
            raise GroundingError(f"the {levels} pyramid takes {n_slots} bricks, not {t}")
        if t in lx.COLORS:
            raise GroundingError("choosing bricks by colour is not supported for the pyramid")
        if not (t in _PYRAMID_WORDS or t == levels or noun is not None or lx.number(t) is not None):
            raise GroundingError(f"unknown word {t!r}")
    if lx.STRUCTURE not in tokens and not any(lx.singular(t, {"brick"}) for t in tokens):
        raise GroundingError("build what? e.g. 'build a pyramid'")
    # target "" lets selection choose which brick fills which slot (cost-based assignment).
    return [make_goal("", "at_slot", {"slot": name}, scene) for name in pyramid_slots(scene)]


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


# ---- clean board -----------------------------------------------------------------------
def _clean(tokens: list[str], scene: SceneState) -> list[GroundedGoal]:
    nouns = _nouns(scene)
    cut = next((i for i, t in enumerate(tokens) if t in lx.TOOL), len(tokens))
    surface = _one_object(tokens[:cut], nouns, scene, "clean")
    if surface != "board":
        raise GroundingError(f"I can only clean the board, not the {surface}")
    tool = _one_object(tokens[cut + 1:], nouns, scene, "clean with") if cut < len(tokens) else "eraser"
    tools = scene.of_concept(tool)
    if not tools:
        raise GroundingError(f"there is no {tool} in the scene to clean with")
    board = next((o.id for o in scene.of_concept("board")), "board")
    return [make_goal(board, "clean", {"tool": tools[0].id}, scene)]


def _one_object(tokens: list[str], nouns: dict[str, str], scene: SceneState, what: str) -> str:
    """The concept of the single noun in a short phrase ("the whiteboard" -> "board")."""
    concepts = []
    for t in tokens:
        noun = lx.singular(t, set(nouns))
        if noun is not None:
            concepts.append(nouns[noun[0]])
        elif t not in lx.DEFINITE | lx.FILLER:
            raise GroundingError(f"unknown word {t!r}")
    if len(concepts) != 1:
        raise GroundingError(f"{what} what? e.g. 'clean the board with the eraser'")
    return concepts[0]


_FAMILIES = {"pick-place": _pick_place, "pyramid": _pyramid, "clean-board": _clean}

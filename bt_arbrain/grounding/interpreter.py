"""Grounding a command's meaning (`meaning.Command`) in a scene: goals of the goal language.

`Interpreter` resolves the phrases (`phrases.Resolver`) and writes the goals in the goal
language (JSON form), open roles and all. What cannot hold is refused with a one-line
reason (GroundingError).

Conventions it follows (docs/reasoning.md, "The rules grounder"):

- a command is a conjunction: "then", "after that", "first ... then" and "and" join steps
  whose goals all hold at the end; composition orders goals that depend on each other (a
  support before what goes on it) and selection orders the rest by cost. One object sent
  to two places is a contradiction, refused;
- "it" / "them" are the objects of the latest step (or of the previous command);
- an open choice ("a block", "any corner", "two blocks") is a `one_of` term; two objects
  cannot stand at one point, so all open places of a command are one distinct group, as
  are the open objects to move and open supports;
- "on the table", "out of the bowl", "off the tower" is any named place on the table
  that no bowl, board or pyramid area covers;
- the pyramid is the catalog's 3-2-1 pyramid of bricks in the pyramid area; "stack the
  bricks" where the scene has that area builds it (the paper's phrasing);
- a step under a condition ("if the bowl is empty, ...") is done when the condition holds
  of the scene the command was first grounded in.
"""
from __future__ import annotations

import itertools
import json
import math
from contextlib import contextmanager
from dataclasses import dataclass, replace
from typing import Any, Iterator

import numpy as np

from bt_arbrain.catalog import NOT_GRASPABLE, PYRAMID
from bt_arbrain.goal_language import DIRECTIONS, LINE_SIDES
from bt_arbrain.places import WORKSPACE
from bt_arbrain.types import SceneState

from .base import GroundingError
from .goals import pyramid_slots
from .meaning import Answer, Command, Condition, Dest, Incomplete, LineOrder, Places, Pyramid, Step, Tower
from .phrases import NP, Item, Order, Pick, Resolver, color_of, listing
from .reader import last_put

#: A shift's direction -> (the workspace axis its "a lot" is a share of, its unit step
#: (x, y) in the base frame, how the refusal that asks which object says it).
SHIFTS = {"left": ("left", (0.0, 1.0), "left"), "right": ("right", (0.0, -1.0), "right"),
          "near": ("below", (-1.0, 0.0), "towards the robot"), "far": ("above", (1.0, 0.0), "away from the robot")}
#: Longest line the goal language allows (LinePlace count).
MAX_LINE = 6
#: The goal-language role that says where, per relation of a placement (Resolver.placement).
PLACEMENT_ROLE = {"in": "container", "on": "support", "at": "place"}
#: An object of the first scene not seen under its id now is the one of its concept this
#: close (m) to where it stood then (a block of a tower seen in its colour only later).
SAME_PLACE = 0.03


# ---- grounding the meaning in a scene -----------------------------------------------------------------
@dataclass
class Discourse:
    """What a command may refer back to from before it (a session's previous command):
    the objects it moved ("it", "them", "the others") and the noun it used ("the red one")."""

    objects: tuple[str, ...] = ()
    noun: str | None = None
    #: The command itself, for a follow-up that repeats its step ("now the blue one").
    command: str = ""
    #: Where its objects were before it: (object, "in" | "on" | "at", bowl / support id or
    #: (x, y) m, base frame), for "put it back" and "undo that".
    before: tuple[tuple[str, str, Any], ...] = ()


def _said_without_colours(np_: NP | None) -> bool:
    """Whether a phrase names its objects without a colour ("the blocks", "every block"):
    then a block the step cannot place by its colour is left out, not refused."""
    return np_ is not None and all(not i.colors for i in np_.items)


@dataclass
class _Goal:
    """A goal in the goal language's JSON form, and the fixed object it moves ('' if open)."""

    data: dict[str, Any]
    mover: str = ""
    weak: bool = False  # gives way to a later goal for the same object


class Interpreter:
    """Grounds one reading of a command in a scene: `task(command)` -> {"goals": [...]}.
    `progress` counts the steps grounded so far (a refusal that got further in one reading
    is the one reported)."""

    def __init__(self, scene: SceneState, discourse: Discourse | None = None, first: SceneState | None = None) -> None:
        self.scene = scene
        self.first = first  # the scene the command was first grounded in (a replan), or None
        self.discourse = discourse or Discourse()
        self.res = self._resolver(scene)
        self.first_res = self._resolver(first) if first is not None and first is not scene else None
        self.goals: list[_Goal] = []
        self.mentioned: list[str] = []
        self.excluded: set[str] = set()
        self.antecedent: Pick | None = None
        self.antecedent_each = False  # the antecedent was "each / every X": "it" is each of them
        self.current: Pick | None = None  # the objects of the step being read ("itself")
        self.recent: list[Pick] = []  # every phrase grounded so far, in order (for "it" as a bowl)
        self.referenced: list[Pick] = []  # phrases inside phrases ("the bowl" in "the block nearest the bowl")
        self.noun: str | None = None
        self.last: Step | None = None
        self.towers: list[tuple[Tower, Pick, str | None]] = []  # a tower, its members, what it stands on
        self.positions: list[tuple[str, str]] = []
        self.reversed: list[list[str]] = []  # the stacks "reverse the tower" asks for, bottom first
        self.towers_said: tuple[int, int] | None = None  # "build two towers (of two)": (count, size)
        self.skipped: list[str] = []  # the conditions that did not hold: their steps are not done
        self.one_of_two: list[list[str]] = []  # the candidates of each "one of the two" moved, in order
        self.other_of_two: list[frozenset[str]] = []  # those that "the other" then named: the two differ
        self.grown: dict[str, str] = {}  # a tower's top block -> what this command stacked on it last
        self.last_source: list[str] = []  # what the latest "out of / off" step took its objects from
        self.last_taken_out: list[str] = []  # and the objects it took
        self.progress = 0
        self._names = itertools.count(1)

    def _resolver(self, scene: SceneState) -> Resolver:
        res = Resolver(scene, self.discourse.objects, self.discourse.noun)
        res.nested = self._reference
        return res

    def _towers(self) -> list[list[str]]:
        """The towers as they stood when the command was first grounded (each bottom
        first): "the tower" of "move the tower to the corner", "put the yellow block on the
        tower" or "unstack the tower" is the one that stood when it was said, not what is
        left of it half-way through (a replan reads the command again)."""
        if self.first_res is None or self.res is self.first_res:
            return self.res.towers()
        towers = self.first_res.towers()
        alias = self._seen_now([m for t in towers for m in t])
        if alias is None:
            return self.res.towers()  # the first scene's towers cannot be found again: read them now
        return [[alias.get(m, m) for m in t] for t in towers]

    def _seen_now(self, ids: list[str]) -> dict[str, str] | None:
        """The first scene's objects under their ids now: an object seen then without its
        colour (a block hidden in a tower: "unknown_block") takes its colour's id once seen,
        keeping the old one among its "aliases" (perception/tracking.py); else the one of its
        concept where it stood (within SAME_PLACE). {first id: id now} for those renamed,
        None when one is not found."""
        assert self.first is not None
        out: dict[str, str] = {}
        first_ids = set(self.first.objects)
        renamed = {old: o.id for o in self.scene.objects.values() for old in o.attrs.get("aliases", ())}
        for obj_id in ids:
            if obj_id in self.scene.objects:
                continue
            if obj_id in renamed:
                out[obj_id] = renamed[obj_id]
                continue
            then = self.first.objects[obj_id]
            near = [(float(np.linalg.norm(o.position - then.position)), o.id) for o in self.scene.objects.values()
                    if o.concept == then.concept and o.id not in first_ids and o.id not in out.values()]
            near = [x for x in near if x[0] < SAME_PLACE]
            if not near:
                return None
            out[obj_id] = min(near)[1]
        return out

    @contextmanager
    def _as_first_seen(self) -> Iterator[None]:
        """Read phrases against the scene the command was first grounded in (if this is a
        replan): for a step whose meaning is where things were when it was said."""
        if self.first_res is None or self.res is self.first_res:
            yield
            return
        scene, res = self.scene, self.res
        self.scene, self.res = self.first_res.scene, self.first_res
        try:
            yield
        finally:
            self.scene, self.res = scene, res

    # ---- the whole command ---------------------------------------------------------------------------
    def task(self, command: Command) -> dict[str, Any]:
        if command.question is not None:
            raise Answer(self._answer(command.question))
        steps = command.steps
        kinds = {"pyramid": "the pyramid", "clean": "cleaning the board"}
        tasks = {kinds.get(s.kind, "placing objects") for s in steps
                 if s.kind != "leave" and not (s.kind == "put" and s.verb == "take" and s.dest is None)}
        if len(tasks) > 1:
            raise GroundingError("one task per command, please (found " + " and ".join(sorted(tasks)) + ")")
        # What is left alone is known before anything moves, except "leave the others",
        # which means the others than what the command moves (read after those steps).
        leave_rest = [s for s in steps if s.kind == "leave" and self._refers_to_rest(s)]
        for step in steps:
            if step.kind == "leave" and step not in leave_rest:
                self._leave(step)
        for step, after in zip(steps, steps[1:]):  # "put the red block and then the green one in the bowl"
            if step.kind == "put" and step.dest is None and step.each is None and step.verb != "take" \
                    and after.kind == "elided" and after.dest is not None and after.after_then:
                step.dest = after.dest
        steps = _levels_upwards(steps)
        later = [s for s in steps if s.kind != "leave" and self._refers_to_rest(s)]
        for step in [s for s in steps if s.kind != "leave" and s not in later]:
            self._step(step)
            self.progress += 1
        for step in leave_rest:
            self._leave(step)
        for step in later:
            self._step(step)
            self.progress += 1
        self._finish_towers()
        return self._finish()

    def _leave(self, step: Step) -> None:
        try:
            pick = self._pick(step.np, role="leave")
        except GroundingError:
            if step.np is not None and all(i.kind == "rest" for i in step.np.items):
                return  # "put every block in the bowl of its colour, leave the rest alone": no rest, nothing to keep
            raise
        self.excluded |= set(pick.ids())
        self._mention(pick)

    def _refers_to_rest(self, step: Step) -> bool:
        return step.np is not None and any(i.kind == "rest" or i.other for i in step.np.items)

    def _step(self, step: Step) -> None:
        if step.condition is not None and not self._holds(step.condition):
            self.skipped.append(step.condition.words)
            if step.np is not None and step.kind == "put":  # "..., otherwise put it in the red bowl"
                try:
                    self._set_antecedent(self._pick(step.np, "mover"), step.np)
                except GroundingError:
                    pass
            return
        if step.kind in ("elided", "again"):
            step = self._inherit(step)
        handler = getattr(self, f"_{step.kind}")
        handler(step)
        if step.kind in ("put", "chain", "tower", "line", "sort", "many_towers", "reverse") or step.kind == "elided":
            self.last = step

    def _holds(self, condition: Condition) -> bool:
        """Whether a condition holds of the scene the command was first grounded in (a
        replan half-way must not find "the bowl is empty" false because of its own work);
        what "there is a block in the bowl" finds is what a later "it" means."""
        with self._as_first_seen():
            try:
                found = self._pick(condition.np, "condition")
            except GroundingError:  # "if there is a purple block in the bowl": there is none
                found = Pick()
            if found.open and condition.negated:
                raise GroundingError(f"'{condition.words}': a condition names what it is about")
            # "if there is a block in the green bowl, ... to the right of that bowl": named too
            said = [f.np for i in condition.np.items for f in i.filters if f.np is not None]
            for np_ in said:
                try:
                    ref = self._pick(np_, "condition")
                except GroundingError:
                    continue
                if len(ref.fixed) == 1 and not ref.open:
                    self._mention(Pick(self._seen_now_ids(ref.fixed)))
        if found.open:
            # "if there is a block on the table, put it in the bowl" with several there: it
            # holds, and "it" is one of them, the same open choice; an object an earlier step
            # named is not "a block" of the condition ("put the red block in the red bowl, and
            # if there is a block on the table, put it in the green bowl").
            choices = [(kept, n) for kept, n in
                       (([i for i in self._seen_now_ids(c) if i not in self.mentioned], n) for c, n in found.open)
                       if len(kept) >= n]
            if not choices:
                return False
            found = Pick(self._seen_now_ids(found.fixed), choices, found.var)
            self._set_antecedent(found, condition.np)
            self._mention(found)
            return True
        found = Pick(self._seen_now_ids(found.ids()))
        if found.fixed and not condition.negated:
            self._set_antecedent(found, condition.np)
            self._mention(found)
        elif condition.negated and not found.fixed:
            # "if the yellow block is not in the bowl, put it in the bowl": "it" is the block
            # the condition is about, named without what is said of it
            subject = NP([replace(i, filters=[]) for i in condition.np.items])
            try:
                named = self._pick(subject, "condition")
            except GroundingError:
                named = Pick()
            if len(named.fixed) == 1 and not named.open \
                    and self.scene.objects[named.fixed[0]].concept not in NOT_GRASPABLE:  # not "if the bowl is empty"
                self._set_antecedent(named, subject)
                self._mention(named)
        return bool(found.fixed) != condition.negated

    def _seen_now_ids(self, ids: list[str]) -> list[str]:
        if self.first_res is None or self.res is self.first_res:
            return ids
        alias = self._seen_now(ids) or {}
        return [alias.get(i, i) for i in ids]

    def _inherit(self, step: Step) -> Step:
        """A step without a verb takes the previous step's verb, and its destination when it
        names none ("put the red block in the bowl and then the blue one"). After "stack X
        on Y" it is a put when it says where its object goes ("... and the blue block on
        the yellow one": two stacks); without a destination it stays unread, for a tower
        spelled out ("stack X on Y and Z") means something else."""
        prev = self.last or self._previous_step()
        if prev is not None and prev.kind == "tower" and prev.tower is not None and prev.tower.base is not None \
                and step.dest is not None:
            return replace(step, kind="put", verb="put")
        if prev is not None and prev.kind == "many_towers" and step.dest is not None:  # "..., green on red"
            return replace(step, kind="put", verb="put")
        if prev is not None and prev.kind == "reverse" and step.dest is not None and step.dest.kind == "position":
            return replace(step, kind="put", verb="put")  # "flip the tower: red at the bottom, ...": a check
        if step.kind == "again" and (prev is None or prev.kind != "put" or prev.dest is None):
            raise Incomplete("do what? the same as which command? say it in full")
        if prev is None or prev.kind not in ("put",):
            raise Incomplete(f"what should happen to '{step.np.words() if step.np else 'it'}'? "
                             f"start the step with a verb")
        dest = step.dest or prev.dest
        return replace(step, kind="put", dest=dest, verb=prev.verb if step.dest is None else "put")

    def _previous_step(self) -> Step | None:
        """The last step with a destination of the command before this one (a session's
        `Discourse.command`), read again: what "and the green one too" or "do the same with
        the blue block" repeats."""
        return last_put(self.discourse.command, self.scene) if self.discourse.command else None

    # ---- objects ---------------------------------------------------------------------------------------
    def _mention(self, pick: Pick) -> None:
        self.mentioned += [i for i in pick.fixed if i not in self.mentioned]
        if pick.fixed and not pick.open:
            self.recent.append(pick)

    def _default_noun(self, role: str) -> str | None:
        if role == "container":
            return "bowl"
        return self.noun or self.discourse.noun

    def _pick(self, np_: NP | None, role: str = "mover", mover: str | None = None,
              default: Item | None = None) -> Pick:
        """What a phrase picks in this command: nouns left out taken from the context (or
        from `default`), "it" / "them" / "the rest" / "the others" resolved, exclusions
        applied for movers."""
        if np_ is None:
            raise GroundingError("which objects? name them, e.g. 'the red block'")
        items = self._complete(np_.items, role, default=default)
        excluded = np_.excluded
        if excluded is not None:
            excluded = NP(self._complete(excluded.items, role, default=items[-1]))
        out = Pick()
        for item in items:
            part = self._item_pick(item, role, mover)
            out.fixed += [i for i in part.fixed if i not in out.fixed]
            out.open += part.open
            out.var = out.var or part.var
        if np_.either:
            if out.open or len(out.fixed) < 2:
                raise GroundingError(f"'{np_.words()}': name the objects to choose between, e.g. "
                                     f"'the red or the green block'")
            out = Pick([], [(list(out.fixed), 1)])
        drop: set[str] = set()
        if excluded is not None:
            for item in excluded.items:
                ex_item = replace(item, det="all") if item.det in ("", "the") and item.kind == "noun" else item
                drop |= set(self._item_pick(ex_item, role, mover).ids())
            if not drop & set(out.ids()):
                # "the bowl except the green block": an exception names some of its phrase's
                # objects, so this is not how the command is read
                raise GroundingError(f"'{excluded.words()}' is not among '{np_.words()}'")
        if role == "mover":
            named = [i for i in out.fixed if i in self.excluded]
            for item in items:
                if item.det in ("", "the") and not item.plural and item.kind == "noun":
                    one = self._item_pick(item, role, mover, strict=False).fixed
                    if one and one[0] in self.excluded:
                        raise GroundingError(f"{one[0]} is both to be moved and to be left where it is")
            drop |= set(named)
        if drop:
            out = Pick([i for i in out.fixed if i not in drop], [([c for c in cands if c not in drop], n)
                                                                 for cands, n in out.open], out.var)
            for cands, n in out.open:
                if len(cands) < n:
                    raise GroundingError(f"only {len(cands)} {'object is' if len(cands) == 1 else 'objects are'} "
                                         f"left to choose {n} from")
            if not out.fixed and not out.open:
                raise GroundingError("nothing is left to move")
        return out

    def _complete(self, items: list[Item], role: str, default: Item | None = None) -> list[Item]:
        """Items with their nouns filled in: a noun left out comes from the next item that has
        one ("the red and blue blocks"), the excluded phrase's included noun, the role (a
        container is a bowl), the latest noun of the command; "one" alone is any object."""
        out = list(items)
        following: Item | None = None
        for k in range(len(out) - 1, -1, -1):
            item = out[k]
            if item.kind in ("noun", "elided") and item.concept is None:
                source = following or default
                if source is not None and source.concept is not None:
                    item = replace(item, concept=source.concept, plural=item.plural or source.plural)
                else:
                    item = replace(item, concept=self._default_noun(role) if role in ("container",) or
                                   self.noun or self.discourse.noun else "thing")
                    if role not in ("container",) and item.concept is not None and \
                            not self.res.matches(replace(item, det="all", plural=True, order=None, other=False,
                                                         different=False)):
                        item = replace(item, concept="thing")  # "the red one": any red object
                out[k] = item
            if item.concept is not None and item.kind in ("noun", "elided"):
                following = item
        return out

    def _item_pick(self, item: Item, role: str, mover: str | None, strict: bool = True) -> Pick:
        if item.kind == "pronoun":
            return self._pronoun(item, role)
        if item.kind == "part":
            return self._part(item)
        if item.kind == "tower":
            return self._tower_item(item)
        if item.kind == "rest":
            concept = None
            if item.of is not None:
                concept = self._complete(item.of.items, role)[0].concept
            item = replace(item, concept=concept or self._default_noun(role) or "thing", kind="noun")
        two = self._one_of_two() if item.other and item.det == "the" and not item.plural else None
        if two is not None:
            # "put one green block on the other", "one green block in the corner and the other
            # in the middle": the other of the two the last "one of them" chose from
            self.other_of_two.append(frozenset(two))
            return Pick([], [(list(two), 1)])
        mentioned = self.mentioned or list(self.discourse.objects)
        if item.other and not self.mentioned and not self.discourse.objects and role == "mover" and \
                item.kind == "noun" and item.det in ("", "the", "all") and item.plural:
            mentioned = []  # "the remaining blocks" with nothing named before: all of them
        if item.kind == "noun" and item.det == "the" and not item.plural and item.order is None and self.mentioned:
            # "... the green bowl, ... to the right of that bowl": of several, the one named before
            found = [o.id for o in self.res.matches(item, mover, mentioned)]
            named = [i for i in found if i in self.mentioned and i != mover and i not in self._movers_now()]
            if len(found) > 1 and len(named) == 1:
                return Pick(named)
        try:
            pick = self.res.pick(item, mover, mentioned)
        except GroundingError:
            if strict:
                raise
            return Pick()
        if item.concept and item.kind in ("noun", "elided") and item.concept != "thing" and role == "mover":
            self.noun = item.concept
        elif role == "mover" and item.kind in ("noun", "elided") and self.noun is None and pick.ids():
            # "put the red one in its bowl, same with the blue": "one" was a block, so is "the blue"
            concepts = {self.scene.objects[i].concept for i in pick.ids() if i in self.scene.objects}
            if len(concepts) == 1:
                self.noun = concepts.pop()
        elif item.concept and item.kind in ("noun", "elided") and item.concept != "thing" and self.noun is None:
            self.noun = item.concept
        if pick.open and len(pick.open) == 1 and pick.open[0][1] == 1:
            pick.var = f"o{next(self._names)}"
        return pick

    def _movers_now(self) -> list[str]:
        """The objects of the step being read ("put the red block in the box": not its box)."""
        return self.current.ids() if self.current is not None else []

    def _one_of_two(self) -> list[str] | None:
        """The candidates of the latest "one of the two" this command moves: of the step
        being read, else of a step before."""
        cur = self.current
        if cur is not None and not cur.fixed and len(cur.open) == 1 and len(cur.open[0][0]) == 2 \
                and cur.open[0][1] == 1:
            return list(cur.open[0][0])
        return self.one_of_two[-1] if self.one_of_two else None

    def _reference(self, np_: NP) -> Pick:
        """What a phrase inside a phrase picks, kept for a later "it"."""
        pick = self._pick(np_, "reference")
        self.referenced.append(pick)
        return pick

    def _pronoun(self, item: Item, role: str = "mover") -> Pick:
        """"it" / "them": the objects of the latest step; as a container, the latest bowl
        named ("put the red block in the bowl, then put the green one in it"), else the
        latest one a phrase referred to ("put the block nearest the red bowl into it")."""
        if role in ("container", "source") and item.pronoun in ("it", "them"):  # "... take the blue block out of it"
            def is_bowl(p: Pick) -> bool:
                return bool(p.fixed) and all(self.scene.objects[i].concept == "bowl" for i in p.fixed)
            bowls = [p for p in self.recent if is_bowl(p)] or [p for p in self.referenced if is_bowl(p)]
            if bowls:
                return bowls[-1]
        if item.pronoun in ("itself", "themselves"):
            if self.current is None:
                raise Incomplete(f"'{item.pronoun}' refers to nothing before it")
            return self.current
        if self.antecedent is not None:
            pick = self.antecedent
        elif self.discourse.objects:  # the previous command's objects (a session)
            pick = Pick(list(self.discourse.objects))
        elif self.current is not None and role != "mover":  # "put the blue block on the brick closest to it"
            pick = self.current
        else:
            raise Incomplete(f"what does '{item.pronoun}' refer to? name the object")
        if role in ("support", "container") and self.current is not None and pick.fixed == self.current.fixed:
            # "put the block closest to the yellow block on top of it": not on itself, on the
            # object its own phrase named
            named = [r for r in reversed(self.referenced) if len(r.fixed) == 1 and not r.open and r.fixed != pick.fixed]
            if named:
                pick = named[0]
        if item.pronoun == "it" and pick.count != 1 and pick.var != "tower" \
                and not (pick is self.antecedent and self.antecedent_each):  # "take the tower and put it ..."
            raise GroundingError(f"'it' should be one object, the last phrase names {pick.count}: say which")
        if pick.open and not pick.var:
            raise GroundingError(f"'{item.pronoun}' refers to objects still to be chosen: name them")
        return pick

    def _part(self, item: Item) -> Pick:
        if item.det == "all" and self.antecedent is None and not self.discourse.objects and self.current is None:
            # "stack them all", said of what is on the table: every object there is to move
            return Pick([o.id for o in self.res.matches(Item("noun", det="all", plural=True,
                                                             concept=self._default_noun("mover") or "thing"))])
        base = self._pronoun(replace(item, pronoun="them"))
        ids = base.ids()
        if item.det == "all":
            return Pick(ids)
        if item.det == "both":
            taken_from = list(dict.fromkeys([*ids, *self.last_source]))
            if len(ids) != 2 and len(taken_from) == 2:  # "move green off red, then put both in the bowl"
                ids = taken_from
            if len(ids) != 2:
                raise GroundingError(f"'both of them': they are {len(ids)}")
            return Pick(ids)
        n = item.count or 1
        if n > len(ids):
            raise GroundingError(f"asked for {n} of {len(ids)}")
        return Pick(ids) if n == len(ids) else Pick(open=[(ids, n)])

    def _tower_item(self, item: Item) -> Pick:
        towers = self._towers()
        if not towers:
            raise GroundingError("there is no tower (no stack) in the scene")
        if not item.plural and item.det in ("", "the") and len(towers) > 1:
            raise GroundingError(f"'{item.words}' is ambiguous: {len(towers)} towers stand on the table")
        if item.filters:  # "the tower in the yellow bowl": of the towers, those whose bottom is so
            towers = [t for t in towers if all(self.res.holds(f, self.scene.objects[t[0]]) != f.negated
                                              for f in item.filters)]
            if not towers:
                raise GroundingError(f"no tower is {' and '.join(f.describe() for f in item.filters)}")
        members = [b for t in towers for b in t]
        return Pick(members, var="tower")

    # ---- steps ------------------------------------------------------------------------------------------
    def _put(self, step: Step) -> None:
        try:
            movers = self._pick(step.np, "mover")
        except GroundingError:
            source = Dest("out", step.source) if step.source is not None else step.dest
            movers = self._from_source(step.np, source)  # or the refusal above
        if step.source is not None:
            self._check_taken_from(movers, step.source)
        included = self._complete(step.np.items, "mover")[-1] if step.np is not None else None
        for ex in step.excepts:
            ex = NP([replace(i, det="all") if i.det in ("", "the") and i.kind in ("noun", "elided") else i
                     for i in ex.items])
            drop = set(self._pick(ex, "mover", default=included).ids()) if ex.items else set()
            movers = Pick([i for i in movers.fixed if i not in drop],
                          [([c for c in cands if c not in drop], n) for cands, n in movers.open], movers.var)
            if not movers.fixed and not movers.open:
                raise GroundingError("nothing is left to move after the exception")
        self._check_movable(movers)
        self._mention(movers)
        self.current = movers
        if not movers.fixed and len(movers.open) == 1 and len(movers.open[0][0]) == 2 and movers.open[0][1] == 1:
            self.one_of_two.append(movers.open[0][0])
        dest = step.each or step.dest
        if dest is None:
            if step.verb == "take":
                self._set_antecedent(movers, step.np)
                return  # picking up only: a later step says where it goes
            raise Incomplete(f"where should {self._words(step.np)} go? name a destination, e.g. 'in the bowl'")
        if self._same_as_before(dest):  # "..., then move the green one into that same bowl"
            dest = self.last.dest
        if dest.kind == "there":
            if self.last is None or self.last.dest is None or self.last.dest.kind == "there":
                raise GroundingError("'there' where? name the destination")
            dest = self.last.dest
            if dest.kind == "out" and len(self.last_source) == 1 \
                    and self.scene.objects[self.last_source[0]].concept == "bowl":
                # "take X out of the bowl and put Y in there": into the bowl X came out of
                for term, mover in self._terms(movers):
                    self._add({"relation": "in", "object": term, "container": self.last_source[0]}, mover)
                self._set_antecedent(movers, step.np)
                return
        step.dest = dest
        self._send(movers, dest, step)
        if dest.kind == "out" and not movers.open and len(self.last_taken_out) > 1:
            # "take the blocks out of the bowls and stack them ...": "them" are the ones taken
            # out (one taken out of "everything" is not what a later "it" means: that is refused)
            movers = Pick(list(self.last_taken_out), var=movers.var)
        self._set_antecedent(movers, step.np)  # after the destination: "put the green block on it" is not itself

    def _from_source(self, np_: NP | None, dest: Dest | None) -> Pick:
        """"take the block out of the red bowl", "take the block off the green one": of the
        objects the phrase could mean, the one in (on) what it is taken from. Re-raises the
        phrase's own refusal when that does not make it one."""
        try:
            if np_ is None or dest is None or dest.kind != "out" or dest.np is None or len(np_.items) != 1:
                raise LookupError
            item = np_.items[0]
            source = self._pick(dest.np, "container")
            # one object out of one holder, or as many as said out of those named ("take
            # both blocks out of the bowls": the two in them)
            wanted = 2 if item.det == "both" else item.count if item.plural else 1
            if item.kind not in ("noun", "elided") or source.open or wanted is None \
                    or (not item.plural and len(source.fixed) != 1):
                raise LookupError
            held = {o for o in self.scene.objects
                    if {self.res.container(o), self.res.support(o)} & set(source.fixed)}
            found = [o.id for o in self.res.matches(replace(item, det="all", count=None), None, self.mentioned)
                     if o.id in held]
            if len(found) != wanted:
                raise LookupError
            return Pick(found)
        except (LookupError, GroundingError):
            return self._pick(np_, "mover")

    def _check_taken_from(self, movers: Pick, source: NP) -> None:
        """"Pop the red cube off the tower into the bowl": it must be on (in) what it is
        taken from."""
        holders = set(self._pick(source, "source").ids())
        for obj in movers.fixed:
            if not holders & {self.res.container(obj), self.res.support(obj), obj}:
                raise GroundingError(f"{obj} is not in or on {self._words(source)}")

    def _same_as_before(self, dest: Dest) -> bool:
        """Whether `dest` is "the same bowl" (or block) with nothing saying the same as what:
        the one the step before sent its objects into (onto)."""
        if dest.kind not in ("in", "on") or dest.np is None or len(dest.np.items) != 1:
            return False
        item = dest.np.items[0]
        before = self.last.dest if self.last is not None else None
        return item.same and not item.filters and before is not None and before.kind == dest.kind

    def _set_antecedent(self, pick: Pick, np_: NP | None) -> None:
        """What a later "it" / "them" refers to; "each" / "every block" lets "it" be each of
        them ("pick up every block and put it in the bowl")."""
        self.antecedent = pick
        self.antecedent_each = np_ is not None and any(i.each for i in np_.items)

    def _check_movable(self, pick: Pick) -> None:
        for obj_id in pick.ids():
            if obj_id not in self.scene.objects:
                raise GroundingError(f"{obj_id} is not seen any more")
            concept = self.scene.objects[obj_id].concept
            if concept in NOT_GRASPABLE:
                raise GroundingError(f"{obj_id} cannot be carried (it is a {concept})")

    def _terms(self, movers: Pick) -> list[tuple[Any, str]]:
        """One (goal-language term, fixed id or '') per object to move."""
        out: list[tuple[Any, str]] = [(i, i) for i in movers.fixed]
        for cands, n in movers.open:
            if len(cands) == 1:
                out.append((cands[0], cands[0]))
                continue
            for _ in range(n):
                term: dict[str, Any] = {"one_of": list(cands), "distinct": "objects"}
                if movers.var and n == 1:
                    term["var"] = movers.var
                out.append((term, ""))
        return out

    def _send(self, movers: Pick, dest: Dest, step: Step) -> None:
        """The goals that send each object of `movers` to `dest`."""
        kind = dest.kind
        if movers.var == "tower" and kind in ("in", "to", "on", "place", "beside", "next", "between", "shift"):
            self._move_tower(movers, dest, step)
            return
        terms = self._terms(movers)
        if kind == "in":
            self._into(terms, dest.np, step)
        elif kind == "to":
            target = self._pick(dest.np, "container")
            if all(self.scene.objects[i].concept == "bowl" for i in target.ids()):
                self._into(terms, dest.np, step)
            elif target.var == "tower":  # "add the yellow block to the tower": on its top
                self._onto(terms, dest.np, step)
            else:
                raise GroundingError(f"to {self._words(dest.np)}: in it, on it or next to it? say which")
        elif kind == "on":
            self._onto(terms, dest.np, step)
        elif kind in ("table", "out"):
            if kind == "out":
                terms = self._out_of(movers, dest.np)
            self._to_table(terms, weak=kind == "out")
        elif kind == "place":
            self._at_place(terms, dest, step.np)
        elif kind == "places":
            assert dest.places is not None
            self._at_places(terms, dest.places, movers)
        elif kind in ("beside", "next", "between"):
            self._beside(terms, dest)
        elif kind == "shift":
            self._shift(terms, dest)
        elif kind == "line":
            self._line(terms, dest.side, dest.order, dest.ends)
        elif kind == "tower":
            assert dest.tower is not None
            self._tower(Step("tower", tower=replace(dest.tower, np=step.np)), movers)
        elif kind == "pyramid":
            assert dest.pyramid is not None
            self._pyramid(Step("pyramid", pyramid=replace(dest.pyramid, np=step.np)))
        elif kind == "back":
            self._back(movers)
        elif kind == "where_was":
            self._where_was(terms, dest)
        elif kind == "position":
            if movers.open or len(movers.fixed) != 1:
                raise GroundingError(f"{dest.position} of the tower: name one object")
            self.positions.append((movers.fixed[0], dest.position))
        else:  # pragma: no cover - every Dest kind is handled above
            raise GroundingError(f"cannot send objects {kind}")

    def _move_tower(self, members: Pick, dest: Dest, step: Step) -> None:
        """"move the tower to the top left corner": its bottom object goes there and the
        others stand on it again in the same order."""
        towers = [t for t in self._towers() if set(t) <= set(members.fixed)]
        if len(towers) != 1:
            raise GroundingError("move which tower? more than one stands on the table")
        bottom, *upper = towers[0]
        self._send(Pick([bottom]), dest, step)
        for lower, obj in zip(towers[0], upper):
            self._add({"relation": "on", "object": obj, "support": lower}, obj)

    def _where_was(self, terms: list[tuple[Any, str]], dest: Dest) -> None:
        """"put the yellow block where the red one was": where that object stood when the
        command was given (its bowl, its support or its point), read as for a swap."""
        assert dest.np is not None
        with self._as_first_seen():
            ref = self._one(dest.np, "where ... was")
            relation, value = self.res.placement(ref)
        if relation != "in" and len(terms) > 1:
            raise GroundingError(f"{len(terms)} objects cannot all stand where {ref} was: one place holds one object")
        key = PLACEMENT_ROLE[relation]
        for term, mover in terms:
            if mover and mover == value:
                raise GroundingError(f"{mover} cannot be on itself")
            self._add({"relation": relation, "object": term, key: value}, mover)

    def _back(self, movers: Pick) -> None:
        """Each object back where it was before the command before this one moved it: in
        the same bowl, on the same support, or at the same point (Discourse.before)."""
        if movers.open:
            raise GroundingError("back: which objects? name them")
        before = {obj: (relation, where) for obj, relation, where in self.discourse.before}
        for obj in movers.fixed:
            if obj not in before:
                raise GroundingError(f"back where? {obj} was not moved by the command before")
            relation, where = before[obj]
            key = PLACEMENT_ROLE[relation]
            self._add({"relation": relation, "object": obj, key: list(where) if relation == "at" else where}, obj)

    def _undo(self, step: Step) -> None:
        """"undo that": what the command before moved goes back where it was."""
        if not self.discourse.before:
            raise GroundingError("nothing to undo: no command before this one moved anything")
        movers = Pick([obj for obj, _, _ in self.discourse.before])
        self._mention(movers)
        self._back(movers)

    def _add(self, data: dict[str, Any], mover: str) -> None:
        self.goals.append(_Goal(data, mover))

    def _into(self, terms: list[tuple[Any, str]], np_: NP | None, step: Step) -> None:
        assert np_ is not None
        if len(np_.items) == 1 and np_.items[0].each and not np_.items[0].plural:
            bowls = self._pick(np_, "container").ids()
            if _several_open(terms):  # "put two blocks in every bowl": two in each ("a block": one each)
                self._k_each(terms, bowls)
                return
            terms = self._one_each(terms, bowls, "bowl")
            step.per = "bowl"
        per_mover = any(i.color_rel or i.different and len(terms) == 1 for i in np_.items) or \
            np_.excluded is not None and any(i.color_rel for i in np_.excluded.items)
        distinct = step.per in ("bowl", "container") or any(i.different or i.own for i in np_.items) and len(terms) > 1
        if distinct:  # one object per bowl: every bowl is a candidate for each
            np_ = NP([replace(i, det="all", each=False, plural=True, different=False, own=False) for i in np_.items],
                     np_.excluded)
        shared = any(i.same for i in np_.items)
        group = f"containers{next(self._names)}" if distinct else ""
        var = f"c{next(self._names)}" if shared else ""
        fixed: Pick | None = None
        # "put the blocks in the bowls of their colour" where some block has none: those stay
        # (a block named by its colour, or every block without one, is still refused)
        generic = _said_without_colours(step.np)
        unmatched: list[GroundingError] = []
        for term, mover in terms:
            if per_mover and not mover:
                raise GroundingError("which bowl goes with which object depends on the object: name the objects")
            try:
                pick = self._pick(np_, "container", mover=mover if per_mover else None) \
                    if per_mover or fixed is None else fixed
            except GroundingError as exc:
                if not (per_mover and generic and len(terms) > 1):
                    raise
                unmatched.append(exc)
                continue
            if not per_mover:
                fixed = pick
            bowls = pick.ids()
            for b in bowls:
                if self.scene.objects[b].concept != "bowl":
                    raise GroundingError(f"{b} is a {self.scene.objects[b].concept}, not a container")
                if b == mover:
                    raise GroundingError(f"{b} cannot go inside itself")
            self._mention(pick)
            container: Any
            if len(bowls) == 1 and not group and not var:
                container = bowls[0]
            else:
                if len(pick.fixed) == 1 and not pick.open and not group and not var:
                    container = pick.fixed[0]
                else:
                    container = {"one_of": bowls}
                    if group:
                        container["distinct"] = group
                    if var:
                        container["var"] = var
            self._add({"relation": "in", "object": term, "container": container}, mover)
        if unmatched and len(unmatched) == len(terms):
            raise unmatched[0]

    def _onto(self, terms: list[tuple[Any, str]], np_: NP | None, step: Step) -> None:
        assert np_ is not None
        if len(terms) > 1 and not np_.plural and not any(i.det in ("a",) or i.different for i in np_.items):
            pick = self._pick(np_, "support")
            if len(pick.fixed) == 1 and not pick.open and pick.var != "tower":
                # "put both green blocks on the red block": one holds one on top, so a tower on it
                if not all(mover for _, mover in terms):
                    raise GroundingError(f"{pick.fixed[0]} can hold one object on top, not {len(terms)}: "
                                         f"say 'stack ... on {self._words(np_)}' for a tower")
                self._tower(Step("tower", tower=Tower(base=np_, bases=1)), Pick([m for _, m in terms]))
                return
        group = f"stack{next(self._names)}"
        for term, mover in terms:
            pick = self._pick(np_, "support", mover=mover or None)
            supports = [s for s in pick.ids() if s != mover]
            if isinstance(term, dict):  # an open object never goes on itself: not among a fixed support
                term = dict(term, one_of=[c for c in term["one_of"] if c not in pick.fixed or pick.open])
                if not term["one_of"]:
                    raise GroundingError("no object is left to put there")
            if not supports:
                raise GroundingError(f"{mover} cannot be on itself")
            for s in supports:
                concept = self.scene.objects[s].concept
                if concept not in ("block", "brick", "bowl"):
                    raise GroundingError(f"{s} is a {concept}: nothing can rest on top of it")
            if pick.var == "tower":  # on the tower: on its top block, or on what this command put there last
                tops = [t[-1] for t in self._towers() if t[-1] in supports]
                supports = [self.grown.get(t, t) for t in tops]
            self._mention(pick)
            if len(pick.fixed) == 1 and not pick.open and pick.var != "tower":
                support: Any = pick.fixed[0]
                if support == mover:
                    raise GroundingError(f"{mover} cannot be on itself")
            elif len(supports) == 1:
                support = supports[0]
            elif isinstance(term, dict):  # both open ("put one block on another"): two different objects
                term = dict(term, distinct=group)
                support = {"one_of": supports, "distinct": group}
            else:
                support = {"one_of": supports, "distinct": "supports"}
            self._add({"relation": "on", "object": term, "support": support}, mover)
            if pick.var == "tower" and mover and isinstance(support, str):
                top = next(t for t, now in [(t, self.grown.get(t, t)) for t in tops] if now == support)
                self.grown[top] = mover  # "... and then the blue block on top of the tower": on this one

    def _out_of(self, movers: Pick, np_: NP | None) -> list[tuple[Any, str]]:
        """Objects taken out of a bowl or off a support: those that are in or on it now.
        "The bowl" among several is the one that holds them ("take the red block out of the
        bowl"), as is "its bowl"."""
        holders = {h for i in movers.fixed for h in (self.res.container(i), self.res.support(i)) if h}
        if np_ is None:  # "take the red block off": off whatever holds it
            if not holders or movers.open:
                raise GroundingError("off what? it stands on the table")
            self.last_taken_out = [i for i in movers.fixed if self.res.container(i) or self.res.support(i)]
            return [(i, i) for i in self.last_taken_out]
        try:
            source = self._pick(np_, "source")
        except GroundingError:
            loose = NP([replace(i, det="all", plural=True) if i.det in ("", "the") and i.kind == "noun" else i
                        for i in np_.items], np_.excluded)
            source = self._pick(loose, "source")
            held = [i for i in source.ids() if i in holders]
            if len(held) != 1:
                raise
            source = Pick(held)
        ids = set(source.ids())
        self.last_source = sorted(ids)
        keep = []
        for obj in movers.fixed:
            if self.res.container(obj) in ids or self.res.support(obj) in ids:
                keep.append(obj)
        if not keep:
            raise GroundingError(f"{listing(movers.fixed) if movers.fixed else 'nothing'} is not in or on "
                                 f"{self._words(np_)}")
        if movers.open:
            raise GroundingError("which ones? name the objects to take out")
        single = [i for i in (movers.fixed if len(movers.fixed) == 1 else [])]
        if single and single[0] not in keep:
            raise GroundingError(f"{single[0]} is not in or on {self._words(np_)}")
        self.last_taken_out = keep
        return [(i, i) for i in keep]

    def _to_table(self, terms: list[tuple[Any, str]], weak: bool = False) -> None:
        """Anywhere on the table (a free named place). `weak`: taking an object out of a
        bowl or off a stack gives way to where a later step puts it ("take the red block
        out of the bowl and put it on the green block")."""
        # An object already resting on the table is there: nothing to do for it ("take the
        # tower apart and put each block on the table": the bottom one stays).
        on_table = [t for t in terms if t[1] and self.res.support(t[1]) is None and self.res.container(t[1]) is None
                    and self.scene.objects[t[1]].state != "held"]
        if len(on_table) < len(terms):
            terms = [t for t in terms if t not in on_table]
        free = self.res.free_places()
        if len(free) < len(terms):
            raise GroundingError(f"only {len(free)} free places on the table for {len(terms)} objects")
        for term, mover in terms:
            self._add({"relation": "at", "object": term, "place": {"one_of": list(free), "distinct": "places"}},
                      mover)
            self.goals[-1].weak = weak

    def _check_place(self, name: str) -> None:
        covered = self.res.covered_by(name)
        if covered is not None:
            raise GroundingError(f"the {name} is covered by {covered}: choose another place")

    def _at_place(self, terms: list[tuple[Any, str]], dest: Dest, np_: NP | None = None) -> None:
        if dest.side:
            raise GroundingError(f"which {dest.side} corner? say e.g. "
                                 + (f"the {dest.side} left corner" if dest.side in ("top", "bottom")
                                    else f"the top {dest.side} corner"))
        name = dest.place
        if name == "pyramid area":
            raise GroundingError("the pyramid area is where the pyramid is built: say 'build a pyramid'")
        if dest.bare and (self.towers or self.reversed):
            raise GroundingError(f"'the {name.split()[0]}' of the tower or of the table? say 'on top' or 'the "
                                 f"{name}'")
        if len(terms) > 1 and name in LINE_SIDES and np_ is not None and len(np_.items) == 1:
            # "move all the blocks to the right side": a line along it (not a list of named
            # ones: "the green block on the left side and the red one" is one on each)
            self._line(terms, name)
            return
        if len(terms) > 1:
            raise GroundingError(f"{len(terms)} objects cannot all stand at the {name}: one place holds one object")
        self._check_place(name)
        for term, mover in terms:
            self._add({"relation": "at", "object": term, "place": name}, mover)

    def _k_each(self, terms: list[tuple[Any, str]], bowls: list[str]) -> None:
        """k open objects into every bowl: k x bowls goals, each bowl named, the objects
        all different (selection chooses which go where)."""
        cands = terms[0][0]["one_of"]
        if len(terms) * len(bowls) > len(cands):
            raise GroundingError(f"{len(terms)} in each of {len(bowls)} bowls takes {len(terms) * len(bowls)} "
                                 f"objects, there are {len(cands)}")
        for bowl in bowls:
            self._mention(Pick([bowl]))
            for _ in terms:
                self._add({"relation": "in", "object": {"one_of": list(cands), "distinct": "objects"},
                           "container": bowl}, "")

    def _one_each(self, terms: list[tuple[Any, str]], targets: list[str], what: str) -> list[tuple[Any, str]]:
        """"one block in each bowl": as many objects as targets; an open "a block" becomes
        that many open picks, all the objects when there are exactly that many."""
        if len(terms) == 1 and isinstance(terms[0][0], dict):
            cands = terms[0][0]["one_of"]
            if len(cands) < len(targets):
                raise GroundingError(f"one in each {what} takes {len(targets)} objects, there are {len(cands)}")
            if len(cands) == len(targets):
                return [(c, c) for c in cands]
            return [({"one_of": list(cands), "distinct": "objects"}, "") for _ in targets]
        if len(terms) != len(targets):
            raise GroundingError(f"one in each {what} takes {len(targets)} objects, not {len(terms)}")
        return terms

    def _at_places(self, terms: list[tuple[Any, str]], places: Places, movers: Pick) -> None:
        names = [n for n in places.names() if self.res.covered_by(n) is None]
        if places.empty:
            names = [n for n in names if not self._occupied(n)]
        if places.other:
            used = set()
            for g in self.goals:  # a place named, or an open one left a single option
                place = g.data.get("place")
                options = [place] if isinstance(place, str) else \
                    place.get("one_of", []) if isinstance(place, dict) else []
                if len(options) == 1 and isinstance(options[0], str):
                    used.add(options[0])
            names = [n for n in names if n not in used]
        kind = places.kind
        if places.order is not None:  # "the corner nearest to it": the one place that is
            origin = None
            if places.order.ref is None and len(movers.fixed) == 1 and not movers.open:
                # "move the red block to the nearest corner": nearest to what moves
                origin = tuple(float(v) for v in self.scene.objects[movers.fixed[0]].position[:2])
            names = [self._nearest_place(names, places.order, origin)]
            places = replace(places, det="a", order=None)
        if places.same:
            raise GroundingError(f"{len(terms)} objects cannot stand in the same {kind}: one place holds one object")
        if places.det == "the" and not places.plural and (places.empty or places.other) and len(names) == 1:
            places = replace(places, det="a")  # "the free corner", "the other corner": the one there is
        elif places.det == "the" and not places.plural:
            raise GroundingError(f"which {kind}? say e.g. the top left {kind}" if kind == "corner"
                                 else "which side? say e.g. the left side")
        if places.det == "each" or (places.det == "all" and not places.plural):
            if len(names) < len(places.names()):
                raise GroundingError(f"not every {kind} is free: {', '.join(sorted(set(places.names()) - set(names)))} "
                                     f"is covered")
            if movers.open and not movers.fixed and len(movers.open) == 1 and movers.open[0][1] == 1:
                cands = movers.open[0][0]
                if len(cands) < len(names):
                    raise GroundingError(f"one in each {kind} takes {len(names)} objects, there are {len(cands)}")
                terms = [({"one_of": list(cands), "distinct": "objects"}, "") for _ in names]
            elif len(terms) != len(names):
                raise GroundingError(f"one in each {kind} takes {len(names)} objects, not {len(terms)}")
            if all(isinstance(t, dict) for t, _ in terms) and len(terms[0][0]["one_of"]) == len(terms):
                terms = [(c, c) for c in terms[0][0]["one_of"]]  # one in each of n corners, of n objects: all
        if places.count is not None and places.count < len(terms):
            raise GroundingError(f"{len(terms)} objects cannot go in {places.count} different {kind}s: one place "
                                 f"holds one object")
        if places.count is not None and places.count > len(terms):
            raise GroundingError(f"{places.count} {kind}s for {len(terms)} objects: say which objects go where")
        if len(names) < len(terms):
            raise GroundingError(f"{len(terms)} objects cannot go in {len(names)} different {kind}s"
                                 + (f" ({len(places.names()) - len(names)} covered)" if len(names) <
                                    len(places.names()) else ""))
        for term, mover in terms:
            self._add({"relation": "at", "object": term, "place": {"one_of": list(names), "distinct": "places"}},
                      mover)

    def _nearest_place(self, names: list[str], order: Order, origin: tuple[float, float] | None = None) -> str:
        """The place of `names` nearest to (farthest from) the order's reference, or from
        `origin` (xy, m, base frame) when given."""
        if order.kind not in ("near", "far"):
            raise GroundingError(f"which {order.kind} corner? name it")
        if not names:
            raise GroundingError("no such place is free")
        if origin is None:
            origin = self.res.origin(order.ref)
        ranked = sorted((math.dist(WORKSPACE.named()[n], origin), n) for n in names)
        if order.kind == "far":
            ranked = ranked[::-1]
        if len(ranked) > 1 and abs(ranked[0][0] - ranked[1][0]) < 0.01:
            raise GroundingError(f"the {ranked[0][1]} and the {ranked[1][1]} are about as close: name one")
        return ranked[0][1]

    def _occupied(self, name: str) -> bool:
        x, y = WORKSPACE.named()[name]
        for obj in self.scene.objects.values():
            if obj.concept not in ("bowl", "board") and abs(obj.position[0] - x) < 0.05 and \
                    abs(obj.position[1] - y) < 0.05:
                return True
        return False

    def _beside(self, terms: list[tuple[Any, str]], dest: Dest) -> None:
        ref = self._pick(dest.np, "reference")
        if ref.var == "tower":  # beside the tower: beside its bottom block (the others stand above it)
            bottoms = [t[0] for t in self._towers() if set(t) <= set(ref.fixed)]
            ref = Pick(bottoms) if len(bottoms) == 1 else ref
        ref_ids = ref.ids()
        for _, mover in terms:
            if mover and mover in ref_ids and len(ref_ids) == 1:
                raise GroundingError(f"{mover} cannot be placed beside itself")
        self._mention(ref)
        if dest.kind == "between":
            if ref.open or len(ref.fixed) != 2:
                raise GroundingError(f"between needs two objects, '{self._words(dest.np)}' names {ref.count}")
            if len(terms) > 1:
                raise GroundingError(f"{len(terms)} objects cannot all stand at one point between two others")
            a, b = (self.scene.objects[i].position for i in ref.fixed)
            point = [round(float(a[0] + b[0]) / 2.0, 3), round(float(a[1] + b[1]) / 2.0, 3)]
            for term, mover in terms:
                self._add({"relation": "at", "object": term, "place": point}, mover)
            return
        if dest.kind == "next":
            if ref.open or len(ref.fixed) != 1:
                raise GroundingError(f"next to which object? '{self._words(dest.np)}' names {ref.count}")
            spots = [{"of": ref.fixed[0], "direction": d, "distance": "a bit"} for d in DIRECTIONS]
            if len(terms) > len(spots):
                raise GroundingError(f"only {len(spots)} spots are next to {ref.fixed[0]}")
            for term, mover in terms:
                self._add({"relation": "at", "object": term, "place": {"one_of": spots, "distinct": "places"}},
                          mover)
            return
        if len(terms) > 1:
            raise GroundingError(f"{len(terms)} objects cannot all stand at one spot {dest.direction} of "
                                 f"{self._words(dest.np)}")
        spots = []
        for r in ref_ids:
            spot: dict[str, Any] = {"of": r, "direction": dest.direction}
            if dest.distance is not None:
                spot["distance"] = dest.distance
            spots.append(spot)
        for term, mover in terms:
            if mover in ref_ids:
                spots = [s for s in spots if s["of"] != mover]
            place: Any = spots[0] if len(spots) == 1 else {"one_of": spots, "distinct": "places"}
            self._add({"relation": "at", "object": term, "place": place}, mover)

    def _shift(self, terms: list[tuple[Any, str]], dest: Dest) -> None:
        """Each object moved by the distance said (or a bit) from where it stands: "left" /
        "right" along +y / -y, "near" / "far" towards / away from the robot (-x / +x)."""
        axis, (ux, uy), words = SHIFTS[dest.direction]
        gap = WORKSPACE.gap(axis, dest.distance)
        for term, mover in terms:
            if not mover:
                raise GroundingError(f"move which object {words}? name it")
            x, y = (float(v) for v in self.scene.objects[mover].position[:2])
            self._add({"relation": "at", "object": term, "place": [round(x + ux * gap, 3), round(y + uy * gap, 3)]},
                      mover)

    def _line(self, terms: list[tuple[Any, str]], side: str, order: LineOrder | None = None,
              ends: list[tuple[NP, str]] = ()) -> None:
        """n objects at the n points along `side`, each at a distinct one; with `order`, the
        objects in the order said (the line's own phrase, or the list after the order) from
        its start: "from left to right: red, green, blue"."""
        if not side:
            raise GroundingError("a line along which side? say e.g. 'along the right side'")
        n = len(terms)
        if n > MAX_LINE:
            raise GroundingError(f"a line holds at most {MAX_LINE} objects, not {n}")
        points = [{"along": side, "index": k, "count": n} for k in range(n)]
        if order is not None:
            in_order = self._line_order(terms, side, order)
            for k, obj in enumerate(in_order):
                self._add({"relation": "at", "object": obj, "place": points[k]}, obj)
            return
        fixed = self._line_ends(terms, side, ends, n) if ends else {}
        for obj, k in fixed.items():
            self._add({"relation": "at", "object": obj, "place": points[k]}, obj)
        terms = [(t, m) for t, m in terms if m not in fixed]
        points = [p for k, p in enumerate(points) if k not in fixed.values()]
        n = len(points)
        group = f"line{next(self._names)}"
        for term, mover in terms:
            place: Any = points[0] if n == 1 else {"one_of": points, "distinct": group}
            self._add({"relation": "at", "object": term, "place": place}, mover)

    def _line_ends(self, terms: list[tuple[Any, str]], side: str, ends: list[tuple[NP, str]], n: int) -> dict[str, int]:
        """{object: point index} of the objects said to be at an end or the middle of the
        line ("red on the left": the left end; index 0 is the side's bottom or right end)."""
        vertical = side in ("left side", "right side")
        index = {"bottom": 0, "top": n - 1} if vertical else {"right": 0, "left": n - 1}
        if n % 2:
            index["middle"] = n // 2
        movers = {m for _, m in terms if m}
        out: dict[str, int] = {}
        for np_, end in ends:
            if end not in index:
                raise GroundingError(f"a line along the {side} has no {end} end" if end != "middle"
                                     else f"a line of {n} has no middle point")
            obj = self._one(np_, "a line's end")
            if obj not in movers:
                raise GroundingError(f"{obj} is not one of the line's objects")
            if index[end] in out.values() or obj in out:
                raise GroundingError(f"the {end} of the line cannot hold two objects, nor one object two ends")
            out[obj] = index[end]
        return out

    def _line_order(self, terms: list[tuple[Any, str]], side: str, order: LineOrder) -> list[str]:
        """The line's objects from point 0 (the side's bottom or right end: goal language)
        to its last, as `order` says them."""
        along = ("bottom", "top") if side in ("left side", "right side") else ("right", "left")
        if {order.start, order.end} != set(along):
            raise GroundingError(f"a line along the {side} runs {along[0]} to {along[1]} or back, not "
                                 f"{order.start} to {order.end}")
        if any(not mover for _, mover in terms):
            raise GroundingError("in which order? name the objects of the line")
        ids = [mover for _, mover in terms]
        if order.listed is not None:
            listed = self._pick(order.listed, "mover")
            if listed.open or sorted(listed.fixed) != sorted(ids):
                raise GroundingError(f"the order '{order.listed.words()}' should name each object of the line once")
            ids = list(listed.fixed)
        return ids if order.start == along[0] else ids[::-1]

    def _chain(self, step: Step) -> None:
        ids = []
        for np_ in step.chain:
            pick = self._pick(np_, "mover")
            if pick.open or len(pick.fixed) != 1:
                raise GroundingError(f"a tower spelled out names one object per level, '{np_.words()}' does not")
            ids.append(pick.fixed[0])
        if len(set(ids)) != len(ids):
            raise GroundingError("an object cannot be on itself, or twice in one tower")
        self._check_movable(Pick(ids[:-1]))
        self.mentioned += [i for i in ids if i not in self.mentioned]
        self.antecedent = Pick(ids[:1])
        for a, b in zip(ids[:-1], ids[1:]):
            self._add({"relation": "on", "object": a, "support": b}, a)

    # ---- towers --------------------------------------------------------------------------------------------
    def _tower(self, step: Step, members: Pick | None = None) -> None:
        tower = step.tower
        assert tower is not None
        if tower.by_size:
            raise GroundingError("I cannot order blocks by size: they are all the same size")
        if tower.states:
            for state in tower.states:
                self._put(state)
            return
        if tower.bases > 1:
            raise GroundingError("a tower stands on one object: name one base")
        named = {pos for _, pos in tower.positions}
        if members is None and tower.np is None and {"top", "middle", "bottom"} <= named and tower.count is None:
            members = Pick([self._one(np_, "tower level") for np_, _ in tower.positions])  # a tower of three named
        if members is None and tower.np is None and tower.above and tower.count is None:
            # "a tower with red at the bottom, then green, then blue": of the blocks it names
            members = Pick([self._one(np_, "tower level") for np_ in [p for p, _ in tower.positions] + tower.above])
        if members is None:
            if tower.np is None:
                concept = tower.concept or "block"
                item = Item("noun", det="count" if tower.count else "all", count=tower.count, concept=concept,
                            plural=True, words=f"{tower.count or 'all'} {concept}s")
                members = self._pick(NP([item]), "mover")
            else:
                members = self._pick(tower.np, "mover")
        base = None
        if tower.base is not None:
            self.current = members
            base_pick = self._pick(tower.base, "support")
            if base_pick.var == "tower":  # on the tower: on its top block
                tops = [t[-1] for t in self._towers() if t[-1] in base_pick.fixed]
                base_pick = Pick(tops)
            if base_pick.open and members.count == 1 and not tower.positions and not tower.place:
                # "stack one green block on the other one": one object on one of several
                self._mention(members)
                self._onto(self._terms(members), tower.base, step)
                return
            if base_pick.open or len(base_pick.fixed) != 1:
                raise GroundingError(f"stack on which object? '{self._words(tower.base)}' should name one")
            base = base_pick.fixed[0]
            if members.fixed == [base] and not members.open:
                raise GroundingError(f"{base} cannot be on itself")
            members = Pick([i for i in members.fixed if i != base],
                           [([c for c in cands if c != base], n) for cands, n in members.open])
            self._mention(base_pick)
        concepts = {self.scene.objects[i].concept for i in members.ids()}
        if concepts == {"brick"} and base is None and not tower.positions and "pyramid_area" in self.scene.regions \
                and not tower.place:
            self._pyramid(Step("pyramid", pyramid=Pyramid(tower.np)))
            return
        self._check_movable(members)
        self._mention(members)
        self.antecedent = members
        if members.count + (1 if base else 0) < 2:
            if base is not None and members.count == 1:
                self._add({"relation": "on", "object": self._terms(members)[0][0], "support": base},
                          members.fixed[0] if members.fixed else "")
                return
            raise GroundingError("a tower needs at least two objects")
        self.towers.append((tower, members, base))

    def _top_said_or_seen(self) -> str | None:
        """What "on top" means without a tower of the command's own: the top of the stack
        the command's `on` goals build ("put red on green and the blue one on top"), else
        of the one tower that stood when the command was given; None when neither is one."""
        on = [g.data for g in self.goals if g.data["relation"] == "on"]
        supports = {g["support"] for g in on if isinstance(g["support"], str)}
        tops = {g["object"] for g in on if isinstance(g["object"], str) and g["object"] not in supports}
        if on:
            return tops.pop() if len(tops) == 1 else None
        towers = self._towers()
        return towers[0][-1] if len(towers) == 1 else None

    def _finish_towers(self) -> None:
        """Each tower as a chain of `on` goals, top first: named levels fixed (top, bottom,
        middle), the others open over the remaining members, one var per level and the
        levels one distinct group; then `at` for its base when the tower has a place."""
        if self.positions and not self.towers:
            for obj, pos in self.positions:
                ends = {"top": -1, "bottom": 0, "middle": None}
                if pos in ends and any(stack[len(stack) // 2 if ends[pos] is None else ends[pos]] == obj
                                       and (pos != "middle" or len(stack) % 2) for stack in self.reversed):
                    continue  # "reverse the tower, so that red is at the bottom": it says so already
                top = self._top_said_or_seen() if pos == "top" else None
                if top is None or top == obj:
                    raise GroundingError(f"{pos} of what? there is no tower in the command (say e.g. 'on the "
                                         f"green block')")
                self._add({"relation": "on", "object": obj, "support": top}, obj)
            return
        for k, (tower, members, base) in enumerate(self.towers):
            pool = members.ids()
            n = members.count
            levels: list[Any] = [None] * n
            # "put the two green blocks on top of each other and then the red one on top": an
            # object said to go on top of the command's only tower, not among its own, grows it
            grown = [obj for obj, pos in self.positions if pos == "top" and obj not in pool and obj != base] \
                if len(self.towers) == 1 else []
            named = [(obj, pos) for obj, pos in self.positions if obj not in grown]
            named += [(self._one(np_, "tower level"), pos) for np_, pos in tower.positions]
            named += [(self._one(np_, "tower level"), f"up {j + 1}") for j, np_ in enumerate(tower.above)]
            if len(tower.above) >= n:
                raise GroundingError(f"a tower of {n} has {n} levels, not {len(tower.above) + 1}")
            for obj, pos in named:
                if obj not in pool:
                    if obj == base and pos == "bottom":
                        continue
                    raise GroundingError(f"{obj} is not one of the tower's objects")
                index = {"top": 0, "bottom": n - 1, "middle": (n - 1) // 2}[pos] if not pos.startswith("up ") \
                    else n - 1 - int(pos.split()[1])
                if pos == "middle" and n % 2 == 0:
                    raise GroundingError(f"a tower of {n} has no middle level")
                if levels[index] not in (None, obj):
                    raise GroundingError(f"the {pos} of the tower cannot be both {levels[index]} and {obj}")
                if obj in levels:
                    raise GroundingError(f"{obj} cannot be at two levels of the tower")
                levels[index] = obj
            free = [i for i in pool if i not in levels]
            group = f"tower{k + 1}"
            open_levels = [j for j, v in enumerate(levels) if v is None]
            if len(free) < len(open_levels):  # pragma: no cover - the pool always covers the levels
                raise GroundingError("not enough objects for the tower")
            for j in open_levels:
                if len(free) == 1 and len(open_levels) == 1:
                    levels[j] = free[0]
                else:
                    levels[j] = {"one_of": list(free), "var": f"t{k + 1}_{j}", "distinct": group}
            if base is not None:
                levels.append(base)
            for upper, lower in zip(levels[:-1], levels[1:]):
                self._add({"relation": "on", "object": upper, "support": lower},
                          upper if isinstance(upper, str) else "")
            for upper, lower in zip(grown, [levels[0], *grown]):
                self._add({"relation": "on", "object": upper, "support": lower}, upper)
            if tower.place:
                if tower.place == "pyramid area":
                    raise GroundingError("the pyramid area is for the pyramid")
                self._check_place(tower.place)
                bottom = levels[-1]
                if base is not None:
                    raise GroundingError(f"the tower stands on {base}: it cannot also stand at the {tower.place}")
                self._add({"relation": "at", "object": bottom, "place": tower.place},
                          bottom if isinstance(bottom, str) else "")

    def _one(self, np_: NP, what: str) -> str:
        pick = self._pick(np_, "mover")
        if pick.open or len(pick.fixed) != 1:
            raise GroundingError(f"{what}: '{np_.words()}' should name one object")
        return pick.fixed[0]

    # ---- the pyramid --------------------------------------------------------------------------------------
    def _pyramid(self, step: Step) -> None:
        spec = step.pyramid
        assert spec is not None
        levels = "-".join(str(n) for n in PYRAMID.levels)
        if spec.levels and spec.levels != levels:
            raise GroundingError(f"only the {levels} pyramid can be built, not {spec.levels}")
        if spec.place and spec.place != "pyramid area":
            raise GroundingError(f"the pyramid is built in the pyramid area, not at the {spec.place}")
        n_slots = sum(PYRAMID.levels)
        if spec.np is not None:
            for item in spec.np.items:
                if item.colors or item.not_colors:
                    raise GroundingError("choosing bricks by colour is not supported for the pyramid")
                if item.concept not in (None, "brick", "thing"):
                    raise GroundingError(f"a pyramid is built from bricks, not {item.concept}s")
                if item.det == "count" and item.count != n_slots:
                    raise GroundingError(f"the {levels} pyramid takes {n_slots} bricks, not {item.count}")
        for name in pyramid_slots(self.scene):
            self._add({"relation": "at_slot", "slot": name}, "")

    # ---- other patterns ------------------------------------------------------------------------------------
    def _sort(self, step: Step) -> None:
        movers = self._pick(step.np, "mover")
        self._check_movable(movers)
        if movers.open:
            raise GroundingError("sort which objects? name them")
        if not self.res.containers():
            raise GroundingError("there is no bowl to sort into")
        self._mention(movers)
        self.antecedent = movers
        generic = _said_without_colours(step.np)
        for obj in movers.fixed:
            containers = self._pick(step.containers, "container", mover=obj) if step.containers is not None else \
                Pick(self.res.containers())
            color = color_of(self.scene.objects[obj])
            bowls = [b for b in containers.ids() if color_of(self.scene.objects[b]) == color]
            bowl_colors = {color_of(self.scene.objects[b]) for b in containers.ids()}
            if not bowls and generic and any(color_of(self.scene.objects[o]) in bowl_colors for o in movers.fixed):
                continue  # "sort the blocks": a block with no bowl of its colour stays where it is
            if not bowls:
                raise GroundingError(f"there is no bowl of {obj}'s colour ({color}) to sort it into")
            self._add({"relation": "in", "object": obj, "container": bowls[0] if len(bowls) == 1 else
                       {"one_of": bowls}}, obj)

    def _swap(self, step: Step) -> None:
        """"swap the red and blue blocks": each goes where the other is now, as perceived:
        into its bowl, onto its support or to its point on the table. One resting on the
        other trades places with it (the lower one goes on top). Refused when the two are
        not exactly two objects, share a bowl or a support (nothing would change), or carry
        a third object (where that one should go is not said). Read against the scene the
        command was first grounded in, so that every replan asks for the same swap."""
        with self._as_first_seen():  # half-way through a swap, "where the other is" has changed
            self._swap_now(step)

    def _swap_now(self, step: Step) -> None:
        picks = [self._pick(np_, "mover") for np_ in (step.np, step.other) if np_ is not None]
        ids = [i for p in picks for i in p.fixed]
        if any(p.open for p in picks) or len(set(ids)) != 2 or len(ids) != 2:
            raise GroundingError(f"swap which two objects? {self._words(step.np)}"
                                 + (f" with {self._words(step.other)}" if step.other else "")
                                 + " should name exactly two")
        movers = Pick(ids)
        self._check_movable(movers)
        self._mention(movers)
        self._set_antecedent(movers, None)
        where = {obj: self.res.placement(obj) for obj in ids}
        for obj in ids:
            above = [o for o in self.scene.objects if self.res.support(o) == obj and o not in ids]
            if above:
                raise GroundingError(f"{above[0]} stands on {obj}: say where it goes before swapping")
        a, b = ids
        if where[a] == where[b]:
            raise GroundingError(f"{a} and {b} are both {where[a][0]} {where[a][1]}: swapping them changes nothing")
        for obj, other in ((a, b), (b, a)):
            relation, value = where[other]
            if value == obj:  # the other rests on this one: this one goes on the other
                value = other
            self._add({"relation": relation, "object": obj, PLACEMENT_ROLE[relation]: value}, obj)

    def _many_towers(self, step: Step) -> None:
        self.towers_said = step.towers

    def _reverse(self, step: Step) -> None:
        """"reverse the tower": the same objects stacked the other way up, the top one at the
        bottom (where it stands is the composer's choice). The tower is the one that stood
        when the command was given, so a replan half-way asks for the same order."""
        members = set(self._pick(step.np, "mover").fixed) if step.np is not None else set()
        towers = [t for t in self._towers() if members and members <= set(t) and len(members) > 1]
        if len(towers) != 1:
            raise GroundingError(f"reverse which tower? {self._words(step.np)} should name one tower of two or "
                                 f"more objects")
        upside_down = towers[0][::-1]
        self.reversed.append(upside_down)
        self._check_movable(Pick(upside_down))
        self._mention(Pick(upside_down))
        self._set_antecedent(Pick(upside_down), None)
        for lower, upper in zip(upside_down, upside_down[1:]):
            self._add({"relation": "on", "object": upper, "support": lower}, upper)

    def _unstack(self, step: Step) -> None:
        if step.np is None:
            whole = [b for t in self._towers() for b in t]
            movers = Pick([b for t in self._towers() for b in t[1:]])
        else:
            pick = self._pick(step.np, "mover")
            movers = Pick([i for i in pick.fixed if self.res.support(i) is not None])
            whole = pick.fixed if pick.var == "tower" else movers.fixed
            if pick.open:
                raise GroundingError("unstack which objects? name them")
        if not movers.fixed:
            raise GroundingError("nothing is stacked: there is no tower to take apart")
        self._check_movable(movers)
        self._mention(movers)
        # "take the tower apart and put them in a row": them are all of its blocks
        self.antecedent = Pick(whole)
        if step.dest is None:  # off the stack, onto the table: gives way to where a later step puts it
            self._to_table(self._terms(movers), weak=True)
        else:
            self._send(movers, step.dest, step)

    def _clean(self, step: Step) -> None:
        spec = step.clean
        assert spec is not None
        if spec.table:
            raise GroundingError("I can only clean the board, not the table")
        if spec.ink_colors:
            raise GroundingError("I can only wipe all of the ink, not ink of one colour")
        boards = [o.id for o in self.res.of_concept("board")]
        if spec.surface is not None:
            for item in spec.surface.items:
                if item.concept not in (None, "board"):
                    raise GroundingError(f"I can only clean the board, not the {item.noun_text()}")
        if not boards:
            raise GroundingError("there is no board in the scene to clean")
        board = boards[0] if spec.surface is None else self._one(spec.surface, "clean")
        goal: dict[str, Any] = {"relation": "clean", "object": board}
        if spec.tool is not None:
            tool = self._pick(spec.tool, "tool")
            if tool.open or len(tool.fixed) != 1:
                raise GroundingError(f"clean with which tool? '{self._words(spec.tool)}'")
            if self.scene.objects[tool.fixed[0]].concept != "eraser":
                raise GroundingError(f"I can only wipe the board with the eraser, not with {tool.fixed[0]}")
            goal["tool"] = tool.fixed[0]
        else:
            erasers = [o.id for o in self.res.of_concept("eraser")]
            if not erasers:
                raise GroundingError("there is no eraser in the scene to clean with")
            goal["tool"] = erasers[0]
        self._add(goal, "")

    # ---- questions ---------------------------------------------------------------------------------------------
    def _answer(self, what: Item | NP) -> str:
        np_ = what if isinstance(what, NP) else NP([what])
        items = self._complete(np_.items, "mover")
        ids: list[str] = []
        for item in items:
            counted = replace(item, det="all", plural=True, order=None) if item.order is None else item
            found = [o.id for o in self.res.matches(counted)] if counted.order is None else \
                self.res.ordered(counted, self.res.matches(replace(counted, order=None)))
            ids += [i for i in found if i not in ids]
        noun = items[0].noun_text() if len(items) == 1 else "objects"
        noun = noun if noun.endswith("s") else noun + "s"
        if not ids:
            return f"there are no {noun} (a question: nothing was moved)"
        singular = noun[:-1] if len(ids) == 1 else noun
        verb = "is" if len(ids) == 1 else "are"
        return f"there {verb} {len(ids)} {singular}: {listing(ids)} (a question: nothing was moved)"

    # ---- the goals together ------------------------------------------------------------------------------
    def _check_towers_said(self, count: int, size: int) -> None:
        """"build two towers of two: green on red, and yellow on blue": the steps after it
        must build that many stacks (of that many objects) of fixed objects."""
        on = [g.data for g in self.goals if g.data["relation"] == "on"]
        if not on or any(not isinstance(g["object"], str) or not isinstance(g["support"], str) for g in on):
            raise GroundingError(f"{count} towers of which objects? say what goes on what, e.g. 'green on red'")
        above = {g["support"]: g["object"] for g in on}
        bottoms = [s for s in above if s not in above.values()]
        heights = []
        for bottom in bottoms:
            n, obj = 1, bottom
            while obj in above:
                n, obj = n + 1, above[obj]
            heights.append(n)
        if len(bottoms) != count or size and any(h != size for h in heights):
            raise GroundingError(f"{count} towers{f' of {size}' if size else ''} were asked for; what goes on what "
                                 f"builds {len(bottoms)} of {', '.join(map(str, sorted(heights)))}")

    def _check_nothing_left_alone_is_lifted(self) -> None:
        """Refuse moving an object from under one that is to stay where it is ("put the
        blue block on the red block without moving anything else", blue at the bottom of
        the tower): it cannot come out without that one being moved first."""
        moved = {g.mover for g in self.goals if g.mover}
        for stack in self._towers():
            for k, obj in enumerate(stack):
                above = [o for o in stack[k + 1:] if o in self.excluded and o not in moved]
                if obj in moved and above:
                    raise GroundingError(f"{obj} is under {above[0]}, which is to stay where it is: it cannot be "
                                         f"taken out without moving {above[0]}")

    def _finish(self) -> dict[str, Any]:
        """The goals as a task: one goal per object, open objects never an object that has
        a goal of its own, vars used once and groups of one dropped."""
        if self.towers_said is not None:
            self._check_towers_said(*self.towers_said)
        if not self.goals:
            if self.antecedent is not None:  # "pick up the red block" and nothing after
                raise Incomplete("where should it go? say where to put it, e.g. 'in the bowl' (holding an object "
                                 "is not a goal)")
            if self.skipped:
                raise GroundingError(f"nothing to do: '{self.skipped[0]}' does not hold")
            raise GroundingError("nothing to do: the command asks for no change")
        self._check_nothing_left_alone_is_lifted()
        for k, pair in enumerate(dict.fromkeys(self.other_of_two)):
            # "one of the red blocks in the bowl and the blue one on the other": one group
            for g in self.goals:
                for role, term in g.data.items():
                    if isinstance(term, dict) and frozenset(term.get("one_of", ())) == pair:
                        g.data[role] = dict(term, distinct=f"pair{k + 1}")
        relations = {g.data["relation"] for g in self.goals}
        families = {"at_slot": "the pyramid", "clean": "cleaning the board"}
        kinds = {families.get(r, "placing objects") for r in relations}
        if len(kinds) > 1:
            raise GroundingError("one task per command, please (found " + " and ".join(sorted(kinds)) + ")")
        unique: list[_Goal] = []
        for goal in self.goals:
            if any(g.data == goal.data and not _has_group(goal.data) for g in unique):
                continue
            unique.append(goal)
        later = {g.mover for g in unique if g.mover and not g.weak} | _surely_moved(unique)
        unique = [g for g in unique if not (g.weak and g.mover in later)]
        by_mover: dict[str, _Goal] = {}
        for goal in unique:
            if goal.mover:
                if goal.mover in by_mover:
                    first = by_mover[goal.mover].data
                    raise GroundingError(f"{goal.mover} cannot both {_say(first)} and {_say(goal.data)}: one command "
                                         f"sends an object to one place (give them as two commands)")
                by_mover[goal.mover] = goal
        at_point: dict[str, str] = {}
        for goal in unique:  # two objects never stand at one fixed point
            place = goal.data.get("place")
            if goal.data["relation"] == "at" and goal.mover and not (isinstance(place, dict) and "one_of" in place):
                key = json.dumps(place, sort_keys=True)
                if key in at_point:
                    raise GroundingError(f"{at_point[key]} and {goal.mover} cannot both stand at {_term(place)}: one "
                                         f"place holds one object")
                at_point[key] = goal.mover
        fixed_movers = set(by_mover)
        fixed_places = [g.data["place"] for g in unique if g.data["relation"] == "at" and
                        isinstance(g.data.get("place"), str)]
        goals = []
        for goal in unique:
            data = dict(goal.data)
            obj = data.get("object")
            if isinstance(obj, dict) and not obj.get("var"):  # a var's candidates stay as its tower set them
                data["object"] = _narrow(obj, fixed_movers, "object")
            place = data.get("place")
            if isinstance(place, dict) and "one_of" in place:
                data["place"] = _narrow(place, set(fixed_places), "place")
            goals.append(data)
        return {"goals": _tidy(goals)}

    def _words(self, np_: NP | None) -> str:
        return f"'{np_.words()}'" if np_ is not None and np_.words() else "it"


def _several_open(terms: list[tuple[Any, str]]) -> bool:
    """Two or more terms, all the same open choice ("two blocks")."""
    return len(terms) > 1 and all(isinstance(t, dict) and t.get("one_of") == terms[0][0].get("one_of")
                                  for t, _ in terms)


def _levels_upwards(steps: list[Step]) -> list[Step]:
    """"build a tower with red at the bottom, then green, then blue": the verbless steps
    without a destination right after a tower whose bottom is named are its next levels
    up, in order (they are not steps of their own)."""
    out: list[Step] = []
    for step in steps:
        prev = out[-1] if out else None
        tower = prev.tower if prev is not None and prev.kind == "tower" else None
        top = step.dest is not None and step.dest.kind == "position" and step.dest.position == "top"
        if tower is not None and step.kind == "elided" and (step.dest is None or top and tower.above) \
                and step.np is not None and not step.excepts \
                and (tower.above or any(pos == "bottom" for _, pos in tower.positions)):
            tower.above.append(step.np)  # "..., and the red one on top": the last of them
            continue
        out.append(step)
    return out


def _surely_moved(goals: list[_Goal]) -> set[str]:
    """Objects that some open goal moves whichever way its choices fall: a group of
    distinct choices with as many goals as options ("stack them on the yellow block" with
    them two blocks) moves every option."""
    groups: dict[str, list[frozenset]] = {}
    for g in goals:
        term = g.data.get("object")
        if not g.weak and isinstance(term, dict) and term.get("distinct") and "one_of" in term:
            groups.setdefault(term["distinct"], []).append(frozenset(term["one_of"]))
    moved: set[str] = set()
    for options in groups.values():
        union = frozenset().union(*options)
        if all(o == union for o in options) and len(options) == len(union):
            moved |= {o for o in union if isinstance(o, str)}
    return moved


def _has_group(data: dict[str, Any]) -> bool:
    return any(isinstance(v, dict) and v.get("distinct") for v in data.values())


def _narrow(term: dict[str, Any], taken: set, what: str) -> Any:
    """An open term without the values other goals hold fixed."""
    options = [v for v in term["one_of"] if not (isinstance(v, str) and v in taken)]
    if not options:
        raise GroundingError(f"no {what} is left to choose: every candidate is taken by another goal")
    out = dict(term, one_of=options)
    return out


def _say(goal: dict[str, Any]) -> str:
    relation = goal["relation"]
    if relation == "in":
        return f"go in {_term(goal['container'])}"
    if relation == "on":
        return f"go on {_term(goal['support'])}"
    return f"go to {_term(goal['place'])}"


def _term(term: Any) -> str:
    if isinstance(term, dict) and "one_of" in term:
        return "one of " + ", ".join(_term(v) for v in term["one_of"])
    if isinstance(term, dict):
        return f"{term.get('direction')} of {term.get('of')}" if "of" in term else f"{term.get('along')} " \
            f"{term.get('index', 0) + 1}/{term.get('count')}"
    if isinstance(term, list):
        return f"({term[0]:.3f}, {term[1]:.3f})"
    return str(term)


def _tidy(goals: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """Vars used once dropped, groups with one member dropped, one-candidate terms made
    constants (when nothing else refers to them)."""
    uses: dict[str, int] = {}
    members: dict[str, set[str]] = {}
    for gi, goal in enumerate(goals):
        for role, term in goal.items():
            if isinstance(term, dict) and "one_of" in term:
                if term.get("var"):
                    uses[term["var"]] = uses.get(term["var"], 0) + 1
                if term.get("distinct"):
                    members.setdefault(term["distinct"], set()).add(term.get("var") or f"{gi}.{role}")
    out = []
    for goal in goals:
        tidy = {}
        for role, term in goal.items():
            if isinstance(term, dict) and "one_of" in term:
                term = dict(term)
                if term.get("var") and uses.get(term["var"], 0) < 2:
                    del term["var"]
                if term.get("distinct") and len(members.get(term["distinct"], ())) < 2:
                    del term["distinct"]
                if len(term["one_of"]) == 1 and not term.get("var") and not term.get("distinct"):
                    term = term["one_of"][0]
            tidy[role] = term
        out.append(tidy)
    return out


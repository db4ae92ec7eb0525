"""Object phrases: what a noun phrase means (`NP`, built by `reader.Reader` from the
parse) and which objects of a scene it picks (`Resolver`).

A phrase is a list of items ("the red block and the blue one"), less an exclusion
("every block except the green one"). An item has a determiner, a head noun (or "one", or
a noun left out: "the red and blue blocks"), colours, and restrictions: filters ("in the
red bowl", "to the left of the bowl", "that has the green block", "the empty bowl"),
a superlative or ordinal ("the block closest to the bowl", "the second block from the
left"), a colour relation to the object being moved ("the bowl of the same colour").

What an item picks (`Pick`):
- a definite singular ("the red block") must match exactly one object: none is "there is
  no ...", several is ambiguous — never a guess;
- a definite plural, "all", "every", "each" and a bare plural pick every match;
  "both" needs exactly two;
- "a", "any", "one" and counts ("two blocks") leave the choice open (`Pick.open`): the
  goal holds a `one_of` term and selection chooses by cost. A count equal to the number
  of matches is all of them;
- "it" / "them" are the last object phrase (the objects of the latest step, or of the
  previous command in a session); "the rest", "the others", "the remaining blocks" are
  the matches not named elsewhere in the command.

Distances (m) are in the robot base frame's xy plane; left = +y, top (far) = +x.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Any, Callable, Iterable, Sequence

import numpy as np

from bt_arbrain.catalog import BOWL
from bt_arbrain.goal_language import PLACE_NAMES
from bt_arbrain.places import WORKSPACE
from bt_arbrain.types import UNKNOWN_COLOR, ObjectDescriptor, SceneState

from . import lexicon as lx
from .base import GroundingError

#: Two objects this close (m) along what a superlative or ordinal orders by are a tie: the
#: phrase is ambiguous rather than decided by a millimetre.
TIE = 0.01
#: "next to", "near": an edge-to-edge gap of at most this much (m).
NEAR_GAP = 0.08
#: A directional filter ("the block left of the bowl") needs this much offset (m).
SIDE_MARGIN = 0.01
#: A place filter ("the block in the top left corner", "in the middle") holds within this (m).
PLACE_RADIUS = 0.10
#: The concepts that hold objects (containers) and that objects can stand on.
CONTAINERS = ("bowl",)
#: Superlative kinds -> (axis, sign) for the directional ones.
_AXES = {"left": (1, 1.0), "right": (1, -1.0), "top": (0, 1.0), "bottom": (0, -1.0)}


# ---- what a phrase says --------------------------------------------------------------------------
@dataclass
class Ref:
    """What a superlative or a place filter measures from: an object phrase ("the bowl"), a
    named place, the robot ("you"), the hand, or something the grounder cannot locate."""

    kind: str  # "np" | "place" | "robot" | "hand" | "me" | "table"
    np: "NP | None" = None
    place: str = ""


@dataclass
class Filter:
    """A restriction on an item. kind: "in" / "on" / "under" / "has_in" / "has_on" (with
    an object phrase), "left" / "right" / "above" / "below" / "next" / "between" (beside
    the phrase's objects), "table", "place" (a named place), "color", "empty", "stacked";
    negated by "not" / "without"."""

    kind: str
    np: "NP | None" = None
    place: str = ""
    value: str = ""
    negated: bool = False

    def describe(self) -> str:
        """"in 'the red bowl'", "not stacked", "left of 'the bowl'"."""
        words = {"in": "in", "on": "on", "under": "under", "has_in": "holding", "has_on": "under", "left": "left of",
                 "right": "right of", "above": "behind", "below": "in front of", "next": "next to",
                 "between": "between"}
        if self.kind in words:
            text = f"{words[self.kind]} '{self.np.words() if self.np else ''}'"
        elif self.kind == "place":
            text = f"at the {self.place}"
        elif self.kind == "table":
            text = "on the table"
        else:
            text = self.value or self.kind
        return ("not " if self.negated else "") + text


@dataclass
class Order:
    """A superlative or ordinal: rank (1 = the most) by `kind` ("near" / "far" from
    `ref`, "left" / "right" / "top" / "bottom" on the table, "high" / "low"); `last`
    counts from the other end."""

    kind: str
    rank: int = 1
    ref: Ref | None = None
    last: bool = False


@dataclass
class Item:
    """One item of a phrase (see the module docstring). kind: "noun" (a head noun or
    "one"), "elided" (no head: "the red" in "the red and blue blocks"), "pronoun",
    "everything", "rest", "tower", "part" ("one of them")."""

    kind: str = "noun"
    det: str = ""  # "the" | "a" | "all" | "both" | "count" | "only" | "vague" | ""
    count: int | None = None
    definite: bool = False  # "the two blocks": the count must be all of them
    concept: str | None = None  # None: "one" / no head: taken from the context
    plural: bool = False
    colors: tuple[str, ...] = ()
    not_colors: tuple[str, ...] = ()
    filters: list[Filter] = field(default_factory=list)
    order: Order | None = None
    other: bool = False  # "other", "remaining", "the rest"
    different: bool = False  # "another", "a different"
    own: bool = False  # "a bowl of its own": one per object
    each: bool = False  # "each" / "every" before a singular noun
    same: bool = False  # "the same bowl"
    color_rel: str = ""  # "same" | "different": relative to the object being moved
    color_as: "NP | None" = None  # "of the same colour as the red block"
    size: bool = False  # "the largest block": refused
    pronoun: str = ""  # "it" | "them"
    of: "NP | None" = None  # "the rest of the blocks"
    words: str = ""  # the item as written, for messages

    def noun_text(self) -> str:
        noun = {None: "object", "thing": "object"}.get(self.concept, self.concept or "object")
        return " ".join((*self.colors, noun + ("s" if self.plural else "")))


@dataclass
class NP:
    """An object phrase: items, less an exclusion."""

    items: list[Item]
    excluded: "NP | None" = None
    either: bool = False  # "the red or the green block": one of the items' objects

    @property
    def plural(self) -> bool:
        if self.either:
            return False
        return len(self.items) > 1 or any(i.plural or (i.count or 0) > 1 or i.det in ("all", "both")
                                          for i in self.items)

    def words(self) -> str:
        return (" or " if self.either else " and ").join(i.words for i in self.items if i.words)


# ---- what a phrase picks ----------------------------------------------------------------------------
@dataclass
class Pick:
    """The objects a phrase picks: `fixed` ids (definite), and open choices, each
    `(candidates, n)`: n objects among the candidates, for selection to choose.
    `var` names an open single choice a later "it" refers to."""

    fixed: list[str] = field(default_factory=list)
    open: list[tuple[list[str], int]] = field(default_factory=list)
    var: str = ""

    @property
    def count(self) -> int:
        return len(self.fixed) + sum(n for _, n in self.open)

    def ids(self) -> list[str]:
        """Every object the pick may take (fixed and candidates)."""
        out = list(self.fixed)
        for candidates, _ in self.open:
            out += [c for c in candidates if c not in out]
        return out


def color_of(obj: ObjectDescriptor) -> str:
    """An object's colour: attrs["color"], else the colour its id starts with ("red_block"),
    else its concept's known colour (lexicon.CONCEPT_COLORS: the pick-place bowl is white)."""
    color = obj.attrs.get("color")
    if color:
        return lx.COLOR_SYNONYMS.get(str(color), str(color))
    head = obj.id.split("_", 1)[0]
    if head in lx.COLORS:
        return head
    return lx.CONCEPT_COLORS.get(obj.concept, "")


def listing(ids: Sequence[str], conjunction: str = "and") -> str:
    """"a", "a and b", "a, b and c" (or "a, b or c")."""
    ids = list(ids)
    return ids[0] if len(ids) == 1 else ", ".join(ids[:-1]) + f" {conjunction} " + ids[-1]


def half_extent(obj: ObjectDescriptor) -> float:
    """Half the object's largest horizontal size (m): a bowl's outer radius, a block's half side."""
    return float(np.max(np.abs(obj.pose[:2, :3]) @ (np.asarray(obj.extent) / 2.0)))


class Resolver:
    """Picks objects for phrases in one scene. `antecedent`: what "it" / "them" refer to
    when the command itself names nothing before them (a session's previous command);
    `hand`: where "closest" is measured from by default (xy, m)."""

    def __init__(self, scene: SceneState, antecedent: Sequence[str] = (), antecedent_noun: str | None = None) -> None:
        self.scene = scene
        self.antecedent = list(antecedent)
        self.antecedent_noun = antecedent_noun
        self.hand = (np.asarray(scene.robot.ee_pose)[:2, 3] if scene.robot is not None else np.zeros(2))
        self.named = WORKSPACE.named()
        #: How a phrase inside a phrase is resolved ("the bowl" in "the block left of the
        #: bowl"): by default here; the interpreter sets its own, which knows "it" and towers.
        self.nested: Callable[[NP], Pick] = self.resolve

    # ---- candidates ---------------------------------------------------------------------------
    def of_concept(self, concept: str | None) -> list[ObjectDescriptor]:
        """Objects of a concept ("thing": every object that can be carried), sorted by id."""
        objs = sorted(self.scene.objects.values(), key=lambda o: o.id)
        if concept in (None, "thing"):
            return [o for o in objs if o.concept not in lx.NOT_THINGS]
        return [o for o in objs if o.concept == concept]

    def concepts(self) -> set[str]:
        return {o.concept for o in self.scene.objects.values()}

    def matches(self, item: Item, mover: str | None = None, mentioned: Iterable[str] = ()) -> list[ObjectDescriptor]:
        """The objects an item describes, before its determiner decides how many it takes:
        concept, colours, filters, "other" (not `mentioned`), colour relation to `mover`."""
        if item.size:
            raise GroundingError("I cannot tell objects apart by size: the blocks are all the same size")
        out = self.of_concept(item.concept)
        if item.colors:
            seen = [o for o in out if color_of(o) in _colors_meant(item.colors)]
            unseen = [o for o in out if color_of(o) == UNKNOWN_COLOR]
            # "gray is on blue" with the gray block hidden under another: the one block whose
            # colour was not seen is it, when no object of that colour is seen anywhere
            out = seen if seen or len(unseen) != 1 or self._seen_in_any(item.colors) else unseen
        if item.not_colors:
            out = [o for o in out if color_of(o) not in _colors_meant(item.not_colors)]
        for f in item.filters:
            out = [o for o in out if self.holds(f, o) != f.negated]
        if item.other or item.different:
            taken = set(mentioned) | ({mover} if mover else set())
            out = [o for o in out if o.id not in taken]
        if item.color_rel:
            if item.color_as is not None and mover is not None and _names(item.color_as, self.scene.objects[mover]):
                reference = color_of(self.scene.objects[mover])  # "differs from the block's": the block being moved
            elif item.color_as is not None:
                reference = color_of(self.scene.objects[self.one(item.color_as, "colour reference")])
            elif mover is not None:
                reference = color_of(self.scene.objects[mover])
            else:
                raise GroundingError("of the same colour as what? name the object")
            out = [o for o in out if (color_of(o) == reference) == (item.color_rel == "same")]
        return out

    def _seen_in_any(self, colors: tuple[str, ...]) -> bool:
        """Whether some object of the scene, of any concept, has one of these colours."""
        meant = _colors_meant(colors)
        return any(color_of(o) in meant for o in self.scene.objects.values())

    # ---- the determiner --------------------------------------------------------------------------
    def pick(self, item: Item, mover: str | None = None, mentioned: Iterable[str] = ()) -> Pick:
        """What one item picks (see the module docstring)."""
        mentioned = list(mentioned)
        found = self.matches(item, mover, mentioned)
        if item.order is not None:
            return Pick(self.ordered(item, found))
        what = item.noun_text()
        if not found:
            raise GroundingError(self._none_message(item, mover))
        ids = [o.id for o in found]
        det = item.det
        if item.same:  # "the same bowl": one choice shared by every object (a var)
            return Pick(open=[(ids, 1)]) if len(ids) > 1 else Pick(ids)
        if det == "a" and item.plural or det == "vague":
            raise GroundingError(f"how many {_plural(what)}? say a number, or all")
        if det == "both":
            if len(ids) != 2:
                raise GroundingError(f"'both {_plural(what)}' needs two, the scene has {len(ids)}: {listing(ids)}")
            return Pick(ids)
        if det == "count":
            n = int(item.count or 0)
            if n < 1:
                raise GroundingError(f"asked for {n} {_plural(what)}")
            if n > len(ids):
                raise GroundingError(f"asked for {n} {_plural(what)}, the scene has {len(ids)}")
            if n == len(ids):
                return Pick(ids)
            if item.definite:
                raise GroundingError(f"'the {n} {_plural(what)}' is ambiguous: the scene has {len(ids)}: "
                                     f"{listing(ids)}")
            return Pick(open=[(ids, n)])
        if det == "a" or (det == "" and item.kind == "noun" and not item.plural and item.different):
            return Pick(open=[(ids, 1)]) if len(ids) > 1 else Pick(ids)
        if det == "all" or item.plural:
            return Pick(ids)
        # definite singular ("the", "only", a bare noun): exactly one
        if len(ids) > 1:
            raise GroundingError(f"'{item.words or 'the ' + what}' is ambiguous: it could be {listing(ids, 'or')}")
        return Pick(ids)

    def _none_message(self, item: Item, mover: str | None) -> str:
        what = item.noun_text()
        if item.color_rel == "same" and mover:
            return f"there is no {item.concept or 'object'} of {mover}'s colour ({color_of(self.scene.objects[mover])})"
        if item.color_rel == "different" and mover:
            return f"there is no {item.concept or 'object'} of another colour than {mover}"
        if item.filters:
            return f"no {_singular_text(item)} is {' and '.join(f.describe() for f in item.filters)}"
        if item.other or item.different:
            return f"no other {_singular_text(item)} is left for '{item.words or what}'"
        return f"there is no {_singular_text(item)} in the scene"

    def one(self, np_: NP, what: str, mover: str | None = None) -> str:
        """The single object a phrase names (a definite reference: "the red bowl")."""
        pick = self.nested(np_)
        if pick.open or len(pick.fixed) != 1:
            raise GroundingError(f"{what}: '{np_.words()}' should name one object, it names "
                                 f"{'a choice' if pick.open else len(pick.fixed)}")
        return pick.fixed[0]

    def resolve(self, np_: NP, mover: str | None = None, mentioned: Iterable[str] = (),
                excluded: Iterable[str] = ()) -> Pick:
        """What a whole phrase picks: its items' picks together, less its exclusion and
        `excluded` (objects the command says to leave alone)."""
        mentioned = list(mentioned)
        out = Pick()
        for item in np_.items:
            part = self.pick(item, mover, mentioned)
            out.fixed += [i for i in part.fixed if i not in out.fixed]
            out.open += part.open
            out.var = out.var or part.var
        drop = set(excluded)
        if np_.excluded is not None:
            for item in np_.excluded.items:
                default = np_.items[-1]
                if item.concept is None and item.kind in ("noun", "elided"):
                    item = replace(item, concept=default.concept)
                ex = self.pick(replace(item, det=item.det if item.det not in ("", "the") else "all"), mover,
                               mentioned)
                drop |= set(ex.ids())
        if drop:
            out = Pick([i for i in out.fixed if i not in drop],
                       [([c for c in cands if c not in drop], n) for cands, n in out.open], out.var)
            for cands, n in out.open:
                if len(cands) < n:
                    raise GroundingError(f"after the exclusion only {len(cands)} candidates are left for {n}")
            if not out.fixed and not out.open:
                raise GroundingError("nothing is left to move after the exclusion")
        return out

    # ---- superlatives and ordinals ---------------------------------------------------------------
    def ordered(self, item: Item, found: list[ObjectDescriptor]) -> list[str]:
        """The objects a superlative or ordinal picks (the top `count` when counted), or a
        refusal for a tie or an order it cannot tell. Objects level (within TIE) along the
        order are a tie, except a stack's blocks for "top" / "bottom": level along the
        table, they are told apart by height."""
        order = item.order
        assert order is not None
        n = int(item.count) if item.det == "count" and item.count else 1
        if not found:
            raise GroundingError(f"there is no {_singular_text(item)} in the scene")
        if order.kind == "middle":
            return self._middle(item, found)
        groups = self._ranked_groups(order, found)
        if order.last:
            groups = [g[::-1] for g in groups[::-1]]
        ranked = [obj for g in groups for obj in g]
        start = order.rank - 1
        if start + n > len(ranked):
            raise GroundingError(f"the scene has only {len(ranked)} {_plural(item.noun_text())} to count in")
        chosen = ranked[start:start + n]
        k = 0
        for g in groups:  # a level group must be wholly inside or outside the choice
            inside = [o for o in g if o in chosen]
            if inside and len(inside) < len(g) and not self._stack(g):
                others = [o for o in g if o not in chosen]
                raise GroundingError(f"'{item.words}' is ambiguous: {inside[0]} and {others[0]} are level")
            k += len(g)
        if order.kind in ("top", "bottom") and any(self._stacked(self.scene.objects[i]) for i in ranked):
            by_height = self._keys(Order("high" if order.kind == "top" else "low"), found)
            tallest = [i for _, i in sorted(zip(by_height, [o.id for o in found]))[start:start + n]]
            if set(tallest) != set(chosen):  # the farthest is not the highest
                far, high = ("farthest", "highest") if order.kind == "top" else ("nearest", "lowest")
                raise GroundingError(f"'{item.words}' is ambiguous: the {far} {chosen[0]} or the {high} "
                                     f"{tallest[0]}? say '{far}' or '{high}'")
        return chosen

    def _middle(self, item: Item, found: list[ObjectDescriptor]) -> list[str]:
        """"the middle block of the tower": of objects one above the other, an odd number of
        them, the one halfway up."""
        ids = [o.id for o in found]
        if len(ids) >= 2 and not self._stack(ids):
            # "move the middle block onto the yellow block" with one tower standing: its middle
            stacks = [t for t in self.towers() if len(t) >= 3 and set(t) <= set(ids)]
            if len(stacks) == 1:
                ids = stacks[0]
        if len(ids) < 2 or not self._stack(ids):
            raise GroundingError(f"'{item.words}': the middle of what? say e.g. 'the middle block of the tower'")
        if len(ids) % 2 == 0:
            raise GroundingError(f"'{item.words}': a tower of {len(ids)} has no middle block")
        return [sorted(ids, key=lambda i: self.scene.objects[i].position[2])[len(ids) // 2]]

    def _ranked_groups(self, order: Order, found: list[ObjectDescriptor]) -> list[list[str]]:
        """The objects in order, objects level within TIE grouped together; for "top" /
        "bottom" a group that is one stack is ordered by height (top first for "top")."""
        if order.kind in ("near", "far") and order.ref is not None and order.ref.kind == "np" \
                and order.ref.np is not None:
            # "the block closest to the yellow block" is another block: the yellow one is
            # at distance 0 from itself
            ref_id = self.one(order.ref.np, "closest to what")
            found = [o for o in found if o.id != ref_id]
        keys = self._keys(order, found)
        ranked = sorted(zip(keys, [o.id for o in found]))
        groups: list[list[str]] = []
        last = None
        for key, obj in ranked:
            if last is not None and key - last < TIE:
                groups[-1].append(obj)
            else:
                groups.append([obj])
            last = key
        if order.kind in ("top", "bottom"):
            up = order.kind == "top"
            groups = [sorted(g, key=lambda i: -self.scene.objects[i].position[2] if up else
                             self.scene.objects[i].position[2]) if self._stack(g) else g for g in groups]
        return groups

    def _stack(self, ids: list[str]) -> bool:
        """Objects standing one above the other (xy within 2 cm of each other)."""
        if len(ids) < 2:
            return True
        xy = [self.scene.objects[i].position[:2] for i in ids]
        return all(math.dist(a, b) < 0.02 for a in xy for b in xy)

    def _keys(self, order: Order, found: list[ObjectDescriptor]) -> list[float]:
        """Sort keys, smallest first = ranked first."""
        if order.kind in _AXES:
            axis, sign = _AXES[order.kind]
            return [-sign * float(o.position[axis]) for o in found]
        if order.kind in ("high", "low"):
            sign = 1.0 if order.kind == "high" else -1.0
            return [-sign * float(o.position[2]) for o in found]
        origin = self.origin(order.ref, exclude={o.id for o in found})
        sign = 1.0 if order.kind == "near" else -1.0
        return [sign * math.dist(o.position[:2], origin) for o in found]

    def origin(self, ref: Ref | None, exclude: set[str] = frozenset()) -> tuple[float, float]:
        """Where a distance is measured from (xy, m): the hand by default."""
        if ref is None or ref.kind == "hand":
            return float(self.hand[0]), float(self.hand[1])
        if ref.kind == "robot":
            return 0.0, 0.0
        if ref.kind == "place":
            return self.place_point(ref.place)
        if ref.kind == "np" and ref.np is not None:
            obj = self.one(ref.np, "closest to what")
            return float(self.scene.objects[obj].position[0]), float(self.scene.objects[obj].position[1])
        if ref.kind == "me":
            raise GroundingError("I cannot see where you are: say closest to the robot, to a place or to an object")
        raise GroundingError("closest to the table means nothing here: say closest to a place or to an object")

    def place_point(self, place: str) -> tuple[float, float]:
        if place not in self.named:
            raise GroundingError(f"{place}: not a point to measure from")
        return self.named[place]

    # ---- filters ----------------------------------------------------------------------------------
    def holds(self, f: Filter, obj: ObjectDescriptor) -> bool:
        """Whether a filter holds of an object now (before negation)."""
        if f.kind == "color":  # a colour, or a family of them ("that are warm")
            return color_of(obj) in _colors_meant((f.value,))
        if f.kind == "empty":
            return obj.concept in CONTAINERS and not self.contents(obj.id)
        if f.kind == "stacked":
            return self.support(obj.id) is not None
        if f.kind == "table":
            return self.support(obj.id) is None and self.container(obj.id) is None
        if f.kind == "place":
            return self._at_place(obj, f.place)
        refs = self._refs(f)
        if f.kind == "in":
            return obj.id in refs if "__tower__" in refs else self.container(obj.id) in refs
        if f.kind == "from":  # "the block from the green bowl": in it or on it now
            return self.container(obj.id) in refs or self.support(obj.id) in refs
        if f.kind == "on":
            if refs == {"__tower_top__"}:
                return any(t[-1] == obj.id for t in self.towers())
            return self.support(obj.id) in refs
        if f.kind == "under":
            return any(self.support(r) == obj.id for r in refs)
        if f.kind == "has_in":
            return bool(set(self.contents(obj.id)) & refs)
        if f.kind == "has_on":
            return any(self.support(r) == obj.id for r in refs)
        if f.kind == "between":
            return self._between(obj, refs)
        if f.kind == "part_of":  # "the top block of the tower": one of the tower's objects
            return obj.id in refs
        return any(self._beside(obj, self.scene.objects[r], f.kind) for r in refs if r != obj.id)

    def _refs(self, f: Filter) -> set[str]:
        assert f.np is not None
        pick = self.nested(f.np)
        if pick.var == "tower" and f.kind == "on":  # "the block on top of the tower": its top block
            return {"__tower_top__"}
        if pick.var == "tower" and f.kind == "in":  # "the blocks in the tower": its members
            return {"__tower__", *pick.ids()}
        return set(pick.ids())

    def _beside(self, obj: ObjectDescriptor, ref: ObjectDescriptor, kind: str) -> bool:
        d = obj.position[:2] - ref.position[:2]
        if kind == "next":
            return float(np.linalg.norm(d)) - half_extent(obj) - half_extent(ref) <= NEAR_GAP
        axis, sign = {"left": (1, 1.0), "right": (1, -1.0), "above": (0, 1.0), "below": (0, -1.0)}[kind]
        return sign * float(d[axis]) > SIDE_MARGIN

    def _between(self, obj: ObjectDescriptor, refs: set[str]) -> bool:
        if len(refs) != 2:
            raise GroundingError(f"between needs two objects, got {len(refs)}")
        a, b = (self.scene.objects[r].position[:2] for r in sorted(refs))
        ab = b - a
        t = float(np.dot(obj.position[:2] - a, ab) / max(float(np.dot(ab, ab)), 1e-9))
        off = float(np.linalg.norm(a + t * ab - obj.position[:2]))
        return 0.0 < t < 1.0 and off <= NEAR_GAP

    def _at_place(self, obj: ObjectDescriptor, place: str) -> bool:
        """A named place as a filter: a corner or the middle within PLACE_RADIUS, a side as
        the half of the table on that side of the middle."""
        x, y = float(obj.position[0]), float(obj.position[1])
        mx, my = self.named["middle"]
        if place.endswith("side"):
            return {"left side": y > my + SIDE_MARGIN, "right side": y < my - SIDE_MARGIN,
                    "top side": x > mx + SIDE_MARGIN, "bottom side": x < mx - SIDE_MARGIN}[place]
        if place == "pyramid area":
            area = self.scene.regions.get("pyramid_area")
            if area is None:
                raise GroundingError("there is no pyramid area in the scene")
            return math.dist((x, y), np.asarray(area["pose"])[:2, 3]) <= PLACE_RADIUS
        px, py = self.named[place]
        return math.hypot(x - px, y - py) <= PLACE_RADIUS

    # ---- relations now -------------------------------------------------------------------------------
    def support(self, obj_id: str) -> str | None:
        """What the object rests on (another object), from the perceived relations."""
        below = [r.object for r in self.scene.relations if r.kind == "on" and r.subject == obj_id]
        if below:
            return below[0]
        support = self.scene.objects[obj_id].attrs.get("support")
        return str(support) if support in self.scene.objects and support not in self.containers() else None

    def container(self, obj_id: str) -> str | None:
        """The bowl the object is in: a perceived "in" relation, else its centre inside a
        bowl's region (below the rim)."""
        inside = [r.object for r in self.scene.relations if r.kind == "in" and r.subject == obj_id]
        if inside:
            return inside[0]
        obj = self.scene.objects[obj_id]
        if obj.concept in CONTAINERS:
            return None
        for bowl in self.containers():
            region = self.scene.regions.get(bowl)
            if region and "radius" in region:
                c = np.asarray(region["center"], dtype=float)
                if math.dist(obj.position[:2], c[:2]) < float(region["radius"]) and obj.position[2] < c[2]:
                    return bowl
        return None

    def placement(self, obj_id: str) -> tuple[str, Any]:
        """Where an object is now: ("in", bowl), ("on", support) or ("at", [x, y]) (m, base
        frame, to the millimetre): what "swap" and "where the red block was" send another
        object to."""
        bowl = self.container(obj_id)
        if bowl is not None:
            return ("in", bowl)
        support = self.support(obj_id)
        if support is not None:
            return ("on", support)
        x, y = self.scene.objects[obj_id].position[:2]
        return ("at", [round(float(x), 3), round(float(y), 3)])

    def contents(self, bowl: str) -> list[str]:
        return [o for o in sorted(self.scene.objects) if o != bowl and self.container(o) == bowl]

    def containers(self) -> list[str]:
        return [o.id for o in self.of_concept("bowl")]

    def towers(self) -> list[list[str]]:
        """Stacks in the scene, each bottom first."""
        out = []
        for obj in sorted(self.scene.objects):
            if self.support(obj) is None and any(self.support(o) == obj for o in self.scene.objects):
                tower = [obj]
                while True:
                    above = [o for o in sorted(self.scene.objects) if self.support(o) == tower[-1]]
                    if not above:
                        break
                    tower.append(above[0])
                out.append(tower)
        return out

    def _stacked(self, obj: ObjectDescriptor) -> bool:
        return self.support(obj.id) is not None

    # ---- places ------------------------------------------------------------------------------------------
    def free_places(self, names: Iterable[str] = PLACE_NAMES, size: float = 0.02) -> list[str]:
        """Named places an object of half size `size` (m) can stand on: not under a bowl's
        rim, on the board or in the pyramid area (other objects there are moved out of the
        way by composition)."""
        out = []
        for name in names:
            if self.covered_by(name, size) is None:
                out.append(name)
        return out

    def covered_by(self, name: str, size: float = 0.02) -> str | None:
        """The fixture (a bowl, the board, the pyramid area) that covers a named place, else None."""
        xy = np.asarray(self.named[name])
        for obj in self.scene.objects.values():
            if obj.concept == "bowl":
                reach = half_extent(obj) + size + 0.01
                if float(np.linalg.norm(obj.position[:2] - xy)) < reach:
                    return obj.id
        for name_, region in self.scene.regions.items():
            if "size" in region and "pose" in region:
                T = np.asarray(region["pose"], dtype=float)
                local = T[:2, :2].T @ (xy - T[:2, 3])
                half = np.asarray(region["size"][:2], dtype=float) / 2.0 + size
                if np.all(np.abs(local) < half):
                    return name_
        return None


def _names(np_: NP, obj: ObjectDescriptor) -> bool:
    """Whether a phrase inside a description of a moved object ("whose colour differs from
    the block's") is that object: a plain "the <its noun>"."""
    return (len(np_.items) == 1 and np_.items[0].kind == "noun" and np_.items[0].det in ("", "the")
            and not np_.items[0].colors and not np_.items[0].filters and np_.items[0].concept == obj.concept)


def _colors_meant(said: tuple[str, ...]) -> set[str]:
    """The colours that colour words said stand for (a family such as "warm": each of its)."""
    return {c for word in said for c in lx.COLOR_GROUPS.get(word, (word,))}


def _plural(text: str) -> str:
    return text if text.endswith("s") else text + "s"


def _singular_text(item: Item) -> str:
    noun = {None: "object", "thing": "object"}.get(item.concept, item.concept or "object")
    return " ".join((*item.colors, noun))


__all__ = ["BOWL", "CONTAINERS", "Filter", "Item", "NP", "Order", "Pick", "Ref", "Resolver", "color_of", "listing"]

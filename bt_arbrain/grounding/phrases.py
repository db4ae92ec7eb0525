"""Object phrases of the command language: parse them into selectors, resolve against a scene.

A phrase is a conjunction of noun groups ("the red and blue blocks", "two cubes and the
yellow one"); each group has an optional quantity (the / a / all / every / both / a number),
colours and a noun (or the pronoun "one"). Groups without a noun take the noun of the
group to their right, then the phrase's default (for exclusions: the included noun).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from bt_arbrain.types import ObjectDescriptor, SceneState

from . import lexicon as lx
from .base import GroundingError


@dataclass(frozen=True)
class Selector:
    """One noun group. quantity: "the" (definite), "some" (one, any), "all", or a count;
    exact: a required number of matches ("both" = 2), else None."""

    concept: str | None
    colors: tuple[str, ...] = ()
    quantity: str | int | None = None
    plural: bool = False
    exact: int | None = None

    def describe(self) -> str:
        noun = self.concept or "object"
        return " ".join((*self.colors, noun + ("s" if self.plural else "")))


def parse_phrase(tokens: list[str], nouns: dict[str, str], default: Selector | None = None) -> list[Selector]:
    """Selectors of a phrase. `nouns` maps singular nouns to concepts; `default` gives the noun
    (and plurality) for groups that name none. GroundingError on unknown words."""
    groups = [g for g in _split(tokens) if g]
    selectors = [_group(g, nouns) for g in groups]
    if not selectors:
        raise GroundingError("no objects named")
    following: Selector | None = default
    out: list[Selector] = []
    for sel in reversed(selectors):
        if sel.concept is None:
            if following is None or following.concept is None:
                raise GroundingError(f"which objects does '{sel.describe()}' mean?")
            sel = replace(sel, concept=following.concept, plural=sel.plural or following.plural)
        out.append(sel)
        following = sel
    return _default_quantities(out[::-1])


def _split(tokens: list[str]) -> list[list[str]]:
    groups: list[list[str]] = [[]]
    for t in tokens:
        if t == lx.AND:
            groups.append([])
        elif t not in lx.FILLER:
            groups[-1].append(t)
    return groups


def _group(tokens: list[str], nouns: dict[str, str]) -> Selector:
    concept: str | None = None
    plural = False
    colors: list[str] = []
    quantity: str | int | None = None
    exact: int | None = None
    for i, t in enumerate(tokens):
        nxt = tokens[i + 1] if i + 1 < len(tokens) else ""
        n = lx.number(t)
        noun = lx.singular(t, nouns.keys() | lx.PRONOUN)
        if t in lx.DEFINITE:
            quantity = quantity or "the"
        elif t in lx.INDEFINITE:
            quantity = "some"
        elif t == "both":
            quantity, exact = "all", 2
        elif t in lx.UNIVERSAL:
            quantity = "all"
        elif n is not None and not (t == "one" and not nxt):  # a final "one" is the pronoun
            quantity = n
        elif t in lx.COLORS:
            colors.append(t)
        elif noun is not None:
            word, plural = noun
            concept = None if word in lx.PRONOUN else nouns[word]
            plural = plural or word == "ones"
        else:
            raise GroundingError(f"unknown word {t!r}")
    if isinstance(quantity, int) and quantity > 1:
        plural = True
    return Selector(concept, tuple(colors), quantity, plural, exact)


def _default_quantities(selectors: list[Selector]) -> list[Selector]:
    """A group without a quantity takes its left neighbour's ("the red and blue blocks");
    a bare plural means all of them, a bare singular the one."""
    out: list[Selector] = []
    for sel in selectors:
        if sel.quantity is None:
            inherited = out[-1].quantity if out and not isinstance(out[-1].quantity, int) else None
            sel = replace(sel, quantity=inherited or ("all" if sel.plural else "the"))
        out.append(sel)
    return out


def color_of(obj: ObjectDescriptor) -> str:
    """An object's colour: attrs["color"], else the colour its id starts with ("red_block")."""
    color = obj.attrs.get("color")
    if color:
        return str(color)
    head = obj.id.split("_", 1)[0]
    return head if head in lx.COLORS else ""


def resolve(sel: Selector, scene: SceneState, origin: np.ndarray) -> list[str]:
    """Object ids a selector picks in the scene. Counted and indefinite selections take the
    objects nearest to `origin` (xy, m), ties by id, so the choice is deterministic."""
    matches = [o for o in scene.of_concept(sel.concept or "")
               if not sel.colors or color_of(o) in sel.colors]
    if not matches:
        raise GroundingError(f"there is no {sel.describe()} in the scene")
    if sel.exact is not None and len(matches) != sel.exact:
        raise GroundingError(f"'{sel.describe()}' should be {sel.exact} objects, the scene has {len(matches)}")
    nearest = sorted(matches, key=lambda o: (math.dist(o.position[:2], origin[:2]), o.id))
    if sel.quantity == "all" or (sel.quantity == "the" and sel.plural):
        return [o.id for o in matches]
    if sel.quantity == "the":
        if len(matches) > 1:
            raise GroundingError(f"'the {sel.describe()}' is ambiguous: {', '.join(o.id for o in matches)}")
        return [matches[0].id]
    count = 1 if sel.quantity == "some" else int(sel.quantity)  # type: ignore[arg-type]
    if count < 1 or count > len(matches):
        raise GroundingError(f"asked for {count} {sel.describe()}, the scene has {len(matches)}")
    return [o.id for o in nearest[:count]]

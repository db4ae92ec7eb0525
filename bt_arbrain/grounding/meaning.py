"""The meaning of a command as data, between the parse and the scene.

`reader.Reader` builds it from a parse of `grammar/commands.lark`: the command's `Step`s
with their object phrases (`phrases.NP`), destinations (`Dest`), towers (`Tower`), the
pyramid (`Pyramid`), cleaning (`Clean`) and conditions (`Condition`). It knows no scene;
`interpreter.Interpreter` grounds it in one. `Answer` and `Incomplete` are the refusals
that say what kind of refusal they are.
"""
from __future__ import annotations

from dataclasses import dataclass, field

from .base import GroundingError
from .phrases import NP, Item, Order

#: The four corners and four sides, as the goal language names them.
CORNERS = ("top left corner", "top right corner", "bottom left corner", "bottom right corner")
SIDES = ("top side", "bottom side", "left side", "right side")


class Answer(GroundingError):
    """A question, answered from the scene: nothing is to be done (one line)."""


class Incomplete(GroundingError):
    """A reading that leaves something out (no destination, a pronoun with nothing before
    it). When every reading fails, a refusal about the scene from another reading says
    more, and is the one reported."""


# ---- the meaning of a command ----------------------------------------------------------------------
@dataclass
class Places:
    """A set of places: corners or sides, and how the command takes them ("each corner",
    "different corners", "two corners", "a free corner", "the same corner")."""

    kind: str  # "corner" | "side"
    det: str = ""  # "the" | "a" | "each" | "all" | "its" | ""
    plural: bool = False
    count: int | None = None
    empty: bool = False
    other: bool = False
    same: bool = False
    where: tuple[str, ...] = ()  # "the left corners", "the corners on the top": their words
    order: Order | None = None  # "the corner nearest to it"

    def names(self) -> tuple[str, ...]:
        names = CORNERS if self.kind == "corner" else SIDES
        return tuple(n for n in names if all(w in n.split() for w in self.where))


@dataclass
class Dest:
    """Where a step sends its objects. kind: "in" / "on" / "to" / "out" (with `np`),
    "table", "place" (`place`), "places" (`places`), "beside" (`direction` of `np`,
    `distance`), "next" / "between" (`np`), "shift" (`direction`, `distance`), "line"
    (`side`), "tower", "pyramid", "position" (`position`: "top" | "bottom" | "middle" of
    the command's tower), "there" (the previous step's destination), "where_was" (where
    `np` stood when the command was given)."""

    kind: str
    np: NP | None = None
    place: str = ""
    places: Places | None = None
    direction: str = ""
    distance: float | str | None = None
    side: str = ""
    order: "LineOrder | None" = None  # a line's: from which end to which, the objects listed in order
    ends: list[tuple[NP, str]] = field(default_factory=list)  # a line's objects at named ends ("left", "middle")
    position: str = ""
    tower: "Tower | None" = None
    pyramid: "Pyramid | None" = None
    bare: bool = False  # "at the top": a side of the table, or the tower's top


@dataclass
class Tower:
    """A tower: its members (`np`, None for "the blocks"), what stands where (top /
    bottom / middle), what it stands on (`base`), where (`place`), an explicit order
    ("so that red is on blue": `states`), a size order (refused)."""

    np: NP | None = None
    count: int | None = None
    concept: str | None = None
    positions: list[tuple[NP, str]] = field(default_factory=list)
    base: NP | None = None
    place: str = ""
    states: list["Step"] = field(default_factory=list)
    by_size: bool = False
    bases: int = 0  # how many bases the command gave (more than one is refused)
    above: list[NP] = field(default_factory=list)  # "... red at the bottom, then green, then blue": upwards


@dataclass
class Pyramid:
    """The 3-2-1 pyramid: of which bricks, its level spec ("3-2-1"), where."""

    np: NP | None = None
    levels: str = ""
    place: str = ""


@dataclass
class Clean:
    """Wiping: the surface (None: the board), the ink named (colours refused), the tool."""

    surface: NP | None = None
    ink_colors: tuple[str, ...] = ()
    tool: NP | None = None
    table: bool = False


@dataclass
class Step:
    """One step of a command. kind: "put" (movers to dest; verb "take" without a dest
    only picks up), "elided" (verb and maybe dest from the step before), "chain", "tower",
    "pyramid", "line", "sort", "fill", "clean", "leave", "unstack", "swap" (np's two objects,
    or np's one and other's one, each where the other is), "reverse" (np's tower upside down),
    "many_towers" ("build two towers": the steps after it build them)."""

    kind: str
    np: NP | None = None
    dest: Dest | None = None
    verb: str = "put"
    excepts: list[NP] = field(default_factory=list)
    per: str = ""
    each: Dest | None = None  # "so that there is one in every corner"
    chain: list[NP] = field(default_factory=list)
    tower: Tower | None = None
    pyramid: Pyramid | None = None
    containers: NP | None = None
    other: NP | None = None  # swap: the second object ("swap the red block with the blue one")
    clean: Clean | None = None
    towers: tuple[int, int] = (0, 0)  # "build two towers of three": how many, of how many each (0: unsaid)
    condition: "Condition | None" = None  # "if the bowl is empty, ...": done only when it holds
    source: NP | None = None  # "off the tower into the bowl": what the objects are taken from
    after_then: bool = False  # the step follows "then" / "after that" (not just "and" or a comma)


@dataclass
class Condition:
    """"if there is a block in the green bowl", "if the bowl is empty": `np` (with what is
    said of it among its items' filters) names something in the scene as it was when the
    command was given, or (`negated`) names nothing."""

    np: NP
    words: str
    negated: bool = False


@dataclass
class Command:
    steps: list[Step]
    question: Item | NP | None = None


# ---- reading the parse ------------------------------------------------------------------------------


@dataclass
class LineOrder:
    """"from left to right (: red, green, blue)": the end the line starts at, and the
    objects in order when listed apart from the line's own phrase."""

    start: str
    end: str
    listed: NP | None = None

"""From a parse of the command language to the command's meaning (`meaning.Command`).

`Reader` is a lark Transformer with one method per construction of the grammar
(`grammar/commands.lark`), named as its rule: it returns that construction's part of the
meaning, and the steps, phrases and destinations come out of the root as a `Command`. It
knows no scene (`interpreter.Interpreter` grounds the meaning in one). `last_put` reads a
command again for the step a follow-up repeats ("now the blue one").
"""
from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any, Iterable

from lark import Token, Transformer, v_args

from bt_arbrain.catalog import PYRAMID
from bt_arbrain.types import SceneState

from . import grammar
from . import lexicon as lx
from .base import GroundingError
from .lexicon import UNITS, Word
from .meaning import Clean, Command, Condition, Dest, LineOrder, Places, Pyramid, Step, Tower
from .phrases import NP, Filter, Item, Order, Ref

#: Offsets longer than this (m) are not "beside" anything on this table.
MAX_OFFSET = 0.5


def _tokens(children: Iterable[Any], *types: str) -> list[Token]:
    return [c for c in children if isinstance(c, Token) and (not types or c.type in types)]


def _of(children: Iterable[Any], kind: type) -> list[Any]:
    return [c for c in children if isinstance(c, kind)]


def _first(children: Iterable[Any], kind: type) -> Any:
    found = _of(children, kind)
    return found[0] if found else None


@dataclass
class _Mod:
    """A parsed modifier before it is attached to its item."""

    kind: str
    value: Any = None


@dataclass
class _Det:
    kind: str
    count: int | None = None
    definite: bool = False
    each: bool = False


@dataclass
class _Place:
    """A named place as parsed (a half corner like "the top corner" is kept to be refused)."""

    name: str
    bare: bool = False
    half: str = ""


@dataclass
class _Rel:
    direction: str  # left | right | above | below | next | between
    np: NP


@dataclass
class _Side:
    name: str


@dataclass
class _Except:
    np: NP


@dataclass
class _Per:
    what: str


@dataclass
class _Each:
    dest: Dest


@dataclass
class _Tool:
    np: NP


@dataclass
class _Ink:
    colors: tuple[str, ...]


class Reader(Transformer):
    """Parse tree -> Command. One method per grammar construction; `words` gives each
    token's Word back (its text and whether a noun was plural)."""

    def __init__(self, words: list[Word]) -> None:
        super().__init__(visit_tokens=False)
        self.words = words

    def _word(self, tok: Token) -> Word:
        return self.words[tok.start_pos]  # type: ignore[index]

    def _text(self, children: Iterable[Any]) -> str:
        toks = [c for c in _flatten(children) if isinstance(c, Token)]
        return " ".join(self._word(t).text for t in sorted(toks, key=lambda t: t.start_pos))

    # ---- the command -----------------------------------------------------------------------------
    def start(self, c: list) -> Command:
        return c[0]

    def sequence(self, c: list) -> Command:
        steps: list[Step] = []
        after_then = False
        condition: Condition | None = None
        for x in c:
            if isinstance(x, _Break):
                after_then, condition = True, None  # a condition holds up to the next "then"
            if isinstance(x, _Otherwise):
                if condition is None:
                    raise GroundingError("otherwise than what? 'otherwise' follows an 'if ...'")
                condition = replace(condition, negated=not condition.negated,
                                    words=f"otherwise than {condition.words}")
            for step in x if isinstance(x, list) else [x]:
                if isinstance(step, Step):
                    step.after_then, after_then = after_then, False
                    condition = step.condition = step.condition or condition
                    steps.append(step)
        return Command(steps)

    def so_states(self, c: list) -> list[Step]:
        return _of(c, Step)

    @v_args(meta=True)
    def condition(self, meta: Any, c: list) -> Condition:
        nps = _of(c, NP)
        words = self._span(meta)
        if _tokens(c, "HAS"):  # "if the bowl has a block in it": the bowl that has one
            kind = "has_on" if any(isinstance(x, _OnIt) for x in c) else "has_in"
            said = [Filter(kind, nps[1], negated=bool(_tokens(c, "DONT")))]
        else:
            said = [x for x in c if isinstance(x, Filter)]
            said += [f for x in c if isinstance(x, list) for f in x if isinstance(f, Filter)]
            if any(isinstance(x, Order) for x in c):
                raise GroundingError(f"'{words}': a condition on an order is not one I can check")
        negated = bool(_tokens(c, "NOT")) and not _tokens(c, "HAS")
        np_ = nps[0]
        if said:
            items = [replace(i, filters=[*i.filters, *said]) for i in np_.items]
            np_ = NP(items, np_.excluded)
        return Condition(np_, words, negated)

    def otherwise(self, c: list) -> "_Otherwise":
        return _Otherwise()

    def part_break(self, c: list) -> "_Break":
        return _Break()

    def ask(self, c: list) -> Command:
        return Command([], question=c[0])

    def step(self, c: list) -> Step | list[Step]:
        step = _first(c, Step)
        condition = _first(c, Condition)
        if condition is not None:
            step.condition = condition
        fronted = _first(c, _Fronted)
        return step if fronted is None else self._with_fronted(step, fronted)

    def _with_fronted(self, step: Step, fronted: "_Fronted") -> Step | list[Step]:
        """"Onto the red block, move the green block": the destination said first is the
        step's; "with the blue block at the bottom, stack the blocks": the levels are its
        tower's (or, for a tower reversed, what it should come to)."""
        if fronted.dest is not None:
            if step.dest is not None and step.dest.kind == fronted.dest.kind == "line" and not step.dest.side:
                step.dest.side = fronted.dest.side  # "along the right side, arrange the blocks in a line"
                return step
            if step.dest is not None or step.kind != "put":
                raise GroundingError("where should it go: the place said first, or the one after the verb?")
            step.dest = fronted.dest
            return step
        tower = step.tower if step.kind == "tower" else step.dest.tower if step.dest is not None else None
        if tower is not None:
            tower.positions += fronted.positions
            return step
        return [step, *(Step("put", np_, Dest("position", position=pos)) for np_, pos in fronted.positions)]

    def fronted(self, c: list) -> "_Fronted":
        dest = _first(c, Dest)
        return _Fronted(dest, [] if dest is not None else [x for x in c if isinstance(x, tuple)])

    def _with_mods(self, step: Step, c: list) -> Step:
        step.excepts += [e.np for e in _of(c, _Except)]
        per = _first(c, _Per)
        step.per = per.what if per else ""
        each = _first(c, _Each)
        step.each = each.dest if each else None
        return step

    def put(self, c: list) -> Step:
        return self._step_to(Step("put", _first(c, NP), verb=_tokens(c)[0].type.lower()), c)

    def _step_to(self, step: Step, c: list) -> Step:
        """The step's destination; with two, "off the tower into the bowl": where from says
        which objects, where to where they go."""
        dests = _of(c, Dest)
        if len(dests) == 2:
            step.source, step.dest = dests[0].np, dests[1]
        else:
            step.dest = _first(c, Dest)
        return self._with_mods(step, c)

    def elided(self, c: list) -> Step:
        return self._step_to(Step("elided", _first(c, NP)), c)

    def first_elided(self, c: list) -> Step:
        dest = _first(c, Dest)
        return self._with_mods(Step("put" if dest is not None else "elided", _first(c, NP), dest), c)

    def again(self, c: list) -> Step:
        return Step("again", _first(c, NP))

    def undo(self, c: list) -> Step:
        return Step("undo")

    def want(self, c: list) -> Step:
        return self._with_mods(Step("put", _first(c, NP), _first(c, Dest)), c)

    def swap_where(self, c: list) -> None:
        return None

    def swap(self, c: list) -> Step:
        nps = _of(c, NP)
        return Step("swap", nps[0], other=nps[1] if len(nps) > 1 else None)

    def towers_said(self, c: list) -> Step:
        count, *size = (int(float(t.value)) for t in _tokens(c, "NUMBER"))
        return Step("many_towers", towers=(count, size[0] if size else 0))

    def reverse(self, c: list) -> Step:
        return Step("reverse", _first(c, NP))

    def want_holds(self, c: list) -> Step:
        holder, held = _of(c, NP)[:2]
        kind = "on" if _first(c, _OnIt) is not None else "in" if _first(c, _InIt) is not None else "to"
        return Step("put", held, Dest(kind, holder))

    def want_stacked(self, c: list) -> Step:
        return Step("tower", tower=self._tower(_first(c, NP), c))

    def chain(self, c: list) -> Step:
        return Step("chain", chain=_of(c, NP))

    def not_there(self, c: list) -> None:
        return None  # where it should not be adds nothing to where it should be

    def one_each(self, c: list) -> _Each:
        return _Each(_first(c, Dest))

    def except_(self, c: list) -> _Except:
        return _Except(_first(c, NP))

    def per(self, c: list) -> _Per:
        targets = _tokens(c, "NOUN", "CORNER", "SIDE")
        return _Per(targets[-1].value if targets else "")

    # ---- destinations ---------------------------------------------------------------------------
    def d_in(self, c: list) -> Dest:
        return Dest("in", _first(c, NP))

    def d_on(self, c: list) -> Dest:
        return Dest("on", _first(c, NP))

    def d_to(self, c: list) -> Dest:
        return Dest("to", _first(c, NP))

    def d_table(self, c: list) -> Dest:
        return Dest("table")

    def d_out(self, c: list) -> Dest:
        return Dest("out", _first(c, NP))

    def d_back(self, c: list) -> Dest:
        return Dest("back")  # where the command before moved it from (a session's Discourse.before)

    def d_off(self, c: list) -> Dest:
        return Dest("out")  # "take the red block off": off what it stands on or out of its bowl

    def d_place(self, c: list) -> Dest:
        place = _first(c, _Place)
        return Dest("place", place=place.name, bare=place.bare, side=place.half)

    def d_place_bare(self, c: list) -> Dest:
        return Dest("place", place=f"{_tokens(c, 'LEFT', 'RIGHT')[0].value} side")

    def d_places(self, c: list) -> Dest:
        return Dest("places", places=_first(c, Places))

    def d_rel(self, c: list) -> Dest:
        rel = _first(c, _Rel)
        distance = next((x for x in c if isinstance(x, (float, _Distance))), None)
        if rel.direction in ("next", "between"):
            if distance is not None:
                raise GroundingError("a distance goes with left of, right of, in front of or behind")
            return Dest(rel.direction, rel.np)
        return Dest("beside", rel.np, direction=rel.direction, distance=_distance(distance))

    def d_shift(self, c: list) -> Dest:
        distance = next((x for x in c if isinstance(x, (float, _Distance))), None)
        return Dest("shift", direction=_tokens(c, "LEFT", "RIGHT", "TOWARD")[0].value, distance=_distance(distance))

    def d_line(self, c: list) -> Dest:
        """A line along a side, in an order or with ends named (the `line` step's too)."""
        side = _first(c, _Side)
        ends = _first(c, _LineEnds)
        return Dest("line", side=side.name if side else "", order=_first(c, LineOrder),
                    ends=ends.items if ends else [])

    def line_ends(self, c: list) -> "_LineEnds":
        return _LineEnds([x for x in c if isinstance(x, tuple)])

    def line_end(self, c: list) -> tuple[NP, str]:
        end = _tokens(c, "LEFT", "RIGHT", "TOP", "BOTTOM", "MIDDLE")[0].value
        return _first(c, NP), end

    def line_order(self, c: list) -> LineOrder:
        start, end = (t.value for t in _tokens(c, "LEFT", "RIGHT", "TOP", "BOTTOM"))
        return LineOrder(start, end, _first(c, NP))

    def d_tower(self, c: list) -> Dest:
        return Dest("tower", tower=self._tower(None, c))

    def d_pyramid(self, c: list) -> Dest:
        return Dest("pyramid", pyramid=self._pyramid(None, c))

    def d_position(self, c: list) -> Dest:
        return Dest("position", position=c[0])

    def d_where_was(self, c: list) -> Dest:
        return Dest("where_was", _first(c, NP))

    def d_there(self, c: list) -> Dest:
        return Dest("there")

    # ---- places ----------------------------------------------------------------------------------
    def vpos(self, c: list) -> str:
        return c[0].value

    hpos = vpos

    def p_corner(self, c: list) -> _Place:
        v = next(x for x in c if x in ("top", "bottom"))
        h = next(x for x in c if x in ("left", "right"))
        return _Place(f"{v} {h} corner")

    def p_corner_half(self, c: list) -> _Place:
        pos = next(x for x in c if isinstance(x, str) and not isinstance(x, Token))
        return _Place("", half=pos)

    def p_side(self, c: list) -> _Place:
        pos = next(x for x in c if isinstance(x, str) and not isinstance(x, Token))
        return _Place(f"{pos} side")

    def p_side_bare(self, c: list) -> _Place:
        pos = next(x for x in c if isinstance(x, str) and not isinstance(x, Token))
        return _Place(f"{pos} side", bare=True)

    p_side_the = p_side_bare

    def p_middle(self, c: list) -> _Place:
        return _Place("middle")

    def p_area(self, c: list) -> _Place:
        return _Place("pyramid area")

    def places(self, c: list) -> Places:
        toks = _tokens(c)
        types = [t.type for t in toks]
        word = next(t for t in toks if t.type in ("CORNER", "CORNERS", "SIDE", "SIDES"))
        kind = "corner" if word.type in ("CORNER", "CORNERS") else "side"
        plural = word.type in ("CORNERS", "SIDES")
        det = ""
        for t in types:
            if t in ("EACH", "EVERY"):
                det = "each"
            elif t in ("A", "ANY") or (t == "ONE" and not det):
                det = det or "a"
            elif t == "ALL":
                det = "all"
            elif t == "THE":
                det = det or "the"
            elif t == "ITS":
                det = "its"
        numbers = [int(float(t.value)) for t in toks if t.type == "NUMBER"]
        where = tuple(x for x in c if isinstance(x, str) and not isinstance(x, Token))
        own = "OWN" in types
        order = _first(c, Order)
        ref = _first(c, Ref)  # "the nearest corner to the bowl"
        if order is not None and ref is not None:
            order = replace(order, ref=ref)
        return Places(kind, det or ("its" if own else ""), plural, numbers[0] if numbers else None,
                      empty="EMPTY" in types, other="OTHER" in types or "REMAINING" in types, same="SAME" in types,
                      where=where, order=order)

    def r_left(self, c: list) -> _Rel:
        return _Rel("left", _first(c, NP))

    def r_right(self, c: list) -> _Rel:
        return _Rel("right", _first(c, NP))

    def r_below(self, c: list) -> _Rel:
        return _Rel("below", _first(c, NP))

    def r_above(self, c: list) -> _Rel:
        return _Rel("above", _first(c, NP))

    def r_next(self, c: list) -> _Rel:
        return _Rel("next", _first(c, NP))

    def r_between(self, c: list) -> _Rel:
        return _Rel("between", _first(c, NP))

    def offset(self, c: list) -> "_Distance | float":
        toks = _tokens(c)
        if toks[0].type == "ABIT":
            return _Distance("a bit")
        if toks[0].type == "ALOT":
            return _Distance("a lot")
        value = float(toks[0].value) * UNITS[toks[1].value]
        if not 0.0 < value <= MAX_OFFSET:
            raise GroundingError(f"{self._text(c)} is not a distance on this table (at most {MAX_OFFSET:.1f} m)")
        return value

    def lineside(self, c: list) -> _Side:
        pos = next(x for x in c if isinstance(x, str) and not isinstance(x, Token))
        return _Side(f"{pos} side")

    def along(self, c: list) -> _Side:
        pos = next(x for x in c if isinstance(x, str) and not isinstance(x, Token))
        return _Side(f"{pos} side")

    def position(self, c: list) -> str:
        return _tokens(c, "TOP", "BOTTOM", "MIDDLE")[0].value

    # ---- noun phrases ------------------------------------------------------------------------------
    def np(self, c: list) -> NP:
        either = _first(c, NP)
        if either is not None:
            return either
        excluded = _first(c, _Except)
        items = _of(c, Item)
        if len(items) == 2 and items[0].det == "both":  # "both the red and the green blocks"
            items[0] = replace(items[0], det="the", definite=True)
        return NP(items, excluded.np if excluded else None)

    def either(self, c: list) -> NP:
        return NP(_of(c, Item), either=True)

    def _span(self, meta: Any) -> str:
        """The words a subtree covers, as written."""
        if getattr(meta, "empty", True):
            return ""
        return " ".join(w.text for w in self.words[meta.start_pos:meta.end_pos])

    def _item(self, kind: str, c: list, head: Token | None = None, meta: Any = None) -> Item:
        item = Item(kind, words=self._span(meta) if meta is not None else self._text(c))
        det = _first(c, _Det)
        if det is not None:
            item.det, item.count, item.definite, item.each = det.kind, det.count, det.definite, det.each
        if head is not None:
            word = self._word(head)
            if head.type == "NOUN":
                item.concept, item.plural = head.value, word.plural
            elif head.type == "ONES":
                item.plural = True
        for mod in _of(c, _Mod) + [m for x in c if isinstance(x, list) for m in x if isinstance(m, _Mod)]:
            _apply(item, mod)
        for f in _of(c, Filter) + [f for x in c if isinstance(x, list) for f in x if isinstance(f, Filter)]:
            item.filters.append(f)
        orders = _of(c, Order)
        refs = _of(c, Ref)
        if orders:
            if len(orders) > 1 or item.order is not None:
                raise GroundingError(f"'{item.words}': one order at a time (closest, leftmost, second from ...)")
            item.order = orders[0]
        if refs:
            if item.order is None or item.order.kind not in ("near", "far"):
                raise GroundingError(f"'{item.words}': closest or farthest to what?")
            item.order.ref = refs[0]
        if item.order is not None and item.order.kind == "ordinal":
            raise GroundingError(f"'{item.words}': counted from where? say e.g. 'the second block from the left'")
        return item

    @v_args(meta=True)
    def item(self, meta: Any, c: list) -> Item:
        heads = _tokens(c, "NOUN", "ONE", "ONES")
        return self._item("noun", c, heads[-1] if heads else None, meta)

    def head(self, c: list) -> Token:
        return c[0]

    @v_args(meta=True)
    def item_same_as(self, meta: Any, c: list) -> Item:
        """"the same bowl as the green block": the bowl the green block is in; "the same
        block as ...": the one it stands on."""
        head = _tokens(c, "NOUN", "ONE", "ONES")[0]
        item = Item("noun", det="the", words=self._span(meta))
        if head.type == "NOUN":
            item.concept = head.value
        kind = "has_in" if item.concept == "bowl" else "has_on"
        item.filters.append(Filter(kind, _first(c, NP)))
        return item

    def item_contents(self, c: list) -> Item:
        """"the contents of the red bowl": everything in it."""
        container = _first(c, NP)
        return Item("everything", det="all", plural=True, concept="thing", filters=[Filter("in", container)],
                    words=f"the contents of {container.words()}")

    @v_args(meta=True)
    def item_others(self, meta: Any, c: list) -> Item:
        """"the other two": all of the others, and they must be that many."""
        item = self._item("elided", c, meta=meta)
        item.det, item.count, item.definite = "count", int(float(_tokens(c, "NUMBER")[0].value)), True
        item.plural = item.count > 1
        return item

    @v_args(meta=True)
    def item_elided(self, meta: Any, c: list) -> Item:
        item = self._item("elided", c, meta=meta)
        if not (item.colors or item.not_colors or item.different or item.det and item.other or item.det == "count"
                or item.order is not None and any(f.kind == "part_of" for f in item.filters)):
            # a noun is left out after a colour ("the red and blue blocks", "red is on blue") or
            # "the other"; "on top", "to the left of" are not "on the top one", "to the leftmost one of"
            raise GroundingError(f"'{item.words}' names no object")
        if item.different and not item.det:
            item.det = "a"  # "another": an other one
        return item

    def item_pronoun(self, c: list) -> Item:
        tok = _tokens(c)[0]
        return Item("pronoun", pronoun=tok.value, plural=tok.type == "THEM", words=self._text(c))

    def item_part(self, c: list) -> Item:
        det = next(t for t in _tokens(c) if t.type != "THEM")  # "all of them" or "them all"
        item = Item("part", pronoun="them", words=self._text(c))
        if det.type in ("ALL", "EACH"):
            item.det = "all"
        elif det.type == "BOTH":
            item.det = "both"
        elif det.type == "NUMBER":
            item.det, item.count = "count", int(float(det.value))
        else:
            item.det = "a"
        return item

    @v_args(meta=True)
    def item_everything(self, meta: Any, c: list) -> Item:
        item = self._item("everything", c, meta=meta)
        item.det, item.plural, item.concept = "all", True, "thing"
        return item

    def item_rest(self, c: list) -> Item:
        of = _first(c, NP)
        item = Item("rest", det="all", plural=True, other=True, of=of, words=self._text(c))
        return item

    @v_args(meta=True)
    def item_tower(self, meta: Any, c: list) -> Item:
        item = self._item("tower", c, meta=meta)
        item.plural = bool(_tokens(c, "TOWERS"))
        return item

    def d_the(self, c: list) -> _Det:
        return _Det("the")

    def d_a(self, c: list) -> _Det:
        if _tokens(c, "THE"):  # "one of the blocks", "any of the red blocks": one, open
            return _Det("count", 1)
        return _Det("a")

    def d_all(self, c: list) -> _Det:
        return _Det("all", each=any(t.type in ("EACH", "EVERY") for t in _tokens(c)))

    def d_both(self, c: list) -> _Det:
        return _Det("both")

    def d_count(self, c: list) -> _Det:
        toks = _tokens(c)
        n = next(int(float(t.value)) for t in toks if t.type == "NUMBER")
        return _Det("count", n, definite=toks[0].type in ("THE", "ALL"))  # "the two", "all three"; not "two of the"

    def d_only(self, c: list) -> _Det:
        inner = _first(c, _Det)
        return inner if inner is not None else _Det("the")

    def d_vague(self, c: list) -> _Det:
        return _Det("vague")

    def m_color(self, c: list) -> _Mod:
        return _Mod("color", c[0].value)

    def m_not_color(self, c: list) -> _Mod:
        return _Mod("not_color", _tokens(c, "COLOR")[0].value)

    def m_superl(self, c: list) -> _Mod:
        tok = c[0]
        return _Mod("order", Order(tok.value if tok.type == "SUPERL" else tok.value))

    def m_middle(self, c: list) -> _Mod:
        return _Mod("order", Order("middle"))

    def m_ordinal(self, c: list) -> _Mod:
        tok = c[0]
        if tok.type == "LAST":
            return _Mod("ordinal", Order("ordinal", 1, last=True))
        return _Mod("ordinal", Order("ordinal", 1 if tok.type == "FIRST" else int(tok.value)))

    def m_ordinal_superl(self, c: list) -> _Mod:
        rank, superl = c[0], c[-1]
        if rank.type == "LAST":
            return _Mod("order", Order(superl.value, 1, last=True))
        return _Mod("order", Order(superl.value, int(rank.value)))

    def m_empty(self, c: list) -> _Mod:
        return _Mod("filter", Filter("empty"))

    def m_other(self, c: list) -> _Mod:
        return _Mod("other")

    def m_different(self, c: list) -> _Mod:
        return _Mod("different")

    def m_same(self, c: list) -> _Mod:
        return _Mod("same")

    def m_same_color(self, c: list) -> _Mod:
        return _Mod("color_rel", ("same", None))

    def m_different_color(self, c: list) -> _Mod:
        return _Mod("color_rel", ("different", None))

    def m_stacked(self, c: list) -> _Mod:
        return _Mod("filter", Filter("stacked"))

    def m_size(self, c: list) -> _Mod:
        return _Mod("size")

    # postmodifiers
    def relclause(self, c: list) -> list:
        negated = bool(_tokens(c, "NOT", "DONT"))
        out: list = []
        for x in c:
            if isinstance(x, Filter):
                out.append(replace(x, negated=x.negated != negated))
            elif isinstance(x, list):
                out += [replace(f, negated=f.negated != negated) if isinstance(f, Filter) else f for f in x]
            elif isinstance(x, Order):
                if negated:
                    raise GroundingError("'not the closest' is not an order I can use")
                out.append(_Mod("order", x))
        return out

    def has(self, c: list) -> Filter:
        negated = bool(_tokens(c, "DONT"))
        kind = "has_on" if _tokens(c, "TOP") or any(isinstance(x, _OnIt) for x in c) else "has_in"
        return Filter(kind, _first(c, NP), negated=negated)

    def has_not(self, c: list) -> Filter:
        f = self.has(c)
        return replace(f, negated=True)

    def onit_in(self, c: list) -> "_InIt":
        return _InIt()

    def onit_on(self, c: list) -> "_OnIt":
        return _OnIt()

    def place_superl(self, c: list) -> Order:
        return Order(_tokens(c, "SUPERL")[0].value)

    def on_top(self, c: list) -> Order:
        """"the block on top": the highest one (of a single tower, its top)."""
        return Order("high")

    def superl_tail(self, c: list) -> Order:
        tok = _tokens(c, "SUPERL")[0]
        ref = _first(c, Ref) or _ref_of(c)
        return Order(tok.value, ref=ref)

    def own(self, c: list) -> _Mod:
        return _Mod("own")

    def f_from(self, c: list) -> Filter:
        return Filter("from", _first(c, NP))

    def part_of(self, c: list) -> Filter:
        return Filter("part_of", _first(c, NP))

    def ref_tail(self, c: list) -> Ref:
        return _first(c, Ref) or _ref_of(c)

    place_ref = ref_tail  # "the nearest corner to the bowl"

    def ordinal_from(self, c: list) -> _Mod:
        return _Mod("from", _tokens(c, "LEFT", "RIGHT", "TOP", "BOTTOM")[0].value)

    def ordinal_on(self, c: list) -> _Mod:
        return _Mod("on_side", _tokens(c, "LEFT", "RIGHT")[0].value)

    def p_color(self, c: list) -> Filter:
        return Filter("color", value=c[0].value)

    def p_empty(self, c: list) -> Filter:
        return Filter("empty")

    def p_stacked(self, c: list) -> list:
        inner = _of(c, Filter)
        return [Filter("stacked"), *inner]

    def f_in(self, c: list) -> Filter:
        return Filter("in", _first(c, NP))

    def f_on(self, c: list) -> Filter:
        return Filter("on", _first(c, NP))

    def f_under(self, c: list) -> Filter:
        return Filter("under", _first(c, NP))

    def f_rel(self, c: list) -> Filter:
        rel = _first(c, _Rel)
        return Filter(rel.direction, rel.np)

    def f_table(self, c: list) -> Filter:
        return Filter("table")

    def f_place(self, c: list) -> Filter:
        place = _first(c, _Place)
        if place.half:
            raise GroundingError(f"which {place.half} corner? say e.g. the {place.half} left corner"
                                 if place.half in ("top", "bottom") else f"which {place.half} corner? say e.g. "
                                 f"the top {place.half} corner")
        return Filter("place", place=place.name)

    def ref_robot(self, c: list) -> Ref:
        return Ref("robot")

    def ref_hand(self, c: list) -> Ref:
        return Ref("hand")

    def ref_me(self, c: list) -> Ref:
        return Ref("me")

    def ref_table(self, c: list) -> Ref:
        return Ref("table")

    def same_color(self, c: list) -> _Mod:
        return _Mod("color_rel", ("same", _first(c, NP)))

    def different_color(self, c: list) -> _Mod:
        return _Mod("color_rel", ("different", _first(c, NP)))

    # ---- patterns -------------------------------------------------------------------------------------
    def _tower(self, members: NP | None, c: list) -> Tower:
        tower = Tower(members)
        for x in c:
            if isinstance(x, _Positions):
                tower.positions += x.items
            elif isinstance(x, _Place):
                if x.half:
                    raise GroundingError(f"which {x.half} corner?")
                tower.place = x.name
            elif isinstance(x, _States):
                tower.states += x.steps
            elif isinstance(x, _SizeOrder):
                tower.by_size = True
            elif isinstance(x, _Base):
                tower.base = x.np
                tower.bases += 1
            elif isinstance(x, _Order):
                listed = x.listed or members
                if listed is None or len(listed.items) < 2:
                    raise GroundingError("in which order? name the tower's objects, e.g. 'green, blue, red'")
                items = [NP([i]) for i in listed.items]
                items = items if x.start == "bottom" else items[::-1]  # bottom first
                tower.positions.append((items[0], "bottom"))
                tower.above += items[1:]
        return tower

    def stack(self, c: list) -> Step:
        nps = _of(c, NP)  # the members (a base is inside its _Base)
        tower = self._tower(nps[-1] if nps else None, c)
        numbers = _tokens(c, "NUMBER")
        nouns = [t for t in _tokens(c, "NOUN")]
        if numbers and not nps:
            tower.count = int(float(numbers[0].value))
        if nouns and not nps:
            tower.concept = nouns[0].value
        return Step("tower", tower=tower)

    def stack_on(self, c: list) -> Step:
        movers, base = _of(c, NP)[:2]
        tower = self._tower(movers, c)
        tower.base = base
        tower.bases += 1
        return Step("tower", tower=tower)

    stack_bare = stack

    def m_order(self, c: list) -> "_Order":
        ends = [t.value for t in _tokens(c, "TOP", "BOTTOM")]
        if len(ends) == 2 and ends[0] == ends[1]:
            raise GroundingError(f"from the {ends[0]} to the {ends[1]}? say 'from bottom to top'")
        return _Order(ends[0], _first(c, NP))

    def m_positions(self, c: list) -> "_Positions":
        return _Positions([x for x in c if isinstance(x, tuple)])

    def positioned(self, c: list) -> tuple[NP, str]:
        return _first(c, NP), next(x for x in c if isinstance(x, str) and not isinstance(x, Token))

    def m_place(self, c: list) -> _Place:
        return _first(c, _Place)

    def m_states(self, c: list) -> "_States":
        return _States(_of(c, Step))

    def state(self, c: list) -> Step:
        return Step("put", _first(c, NP), _first(c, Dest))

    def m_base(self, c: list) -> "_Base":
        return _Base(_first(c, NP))

    def m_size_order(self, c: list) -> "_SizeOrder":
        return _SizeOrder()

    def pyr_level(self, c: list) -> tuple[int, str]:
        return int(float(_tokens(c, "NUMBER", "ONE")[0].value)), next(x for x in c if isinstance(x, str)
                                                                      and not isinstance(x, Token))

    def pyr_levels(self, c: list) -> "_PyramidLevels":
        return _PyramidLevels([x for x in c if isinstance(x, tuple)])

    def _pyramid(self, bricks: NP | None, c: list) -> Pyramid:
        levels = _tokens(c, "LEVELS")
        spec = levels[0].value if levels else ""
        if _tokens(c, "LEVEL"):  # "a three-level pyramid": n levels of n, n-1, ..., 1
            n = int(float(_tokens(c, "NUMBER")[0].value))
            spec = "-".join(str(k) for k in range(n, 0, -1))
        described = _first(c, _PyramidLevels)
        if described is not None:  # "three on the bottom, two in the middle and one on top", or some of it
            level = {"bottom": 0, "middle": len(PYRAMID.levels) // 2, "top": len(PYRAMID.levels) - 1}
            if any(n != PYRAMID.levels[level[pos]] for n, pos in described.levels):
                rank = {"bottom": 0, "middle": 1, "top": 2}
                spec = "-".join(str(n) for n, _ in sorted(described.levels, key=lambda lv: rank[lv[1]]))
        place = _first(c, _Place)
        return Pyramid(bricks, spec, place.name if place else "")

    def pyramid(self, c: list) -> Step:
        return Step("pyramid", pyramid=self._pyramid(None, c))

    def pyramid_of(self, c: list) -> Step:
        return Step("pyramid", pyramid=self._pyramid(_first(c, NP), c))

    def line(self, c: list) -> Step:
        side = _first(c, _Side)
        if side is None:
            pos = [x for x in c if isinstance(x, str) and not isinstance(x, Token)]
            side = _Side(f"{pos[0]} side") if pos else None
        dest = replace(self.d_line(c), side=side.name if side else "")
        return self._with_mods(Step("put", _first(c, NP), dest), c)

    def sort(self, c: list) -> Step:
        nps = _of(c, NP)
        return Step("sort", nps[0], containers=nps[1] if len(nps) > 1 else None)

    def fill(self, c: list) -> Step:
        container, movers = _of(c, NP)[:2]
        dest = Dest("in", container)
        return self._with_mods(Step("put", movers, dest), c)

    def empty(self, c: list) -> Step:
        """"empty the bowl": every object in it goes out of it (or where the step says)."""
        container = _first(c, NP)
        inside = Item("everything", det="all", plural=True, concept="thing", filters=[Filter("in", container)],
                      words=f"everything in {container.words()}")
        return self._with_mods(Step("put", NP([inside]), _first(c, Dest) or Dest("out", container)), c)

    # ---- cleaning ----------------------------------------------------------------------------------------
    def _clean(self, surface: NP | None, c: list) -> Step:
        ink = _first(c, _Ink)
        tool = _first(c, _Tool)
        return Step("clean", clean=Clean(surface, ink.colors if ink else (), tool.np if tool else None))

    def clean_surface(self, c: list) -> Step:
        return self._clean(_first(c, NP), c)

    def clean_ink(self, c: list) -> Step:
        return self._clean(_first(c, NP), c)

    def clean_use(self, c: list) -> Step:
        nps = _of(c, NP)
        step = self._clean(nps[1] if len(nps) > 1 else None, c)
        assert step.clean is not None
        step.clean.tool = nps[0]
        return step

    def clean_want(self, c: list) -> Step:
        return self._clean(_first(c, NP), c)

    def clean_table(self, c: list) -> Step:
        step = self._clean(None, c)
        assert step.clean is not None
        step.clean.table = True
        return step

    def tool(self, c: list) -> _Tool:
        return _Tool(_first(c, NP))

    def clean_adj(self, c: list) -> None:
        return None

    def ink(self, c: list) -> _Ink:
        colors = tuple(m.value for m in _of(c, _Mod) if m.kind == "color")
        return _Ink(colors)

    # ---- restrictions and questions ------------------------------------------------------------------
    def leave(self, c: list) -> Step:
        return Step("leave", _first(c, NP))

    def dont(self, c: list) -> Step:
        return Step("leave", _first(c, NP))

    def unstack(self, c: list) -> Step:
        return Step("unstack", _first(c, NP), _first(c, Dest))

    def question(self, c: list) -> Item | NP:
        found = _first(c, NP)
        if found is not None:
            return found
        heads = _tokens(c, "NOUN", "ONE", "ONES")
        item = self._item("noun", c, heads[-1] if heads else None)
        item.det, item.plural = "all", True
        return item


# The grammar names this rule "except"; a method cannot be called that.
setattr(Reader, "except", Reader.except_)


@dataclass
class _Distance:
    word: str


@dataclass
class _PyramidLevels:
    levels: list[tuple[int, str]]  # (how many, "bottom" | "middle" | "top")


@dataclass
class _Positions:
    items: list[tuple[NP, str]]


@dataclass
class _Order:
    """"from bottom to top: green, blue, red": the end the list starts at, and the list
    (None: the tower's own phrase lists them)."""

    start: str
    listed: NP | None


@dataclass
class _States:
    steps: list[Step]


@dataclass
class _SizeOrder:
    pass


@dataclass
class _Base:
    np: NP


@dataclass
class _LineEnds:
    """"..., red on the left and yellow on the right": objects at named ends of a line."""

    items: list[tuple[NP, str]]


@dataclass
class _Fronted:
    """What is said before a step's verb: its destination, or its tower's levels."""

    dest: Dest | None
    positions: list[tuple[NP, str]]


class _Break:
    """Where "then" / "after that" joined two parts of the command."""


class _Otherwise:
    """Where "otherwise" turned the condition before round: the steps after it are done
    when it does not hold."""


class _InIt:
    pass


class _OnIt:
    pass


def _distance(d: Any) -> float | str | None:
    if d is None:
        return None
    return d.word if isinstance(d, _Distance) else float(d)


def last_put(command: str, scene: SceneState) -> Step | None:
    """The command's last step that puts objects somewhere it names, as read on its own
    (the first reading that reads); None when it has none or does not read ("now the blue
    one" names no destination: a session keeps the command before it for the next)."""
    try:
        words = lx.tokenize(command, {o.concept for o in scene.objects.values()})
        readings = grammar.readings(words)
    except GroundingError:
        return None
    for _, tree in readings:
        try:
            read = Reader(words).transform(tree)
        except Exception:  # noqa: BLE001 - a reading that does not read; the next may
            continue
        if not isinstance(read, Command):
            return None
        steps = [put for put in map(_as_put, read.steps) if put is not None and put.dest is not None]
        return steps[-1] if steps else None
    return None


def _as_put(step: Step) -> Step | None:
    """A step as the put it amounts to ("stack X on Y" puts X on Y), or None."""
    if step.kind == "put":
        return step
    tower = step.tower
    if step.kind == "tower" and tower is not None and tower.base is not None and tower.bases == 1:
        return Step("put", tower.np, Dest("on", tower.base))
    return None


def _ref_of(c: list) -> Ref | None:
    """The reference of "closest to X": an object phrase or a named place."""
    np_ = _first(c, NP)
    if np_ is not None:
        return Ref("np", np_)
    place = _first(c, _Place)
    if place is not None:
        return Ref("place", place=place.name)
    return None


def _flatten(children: Iterable[Any]) -> Iterable[Any]:
    for c in children:
        if isinstance(c, Token):
            yield c


def _apply(item: Item, mod: _Mod) -> None:
    """Attach a parsed modifier to its item."""
    if mod.kind == "color":
        item.colors += (mod.value,)
    elif mod.kind == "not_color":
        item.not_colors += (mod.value,)
    elif mod.kind == "order":
        if item.order is not None and item.order.kind == "ordinal":
            item.order = replace(mod.value, rank=item.order.rank, last=item.order.last)
        elif item.order is not None:
            raise GroundingError(f"'{item.words}': one order at a time (closest, leftmost, ...)")
        else:
            item.order = mod.value
    elif mod.kind == "ordinal":
        if item.order is not None:
            item.order = replace(item.order, rank=mod.value.rank, last=mod.value.last)
        else:
            item.order = mod.value
    elif mod.kind in ("from", "on_side"):
        kind = {"left": "left", "right": "right", "top": "top", "bottom": "bottom"}[mod.value]
        rank, last = (item.order.rank, item.order.last) if item.order is not None else (1, False)
        if mod.kind == "on_side" and last:
            rank, last = 1, False  # "the last block on the right" is the rightmost
        item.order = Order(kind, rank, last=last)
    elif mod.kind == "filter":
        item.filters.append(mod.value)
    elif mod.kind == "other":
        item.other = True
    elif mod.kind == "different":
        item.different = True
    elif mod.kind == "own":
        item.own = True
    elif mod.kind == "same":
        item.same = True
    elif mod.kind == "color_rel":
        item.color_rel, item.color_as = mod.value
    elif mod.kind == "size":
        item.size = True

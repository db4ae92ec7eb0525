"""The grammar of the rules grounder's command language (`commands.lark`) and its parser.

`parse(words)` returns every reading of a tokenised command: lark's Earley parser with
explicit ambiguity, the shared parse forest expanded into trees (at most MAX_READINGS).
The terminals are the lexicon's word classes; the text was split and classified by
`lexicon.tokenize`, so the lexer here only hands those words to the parser.

Speed (a command is grounded again on every replan, and a session waits for it):

- lark's Earley predictor adds, for every nonterminal it expects, every rule of its
  left-corner closure; most cannot start with the next word. `_Lookahead` filters each
  prediction by the next word's class (one token of lookahead, the classic refinement);
- its completer looks for the items waiting on a finished symbol by scanning the whole
  Earley set where that symbol started; `_IndexedEarley` indexes the finished sets by the
  symbol each item waits on;
- "then", "after that", "next" only ever join steps, so a command is split there and its
  parts parsed apart (Earley's cost grows faster than the length), the readings of the
  whole being the combinations of the parts' readings;
- parses depend only on the word classes, so they are kept (`_CACHE`) by class sequence
  and re-bound to the words of each new command.
"""
from __future__ import annotations

import hashlib
import sys
from collections import OrderedDict, deque
from functools import lru_cache
from importlib import resources
from pathlib import Path
from typing import Any, Iterator, Sequence

import lark as lark_package
from lark import Lark, Token, Tree
from lark.exceptions import UnexpectedEOF, UnexpectedInput, UnexpectedToken
from lark.lexer import Lexer
from lark.parsers.earley import Parser as EarleyParser
from lark.parsers.earley_common import Item

from ..base import GroundingError
from ..lexicon import Word
from . import kept

#: Readings kept at most: the simplest ones (`_kbest`).
MAX_READINGS = 24
#: What makes a reading less simple: a phrase attached to a noun as a restriction rather
#: than to the verb ("put the block in the bowl on the left"), and one more step. The
#: classic preference for minimal attachment; readings are kept simplest first.
COSTS = {"f_in": 1, "f_on": 1, "f_under": 1, "f_rel": 1, "f_table": 1, "f_place": 1, "relclause": 1, "has": 1,
         "has_not": 1, "ordinal_on": 1, "ref_tail": 1, "part_of": 1, "step": 1, "elided": 1,
         # "the one on top" only where "on top" cannot be where the step puts it
         "on_top": 2,
         # "stack the blocks so that red is on green": the tower's states before steps of their own
         "so_states": 1}
#: Word classes that only ever join steps: a command is split there.
STEP_BREAKS = ("_THEN",)
#: Word classes dropped at either end of a part (", then" leaves a comma behind).
_JOINERS = ("_COMMA", "_AND")
END = "$END"
#: Parses kept, by word-class sequence.
CACHE_SIZE = 512


class _Lookahead(dict):
    """lark's Earley `predictions` (nonterminal -> rules to predict), filtered by the class
    of the word that comes next (`next_type`, set by the lexer as it hands out words): a
    predicted rule is kept when it can start with that word, or with nothing."""

    def __init__(self, predictions: dict, first: dict, nullable: set) -> None:
        super().__init__(predictions)
        self.first = {sym: {t.name for t in terms} for sym, terms in first.items()}
        self.nullable = nullable
        self.next_type = END
        self._cache: dict[tuple[Any, str], list] = {}

    def __getitem__(self, symbol: Any) -> list:
        key = (symbol, self.next_type)
        rules = self._cache.get(key)
        if rules is None:
            rules = self._cache[key] = [r for r in dict.__getitem__(self, symbol) if self._viable(r)]
        return rules

    def _viable(self, rule: Any) -> bool:
        for sym in rule.expansion:
            if sym.is_term:
                return sym.name == self.next_type
            if self.next_type in self.first.get(sym, ()):
                return True
            if sym not in self.nullable:
                return False
        return True  # every symbol can be empty: the rule may complete here


class _IndexedEarley(EarleyParser):
    """lark's Earley parser, its completer finding the items that wait on a finished symbol
    through an index of each finished Earley set (lark scans the whole set for each). The
    predictor and completer below are lark 1.x's, with that one change (marked)."""

    def parse(self, lexer: Any, start: Any) -> Any:
        self._index: dict[int, dict[Any, list]] = {}
        return super().parse(lexer, start)

    def _waiting(self, columns: list, k: int, symbol: Any) -> list:
        index = self._index.get(k)
        if index is None:
            index = self._index[k] = {}
            for item in columns[k]:
                if item.expect is not None:
                    index.setdefault(item.expect, []).append(item)
        return index.get(symbol, [])

    def predict_and_complete(self, i, to_scan, columns, transitives, node_cache):  # noqa: C901 - lark's
        held_completions = {}
        column = columns[i]
        items = deque(column)
        while items:
            item = items.pop()
            if item.is_complete:
                if item.node is None:
                    label = (item.s, item.start, i)
                    item.node = node_cache[label] if label in node_cache else node_cache.setdefault(
                        label, self.SymbolNode(*label))
                    item.node.add_family(item.s, item.rule, item.start, None, None)
                if item.rule.origin in transitives[item.start]:
                    transitive = transitives[item.start][item.s]
                    if transitive.previous in transitives[transitive.column]:
                        root_transitive = transitives[transitive.column][transitive.previous]
                    else:
                        root_transitive = transitive
                    new_item = Item(transitive.rule, transitive.ptr, transitive.start)
                    label = (root_transitive.s, root_transitive.start, i)
                    new_item.node = node_cache[label] if label in node_cache else node_cache.setdefault(
                        label, self.SymbolNode(*label))
                    new_item.node.add_path(root_transitive, item.node)
                    if new_item.expect in self.TERMINALS:
                        to_scan.add(new_item)
                    elif new_item not in column:
                        column.add(new_item)
                        items.append(new_item)
                else:
                    is_empty_item = item.start == i
                    if is_empty_item:
                        held_completions[item.rule.origin] = item.node
                    if item.start < i:  # changed: a finished set, through its index
                        originators = self._waiting(columns, item.start, item.s)
                    else:
                        originators = [o for o in columns[item.start] if o.expect is not None and o.expect == item.s]
                    for originator in originators:
                        new_item = originator.advance()
                        label = (new_item.s, originator.start, i)
                        new_item.node = node_cache[label] if label in node_cache else node_cache.setdefault(
                            label, self.SymbolNode(*label))
                        new_item.node.add_family(new_item.s, new_item.rule, i, originator.node, item.node)
                        if new_item.expect in self.TERMINALS:
                            to_scan.add(new_item)
                        elif new_item not in column:
                            column.add(new_item)
                            items.append(new_item)
            elif item.expect in self.NON_TERMINALS:
                new_items = []
                for rule in self.predictions[item.expect]:
                    new_items.append(Item(rule, 0, i))
                if item.expect in held_completions:
                    new_item = item.advance()
                    label = (new_item.s, item.start, i)
                    new_item.node = node_cache[label] if label in node_cache else node_cache.setdefault(
                        label, self.SymbolNode(*label))
                    new_item.node.add_family(new_item.s, new_item.rule, new_item.start, item.node,
                                             held_completions[item.expect])
                    new_items.append(new_item)
                for new_item in new_items:
                    if new_item.expect in self.TERMINALS:
                        to_scan.add(new_item)
                    elif new_item not in column:
                        column.add(new_item)
                        items.append(new_item)


class _WordLexer(Lexer):
    """Hands the lexicon's Words to the parser as tokens (type = the word class; positions
    = word indices in the whole command), and tells the predictor which class comes next."""

    #: lark's newest lexer interface: lark uses this class as it is, where older ones are
    #: wrapped in a class local to a lark function, which pickle cannot name.
    __future_interface__ = 2
    lookahead: _Lookahead | None = None

    def __init__(self, lexer_conf: Any) -> None:  # lark's interface
        pass

    def lex(self, lexer_state: Any, parser_state: Any) -> Iterator[Token]:  # type: ignore[override]
        data: Sequence[tuple[int, Word]] = lexer_state.text  # the (offset, Word) pairs given to parse
        for i, word in data:
            if self.lookahead is not None:
                self.lookahead.next_type = word.terminal
            yield _token(word, i)
        if self.lookahead is not None:
            self.lookahead.next_type = END


def _token(word: Word, i: int) -> Token:
    return Token(word.terminal, word.meaning, start_pos=i, end_pos=i + 1, line=1, column=i, end_line=1,
                 end_column=i + 1)


#: What the built parser depends on besides the grammar text: lark's and Python's versions
#: and this module (its classes are pickled with the parser).
_BUILT_FROM = (lark_package.__version__, ".".join(map(str, sys.version_info[:2])),
               hashlib.sha256(Path(__file__).read_bytes()).hexdigest())


@lru_cache(maxsize=1)
def parser() -> Lark:
    """The Earley parser of commands.lark with the speed-ups above: built once and kept on
    disk (`kept.load_or_build`), so that a run only unpickles it."""
    text = resources.files(__package__).joinpath("commands.lark").read_text()
    lark = kept.load_or_build("commands-parser", (text, *_BUILT_FROM), lambda: build_parser(text), Lark)
    _WordLexer.lookahead = lark.parser.parser.predictions  # a class attribute: not pickled
    return lark


def build_parser(text: str) -> Lark:
    """The Earley parser of grammar `text`, built from the text."""
    lark = Lark(text, parser="earley", lexer=_WordLexer, ambiguity="explicit", propagate_positions=True,
                start=["start", "continuation"])
    earley = lark.parser.parser
    earley.__class__ = _IndexedEarley
    earley.predictions = _Lookahead(earley.predictions, earley.FIRST, earley.NULLABLE)
    # What only building needed: half of what would be kept, and of its load time.
    for name in ("grammar", "source_grammar", "_parse_tree_builder"):
        delattr(lark, name)
    return lark


_CACHE: OrderedDict[tuple[str, tuple[str, ...]], list[Tree]] = OrderedDict()


def clear_cache() -> None:
    """Forget the parses kept (the language benchmark measures cold parses too)."""
    _CACHE.clear()


def parse(words: Sequence[Word]) -> list[Tree]:
    """The readings of the command (the MAX_READINGS simplest), simplest first."""
    return [tree for _, tree in readings(words)]


def readings(words: Sequence[Word], limit: int = MAX_READINGS) -> list[tuple[int, Tree]]:
    """The readings of the command with their costs (COSTS), simplest first (at most
    `limit`), each a tree with a `sequence` of steps; or GroundingError saying where the
    command stops making sense."""
    if not words:
        raise GroundingError("the command is empty: say what to do, e.g. \"put all blocks in the bowl\"")
    parts = _parts(words)
    per_part = [_parse_part(words, part, "start" if k == 0 else "continuation", limit) for k, part in enumerate(parts)]
    if len(parts) == 1:
        return per_part[0]
    combos: list[tuple[int, list[Tree]]] = [(0, [])]
    for part in per_part:
        combos = sorted(((c + k, trees + [t]) for c, trees in combos for k, t in part), key=lambda x: x[0])
        combos = combos[:limit]
    out = []
    for cost, trees in combos:  # the parts' steps as one sequence, a `part_break` where "then" was
        steps = []
        for k, tree in enumerate(trees):
            steps += ([Tree("part_break", [])] if k else []) + list(_sequence(tree).children)
        out.append((cost, Tree("start", [Tree("sequence", steps)])))
    return out


def _sequence(tree: Tree) -> Tree:
    node = tree.children[0] if tree.data == "start" else tree
    if node.data != "sequence":
        raise GroundingError("a question cannot be one step of a command")
    return node


def _parts(words: Sequence[Word]) -> list[list[int]]:
    """Word indices of the command's parts, split at STEP_BREAKS, joiners trimmed."""
    parts: list[list[int]] = [[]]
    for i, word in enumerate(words):
        if word.terminal in STEP_BREAKS:
            parts.append([])
        else:
            parts[-1].append(i)
    out = []
    for part in parts:
        while part and words[part[0]].terminal in _JOINERS:
            part = part[1:]
        while part and words[part[-1]].terminal in _JOINERS:
            part = part[:-1]
        if part:
            out.append(part)
    if not out:
        raise GroundingError("the command has no step to carry out")
    return out


def _parse_part(words: Sequence[Word], part: list[int], start: str, limit: int) -> list[tuple[int, Tree]]:
    key = (start, tuple(words[i].terminal for i in part), limit)
    trees = _CACHE.get(key)
    if trees is None:
        trees = _parse_fresh(words, part, start, limit)
        _CACHE[key] = trees
        while len(_CACHE) > CACHE_SIZE:
            _CACHE.popitem(last=False)
    else:
        _CACHE.move_to_end(key)
    return [(cost, _rebind(t, words, part)) for cost, t in trees]


def _parse_fresh(words: Sequence[Word], part: list[int], start: str, limit: int) -> list[tuple[int, Tree]]:
    """Trees whose token positions are offsets 0.. into the part (re-bound by `_rebind`)."""
    lark = parser()
    assert _WordLexer.lookahead is not None
    seq = [(k, words[i]) for k, i in enumerate(part)]
    _WordLexer.lookahead.next_type = seq[0][1].terminal  # the start symbol is predicted before the first word
    try:
        forest = lark.parse(seq, start=start)  # type: ignore[arg-type]
    except UnexpectedEOF:
        raise GroundingError(f"the command stops too early (after {_text(words, part)!r})") from None
    except UnexpectedToken as exc:
        raise GroundingError(_unexpected(words, part, exc)) from None
    except UnexpectedInput as exc:  # pragma: no cover - other lark input errors
        raise GroundingError(f"cannot read the command: {exc}") from None
    return _kbest(forest, {}, limit)


def _kbest(node: Any, memo: dict[int, list[tuple[int, Any]]], limit: int) -> list[tuple[int, Any]]:
    """The `limit` simplest trees (cost, tree) of an explicitly ambiguous parse tree
    (lark's `_ambig` nodes where readings part), simplest first (COSTS): each `_ambig`
    node keeps its simplest alternatives, each rule node the simplest combinations of its
    children's. Subtrees shared by several readings are expanded once (memo)."""
    if not isinstance(node, Tree):
        return [(0, node)]
    key = id(node)
    if key in memo:
        return memo[key]
    if node.data == "_ambig":
        out = sorted((x for child in node.children for x in _kbest(child, memo, limit)), key=lambda x: x[0])[:limit]
    else:
        combos: list[tuple[int, list[Any]]] = [(COSTS.get(str(node.data), 0), [])]
        for child in node.children:
            alternatives = _kbest(child, memo, limit)
            if len(alternatives) == 1:
                cost, tree = alternatives[0]
                combos = [(c + cost, kids + [tree]) for c, kids in combos]
            else:
                combos = sorted(((c + cost, kids + [tree]) for c, kids in combos for cost, tree in alternatives),
                                key=lambda x: x[0])[:limit]
        out = [(cost, Tree(node.data, kids, node.meta)) for cost, kids in combos]
    memo[key] = out
    return out


def _rebind(tree: Tree, words: Sequence[Word], part: list[int]) -> Tree:
    """A cached tree with its tokens and positions taken from this command's words."""
    children = [_token(words[part[c.start_pos]], part[c.start_pos]) if isinstance(c, Token)
                else _rebind(c, words, part) for c in tree.children]
    out = Tree(tree.data, children)
    meta = tree.meta
    if not getattr(meta, "empty", True):
        out.meta.empty = False
        out.meta.start_pos = part[meta.start_pos]
        out.meta.end_pos = part[meta.end_pos - 1] + 1
    return out


def _text(words: Sequence[Word], part: Sequence[int] | None = None) -> str:
    idx = part if part is not None else range(len(words))
    return " ".join(words[i].text for i in idx)


def _unexpected(words: Sequence[Word], part: list[int], exc: UnexpectedToken) -> str:
    """'cannot read "on" after "put the red block"': the first word no rule continues with."""
    at = exc.token.start_pos if isinstance(exc.token.start_pos, int) else len(part)
    if exc.token.type == END or at >= len(part):
        return f"the command stops too early (after {_text(words, part)!r})"
    before = _text(words, part[:at])
    word = words[part[at]].text
    return f"cannot read {word!r} after {before!r}" if before else f"cannot start a command with {word!r}"

"""The tabletop family's command set: seeded commands, each written beside its expected goals.

A category is a kind of task (block on block, matching colours, a tower with a named top,
...): how its scene is set up (tabletop scene options), a few ways people phrase it, and
the goals a careful person means by each phrasing, in the goal language
(docs/goal-language.md). `tabletop_trial(seed, category)` draws the colours, the
phrasing and the details (a place, a tower's height) from the seed. The phrasings are
our own, written in the style of the tabletop benchmarks (Code as Policies'
blocks-and-bowls tasks, CLIPort/Ravens, LoHoRavens, SayCan's tabletop).

This is the referee's side of a trial: what is expected never comes from the brain's
grounding, and nothing here imports it. To add a category, write one function
`(rng, seed) -> (scene options, command, goals)` and register it with `@_category`
(docs/sim.md, "Command set").
"""
from __future__ import annotations

import math
import zlib
from dataclasses import dataclass, field
from typing import Any, Callable, Iterable, Sequence

import numpy as np

from bt_arbrain.goal_language import LINE_SIDES, PLACE_NAMES

from ..places import CORNERS, named_point
from ..scenes.pick_place import DISTRACTORS
from ..scenes.tabletop import COLORS

Goal = dict[str, Any]
Made = tuple[dict[str, str], str, list[Goal]]


@dataclass(frozen=True)
class TabletopTrial:
    """One command of the set: its category, the seed it was drawn from (build the scene
    with the same seed), the tabletop scene options (strings, as --scene-opt), the command
    and the expected task in the goal language ({"goals": [...]}, JSON-able)."""

    category: str
    seed: int
    scene_options: dict[str, str]
    command: str
    expected: dict[str, Any]


@dataclass(frozen=True)
class Category:
    """A kind of tabletop task: name, one-line description, its maker and whether it is one
    of issue 13's success targets (the others are extra combinations)."""

    name: str
    description: str
    make: Callable[[np.random.Generator, int], Made] = field(repr=False)
    target: bool = True


CATEGORIES: dict[str, Category] = {}


def _category(name: str, description: str, target: bool = True) -> Callable:
    def register(make: Callable[[np.random.Generator, int], Made]) -> Callable:
        CATEGORIES[name] = Category(name, description, make, target)
        return make
    return register


# -- small helpers ------------------------------------------------------------------------
def _colors(rng: np.random.Generator, n: int) -> list[str]:
    """n different colours, in a seeded order."""
    return [COLORS[int(k)] for k in rng.choice(len(COLORS), size=n, replace=False)]


def _pick(rng: np.random.Generator, options: Sequence[Any]) -> Any:
    return options[int(rng.integers(len(options)))]


def _shuffled(rng: np.random.Generator, items: Sequence[str]) -> list[str]:
    return [items[int(k)] for k in rng.permutation(len(items))]


def _scene(blocks: Sequence[str], bowls: Sequence[str] = (), **extra: Any) -> dict[str, str]:
    """Tabletop scene options as strings (empty ones left out)."""
    out = {"blocks": ",".join(blocks)}
    if bowls:
        out["bowls"] = ",".join(bowls)
    out.update({k: str(v) for k, v in extra.items() if v not in (None, "", 0)})
    return out


def _block(color: str) -> str:
    return f"{color}_block"


def _bowl(color: str) -> str:
    return f"{color}_bowl"


def _on(obj: Any, support: Any) -> Goal:
    return {"relation": "on", "object": obj, "support": support}


def _in(obj: Any, container: Any) -> Goal:
    return {"relation": "in", "object": obj, "container": container}


def _at(obj: Any, place: Any) -> Goal:
    return {"relation": "at", "object": obj, "place": place}


def _listing(colors: Sequence[str]) -> str:
    """"red", "red and green", "red, green and blue"."""
    return colors[0] if len(colors) == 1 else ", ".join(colors[:-1]) + " and " + colors[-1]


def _tower(levels: Sequence[Any]) -> list[Goal]:
    """A tower from the top down as a chain of `on`: levels[0] on levels[1] on ..."""
    return [_on(a, b) for a, b in zip(levels[:-1], levels[1:])]


def _open_levels(candidates: Sequence[str], n: int, group: str = "tower") -> list[Goal]:
    """n open tower levels over the candidates: vars l1..ln, pairwise distinct."""
    return [{"one_of": list(candidates), "var": f"l{k + 1}", "distinct": group} for k in range(n)]


def _free(place: str) -> str:
    """The scene option value keeping a named place free at the start."""
    x, y = named_point(place)
    return f"{x:g},{y:g}"


def _place_phrase(rng: np.random.Generator, name: str) -> str:
    """How people name a place: "the top left corner", "the middle of the table", ..."""
    if name == "middle":
        return _pick(rng, ("the middle", "the middle of the table", "the center of the table"))
    if name.endswith("side"):
        return _pick(rng, (f"the {name}", f"the {name} of the table"))
    return f"the {name}"


# -- the categories ---------------------------------------------------------------------------
@_category("block_on_block", "one block on another, among 3-4 blocks (a bowl and a distractor may be about)")
def _block_on_block(rng: np.random.Generator, seed: int) -> Made:
    blocks = _colors(rng, int(rng.integers(3, 5)))
    a, b = blocks[0], blocks[1]
    bowls = _colors(rng, int(rng.integers(0, 2)))
    command = _pick(rng, ("put the {a} block on the {b} block", "stack the {a} block on top of the {b} block",
                          "place the {a} block onto the {b} one", "pick up the {a} block and set it on the {b} block",
                          "could you put the {a} block on top of the {b} block?")).format(a=a, b=b)
    scene = _scene(_shuffled(rng, blocks), bowls, distractors=int(rng.integers(0, 2)))
    return scene, command, [_on(_block(a), _block(b))]


@_category("block_on_bowl", "one block on a bowl (it rests on the bowl's floor, near its centre), 2 bowls")
def _block_on_bowl(rng: np.random.Generator, seed: int) -> Made:
    blocks = _colors(rng, int(rng.integers(2, 4)))
    bowls = _colors(rng, 2)
    a, b = blocks[0], bowls[0]
    command = _pick(rng, ("put the {a} block on the {b} bowl", "place the {a} block on top of the {b} bowl",
                          "set the {a} block down on the {b} bowl")).format(a=a, b=b)
    return _scene(_shuffled(rng, blocks), _shuffled(rng, bowls)), command, [_on(_block(a), _bowl(b))]


@_category("block_in_bowl", "1-3 named blocks into one bowl (others may stay out), 1-2 bowls")
def _block_in_bowl(rng: np.random.Generator, seed: int) -> Made:
    n = 1 + seed % 3  # 1, 2, 3 blocks in turn over the seeds
    extra = int(rng.integers(0, 2))
    blocks = _colors(rng, n + extra)
    bowls = _colors(rng, int(rng.integers(1, 3)))
    moved, bowl = blocks[:n], bowls[0]
    if n == 1:
        command = _pick(rng, ("put the {a} block in the {b} bowl", "drop the {a} block into the {b} bowl",
                              "place the {a} block inside the {b} bowl")).format(a=moved[0], b=bowl)
    elif extra == 0:
        command = _pick(rng, ("put all the blocks in the {b} bowl", "put the {l} blocks in the {b} bowl",
                              "place every block into the {b} bowl")).format(l=_listing(moved), b=bowl)
    else:
        command = _pick(rng, ("put the {l} blocks in the {b} bowl", "move the {l} blocks into the {b} bowl",
                              "place the {l} blocks inside the {b} bowl")).format(l=_listing(moved), b=bowl)
    scene = _scene(_shuffled(rng, blocks), _shuffled(rng, bowls), distractors=int(rng.integers(0, 2)))
    return scene, command, [_in(_block(c), _bowl(bowl)) for c in moved]


@_category("block_at_place", "one block to a named place, the nine places in turn over the seeds, 3 blocks")
def _block_at_place(rng: np.random.Generator, seed: int) -> Made:
    place = PLACE_NAMES[seed % len(PLACE_NAMES)]
    blocks = _colors(rng, 3)
    a = blocks[0]
    where = _place_phrase(rng, place)
    command = _pick(rng, ("move the {a} block to {p}", "put the {a} block at {p}", "slide the {a} block over to {p}",
                          "bring the {a} block to {p}")).format(a=a, p=where)
    # The place starts free (as if a block stood there), so no trial starts done.
    return _scene(_shuffled(rng, blocks), free=_free(place)), command, [_at(_block(a), place)]


@_category("matching_colors", "3 blocks and 3 bowls of the same colours: each block in its colour's bowl")
def _matching_colors(rng: np.random.Generator, seed: int) -> Made:
    colors = _colors(rng, 3)
    command = _pick(rng, ("put each block in the bowl of the same colour",
                          "put the blocks in the bowls with matching colours",
                          "sort the blocks into the bowls by colour",
                          "place every block into the bowl that matches its colour"))
    goals = [_in(_block(c), _bowl(c)) for c in colors]
    return _scene(_shuffled(rng, colors), _shuffled(rng, colors)), command, goals


@_category("mismatched_colors", "3 blocks and 3 bowls of the same colours: each block in a bowl of another colour "
                                "(one per bowl where the sentence says so)")
def _mismatched_colors(rng: np.random.Generator, seed: int) -> Made:
    colors = _colors(rng, 3)
    one_per_bowl = bool(rng.integers(0, 2))
    if one_per_bowl:
        command = _pick(rng, ("put each block in a different bowl, never the one of its own colour",
                              "put every block into a bowl that does not match its colour, one block per bowl"))
    else:
        command = _pick(rng, ("put each block in a bowl of a different colour",
                              "place every block in a bowl whose colour differs from the block's"))
    goals = []
    for c in colors:
        term: dict[str, Any] = {"one_of": [_bowl(o) for o in colors if o != c]}
        if one_per_bowl:
            term["distinct"] = "bowl"
        goals.append(_in(_block(c), term))
    return _scene(_shuffled(rng, colors), _shuffled(rng, colors)), command, goals


@_category("different_corners", "4 blocks, one in each corner (which block where is open)")
def _different_corners(rng: np.random.Generator, seed: int) -> Made:
    blocks = _colors(rng, 4)
    command = _pick(rng, ("put the blocks in different corners", "move each block to its own corner of the table",
                          "spread the blocks out so that there is one in every corner",
                          "put one block in each corner"))
    goals = [_at(_block(c), {"one_of": list(CORNERS), "distinct": "corner"}) for c in blocks]
    return _scene(_shuffled(rng, blocks)), command, goals


def _tower_named(rng: np.random.Generator, n: int, end: str) -> Made:
    """A tower of n blocks with its bottom or top block named: the scene has the n blocks
    (the command says "the blocks") or one more (the command lists them)."""
    extra = int(rng.integers(0, 2))
    blocks = _colors(rng, n + extra)
    used, named = blocks[:n], blocks[0]
    others = [_block(c) for c in used[1:]]
    if extra:
        which = f"the {_listing(_shuffled(rng, used))} blocks"
    else:
        which = _pick(rng, ("the blocks", "all the blocks", "all {n} blocks")).format(n=n)
    if end == "bottom":
        command = _pick(rng, ("stack {w} into one tower with the {a} block at the bottom",
                              "build a tower out of {w} on top of the {a} block",
                              "make a single stack of {w}, the {a} one at the bottom")).format(w=which, a=named)
        goals = _tower([*reversed(_open_levels(others, n - 1)), _block(named)])
    else:
        command = _pick(rng, ("stack {w} with the {a} one on top",
                              "build one tower out of {w} and put the {a} block on top",
                              "make a tower of {w}, with the {a} block at the top")).format(w=which, a=named)
        goals = _tower([_block(named), *_open_levels(others, n - 1)])
    return _scene(_shuffled(rng, blocks)), command, goals


@_category("tower_3_named_bottom", "3 blocks in one tower, the bottom block named, the order above it open")
def _tower_3_bottom(rng: np.random.Generator, seed: int) -> Made:
    return _tower_named(rng, 3, "bottom")


@_category("tower_3_named_top", "3 blocks in one tower, the top block named, the order below it open")
def _tower_3_top(rng: np.random.Generator, seed: int) -> Made:
    return _tower_named(rng, 3, "top")


@_category("tower_4_named_bottom", "4 blocks in one tower, the bottom block named, the order above it open")
def _tower_4_bottom(rng: np.random.Generator, seed: int) -> Made:
    return _tower_named(rng, 4, "bottom")


@_category("tower_4_named_top", "4 blocks in one tower, the top block named, the order below it open")
def _tower_4_top(rng: np.random.Generator, seed: int) -> Made:
    return _tower_named(rng, 4, "top")


@_category("line_along_side", "3-4 blocks in a line along one side (the four sides in turn), order open")
def _line_along_side(rng: np.random.Generator, seed: int) -> Made:
    side = LINE_SIDES[seed % len(LINE_SIDES)]
    n = int(rng.integers(3, 5))
    blocks = _colors(rng, n)
    where = _pick(rng, (f"the {side}", f"the {side} of the table"))
    command = _pick(rng, ("line the blocks up along {s}", "put the blocks in a row along {s}",
                          "arrange the blocks in a line on {s}")).format(s=where)
    points = [{"along": side, "index": k, "count": n} for k in range(n)]
    goals = [_at(_block(c), {"one_of": points, "distinct": "line"}) for c in blocks]
    return _scene(_shuffled(rng, blocks)), command, goals


@_category("line_in_order", "3-4 blocks in a line along one side in a named order ('from left to right: red, "
                           "green, blue'), either way along the side", target=False)
def _line_in_order(rng: np.random.Generator, seed: int) -> Made:
    side = LINE_SIDES[seed % len(LINE_SIDES)]
    n = int(rng.integers(3, 5))
    blocks = _colors(rng, n)  # in the order said
    # Point 0 of a line is its bottom end (left / right side) or its right end (top / bottom
    # side): docs/goal-language.md. The order said runs from `start`.
    ends = ("bottom", "top") if side in ("left side", "right side") else ("right", "left")
    start, end = ends if rng.integers(2) else ends[::-1]
    listed = ", ".join(blocks[:-1]) + " and " + blocks[-1]
    command = _pick(rng, ("line up the {l} blocks along the {s} from {a} to {b}",
                          "put the blocks in a row along the {s}, from {a} to {b}: {c}",
                          "arrange the blocks in a line on the {s} of the table from the {a} to the {b}: {c}"))
    command = command.format(l=listed, s=side, a=start, b=end, c=", ".join(blocks))
    from_zero = blocks if start == ends[0] else blocks[::-1]
    goals = [_at(_block(c), {"along": side, "index": k, "count": n}) for k, c in enumerate(from_zero)]
    return _scene(_shuffled(rng, blocks)), command, goals


@_category("sussman", "the Sussman anomaly: C starts on A; the goal is A on B on C")
def _sussman(rng: np.random.Generator, seed: int) -> Made:
    a, b, c = _colors(rng, 3)
    command = _pick(rng, ("put the {a} block on the {b} block and the {b} block on the {c} block",
                          "stack the blocks so that {a} is on {b} and {b} is on {c}",
                          "build a tower with the {c} block at the bottom, the {b} one in the middle "
                          "and the {a} one on top"))
    scene = _scene(_shuffled(rng, [a, b, c]), stacks=f"{c}/{a}")
    return scene, command.format(a=a, b=b, c=c), _tower([_block(a), _block(b), _block(c)])


# -- extra combinations (beyond issue 13's targets) --------------------------------------------
@_category("any_blocks_in_bowl", "any two of 3-4 blocks in a bowl (which two is open)", target=False)
def _any_blocks_in_bowl(rng: np.random.Generator, seed: int) -> Made:
    blocks = _colors(rng, int(rng.integers(3, 5)))
    bowls = _colors(rng, int(rng.integers(1, 3)))
    command = _pick(rng, ("put any two blocks in the {b} bowl", "put two of the blocks into the {b} bowl",
                          "drop a couple of blocks in the {b} bowl")).format(b=bowls[0])
    term = {"one_of": [_block(c) for c in blocks], "distinct": "pair"}
    goals = [_in(term, _bowl(bowls[0])) for _ in range(2)]
    return _scene(_shuffled(rng, blocks), _shuffled(rng, bowls)), command, goals


@_category("tower_at_place", "all 3 blocks stacked at a named place with a named top block", target=False)
def _tower_at_place(rng: np.random.Generator, seed: int) -> Made:
    blocks = _colors(rng, 3)
    top = blocks[0]
    place = _pick(rng, ("middle", *CORNERS))
    command = _pick(rng, ("stack all the blocks in {p} with the {a} one on top",
                          "build a tower of the blocks at {p}, {a} on top")).format(p=_place_phrase(rng, place), a=top)
    levels = _open_levels([_block(c) for c in blocks[1:]], 2)
    goals = _tower([_block(top), *levels]) + [_at(dict(levels[-1]), place)]
    return _scene(_shuffled(rng, blocks), free=_free(place)), command, goals


@_category("two_stacks", "two named blocks each on another named one (two stacks of two), 4 blocks", target=False)
def _two_stacks(rng: np.random.Generator, seed: int) -> Made:
    a, b, c, d = _colors(rng, 4)
    command = _pick(rng, ("stack the {a} block on the {b} block and the {c} block on the {d} block",
                          "put the {a} block on top of the {b} one, and the {c} one on top of the {d} one",
                          "stack the {a} block on the {b} block, then the {c} block on the {d} block"))
    scene = _scene(_shuffled(rng, [a, b, c, d]), _colors(rng, int(rng.integers(0, 2))))
    return scene, command.format(a=a, b=b, c=c, d=d), [_on(_block(a), _block(b)), _on(_block(c), _block(d))]


@_category("round_in_bowl", "a cylinder or a sphere (a distractor) into a bowl, among blocks and the other distractors",
           target=False)
def _round_in_bowl(rng: np.random.Generator, seed: int) -> Made:
    n = int(rng.integers(1, len(DISTRACTORS) + 1))
    color, shape, _ = DISTRACTORS[int(rng.integers(0, n))]
    blocks = _colors(rng, int(rng.integers(2, 4)))
    bowl = _colors(rng, 1)[0]
    noun = _pick(rng, ("ball", "sphere")) if shape == "sphere" else "cylinder"
    command = _pick(rng, ("put the {c} {s} in the {b} bowl", "drop the {c} {s} into the {b} bowl",
                          "place the {c} {s} inside the {b} bowl")).format(c=color, s=noun, b=bowl)
    scene = _scene(_shuffled(rng, blocks), [bowl], distractors=n)
    return scene, command, [_in(f"{color}_{shape}", _bowl(bowl))]


@_category("two_per_bowl", "two blocks (which ones open, all different) in each of 2 bowls, 4-5 blocks", target=False)
def _two_per_bowl(rng: np.random.Generator, seed: int) -> Made:
    blocks = _colors(rng, int(rng.integers(4, 6)))
    bowls = _colors(rng, 2)
    command = _pick(rng, ("put two blocks in every bowl", "put two blocks into each bowl",
                          "place two of the blocks in each bowl"))
    term = {"one_of": [_block(c) for c in blocks], "distinct": "blocks"}
    goals = [_in(dict(term), _bowl(b)) for b in bowls for _ in range(2)]
    return _scene(_shuffled(rng, blocks), _shuffled(rng, bowls)), command, goals


@_category("where_was", "a block into a bowl, another block to where the first one stood (pinned), 3-4 blocks",
           target=False)
def _where_was(rng: np.random.Generator, seed: int) -> Made:
    a, b, *others = _colors(rng, int(rng.integers(3, 5)))
    bowl = _colors(rng, 1)[0]
    pa = _SWAP_GRID[int(rng.integers(len(_SWAP_GRID)))]
    command = _pick(rng, ("put the {a} block in the {w} bowl and put the {b} block where the {a} one was",
                          "move the {a} block into the {w} bowl, then put the {b} block where the {a} block used "
                          "to be")).format(a=a, b=b, w=bowl)
    scene = _scene(_shuffled(rng, [a, b, *others]), [bowl], at=f"{a}:{pa[0]:g},{pa[1]:g}")
    return scene, command, [_in(_block(a), _bowl(bowl)), _at(_block(b), list(pa))]


@_category("stack_two_on_one", "two named blocks put on a third: a tower on it, the order of the two open, 3-4 "
                               "blocks", target=False)
def _stack_two_on_one(rng: np.random.Generator, seed: int) -> Made:
    a, b, c, *others = _colors(rng, int(rng.integers(3, 5)))
    command = _pick(rng, ("put the {a} and {b} blocks on the {c} block",
                          "put the {a} block and the {b} block on the {c} block, one on top of the other"))
    levels = _open_levels([_block(a), _block(b)], 2)
    goals = _tower([*levels, _block(c)])
    return _scene(_shuffled(rng, [a, b, c, *others])), command.format(a=a, b=b, c=c), goals


@_category("move_tower", "a tower of 2-3 blocks moved to a named place, rebuilt there in the same order", target=False)
def _move_tower(rng: np.random.Generator, seed: int) -> Made:
    n = 2 + seed % 2
    blocks = _colors(rng, n + int(rng.integers(1, 3)))
    tower = blocks[:n]  # top first
    place = _pick(rng, ("middle", *CORNERS))
    noun = _pick(rng, ("tower", "stack"))
    command = _pick(rng, ("move the {t} to {p}", "put the {t} in {p}", "carry the whole {t} over to {p}",
                          "relocate the {t} to {p}")).format(t=noun, p=_place_phrase(rng, place))
    goals = _tower([_block(c) for c in tower]) + [_at(_block(tower[-1]), place)]
    scene = _scene(_shuffled(rng, blocks), _colors(rng, int(rng.integers(0, 2))), stacks="/".join(tower),
                   free=_free(place))
    return scene, command, goals


@_category("reverse_tower", "a tower of 2-3 blocks rebuilt upside down (the top block at the bottom), 1-2 more "
                           "blocks, 0-1 bowls", target=False)
def _reverse_tower(rng: np.random.Generator, seed: int) -> Made:
    n = 2 + seed % 2
    blocks = _colors(rng, n + int(rng.integers(1, 3)))
    tower = blocks[:n]  # top first
    noun = _pick(rng, ("tower", "stack"))
    command = _pick(rng, ("reverse the {t}", "turn the {t} upside down", "flip the {t}",
                          "rebuild the {t} in reverse order", "reverse the order of the blocks in the {t}"))
    goals = _tower([_block(c) for c in reversed(tower)])  # the old bottom on top
    scene = _scene(_shuffled(rng, blocks), _colors(rng, int(rng.integers(0, 2))), stacks="/".join(tower))
    return scene, command.format(t=noun), goals


@_category("conditional", "'if the X bowl is empty, put the A block in it, then put C on D': one bowl holds a "
                         "block, the other not; the condition is about either (so it holds on half the seeds)",
           target=False)
def _conditional(rng: np.random.Generator, seed: int) -> Made:
    a, held, c, d = _colors(rng, 4)
    empty, full = _colors(rng, 2)
    asked = empty if seed % 2 == 0 else full
    command = _pick(rng, ("if the {b} bowl is empty, put the {a} block in it, then put the {c} block on the {d} block",
                          "if there is nothing in the {b} bowl, put the {a} block in it; after that, stack the {c} "
                          "block on the {d} block"))
    goals = [_in(_block(a), _bowl(asked))] if asked == empty else []
    goals.append(_on(_block(c), _block(d)))
    scene = _scene(_shuffled(rng, [a, held, c, d]), _shuffled(rng, [empty, full]), inbowl=f"{held}/{full}")
    return scene, command.format(a=a, b=asked, c=c, d=d), goals


#: Points (m) a swapped block may be pinned to: a 5 cm grid inside the place rectangle.
_SWAP_GRID = [(x, y) for x in (0.42, 0.47, 0.52, 0.57, 0.62) for y in (-0.20, -0.15, -0.10, -0.05, 0.0, 0.05, 0.10,
                                                                        0.15, 0.20)]


@_category("swap", "two blocks trade places: both on the table (pinned, so the points are known), both in bowls, "
                   "or one in a bowl and one on the table", target=False)
def _swap(rng: np.random.Generator, seed: int) -> Made:
    a, b, *others = _colors(rng, int(rng.integers(3, 5)))
    where = ("table", "bowls", "mixed")[seed % 3]
    bowls = _colors(rng, 2) if where != "table" else _colors(rng, int(rng.integers(0, 2)))
    pa, pb = (0.0, 0.0), (0.0, 0.0)
    while math.dist(pa, pb) < 0.15:
        pa, pb = (_SWAP_GRID[int(k)] for k in rng.choice(len(_SWAP_GRID), size=2, replace=False))
    if where == "table":
        extra = {"at": f"{a}:{pa[0]:g},{pa[1]:g}+{b}:{pb[0]:g},{pb[1]:g}"}
        goals = [_at(_block(a), list(pb)), _at(_block(b), list(pa))]
    elif where == "bowls":
        extra = {"inbowl": f"{a}/{bowls[0]}+{b}/{bowls[1]}"}
        goals = [_in(_block(a), _bowl(bowls[1])), _in(_block(b), _bowl(bowls[0]))]
    else:
        extra = {"inbowl": f"{a}/{bowls[0]}", "at": f"{b}:{pb[0]:g},{pb[1]:g}"}
        goals = [_at(_block(a), list(pb)), _in(_block(b), _bowl(bowls[0]))]
    phrasings = ["swap the {a} and {b} blocks", "switch the {a} block with the {b} one",
                 "exchange the positions of the {a} block and the {b} block",
                 "make the {a} and {b} blocks trade places", "the {a} block and the {b} block should swap places"]
    if where == "bowls":
        phrasings.append("swap the blocks in the {x} and {y} bowls")
    command = _pick(rng, phrasings).format(a=a, b=b, x=bowls[0] if bowls else "", y=bowls[1] if len(bowls) > 1 else "")
    scene = _scene(_shuffled(rng, [a, b, *others]), _shuffled(rng, bowls), **extra)
    return scene, command, goals


#: The categories issue 13 sets success targets for (the default set of a campaign).
TARGET_CATEGORIES: tuple[str, ...] = tuple(name for name, c in CATEGORIES.items() if c.target)


def tabletop_trial(seed: int, category: str | None = None) -> TabletopTrial:
    """The trial of a seed: `category`, or (None) the target category seed % their number.
    Deterministic: the draws come from SeedSequence([seed, crc32(category)]), so adding a
    category changes no other category's trials. ValueError for an unknown category."""
    name = TARGET_CATEGORIES[seed % len(TARGET_CATEGORIES)] if category is None else category
    if name not in CATEGORIES:
        raise ValueError(f"unknown tabletop category {name!r} (known: {', '.join(CATEGORIES)})")
    rng = np.random.default_rng(np.random.SeedSequence([int(seed), zlib.crc32(name.encode())]))
    scene, command, goals = CATEGORIES[name].make(rng, int(seed))
    return TabletopTrial(name, int(seed), scene, command, {"goals": goals})


def tabletop_trials(seeds: Iterable[int], categories: Iterable[str] | None = None) -> list[TabletopTrial]:
    """Every (category, seed) trial, categories outer (default TARGET_CATEGORIES)."""
    names = list(TARGET_CATEGORIES if categories is None else categories)
    seeds = list(seeds)
    return [tabletop_trial(s, c) for c in names for s in seeds]

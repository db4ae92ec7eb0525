"""The lexicon of the rules grounder: every word it knows, the word class (a terminal of
the grammar, `grammar/commands.lark`) each belongs to, and what it means.

A command is read in three steps, each in its own place:

1. here, `tokenize`: the text becomes a list of `Word`s. Spelling is normalised first
   (case, contractions, "top-left", "5cm"), then multi-word expressions are matched
   longest first ("on top of", "other than", "get rid of", "how many"), then single
   words. Politeness and filler ("please", "could you", "go ahead and") are dropped here.
   A long word one typo away from exactly one known word is read as that word; any other
   word the lexicon does not know is a refusal that names it, before any parsing;
2. the grammar arranges word classes into constructions (`grammar/commands.lark`);
3. the reader (`reader.py`) turns a parse into the command's meaning (`meaning.py`), and
   the interpreter (`interpreter.py`, with `phrases.py` for object phrases) turns that
   into goals of the goal language, against the scene.

To add a word, add it to the table of its class below (a synonym takes the meaning of the
word it stands for: "violet" means "purple"). A new class needs a terminal in the grammar.
Terminal names starting with "_" are connectors the parse tree leaves out.
"""
from __future__ import annotations

import re
from dataclasses import dataclass, replace
from typing import Iterable

from .base import GroundingError


class UnknownWord(GroundingError):
    """A word the lexicon cannot place (`word`, as written); `first`: no other word came
    before it (the command starts with it, so it has no action verb I know)."""

    def __init__(self, word: str, first: bool, like: str = "") -> None:
        hint = f" (did you mean {like!r}?)" if like else \
            " (no action verb I know, e.g. put, stack, build, line up, sort, clean)" if first else ""
        super().__init__(f"unknown word {word!r}{hint}")
        self.word = word
        self.first = first
        self.like = like


@dataclass(frozen=True)
class Word:
    """One token of a command: its grammar terminal, its meaning (a normalised value: the
    concept of a noun, the colour, the number) and the text it was read from."""

    terminal: str
    meaning: str
    text: str
    plural: bool = False
    typo: str = ""  # the word as written when it was read as `text`, one typo away


# ---- the open classes -------------------------------------------------------------------------
#: The colours objects come in (tabletop blocks and bowls, the white pick-place bowl and board).
COLORS = ("red", "green", "blue", "yellow", "orange", "purple", "pink", "cyan", "brown", "gray", "white", "black",
          "tan")
#: Colour words people use for them. Vague or figurative colours ("sun-coloured") are unknown
#: words, refused by name.
COLOR_SYNONYMS = {"grey": "gray", "violet": "purple", "lilac": "purple", "lavender": "purple", "magenta": "pink",
                  "crimson": "red", "scarlet": "red", "navy": "blue", "azure": "blue", "turquoise": "cyan",
                  "aqua": "cyan", "teal": "cyan", "golden": "yellow", "gold": "yellow", "beige": "tan",
                  # "-ish": a colour said loosely is still that colour
                  "reddish": "red", "greenish": "green", "bluish": "blue", "blueish": "blue", "yellowish": "yellow",
                  "orangish": "orange", "orangey": "orange", "purplish": "purple", "pinkish": "pink",
                  "brownish": "brown", "grayish": "gray", "greyish": "gray", "whitish": "white",
                  "blackish": "black"}
#: Colour families people name (the painter's colour wheel: red, yellow and blue primary,
#: their mixtures secondary; red to yellow warm, green to purple cool): a COLOR word that
#: stands for any of its colours ("the warm-coloured blocks").
COLOR_GROUPS = {"warm": ("red", "orange", "yellow", "pink"), "cool": ("green", "blue", "purple", "cyan"),
                "primary": ("red", "yellow", "blue"), "secondary": ("green", "orange", "purple")}
#: The colour of a concept whose objects the scene reports without one (the pick-place bowl
#: and the board are white; bricks are tan): what "the white bowl" can still refer to.
CONCEPT_COLORS = {"bowl": "white", "board": "white", "brick": "tan"}

#: Nouns (singular) -> concept. "thing" is any object that can be carried.
NOUNS = {"block": "block", "cube": "block", "box": "block", "brick": "brick", "bowl": "bowl", "container": "bowl",
         "dish": "bowl", "board": "board", "whiteboard": "board", "eraser": "eraser", "cylinder": "cylinder",
         "sphere": "sphere", "ball": "sphere", "object": "thing", "thing": "thing", "item": "thing", "piece": "thing",
         "toy": "thing"}
#: Concepts that are places or fixtures, never "things" to carry (catalog.NOT_GRASPABLE and
#: tools): what "everything" and "object" leave out.
NOT_THINGS = ("bowl", "board", "table", "eraser")

#: Verbs by the construction they head (the terminal); every form listed is an imperative.
VERBS: dict[str, tuple[str, ...]] = {
    "PUT": ("put", "place", "move", "set", "drop", "bring", "carry", "transfer", "relocate", "shift", "slide",
            "push", "get", "throw", "toss", "pop", "deposit", "insert", "stick", "position", "lay", "return", "deliver",
            "send", "tidy", "add", "chuck", "plop", "stash"),
    "TAKE": ("take", "pick", "grab", "lift", "fetch", "grasp", "hold", "collect"),
    "STACK": ("stack", "pile", "heap"),
    "BUILD": ("build", "make", "assemble", "construct", "form", "create", "erect"),
    "CLEAN": ("clean", "wipe", "erase", "scrub", "clear", "rub", "polish", "wash"),
    "REMOVE": ("remove", "eliminate"),
    "LINE": ("line",),
    "ARRANGE": ("arrange", "align", "organize", "organise"),
    "SORT": ("sort", "group"),
    "MATCH": ("match", "matches", "pair"),
    "FILL": ("fill", "load"),
    "SPREAD": ("spread", "scatter", "distribute", "disperse"),
    "USE": ("use",),
    "LEAVE": ("leave", "keep"),
    "UNSTACK": ("unstack", "dismantle", "disassemble"),
    "TOUCH": ("touch", "disturb"),
    "COUNT": ("count",),
    "SWAP": ("swap", "switch", "exchange", "interchange", "trade"),
    "REVERSE": ("reverse", "invert", "flip"),
}
#: Superlatives -> what they order by (phrases.SUPERLATIVES).
SUPERLATIVES = {"closest": "near", "nearest": "near", "farthest": "far", "furthest": "far", "farther": "far",
                "further": "far", "leftmost": "left",
                "rightmost": "right", "topmost": "top", "uppermost": "top", "bottommost": "bottom",
                "lowermost": "bottom", "highest": "high", "lowest": "low"}
#: Size words: every block has the same size, so an order by size is refused (interpreter).
SIZES = ("largest", "biggest", "smallest", "tallest", "shortest", "heaviest", "lightest", "big", "small", "large",
         "little", "tiny", "huge", "bigger", "smaller", "larger")
NUMBERS = {w: i for i, w in enumerate(("zero", "one", "two", "three", "four", "five", "six", "seven", "eight",
                                       "nine", "ten", "eleven", "twelve"))}
ORDINALS = {"second": 2, "third": 3, "fourth": 4, "fifth": 5, "sixth": 6, "2nd": 2, "3rd": 3, "4th": 4,
            "5th": 5, "6th": 6}
#: Length units -> metres.
UNITS = {"cm": 0.01, "centimeter": 0.01, "centimetre": 0.01, "centimeters": 0.01, "centimetres": 0.01,
         "mm": 0.001, "millimeter": 0.001, "millimetre": 0.001, "millimeters": 0.001, "millimetres": 0.001,
         "m": 1.0, "meter": 1.0, "metre": 1.0, "meters": 1.0, "metres": 1.0, "inch": 0.0254, "inches": 0.0254}
#: What is wiped off a board.
INK = ("ink", "marker", "markers", "marking", "markings", "mark", "marks", "writing", "writings", "drawing",
       "drawings", "scribble", "scribbles", "scribbling", "scribblings", "doodle", "doodles", "text", "stroke",
       "strokes", "smudge", "smudges", "handwriting", "dirt", "mess")

# ---- the closed classes: terminal -> its words (the meaning is the word unless _MEANINGS says) ----
_CLOSED: dict[str, tuple[str, ...]] = {
    "THE": ("the", "this", "these", "those", "whichever"),
    "THAT": ("that", "which", "who"),
    "A": ("a", "an"),
    "ANY": ("any",),
    "SOME": ("some",),
    "ALL": ("all",),
    "EVERY": ("every",),
    "EACH": ("each",),
    "BOTH": ("both",),
    "ONLY": ("only",),
    "FEW": ("few", "several", "many", "various"),
    "FIRST": ("first",),
    "LAST": ("last",),
    "IT": ("it", "itself"),
    "THEM": ("them", "they", "themselves"),
    "EVERYTHING": ("everything", "anything"),
    "REST": ("rest",),
    "REMAINING": ("remaining", "leftover"),
    "OTHER": ("other",),
    "OTHERS": ("others",),
    "DIFFERENT": ("different", "another", "separate", "distinct"),
    "SAME": ("same",),
    "OWN": ("own",),
    "PER": ("per",),
    "ITS": ("its", "their"),
    "COLOUR": ("colour", "color", "colours", "colors", "coloured", "colored"),
    "MATCHING": ("matching", "corresponding"),
    "MISMATCHED": ("mismatched", "unmatched", "wrong"),
    "DIFFERS": ("differs", "differ"),
    "WHOSE": ("whose",),
    "EMPTY": ("empty", "free", "unoccupied"),
    "STACKED": ("stacked", "piled"),
    "DESIRE": ("ensure",),
    "SHOULDBE": ("should", "must", "goes", "go", "belongs", "belong"),
    "_AND": ("and", "plus", "&"),
    "_OR": ("or",),
    "MADE": ("made", "built", "constructed", "assembled", "formed"),
    "LEVEL": ("level", "levels", "tier", "tiers", "tiered", "layer", "layers", "layered", "story", "storey",
              "stories", "storeys", "high"),
    "EITHER": ("either",),
    "_THEN": ("then", "afterwards", "afterward", "next", "finally", "lastly", "later", "subsequently"),
    "EXCEPT": ("except", "but", "excluding", "besides", "minus"),
    "NOT": ("not", "non"),
    "DONT": ("dont",),
    "NEVER": ("never",),
    "_IN": ("in", "into", "inside", "within", "across"),
    "_ON": ("on", "onto", "upon", "atop"),
    "_AT": ("at",),
    "_TO": ("to", "towards", "toward"),
    "_FROM": ("from", "than"),
    "_OF": ("of",),
    "_WITH": ("with",),
    "_FOR": ("for",),
    "BACK": ("back",),
    "UNDO": ("undo", "revert"),
    "_USING": ("using",),
    "_OFF": ("off",),
    "_AS": ("as",),
    "_BY": ("by",),
    "_ALONG": ("along", "alongside"),
    "BEHIND": ("behind", "beyond"),
    "STAY": ("stay", "stays", "remain", "remains"),
    "ABOVE": ("above",),
    "BELOW": ("below",),
    "UNDER": ("under", "underneath", "beneath"),
    "NEXTTO": ("beside", "near", "nearby"),
    "BETWEEN": ("between",),
    "TOP": ("top", "upper", "peak", "apex", "summit"),
    "BOTTOM": ("bottom", "lower", "base"),
    "LEFT": ("left",),
    "RIGHT": ("right",),
    "MIDDLE": ("middle", "center", "centre", "central"),
    "CORNER": ("corner",),
    "CORNERS": ("corners",),
    "SIDE": ("side", "edge", "border"),
    "SIDES": ("sides", "edges"),
    "TABLE": ("table", "tabletop", "workspace"),
    "AREA": ("area", "zone", "region"),
    "TOWER": ("tower", "column"),
    "TOWERS": ("towers", "stacks", "piles", "columns"),
    "PYRAMID": ("pyramid",),
    "ROW": ("row", "line"),
    "ROWS": ("rows", "lines"),
    "IS": ("is", "are", "be", "sits", "sit", "sitting", "balanced", "lies", "lie", "lying", "rests", "resting",
           "stands",
           "standing", "located", "placed", "positioned", "currently",
           # "I'd like the green block moved to the corner": the state a move leaves
           "moved", "dropped", "brought", "carried", "shifted", "relocated", "transferred"),
    "HAS": ("has", "have", "holds", "contains", "contain", "containing", "holding", "carrying", "having"),
    "WITHOUT": ("without",),
    "YOU": ("you", "robot", "arm", "yourself"),
    "HAND": ("hand", "gripper", "claw", "fingers"),
    "ME": ("me", "i", "myself", "us", "user"),
    "_THERE": ("there",),
    "SEE": ("see", "notice"),
    "SOTHAT": ("so",),
    "IF": ("if",),
    "OTHERWISE": ("otherwise", "else"),
    "_ONCE": ("once",),
    "QWORD": ("what", "why", "when", "how", "does", "do", "did", "whats", "can", "will", "am", "who"),
    "WHERE": ("where",),
    "WAS": ("was", "were", "stood", "sat", "lay", "started"),
    "_COMMA": (",",),
    "QMARK": ("?",),
    "ALONE": ("alone", "untouched", "unchanged", "unmoved"),
    "WRITTEN": ("written", "drawn", "scribbled", "marked"),
    "APART": ("apart",),
    "UNIT": tuple(UNITS),
    "ABIT": ("slightly",),
    "ALOT": ("far",),
    "SIZE": SIZES + ("size", "sizes", "height"),
    "INK": INK,
    "CONTENTS": ("contents", "content"),
}
#: Closed-class word -> meaning where it is not the word itself.
_MEANINGS = {"into": "in", "inside": "in", "within": "in", "onto": "on", "upon": "on", "atop": "on", "towards": "to",
             "toward": "to", "upper": "top", "lower": "bottom", "base": "bottom", "center": "middle",
             "centre": "middle", "central": "middle", "edge": "side", "border": "side", "edges": "sides",
             "another": "different", "line": "row", "lines": "rows", "column": "tower", "stacks": "towers",
             "piles": "towers", "columns": "towers", "they": "them", "their": "its", "which": "that",
             "who": "that", "these": "the", "those": "the", "this": "the", "color": "colour", "colours": "colour",
             "colors": "colour", "coloured": "colour", "colored": "colour", "tabletop": "table",
             "workspace": "table", "corresponding": "matching", "near": "beside", "nearby": "beside",
             "peak": "top", "apex": "top", "summit": "top"}
#: Words dropped before parsing: politeness, filler, particles that add nothing here.
FILLER = frozenset((
    "please", "pls", "kindly", "now", "just", "simply", "hey", "ok", "okay", "thanks", "thank", "carefully",
    "gently", "quickly", "slowly", "also", "too", "again", "up", "down", "over", "out", "away", "around",
    "together", "single", "whole", "entire", "well", "oh", "um", "uh", "actually", "really", "neatly", "nicely",
    "colored", "coloured", "colorful", "colourful",  # "the coloured blocks": every block has a colour
    "properly", "completely", "fully", "thoroughly", "very", "individually", "respectively", "somewhere",
    "instead", "alright", "quick", "anymore", "exactly", "precisely", "directly", "yo",
    "hi", "hiya", "hello", "cheers", "already", "flat", "immediately", "anywhere",
))

#: Multi-word expressions, matched before single words (longest first): words -> (terminal,
#: meaning); terminal "" drops the words (filler).
PHRASES: dict[tuple[str, ...], tuple[str, str]] = {}


def _phrases(terminal: str, meaning: str, *texts: str) -> None:
    """Add multi-word expressions of one class: `meaning` is what they all mean, `texts`
    the expressions (each of several words)."""
    for text in texts:
        assert " " in text, f"a phrase has several words: {text!r}"
        PHRASES[tuple(text.split())] = (terminal, meaning)


_phrases("", "", "could you", "can you", "would you", "will you", "would you please", "could you please",
         "would you kindly", "i want you to", "i would like you to", "i need you to", "i would like for you to",
         "go ahead and", "for me", "thank you", "let us", "try to", "be sure to", "make sure to", "remember to",
         "if you can", "if possible", "if you could", "do me a favor and", "do me a favour and", "when you can",
         "as well", "at once", "right now", "one by one", "one at a time", "one after the other",
         "one after another", "you should", "you must", "you need to", "hey robot", "ok robot", "okay robot",
         "are you able to", "is it possible to", "i am asking you to", "i ask you to", "would you mind",
         "ok so", "okay so", "so now", "all right", "right so", "alright so", "so first", "how about", "so uh",
         "so um",
         # what is left open anyway, said aloud
         # (as spelled once normalised: "does not" is "dont")
         "in any order", "any order is fine", "the order dont matter", "order dont matter",
         "it dont matter which", "it dont matter which goes where", "it dont matter which one", "whatever combination",
         "in whatever combination", "i dont care which", "i dont care which goes where",
         "i dont care which colour goes where", "i dont care which color goes where", "any block is fine",
         "in any arrangement", "any arrangement is fine", "keeping it in the same order", "keeping the same order",
         "in the same order", "same order", "real quick", "preserving the stacking order", "preserving the order",
         "keeping the stacking order", "keeping its order", "keeping their order",
         "i would be very grateful if you could", "i would be grateful if you could",
         "if it is not too much trouble", "if it is no trouble")
_phrases("DESIRE", "want", "i want", "i would like", "i need", "i wish", "i would love", "i want to have",
         "i would like to have", "i want to see", "i would like to see", "make sure", "see to it", "i would prefer",
         "i prefer", "we need", "we want", "i would love to see")
_phrases("SHOULDBE", "should", "should be", "must be", "needs to be", "need to be", "has to be", "have to be",
         "ought to be", "should end up", "should go", "must go", "should sit", "should stand", "ends up", "end up",
         "is to be", "are to be", "must end up", "should all be", "must all be", "should both be")
_phrases("ONTOP", "on", "on top of", "on the top of", "on to the top of", "onto the top of", "onto the top")
_phrases("FRONTOF", "front", "in front of", "to the front of", "at the front of")
_phrases("BEHIND", "behind", "in back of", "at the back of", "to the back of")
_phrases("NEXTTO", "beside", "next to", "close to", "closer to", "nearer to", "near to", "right next to",
         "right beside", "by the side of",
         "adjacent to", "alongside of", "right by", "close by")
_phrases("BETWEEN", "between", "in between")
_phrases("_OUTOF", "out", "out of", "out from", "from inside")
_phrases("_IN", "in", "in to", "inside of")
_phrases("_ON", "on", "on to")
_phrases("EXCEPT", "except", "except for", "other than", "apart from", "aside from", "with the exception of",
         "but not", "save for", "not including", "leaving out", "but leave out", "except that")
_phrases("_THEN", "then", "and then", "after that", "after this", "once that is done", "once done",
         "when that is done", "when you are done", "following that", "after which", "and after that",
         "and finally", "and lastly", "and next", "when done", "to finish", "and also", "and afterwards")
_phrases("FIRST", "first", "to begin with", "to start", "to start with", "start by", "begin by", "first of all",
         "before anything else", "at first")
_phrases("REMOVE", "remove", "get rid of", "getting rid of", "take away", "take off", "do away with")
_phrases("UNSTACK", "unstack", "take apart", "break up", "pull apart", "tear down", "break down", "knock down")
_phrases("LINE", "line", "line up")
_phrases("TAKE", "take", "pick up", "take hold of", "get hold of")
_phrases("DOSAME", "same", "do the same", "do the same thing", "do that", "do the same again")
_phrases("_AS", "as", "in the shape of", "in the form of", "into the shape of", "into the form of")
# "put it back (where it was)": where the command before moved it from (a session)
_phrases("BACK", "back", "back where it was", "back where they were", "back to where it was", "back to where they were",
         "back in its place", "back in their places", "back to its place", "back to their places",
         "back where it came from", "back where they came from", "back to its original place",
         "back to their original places", "back to where it started", "back to where they started")
_phrases("UNDO", "undo", "undo that", "undo it", "undo the last step", "undo the last move", "undo the last command",
         "take that back", "revert that", "undo what you did", "undo what you just did")
# "swap the positions of X and Y", "X and Y trade places": each goes where the other is
_phrases("SPOTSOF", "positions of", "the positions of", "the places of", "the locations of", "the spots of",
         "places of", "locations of", "spots of", "the position of", "the place of", "the location of")
_phrases("SWAPPLACES", "swap places", "swap places", "switch places", "trade places", "exchange places",
         "change places", "swap positions", "switch positions", "trade positions", "exchange positions",
         "change positions", "swap spots", "switch spots", "trade spots", "swap their places",
         "switch their places", "swap their positions", "switch their positions", "exchange their positions",
         "exchange their places", "trade their places")
_phrases("THE", "the", "the only", "the one and only")  # "the only yellow block": the one there is
# "coloured" alone is filler (every block has a colour); beside same / different it says which
_phrases("MATCHING", "matching", "same coloured", "same colored", "like coloured", "like colored")
_phrases("MISMATCHED", "mismatched", "different coloured", "different colored", "differently coloured",
         "differently colored", "other coloured", "other colored")
_phrases("BUILD", "build", "build me", "make me", "build us", "make us")
_phrases("HOWMANY", "how many", "how many", "how much")
_phrases("ABIT", "a bit", "a bit", "a little", "a little bit", "a tiny bit", "a touch", "a few centimeters",
         "a few centimetres", "a few cm", "just a bit")
_phrases("ALOT", "a lot", "a lot", "quite far", "a long way", "all the way", "a good distance")
# a shift along the robot's line of sight: "a bit closer to you", "10 cm towards the robot",
# "further away from me" (the speaker faces the robot across the table, so "me" and "you"
# name the same side: the robot's)
_phrases("TOWARD", "near", "towards you", "toward you", "towards the robot", "toward the robot",
         "towards me", "toward me", "closer to you", "closer to the robot", "closer to me", "nearer to you",
         "nearer to the robot", "nearer to me", "nearer you", "nearer the robot", "nearer me")
_phrases("TOWARD", "far", "away from you", "away from the robot", "away from me", "farther away from you",
         "further away from you", "farther away from the robot", "further away from the robot", "farther away",
         "further away")
_phrases("WHEREITIS", "in place", "where it is", "where they are", "where it stands", "where they stand",
         "where it was", "where they were", "as it is", "as they are", "in place", "in its place", "in their place",
         "in their places", "where it sits", "where they sit", "in its spot", "in its current place",
         "in its current position", "where it currently is", "where they currently are", "in position",
         "where it is now", "where they are now", "as is")
_phrases("SOTHAT", "so that", "so that", "such that", "in such a way that", "in a way that", "so as to have")
_phrases("OTHERWISE", "otherwise", "if not", "or else", "and if not", "and otherwise", "but otherwise", "or otherwise")
_phrases("EACHOTHER", "each other", "each other", "one another")
_phrases("NUMBER", "2", "a couple of", "a pair of", "couple of", "pair of")
_phrases("NUMBER", "3", "a trio of")
_phrases("FEW", "few", "a few", "a bunch of", "a number of", "lots of", "a lot of", "a handful of", "some of")
_phrases("SEE", "see", "do you see", "can you see", "do you spot", "are visible", "is visible", "you can see",
         "can be seen", "you see", "in view", "are there", "is there")
_phrases("NOUN", "board", "white board", "dry erase board", "marker board", "writing board")
_phrases("NOUN", "eraser", "board eraser", "whiteboard eraser", "board wiper", "sponge eraser")
_phrases("NOUN", "bowl", "mixing bowl")
_phrases("HAND", "hand", "end effector")
_phrases("IS", "is", "to be", "is now", "are now", "happens to be", "happen to be", "is currently",
         "are currently", "is sitting", "are sitting", "to end up", "to end up being", "to sit", "to rest",
         "to stand", "to lie", "lined up")
# "the yellow, orange and purple blocks stay put": left where they are
_phrases("_WITH", "with", "starting with", "beginning with", "starting from")
# "where the red block was": where it stood when the command was given
_phrases("WAS", "was", "used to be", "used to stand", "used to sit", "was before", "was standing", "was sitting",
         "had been", "was at the start", "started out", "was originally", "originally was")
# "..., one on top of the other": a tower, which putting several on one object makes anyway
_phrases("", "", ", one on top of the other", ", one on top of another", ", one above the other",
         ", one on the other")
_phrases("STAY", "stay", "stay put", "stays put", "stay where they are", "stays where it is", "remain where they are",
         "remains where it is", "stay in place", "stays in place", "stay unmoved", "remain untouched")
_phrases("TABLE", "table", "table top", "work surface", "work space")
_phrases("SIZE", "size", "by size", "by height", "order of size")

#: A multi-word NOUN phrase's concept (the phrase table's meaning field is its first word).
_PHRASE_NOUNS = {"board": "board", "white board": "board", "dry erase board": "board", "marker board": "board",
                 "writing board": "board", "eraser": "eraser", "board eraser": "eraser",
                 "whiteboard eraser": "eraser", "board wiper": "eraser", "sponge eraser": "eraser", "bowl": "bowl",
                 "mixing bowl": "bowl"}

#: The colour words as a regular expression's alternatives (the spelling rules' "COLOUR").
_COLOR_WORDS = "|".join((*COLORS, "grey"))
#: Spelling normalisation before words are looked up: (pattern, replacement), in order.
_SPELLING = (
    (r"[\u2019`\u2018]", "'"),
    (r"\b(left|right)[- ]hand\b", r"\1"),
    # "the red block's left": the left of the red block (before "'s" is dropped)
    (r"\b(?:the )?((?:\w+ )?(?:block|cube|box|bowl|dish|brick|one))'s (left|right)( side)?\b", r"the \2 of the \1"),
    # Every "do not" / "doesn't" is "dont" from here on, and "that's" is "that is": the
    # rules below spell only those forms.
    (r"\b(do|does|did)\s+not\b", "dont"), (r"\b(do|does|did)n'?t\b", "dont"),
    (r"\bcan't\b", "can not"), (r"\bwon't\b", "will not"), (r"\b(\w+)n't\b", r"\1 not"),
    (r"\bi'd\b", "i would"), (r"\bi'm\b", "i am"), (r"\bwe'd\b", "we would"), (r"\byou'd\b", "you would"),
    (r"\blet's\b", "let us"), (r"\b(it|that|there|what|where|here|who|which)'s\b", r"\1 is"),
    (r"\b(they|you|we)'re\b", r"\1 are"),
    # the same contractions typed without the apostrophe ("thats", "isnt", "whatevers")
    (r"\b(that|there|what|whatever|where|here)s\b", r"\1 is"), (r"\b(is|are|was|were|has|have)nt\b", r"\1 not"),
    (r"\bcant\b", "can not"), (r"\bim\b", "i am"), (r"\byoure\b", "you are"), (r"\bya\b", "you"),
    # spoken: "uh, so, like... put", "mmm move", "thank you very much in advance", "..., i guess"
    (r"^(?:\s*(?:uh+|um+|so|well|right|okay|ok|alright)\s*[,.]+)+\s*", ""),
    (r",?\s*\bi (?:guess|think|suppose)(?=\s*(?:[.!?]|$))", ""),
    (r"(?:^|(?<=[\s,]))like\s*(?:\.\.\.|,)\s*", " "), (r"\b(?:mmm+|hmm+|erm+|umm+|uhh+)\b", ""),
    (r"\bthank you(?: very much| so much)?(?: in advance)?\b", ""),
    # the object said first, the request after it: "whatever is sitting on the red block, put
    # it in the green bowl", "whichever block is next to the bowl, put it in" (a topic)
    (r"^(?:as for |about )?(?:whatever|anything that) (?:is|are) (?:sitting |lying |resting |standing )?(on|in|inside)"
     r"\b(?=[^,]*,)", r"the thing \1"),
    (r"^(?:as for |about )?whichever (block|cube|box|one|thing) (?=(?:is|are)\b[^,]*,)", r"the \1 that "),
    (r"^((?:the|this|that)\b[^,]+?)\s*,\s*(?:(?:could|can|would|will) you |please |just |now |then )*"
     r"(put|place|move|drop|set|stack|bring|pop) (?:it|them)\b(\s+in(?=\s*(?:[.!?]|$)))?",
     lambda m: f"{m[2]} {m[1]}{' in it' if m[3] else ''}"),
    # short words one letter off, too short for the general correction, with one known word
    # so near ("gren" is not here: green or grey)
    (r"\bblu\b", "blue"), (r"\bstak\b", "stack"), (r"\b(?:u|yu)\b", "you"),
    # non-native forms: "the block of yellow", "please you put", "on top of him", "and after the"
    (r"\bthe (block|cube|box|bowl|brick|one) of (" + _COLOR_WORDS + r")\b", r"the \2 \1"),
    (r"\bplease you\b", "please"), (r"\b(?:him|her)\b", "it"), (r"\band after (?=the\b)", "and then "),
    # "that little pile": a stack
    (r"\b(?:little |small )?(?:pile|heap)\b", "stack"),
    # "line the blocks up in a row ...", "put them in a straight line ...": a line
    (r"\b(?:line up|arrange|put|place|set|lay out|lay) ((?:(?!\b(?:in|into|and|then|on|to)\b)[\w ,])+?) "
     r"(?:in|into) (?:a|one) (?:straight |single )?(?:row|line)\b", r"line up \1"),
    # "i want blue on the bottom, then green, then red on top": a tower in that order
    (r"^(?:i want|i would like|i need|we want|we need) ((?:the )?\w+(?: block| one| cube)?) (?:on|at) the "
     r"(bottom|base)\b", r"build a tower: \1 at the bottom"),
    # "..., otherwise leave it": nothing to do otherwise
    (r"[,;]?\s*\botherwise,? leave it(?: alone| be| where it is| as it is)?(?=\s*(?:[.!?]|$))", ""),
    # benchmark verbs: "pack the red block into the bowl" (CLIPort); "rearrange to this: ...",
    # "follow this order: ...": the list after it
    (r"^pack\b", "put"), (r"^(?:rearrange|arrange) (?:them |the (?:blocks|objects|scene|table) )?(?:to|into|like) "
                          r"(?:this|the following)\s*:\s*", ""),
    (r"^(?:follow this order|in this order|do this|do the following|here is the plan)\s*:\s*", ""),
    (r"^rearrange\b", "arrange"),
    # spoken restatements: "since they match", "you know", "like right beside it", "so theres
    # three in the stack", "i dont care about the order"
    (r",?\s*\b(?:since|because|as) (?:they|it|the colou?rs?) (?:match|matches|are the same colou?r)"
     r"(?=\s*(?:[,.;!?]|$))", ""),
    (r",?\s*\byou know\b,?", ""),
    (r",?\s*(?:please )?(?:like )?right (?:beside|next to|by) it(?=\s*(?:[,.;!?]|$))", ""),
    (r",?\s*so (?:that )?there (?:is|are) (?:two|three|four|five|six|\d) (?:blocks? )?"
     r"(?:in the (?:stack|tower)|stacked)(?=\s*(?:[,.;!?]|$))", ""),
    (r",?\s*\bi dont care (?:about|what|which) (?:the )?order\b", ""),
    # "at the back of the table, far away from you", "near the front, close to you": the same place
    (r"(\b(?:back|far end|far side)\b[\w ]*?),?\s*(?:far|farther|further)(?: away)? from (?:you|the robot|me)"
     r"(?=\s*(?:[,.;!?]|$))", r"\1"),
    (r"(\b(?:front|near end|near side)\b[\w ]*?),?\s*(?:close|closer|near|nearer) to (?:you|the robot|me)"
     r"(?=\s*(?:[,.;!?]|$))", r"\1"),
    # "a couple of the blocks": two of them
    (r"\ba couple of (?=the\b|them\b)", "two of "), (r"\ba couple of\b", "two"),
    # "take the red block off the top": off the tower
    (r"\boff (?:the )?top\b(?! of\b)", "off the tower"),
    # "without touching the red block", "without moving anything else": left alone
    (r",?\s*\bwithout (?:moving|touching|disturbing) (?:anything|any other (?:block|object)s?) else\b",
     ", leave the rest alone"),
    (r",?\s*\bwithout (?:moving|touching|disturbing) (the (?!other\b|remaining\b|rest\b)[\w ]+?)(?=\s*(?:[,.;!?]|$))",
     r", leave \1 alone"),
    # "i'd love it if the green block ended up on the blue one": a wish
    (r"\bi would (love|like|prefer) it if\b", r"i would \1"),
    (r"\bit would be (?:great|nice|good) if\b", "i would like"),
    (r"\bended up\b", "is"),
    # "turn the tower upside down", "rebuild it in reverse order": reverse it
    (r"\b(?:turn|rebuild|restack|stack|build|flip|invert|reverse) ((?:the |that |this |it|them)\w*(?: \w+)?) "
     r"(?:upside down|(?:back )?in (?:the )?reversed? order|the other way (?:round|around)|in the opposite order)\b",
     r"reverse \1"),
    (r"\breverse the order of\b", "reverse"),
    # "take it back out (of the bowl)": back is out's, not "put it back"
    (r"\bback (out|off)\b", r"\1"),
    # "the corner that has no bowl", "a corner without anything on it": a free one
    (r"\b(corners?|sides?|places?|spots?) (?:that (?:has|have|is|are) no |with no |without (?:a |an |any )?)"
     r"(?:bowls?|objects?|things?|blocks?|anything|nothing)(?: (?:in|on|at) (?:it|them))?\b", r"free \1"),
    # "if there is nothing in the red bowl": if it is empty
    (r"\bif there (?:is|are) (?:nothing|no \w+) (?:in|inside) (the (?:\w+ )?(?:bowl|dish|container|box))\b",
     r"if \1 is empty"),
    # "its blocks" (of a tower named before): the blocks of it
    (r"\b(?:its|their) (blocks|cubes|boxes|bricks|pieces|objects)\b", r"the \1 of them"),
    # "its own bowl": the bowl of its colour; "the loose blocks": those on the table
    (r"\b(its|their) own (bowls?|dish(?:es)?|containers?)\b", r"\1 matching \2"),
    (r"\bloose (blocks?|cubes?|boxes|ones?|objects?)\b", r"\1 on the table"),
    # "every block that has no matching bowl": that does not have one
    (r"\b(that|which) (?:has|have) no\b", r"\1 dont have a"),
    # more ways to ask politely
    (r"\bwould it be possible (?:for you )?to\b", ""), (r"\bwould you be so kind as to\b", ""),
    (r"\bwhenever you are ready\b,?", ""), (r",?\s*(?:would|will|could|can) you\s*\?", ","),
    (r"\bi would rather (?:have|see)\b", "i would like"), (r"\bi would love it if you could\b", ""),
    # "the green block that's closer to the red one" (of two): the closest
    (r"\b(that|which) (is|are) (closer|nearer) to\b", r"\1 \2 closest to"),
    # "put the green block closer to the robot on the red one" (of two): the closest; said
    # with no place after it, "move the blue block closer to you" is a shift (TOWARD)
    (r"\b(block|cube|box|one|bowl) (?:(closer|nearer)|(farther|further)(?: away)?) (?:to |from )?"
     r"(the robot|you|me)(?=\s+(?:on|onto|in|into|to|next|beside|behind|in front|inside)\b)",
     lambda m: f"{m[1]} {'closest to' if m[2] else 'farthest from'} {m[4]}"),
    # "..., but before that / but first, take the blue one out": one more step (the goals
    # are a state; the composer orders what must come first)
    (r",?\s*\b(?:but )?(?:before (?:that|this|doing that|you do that|doing so)|first of all|first)\s*,?\s*"
     r"(?=(?:put|place|move|take|get|set|stack|grab|pick|lift|remove|drop|bring)\b)", ", "),
    # a label before the command: "Test: blue block -> middle", "Goal: ..."
    # a goal stated after its label: "Goal: the red block is inside the bowl." (what should be)
    (r"^\s*(?:goal|target|objective|(?:the )?(?:final|end|desired|goal|target) state(?: should be| is)?)\s*:\s*"
     r"(the [\w ]+?) (?:is|are) (?=(?:in|inside|into|on|at|to|next|beside|left|right|in front|behind|between|under"
     r"|stacked)\b)", r"\1 should be "),
    (r"^\s*(?:test|goal|task|command|instruction|objective|request|target"
     r"|(?:the )?(?:final|end|desired|goal|target) state(?: should be| is)?)\s*:\s*", ""),
    # goals said as a state: "every bowl contains two blocks", "a single tower in which X is on Y"
    (r"^(?:every|each) bowl (?:contains|holds|has|should contain|should hold|should have) (?:exactly )?"
     r"(one|two|three|\d) (?:blocks?|cubes?)\b", r"put \1 blocks in each bowl"),
    (r"^(?:a|one) (?:single )?(?:tower|stack) (?:in which|where|such that|so that)\b", "build a tower so that"),
    # "three towers of two blocks each", "stack the blocks into two towers": towers of a size
    (r"\b(towers|stacks) of (two|three|four|\d) (?:blocks|cubes)(?: each)?\b", r"\1 of \2"),
    (r"\bstack (?:the |all the |all )?(?:blocks|cubes) into (two|three|\d) (?:towers|stacks)\b", r"build \1 towers"),
    # "if X is already in Y, do nothing; otherwise, put it in Y": if X is not in Y, ...
    (r"^if (the [\w ]+?) (is|are) (?:already )?(in|on|inside|at) ([^,;]+?)[,;] do nothing[,;.]?\s*"
     r"(?:otherwise|else|if not)\s*,?\s*", r"if \1 \2 not \3 \4, "),
    # restatements and constraints that add nothing: "..., so that it is between the bowl and
    # the robot", "behind the bowl, on the side farther from the robot", "..., making the
    # stack three blocks high"
    (r",?\s*so that it is between (?:the \w+|it) and (?:the robot|you|me)(?=\s*(?:[,.;!?]|$))", ""),
    (r"(\bbehind (?:the |that |this )?[\w ]+?),\s*on the side (?:of (?:the \w+|it) )?(?:farther|further) "
     r"(?:away )?from (?:the robot|you|me)(?=\s*(?:[,.;!?]|$))", r"\1"),
    (r",?\s*making (?:the|it a|a) (?:stack|tower) (?:two|three|four|five|six|\d) (?:blocks? |cubes? |levels? )?"
     r"(?:high|tall)\b", ""),
    # "into the red bowl, on top of the red block": on the block (which is in the bowl)
    (r"\b(?:into|in|inside) the [\w ]*?bowl, on top of (the [\w ]+?)(?=\s*(?:[,.;!?]|$))", r"on top of \1"),
    # what should stay: "; the yellow blocks should stay where they are", "no other block
    # should be moved", "when you are done with those"
    (r"[,;]\s*(?:the (?:rest|others|other ones|other blocks)|the ones (?:without|with no) (?:a |an )?\w+)"
     r" (?:(?:should|must|will|can|may|need to|are to|is to) )?(?:stay|remain)s?(?: where (?:they are|it is)| put"
     r"| in place| as (?:they are|it is))?(?=\s*(?:[,.;!?]|$))", ", leave the rest alone"),
    (r"[,;]\s*(the [\w ,]+?) (?:should|must|will|need to|are to|is to) (?:stay|remain) (?:where (?:they are|it is)"
     r"|in place|put|untouched|unmoved|as (?:they are|it is))", r" and leave \1 alone"),
    (r"[,;.]?\s*no other (block|object|cube|thing)s? (?:should|must|may|is to|are to) (?:be moved|move|be touched)",
     r", leave the other \1s alone"),
    (r",?\s*\bwhen you are done(?: with (?:those|that|them|it|this))?\s*,?", " "),
    # a state listed: "..., and the green block stacked on the red block": on it
    (r"\b((?:block|cube|one) )(?:stacked|sitting|resting|standing) (on top of|on|onto)\b", r"\1\2"),
    # numbered steps: "1. place the blue block ... 2. place ...": one step after another
    (r"^\s*(?:step )?1\s*[.):]\s+", ""), (r"[.;,]?\s+(?:step )?[2-9]\s*[.):]\s+(?=[a-z])", ", then "),
    # "switch where the red and blue blocks are": swap them
    (r"\b(swap|switch|exchange) where (the [\w ]+?) (?:are|sit|stand|lie)\b", r"\1 \2"),
    # "clear off the red block": everything off it; "clear the red bowl": empty it
    (r"\bclear (?:off )?(the (?:\w+ )?(?:block|cube|box|brick))\b(?!\s+(?:off|from)\b)", r"take everything off \1"),
    (r"\bclear (?:out )?(the (?:\w+ )?(?:bowl|dish|container))\b", r"empty \1"),
    # "get the blue one out of there": out of what holds it
    (r"\bout of there\b", "off"),
    # "put green on its left": on the left of it
    (r"\b(on|to|at) its (left|right)(?: hand)?(?: side)?\b", r"\1 the \2 of it"),
    # "on your left": the robot's left, which is the left of every place name here
    (r"\byour (left|right)\b", r"the \1"),
    # "the left half of the table": its left side (the side's region is that half)
    (r"\b(left|right|top|bottom) half\b", r"\1 side"), (r"\b(?:far|back) half\b", "top side"),
    (r"\b(?:near|front) half\b", "bottom side"),
    # "about 10 cm", "roughly 5 cm": the distance said (every place has a tolerance anyway)
    (r"\b(?:about|around|roughly|approximately|approx|some|maybe) (?=\d)", ""),
    # "from front to back": from the robot's side to the far side, bottom to top
    (r"\b(?:front|near side|near end|near) to (?:the )?(?:back|far side|far end|far)\b", "bottom to top"),
    (r"\b(?:back|far side|far end|far) to (?:the )?(?:front|near side|near end|near)\b", "top to bottom"),
    # "block red", "the bowl of colour blue" (a second-language order): the red block, the blue bowl
    (r"\b(block|cube|box|bowl|dish)s? of (?:the )?colou?r (" + _COLOR_WORDS + r")\b", r"\2 \1"),
    (r"\b(block|cube|box|bowl|dish) (" + _COLOR_WORDS + r")\b(?!\s*(?:,|and\b|or\b|block|cube|box|bowl|dish|ones?\b))",
     r"\2 \1"),
    # "tidy up: all blocks in the yellow bowl": the list of where things go
    (r"^\s*(?:tidy up|clean up|tidy)\s*[:,.]\s*(?=(?:all|every|each)\b)", "put "),
    # a reason before the request: "i need the green bowl empty, so take the blue one out"
    (r"^(?:i|we) (?:need|want|would like) [^,;]+?[,;]?\s*\bso\s*,?\s*(?=(?:could|can|would|will|please|put|take|move"
     r"|place|get|stack|remove|empty|clear|lift)\b)", ""),
    # a remark about how the table got this way: "my kid mixed everything up", "..., my grandson did it"
    (r"[,;.]?\s*\bmy (?:kid|kids|son|daughter|grandson|granddaughter|grandkids|child|children|little one|brother"
     r"|sister|husband|wife|partner|friend|cat|dog) [^,.;!?]*?(?=\s*(?:[,.;!?]|$))", ""),
    # "i dont care which goes on top": the order left open
    (r",?\s*\bi dont care (?:which|what)(?: one| block| cube)? (?:goes|is|ends up|sits) "
     r"(?:on top|at the bottom|first|where|underneath)\b", ""),
    # "every block that has a bowl of the same colour goes in it": in the bowl of its colour
    (r"\ba (bowl|dish|container) of the same colou?r\b", r"a matching \1"),
    (r"^(?:put )?(every|each|all the|all) (blocks?|cubes?) (?:that|which) (?:has|have) (?:a|an|its) matching "
     r"(?:bowls?|dish(?:es)?|containers?)(?: (?:goes|go|should go))? (?:in|into|inside) "
     r"(?:it|them|that bowl|its bowl)\b",
     r"put \1 \2 in the bowl of its colour"),
    (r"\bon each other\b", "on top of each other"),
    # "make it so nothing is stacked": no block on another
    (r"\b(?:make it so|make sure|see to it) (?:that )?nothing is (?:stacked|on top of anything)(?: any ?more)?\b",
     "unstack everything"),
    # "i want a tower with blue at the bottom, ...": build it
    (r"^(?:i want|i would like|i need|we want|we need|give me) (a|one) (?:single )?(tower|stack)\b", r"build \1 \2"),
    # "make a little tower out of the red and blue blocks": stack them
    (r"\b(?:make|build|form|create) (?:a|one) (?:little |small |tiny |short )?(?:tower|stack) (?:out of|using) "
     r"(?=the\b)", "stack "),
    # "a 3 2 1 pyramid"
    (r"\b3 2 1\b", "3-2-1"),
    # orders left open, said aloud: "in either order", "the order below it doesn't matter"
    (r",?\s*\bin (?:either|any) order\b", ""), (r",\s*(?:either|any) order(?=\s*(?:[,;.!?]|$))", ""),
    (r"[,;]?\s*\b(?:and )?the order(?: (?:of|below|above|under|in between|between|beneath)(?: \w+){0,3})?"
     r" (?:dont|is not important|is up to you)(?: matter)?\b", ""),
    # "a tower whose bottom block is the blue one": with the blue one at the bottom
    (r"\bwhose (top|bottom|base) (?:block|cube|box|one|level)? ?is (the \w+(?: one| block| cube| box)?)\b",
     r"with \2 at the \1"),
    # "on the bowl, rather than in it", "without putting it inside": where it should not be, again
    (r",?\s*\b(?:rather than|instead of) (?:in|inside|into) (?:it|the \w+(?: \w+)?)\b", ""),
    (r",?\s*\bwithout putting it (?:in|inside|into)(?: it)?\b", ""),
    # "the middle of the left edge", "the table's left side": the left side
    (r"\bthe table'?s (left|right|top|bottom|far|near|back|front) (side|edge|end)\b", r"the \1 \2 of the table"),
    (r"\bthe (?:middle|centre|center) of the (left|right|top|bottom) (?:side|edge)(?: of the table)?\b",
     r"the \1 side"),
    (r",?\s*in the (?:middle|centre|center) of (?:that|this|the) (?:edge|side)\b", ""),
    # "one block per corner" (no verb), "..., one to each corner": one in each
    (r"^\s*one (block|cube|box) (?:per|in each|in every|to each|for each) corner\b", r"put one \1 in every corner"),
    (r",\s*one (?:to|in|for) (?:each|every) (corner|bowl|side)\b", r", one per \1"),
    # "a bowl of a colour other than its own": of a different colour
    (r"\bof a colou?r other than its own\b", "of a different colour"),
    # "all the blocks piled into one tower": stacked
    (r"\b(stacked|piled)(?: up)? (?:into|in|as) (?:one|a|a single) (?:tower|stack|pile|column)\b", r"\1"),
    # "a pair of the blocks": two of them
    (r"\ba (?:pair|couple) of the\b", "two of the"),
    # "the same colour as it": as the object (each)
    (r"\b(same colou?r) as (?:it|them|itself|themselves|the block|the cube)\b", r"\1"),
    # "with only one cube in each dish", "with no two blocks sharing a bowl": one per bowl
    (r"(?:,\s*|\s+with\s+)(?:with )?(?:only |just )?one (?:block|cube|box|object)? ?(?:in|per|to) (?:each|every|a) "
     r"(?:bowl|dish|container)\b", ", one block per bowl"),
    (r",?\s*\bwith no two (?:blocks|cubes|boxes|objects) (?:sharing|in) (?:a|one|the same) (?:bowl|dish|container)\b",
     ", one block per bowl"),
    # "each of the four blocks": each of the blocks
    (r"\b(each|all|both|every one|either|any) of the (?:two|three|four|five|six|seven|eight|\d+) ", r"\1 of the "),
    # left to the robot, said aloud: "whichever two", "you can pick which ones", "any block in any corner"
    (r",?\s*\b(?:whichever|whatever) (?:one|ones|two|three|four|\d)(?=\s*(?:[,;.!?]|$))", ""),
    (r"[,;]?\s*\byou (?:can|may) (?:pick|choose|decide)(?: which(?: ones?| \w+)?)?(?=\s*(?:[,;.!?]|$))", ""),
    (r",?\s*\byour choice(?: of which \w+)?(?=\s*(?:[,;.!?]|$))", ""),
    (r",\s*any (?:block|cube|one) (?:in|to|at) any (?:corner|bowl|place)(?=\s*(?:[,;.!?]|$))", ""),
    # "to make one tower", "make two separate stacks": a tower is what stacking makes
    (r"(?:,\s*|(?<=\bblock ))to (?:make|form|build|create) (?:one|a|a single) (?:tower|stack|column|pile)"
     r"(?=\s*(?:[,.;!?]|$))", ""),
    (r"\bseparate (towers|stacks|piles|columns)\b", r"\1"), (r"\bseparately\b", ""),
    # "keeping red on green on blue", "without changing its order": how a tower moves anyway
    (r",?\s*\b(?:while )?(?:keeping|still) (?:it |them |the blocks |the order |the same order |its order |"
     r"their order )?(?:\w+ on \w+(?: on \w+)*|in (?:the same|their current|its current|the current) order)"
     r"(?=\s*(?:[,;.!?]|$))", ""),
    (r",?\s*\bwithout changing (?:its|their|the) order\b", ""), (r",?\s*\bjust like now\b", ""),
    # "the red and blue blocks should end up in each other's spots": they trade places
    (r"\b(?:end up |be |go )?(?:in|into|to|at) each other'?s? (?:spots?|places?|positions?|locations?)\b",
     "swap places"),
    # "move the red block to the blue block's place": where the blue block was
    (r"\bto the (\w+ (?:block|cube|box))'s (?:place|position|spot|location)\b", r"to where the \1 was"),
    # "I want the tower reversed", "the tower should end up in reverse order": reverse it
    (r"\b(?:i want|i would like|i need) (the (?:tower|stack|pile)) (?:reversed|flipped|inverted|upside down)\b",
     r"reverse \1"),
    (r"\b(the (?:tower|stack|pile)) should (?:end up |be )?(?:in (?:the )?(?:reversed?|opposite) order|reversed|"
     r"flipped|upside down)\b", r"reverse \1"),
    # "orange block -> green bowl": to it (or with the preposition said after the arrow)
    (r"\s*(?:->|=>|\u2192)\s*(?=(?:in|on|into|onto|at|inside|next|beside|left|right|behind)\b)", " "),
    (r"\s*(?:->|=>|\u2192)\s*", " to "),
    # "to both end up", "should all be": the quantifier floats off its phrase
    (r"\b(to|should|must) (?:both|all) (end up|be)\b", r"\1 \2"),
    (r"\b(blocks|cubes|boxes|ones) each (sit|sits|stand|stands|rest|rests|end up|go|goes)\b", r"\1 \2"),
    # "red green and blue blocks" (commas left out): a list of colours
    (r"\b(" + _COLOR_WORDS + r") (?=(?:" + _COLOR_WORDS + r")\b)", r"\1, "),
    # "with the yellow block left out / untouched", "without moving the other blocks",
    # "while the remaining blocks stay in place", "... dont touch the others": left alone
    (r",?\s*\bwith (the (?:(?!with\b)[\w ,])+?) (?:left out|left alone|left untouched|"
     r"left where (?:it is|they are)|untouched|unmoved|staying put)(?=\s*(?:[.;!?]|$))", r", leave \1 alone"),
    (r",?\s*\bwithout (?:moving|touching|disturbing) (the (?:other|remaining|rest)[\w ]*?)(?=\s*(?:[,.;!?]|$))",
     r", dont touch \1"),
    (r",?\s*\bwhile (the [\w ]+? (?:stay|stays|remain|remains|are left|is left)\b)", r", and \1"),
    (r"\b(?!(?:but|and|please|so|then|just|i|you|we|it|they|that|which|them)\b)(\w+) (dont) "
     r"(touch|move|disturb)\b", r"\1, \2 \3"),
    # restating "in front of": "on the side nearer the robot", "between it and the robot"
    (r",\s*(?:on the side )?(?:nearer|closer) (?:to )?(?:the robot|you|me)(?: than it)?(?=\s*(?:[,.;!?]|$))", ""),
    (r",?\s*\bbetween it and (?:the robot|you|me)(?=\s*(?:[,.;!?]|$))", ""),
    (r",?\s*\bon (?:the )?(?:robot|robots|robot's) side(?=\s*(?:[,.;!?]|$))", ""),
    # "in the gap between", "in the middle of the red and blue blocks": between them
    (r"\bin the (?:gap|space) between\b", "between"),
    (r"\bin the (?:middle|centre|center) (?:of|between) (the \w+,? and (?:the )?\w+ (?:blocks|cubes|boxes|ones))\b",
     r"between \1"),
    (r"\bso its\b", "so it is"),
    # a state restated: "instead of on the green block", "no longer on it", "making the tower four high"
    (r",?\s*\binstead of (?:on|in|at|inside) [\w ]+?(?=\s*(?:[,.;!?]|$|\b(?:and|then|after|but)\b))", ""),
    (r",?\s*\bno longer (?:on|in|at|inside) [\w ]+?(?=\s*(?:[,.;!?]|$|\b(?:and|then|after|but)\b))", ""),
    (r",?\s*\bmaking (?:the tower|the stack|it) \w+ (?:high|tall|levels? high)(?=\s*(?:[,.;!?]|$))", ""),
    (r"\bon (?:their|its) own\b", ""),
    # "the tower should be fully disassembled", "break down the stack": unstack it
    (r"\b(the (?:tower|stack|pile)) should be (?:fully |completely )?"
     r"(?:disassembled|dismantled|unstacked|taken apart)\b", r"unstack \1"),
    # "empty both bowls by setting their blocks on the table": onto the table
    (r"\bby (?:setting|putting|placing) (?:their|the|its) (?:blocks|contents|cubes|things) (?:on|onto) the table\b",
     "onto the table"),
    (r"\bleave (it|them) (?:on|onto) the table\b", r"put \1 on the table"),
    # "whichever bowl the red block is sitting in": the bowl that has it in it
    (r"\bwhichever (bowl|dish|container) (the \w+ (?:block|cube|box)) (?:is )?(?:sitting |lying )?in\b",
     r"the \1 that has \2 in it"),
    # "the top-right bowl": the bowl in the top right corner
    (r"\bthe (top|bottom) (left|right) (bowl|dish|container)\b", r"the \3 in the \1 \2 corner"),
    # "... and drop it in": in there
    (r"\b(drop|put|place|pop|set) (it|them) in(?=\s*(?:[,.;!?]|$))", r"\1 \2 in there"),
    # "ordered left to right as red, green, blue": from left to right
    (r"\bordered (?:from )?(left|right|top|bottom) to (left|right|top|bottom)(?: as)?\b", r"from \1 to \2,"),
    # "everything else / nothing else (should move)", "the red and blue blocks left where they are"
    (r"\b(?:everything|anything) else\b", "the rest"),
    (r",?\s*\bnothing else(?: should| must| is to| may| can)?(?: move| be moved| change| be touched)?"
     r"(?=\s*(?:[,.;!?]|$))", ", leave the rest alone"),
    (r"\b(the (?:(?!the\b)\w+,? ){0,5}?(?:blocks?|cubes?|boxes|ones?)) left (?:exactly )?(?:where (?:it is|they are)|"
     r"as (?:it is|they are))\b", r"leave \1 where they are"),
    (r"\b(?:marker|pen) (scribbles|marks|writing|drawings?|doodles|ink)\b", r"\1"),
    (r",?\s*\b(?:and )?(?:leaving|keeping|leave|keep) (the [\w ,]+?) (?:stacked |standing |sitting )?"
     r"(?:as (?:they are|it is)|exactly as (?:they are|it is)|where they are|in place|unchanged|like now)"
     r"(?=\s*(?:[,.;!?]|$))", r", leave \1 alone"),
    (r",?\s*\b(?:the )?rest of (?:the )?(tower|stack) (?:unchanged|untouched|as it is)(?=\s*(?:[,.;!?]|$))",
     r", leave the rest of the \1 alone"),
    # "em": them; "by the end, ...": the state the command asks for anyway
    (r"\bem\b", "them"), (r"^\s*by the end\s*,?\s*", ""),
    # "the red, green and blue blocks each into the bowl": each floats off its phrase
    (r"\b(blocks|cubes|boxes|ones) each (?=(?:in|into|on|onto|to)\b)", r"\1 "),
    # "their own colour bowls": their matching bowls
    (r"\b(its|their) own colou?r(?:ed)? (bowls?|dish(?:es)?|containers?)\b", r"\1 matching \2"),
    # "(from) bottom to top in the order yellow, red": the order said
    (r"\bgoing (?=(?:from|left|right|top|bottom)\b)", ""), (r",?\s*\bin (?:the|this) order\b", ","),
    # "at corner bottom left": the bottom left corner; "right in the middle": in the middle
    (r"\bcorner (top|bottom|upper|lower) (left|right)\b", r"\1 \2 corner"),
    (r"(?<!\bthe )(?<!\bfrom )(?<!\bon )(?<!\bto )(?<!\bat )(?<!\bfar )(?<!\btop )(?<!\bbottom )\bright "
     r"(?=(?:in|behind|next|beside|on top|at|above|below|under|in front|inside|into|between)\b)", ""),
    # behind, restated: "on the side farther from you", "on the far side from the robot", "past"
    (r",?\s*\bon the (?:side )?(?:farther|further|far side|away) (?:away )?from (?:you|the robot|me)"
     r"(?=\s*(?:[,.;!?]|$))", ""),
    (r",?\s*\bon the far side(?: from (?:you|the robot|me))?(?=\s*(?:[,.;!?]|$))", ""),
    (r",?\s*\bso (?:that )?it is (?:a little |slightly |a bit )?(?:farther|further) (?:away )?from (?:you|the robot|me)"
     r"(?: than [\w ]+?)?(?=\s*(?:[,.;!?]|$))", ""),
    (r"\bjust past\b", "behind"), (r"\bpast the\b", "behind the"),
    # "set it down anywhere", "put it any place": on the table
    (r"\b(?:set|put|place|leave) (it|them) (?:down )?(?:anywhere|any place|anyplace|wherever you like)"
     r"(?: on the table)?(?=\s*(?:[,.;!?]|$|\b(?:and|then)\b))", r"put \1 on the table"),
    (r",?\s*\bwherever you (?:like|want)\b", ""),
    # "into the red bowl alongside the red one (that is already in it)", "..., where the red block is"
    (r"(bowl|dish|container),?\s*(?:alongside|together with) the \w+ (?:one|block|cube)"
     r"(?: that is already (?:in )?(?:it|there)| already in it)?(?=\s*(?:[,.;!?]|$))", r"\1"),
    (r"\b(?:off|from) the table(?=\s*(?:[,.;!?]|$|\b(?:and|then|to|into|in|on|onto)\b))", ""),
    # "either one is fine", "whichever you prefer", "any one of the two is ok"
    (r"[,;]?\s*\b(?:either|any) one(?: of the \w+)? (?:is fine|will do|is ok|works)(?=\s*(?:[,.;!?]|$))", ""),
    (r",?\s*\bwhichever (?:you prefer|you like|you want)(?=\s*(?:[,.;!?]|$))", ""),
    # "use the eraser to get all the scribbles off", "so there are no marks left", "with every scribble wiped away"
    (r"\bget (all )?(the )?((?:marker |pen )?(?:scribbles|marks|ink|writing|drawings?|doodles))\b", r"wipe \1\2\3"),
    (r",?\s*\bso (?:that )?there (?:are|is) no (?:marks?|ink|writing|scribbles?|drawings?)(?: left)?(?: on it)?\b", ""),
    (r",?\s*\bwith (?:every|all the|each) (?:scribble|mark|drawing)s? (?:wiped|erased|gone|removed)(?: away| off)?\b",
     ""),
    # "all but the purple one": all except it
    (r"\ball but\b", "all except"), (r"\beverything but\b", "everything except"),
    # "whatever is in the red bowl": its contents
    (r"\b(?:whatever|what)(?:'s| is| are) (?:in|inside)\b", r"the contents of"),
    # "stack blocks: blue bottom, red top": at the bottom, on top
    (r"\b(" + _COLOR_WORDS + r") (top|bottom)"
     r"(?=\s*(?:[,;.!]|and\b|$))", r"\1 at the \2"),
    (r"\b(" + _COLOR_WORDS + r") middle"
     r"(?=\s*(?:[,;.!]|and\b|$))", r"\1 in the middle"),
    # "the reds": the red ones
    (r"\b(" + _COLOR_WORDS + r")s\b", r"\1 ones"),
    # "the block that matches the bowl's colour": the block that matches the bowl
    (r"\b(match(?:es)?) (the \w+(?: \w+)?)'s colou?r\b", r"\1 \2"),
    # "at the marked spot", "at the target location": the pyramid's area, the only marked one
    (r"\bthe (?:marked|target|designated|goal|assigned) (?:spot|location|area|position|place|site|zone)\b",
     "the pyramid area"),
    # indifference said aloud, at the end of a clause: leaves open what is open anyway
    (r",?\s*(?:(?:it|the order|order|the order in between) )?dont matter"
     r"(?: which(?: ones?)?| the order| what order| which goes where| about the order)?(?=\s*(?:[,;.!]|$))", ""),
    (r",?\s*any (?:one|two|three|four|five|six|\d|order)? ?(?:of them )?(?:will do|is fine|are fine|works|is ok)"
     r"(?=\s*(?:[,;.!]|$|and\b))", ""),
    (r",?\s*if (?:that is|it is) (?:ok|okay|alright|all right|fine)(?=\s*(?:[,;.!?]|$))", ""),
    (r",?\s*if you dont mind(?=\s*(?:[,;.!?]|$))", ""),
    (r"\b(i|you|we|they)'ll\b", r"\1 will"), (r"'s\b", ""),
    (r"s'(\s|$)", r"s\1"),
    (r"(\d)\s*(cm|mm|m|centimeters?|centimetres?|millimeters?|millimetres?|inch(?:es)?)\b", r"\1 \2"),
    (r"\b(top|left|right|bottom|up|upper|lower)\s*-\s*most\b", r"\1most"),
    (r"\bup\s*most\b", "uppermost"), (r"\bupmost\b", "uppermost"),
    (r":", ","),  # "build a tower: red at the bottom, ..."
    # "the corner of up right", "the up left corner": the top right / top left corner
    (r"\bthe corner (?:of|at|in|on) (?:the )?(up|upper|top|down|lower|bottom) (left|right)\b", r"the \1 \2 corner"),
    (r"\b(?:up|upper) (left|right) corner\b", r"top \1 corner"), (r"\bdown (left|right) corner\b", r"bottom \1 corner"),
    # corners said from the robot's seat: back / far = top, front / near = bottom
    (r"\b(back|far) (left|right) corner\b", r"top \2 corner"),
    (r"\b(front|near) (left|right) corner\b", r"bottom \2 corner"),
    (r"\b(top|bottom) (middle|centre|center)\b", r"\1 side"),
    (r"\bthe corner (?:at|in|on) the (top|bottom) (left|right)\b", r"the \1 \2 corner"),
    (r"\bdown the (left|right|top|bottom) (side|edge)\b", r"along the \1 \2"),  # "in a line down the right side"
    (r"\bto the top of the (tower|stack|pile)\b", r"on top of the \1"),  # "add X to the top of the tower"
    (r"\bon top of that( one)?\b", "on top of it"), (r"\bbehind of\b", "behind"),
    (r"\bthe (top|bottom|highest|lowest|uppermost) (two|three|four|2|3|4)\b", r"the \2 \1"),  # "the top two blocks"
    # the far / near end of the table, its back / front: the top / bottom side
    (r"\b(?:the )?(?:far|back) (?:end|edge|side) of the (table|workspace)\b", r"the top side of the \1"),
    (r"\b(?:the )?(?:near|front) (?:end|edge|side) of the (table|workspace)\b", r"the bottom side of the \1"),
    # "along the front edge", "at the far side": of the table, said without it
    (r"\b(along|at|on|to) the (?:far|back) (?:edge|side)\b(?! of\b)", r"\1 the top side"),
    (r"\b(along|at|on|to) the (?:near|front) (?:edge|side)\b(?! of\b)", r"\1 the bottom side"),
    (r"\b(the )?(far|back) end\b", "the top side"), (r"\b(the )?(near|front) end\b", "the bottom side"),
    (r"\bthe back of the table\b", "the top side of the table"),
    (r"\bthe front of the table\b", "the bottom side of the table"),
    # the far / near side of an object: behind it / in front of it
    (r"\b(on |at |to )?the far side of\b", "behind"), (r"\b(on |at |to )?the near side of\b", "in front of"),
)
_TOKEN = re.compile(r"\d+(?:-\d+)+|\d+(?:\.\d+)?(?:st|nd|rd|th)?|[a-z]+(?:-[a-z]+)*|[,?;!.&]")

#: Single words -> (terminal, meaning): built from the tables above.
WORDS: dict[str, tuple[str, str]] = {}


def _build_words() -> None:
    for terminal, words in _CLOSED.items():
        for w in words:
            WORDS.setdefault(w, (terminal, _MEANINGS.get(w, w)))
    for terminal, words in VERBS.items():
        for w in words:
            WORDS.setdefault(w, (terminal, w))
    for w, kind in SUPERLATIVES.items():
        WORDS[w] = ("SUPERL", kind)
    for w, n in ORDINALS.items():
        WORDS[w] = ("ORDINAL", str(n))
    for w, n in NUMBERS.items():
        WORDS.setdefault(w, ("NUMBER", str(n)))
    WORDS["1st"] = ("FIRST", "first")
    WORDS["one"] = ("ONE", "1")
    WORDS["ones"] = ("ONES", "1")
    for c in COLORS:
        WORDS[c] = ("COLOR", c)
    for w, c in COLOR_SYNONYMS.items():
        WORDS[w] = ("COLOR", c)
    for w in COLOR_GROUPS:
        WORDS[w] = ("COLOR", w)


_build_words()

#: Nouns whose plural is not the singular plus "s" / "es".
_IRREGULAR_PLURALS = {"pieces": "piece", "boxes": "box", "spheres": "sphere", "cubes": "cube"}


def singular(word: str, known: Iterable[str]) -> tuple[str, bool] | None:
    """(singular form, was plural) of a noun in `known` ("blocks" -> ("block", True)), else None."""
    known = set(known)
    if word in known:
        return word, False
    if word in _IRREGULAR_PLURALS and _IRREGULAR_PLURALS[word] in known:
        return _IRREGULAR_PLURALS[word], True
    for cut in (1, 2):
        if word.endswith("s") and word[:-cut] in known:
            return word[:-cut], True
    return None


def number(text: str) -> float | None:
    """The value of a number word or digits, else None."""
    if re.fullmatch(r"\d+(\.\d+)?", text):
        return float(text)
    return float(NUMBERS[text]) if text in NUMBERS else None


#: A speaker correcting what they just said: "..., no wait, the green one", "... actually no
#: put it on the green block", "... wait no in the red bowl sorry". A bare "no" counts only
#: before what can replace a phrase (not "no block is ...").
_CORRECTION = re.compile(
    r"[,.;]?\s*\b(?:no,? wait|wait,? no|actually,? no|no,? sorry|sorry,? no|no no|i mean|i meant|or rather|"
    r"wait|actually|sorry|no(?=,?\s+(?:the|in|into|on|onto|put|place|make)\b))\b[,.]?\s+")
#: What a correction may replace, by how it starts (the last such phrase before it).
_CORRECTED_PLACE = re.compile(r"\b(?:in|into|inside|on|onto|on top of|next to|beside|to the (?:left|right) of|"
                              r"in front of|behind)\b")
_CORRECTED_OBJECT = re.compile(r"\b(?:the|a) (?:\w+ )?(?:block|cube|box|one)\b")
_CORRECTED_BOWL = re.compile(r"\b(?:the|a) (?:\w+ )?bowl\b")
_VERB_START = re.compile(r"^(?:put|place|move|stack|set|drop|take)\b")
_STEP_VERB = re.compile(r"\b(?:put|place|move|stack|set|drop|take|grab|pick)\b")


def _self_corrected(text: str) -> str:
    """The command as the speaker finally meant it: the part after a correction replaces
    the last phrase of its kind before it (a place, a bowl, a block), or, when it starts
    with a verb, the step it corrects (from that step's verb on; "it" in it being that
    step's object). Unchanged when no
    phrase of its kind comes before."""
    m = _CORRECTION.search(text)
    if m is None or m.start() == 0:
        return text
    said, fix = text[:m.start()].rstrip(" ,."), re.sub(r"[,.]?\s*\b(?:sorry|i mean)\s*$", "", text[m.end():]).strip()
    if not fix:
        return text
    if _VERB_START.match(fix):  # the step being corrected starts at the last verb before the correction
        verbs = list(_STEP_VERB.finditer(said))
        step_at = verbs[-1].start() if verbs else 0
        mover = _CORRECTED_OBJECT.search(said, step_at)
        fix = re.sub(r"\bit\b", mover.group(0), fix, count=1) if mover else fix
        return _self_corrected(said[:step_at] + fix)
    kind = _CORRECTED_PLACE if _CORRECTED_PLACE.match(fix) else _CORRECTED_BOWL if "bowl" in fix.split()[:4] \
        else _CORRECTED_OBJECT if _CORRECTED_OBJECT.match(fix) else None
    last = list(kind.finditer(said)) if kind is not None else []
    if not last:
        return text
    start = last[-1].start()
    if kind is not _CORRECTED_PLACE:  # "put the red block, i mean the green block, in the bowl"
        fix = re.sub(r"^((?:the|a) (?:\w+ )?(?:block|cube|box|one|bowl)),\s*", r"\1 ", fix)
    # a place replaces the rest of the clause; an object or a bowl only its own phrase
    end = len(said) if kind is _CORRECTED_PLACE else last[-1].end()
    return _self_corrected(said[:start] + fix + said[end:])


def _spelled(command: str) -> str:
    text = command.lower().strip()
    for pattern, repl in _SPELLING:
        text = re.sub(pattern, repl, text)
    return _self_corrected(text).replace("'", " ")


def _raw_words(text: str) -> list[tuple[str, str]]:
    """(word, as written) pairs: hyphenated words split ("top-left" -> "top", "left")
    except a level spec ("3-2-1"); ".", "!" and "?" a comma between sentences ("." and "!"
    dropped at the end), ";" a comma."""
    out: list[tuple[str, str]] = []
    tokens = _TOKEN.findall(text)
    for k, tok in enumerate(tokens):
        more = tok in (".", "!", "?") and any(t not in (".", "!", "?") for t in tokens[k + 1:])
        if tok in (".", "!") or more:
            if more:
                out.append((",", tok))  # "Put the red one in its bowl. Same with the blue."
            continue
        if tok == ";":
            out.append((",", tok))
        elif "-" in tok and not tok[0].isdigit():
            out += [(part, tok) for part in tok.split("-") if part]
        else:
            out.append((tok, tok))
    return out


def tokenize(command: str, scene_nouns: Iterable[str] = ()) -> list[Word]:
    """The command as Words. `scene_nouns` are concept names the scene holds (they are
    nouns too: "cylinder"). GroundingError naming the first word the lexicon does not know
    (a hyphenated word whole: "sun-coloured")."""
    pairs = _raw_words(_spelled(command))
    words = [w for w, _ in pairs]
    nouns = {**NOUNS, **{c: c for c in scene_nouns}}
    out: list[Word] = []
    i = 0
    while i < len(words):
        match = None
        for n in range(min(_LONGEST, len(words) - i), 1, -1):
            key = tuple(words[i:i + n])
            if key in PHRASES:
                match = (n, PHRASES[key])
                break
        if match is not None:
            n, (terminal, meaning) = match
            text = " ".join(words[i:i + n])
            if terminal == "NOUN":
                out.append(Word("NOUN", _PHRASE_NOUNS[text], text))
            elif terminal:
                out.append(Word(terminal, meaning, text))
            i += n
            continue
        word = _word(words[i], nouns)
        if word is None and re.search(r"([a-z])\1\1", words[i]):  # "pleeease", "sooo": drawn out
            word = _word(re.sub(r"([a-z])\1{2,}", r"\1", words[i]), nouns)
        if word is None:
            like = _known_like(words[i], nouns)
            if len(words[i]) < MIN_CORRECTED or not like:
                raise UnknownWord(pairs[i][1], first=not out, like=like)
            word = replace(_word(like, nouns), typo=pairs[i][1])  # "botom": one typo from one known word
        if word.terminal:
            out.append(word)
        i += 1
    if out and out[0].text == "so":  # "so, put ...": a start, not "so that"
        out = out[1:]
    end = len(out) - (1 if out and out[-1].terminal == "QMARK" else 0)
    if end > 1 and out[end - 1].terminal == "_THEN":  # "..., could you move it afterwards?": no later step
        out = out[:end - 1] + out[end:]
    return _without_loose_commas(out)


def _without_loose_commas(words: list[Word]) -> list[Word]:
    """Commas left with nothing to separate once filler is gone ("..., please?", "ok,
    put ..."): at the start, at the end, before "?" and after another comma."""
    out: list[Word] = []
    for k, w in enumerate(words):
        if w.terminal == "_COMMA" and (not out or out[-1].terminal == "_COMMA" or k + 1 == len(words)
                                       or words[k + 1].terminal == "QMARK"):
            continue
        out.append(w)
    return out


_LONGEST = max(len(k) for k in PHRASES)


#: Letters a misspelt word needs for its correction to be read instead of refused: in five
#: letters or more, one edit from exactly one known word is that word ("botom", "stakc");
#: a shorter one is only suggested ("bol": bowl? box?), a guess is not what was said.
MIN_CORRECTED = 5


def _known_like(w: str, nouns: dict[str, str]) -> str:
    """The one known word a misspelt `w` (3 letters or more) is one edit away from (a letter
    added, dropped or changed, or two neighbours swapped); "" when none or several are."""
    if len(w) < 3:
        return ""
    # A typo seldom changes the first letter (unless it swaps the first two): without
    # that rule "warm" would be "arm".
    close = {k for k in (*WORDS, *nouns) if abs(len(k) - len(w)) <= 1 and _one_edit(w, k)
             and (k[0] == w[0] or (k[:2] == w[1::-1] and k[2:] == w[2:]))}
    return close.pop() if len(close) == 1 else ""


def _one_edit(a: str, b: str) -> bool:
    """Whether a and b differ by exactly one insertion, deletion, substitution or swap of
    two adjacent letters (the optimal string alignment distance is 1)."""
    if a == b:
        return False
    if len(a) > len(b):
        a, b = b, a
    i = 0
    while i < len(a) and a[i] == b[i]:
        i += 1
    if len(a) < len(b):
        return a[i:] == b[i + 1:]
    return a[i + 1:] == b[i + 1:] or (i + 1 < len(a) and a[i] == b[i + 1] and a[i + 1] == b[i] and
                                      a[i + 2:] == b[i + 2:])


def _word(w: str, nouns: dict[str, str]) -> Word | None:
    """One word as a Word (terminal "" for filler), None when unknown."""
    if w in FILLER:
        return Word("", "", w)
    if re.fullmatch(r"\d+(?:-\d+)+", w):
        return Word("LEVELS", w, w)
    if re.fullmatch(r"\d+(\.\d+)?", w):
        return Word("NUMBER", w, w)
    if w in WORDS:
        terminal, meaning = WORDS[w]
        return Word(terminal, meaning, w)
    noun = singular(w, nouns)
    if noun is not None:
        return Word("NOUN", nouns[noun[0]], w, plural=noun[1])
    if w in GERUNDS:  # "would you mind putting ...", "how about stacking ...": the verb
        terminal, verb = GERUNDS[w]
        return Word(terminal, verb, w)
    return None


def _gerunds() -> dict[str, tuple[str, str]]:
    """Every verb's -ing form (put -> putting, place -> placing, stack -> stacking) -> its
    (terminal, verb); forms that are words of their own are left out."""
    out: dict[str, tuple[str, str]] = {}
    for terminal, verbs in VERBS.items():
        for v in verbs:
            forms = {v + "ing", v[:-1] + "ing" if v.endswith("e") else "", v + v[-1] + "ing"}
            for form in forms - {""}:
                if form not in WORDS:
                    out.setdefault(form, (terminal, v))
    return out


GERUNDS = _gerunds()

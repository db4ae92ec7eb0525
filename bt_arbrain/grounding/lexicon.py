"""The vocabulary of the rules grounder's command language, and its tokeniser.

Words are grouped by role, not by sentence: a command is a verb, object phrases
(determiners, quantities, colours, nouns, conjunctions, exclusions) and prepositional
phrases (destination, tool). docs/reasoning.md has the grammar.
"""
from __future__ import annotations

import re

#: Verb -> task family.
VERBS: dict[str, str] = {
    **dict.fromkeys(("put", "place", "move", "drop", "transfer", "bring", "carry", "pick", "load", "throw"), "pick-place"),
    **dict.fromkeys(("build", "stack", "make", "assemble", "construct", "form", "create"), "pyramid"),
    **dict.fromkeys(("clean", "wipe", "erase", "clear", "scrub"), "clean-board"),
}
#: Noun (singular) -> object concept; scene concepts are nouns too (e.g. "cylinder").
NOUNS: dict[str, str] = {"block": "block", "cube": "block", "brick": "brick", "eraser": "eraser",
                         "board": "board", "whiteboard": "board", "bowl": "bowl"}
COLORS = frozenset(("red", "green", "blue", "yellow", "orange", "purple", "pink", "white", "black",
                    "brown", "grey", "gray", "cyan", "magenta", "violet"))
NUMBERS: dict[str, int] = {w: i for i, w in enumerate(
    ("zero", "one", "two", "three", "four", "five", "six", "seven", "eight", "nine", "ten"))}
DEFINITE = frozenset(("the", "this", "that", "these", "those"))
INDEFINITE = frozenset(("a", "an", "any", "some"))
UNIVERSAL = frozenset(("all", "every", "each", "both"))
PRONOUN = frozenset(("one", "ones"))  # "the green one"
EXCEPT = "except"
AND = "and"
DESTINATION = frozenset(("in", "into", "inside", "to", "onto", "on"))
TOOL = frozenset(("with", "using"))
STRUCTURE = "pyramid"
#: Words that carry no meaning for grounding.
FILLER = frozenset(("please", "can", "could", "would", "you", "robot", "now", "then", "up", "off", "it", "them",
                    "of", "together", "me", "kindly", "for", "from", "as", "out", "over", "there"))

# Multi-word markers become one token before splitting ("other than" -> "except").
_PHRASES = (
    (r"\bwhite board\b", "whiteboard"), (r"\bwith the exception of\b", "except"), (r"\bexcept for\b", "except"),
    (r"\bother than\b", "except"), (r"\bapart from\b", "except"), (r"\bbut not\b", "except"),
    (r"\bbut\b", "except"), (r"\bexcluding\b", "except"), (r"\bin to\b", "into"), (r"\bon to\b", "onto"),
)
_TOKEN = re.compile(r"\d+(?:-\d+)+|[a-z]+|\d+|,")


def tokenize(command: str) -> list[str]:
    """Lower-case word tokens; commas become "and", digit groups like "3-2-1" stay whole."""
    text = command.lower()
    for pattern, repl in _PHRASES:
        text = re.sub(pattern, repl, text)
    return [AND if t == "," else t for t in _TOKEN.findall(text)]


def singular(word: str, known: set[str] | frozenset[str]) -> tuple[str, bool] | None:
    """(singular form, was plural) of a noun in `known` ("blocks" -> ("block", True)), else None."""
    for form, plural in ((word, False), (word[:-1], True), (word[:-2], True)):
        if form in known and (not plural or word.endswith("s")):
            return form, plural
    return None


def number(word: str) -> int | None:
    """The value of a number word or digits, else None."""
    if word.isdigit():
        return int(word)
    return NUMBERS.get(word)

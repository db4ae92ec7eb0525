"""The rules grounder's parts one at a time: the lexicon (words, synonyms, filler, unknown
words), the parser (readings, the speed-ups giving the same parses), the semantics by
construction (quantities and reference, attributes and selection, relative clauses,
relations and places, patterns, negation, sequencing, cleaning, questions) and the
equivalence of tasks."""
from __future__ import annotations

import pytest
from lark import Lark
from lark.visitors import CollapseAmbiguities

from bt_arbrain.eval import bench_language as bl
from bt_arbrain.eval.bench_planning import block, stacked, tabletop
from bt_arbrain.goal_language import parse_task, task_to_json
from bt_arbrain.grounding import GroundingError, RulesGrounder, grammar
from bt_arbrain.grounding import lexicon as lx
from bt_arbrain.grounding.equivalence import describe, normal_form, same_task
from bt_arbrain.grounding.interpreter import Discourse

G = RulesGrounder()


def goals(command: str, scene) -> list[dict]:
    """The command's goals in the goal language (normal form)."""
    return task_to_json(normal_form(G.to_spec(command, scene)))["goals"]


def refused(command: str, scene) -> str:
    with pytest.raises(GroundingError) as info:
        G.ground(command, scene)
    return str(info.value)


THREE = bl.three_blocks()  # red (0.45, -0.12), green (0.55, 0.08), blue (0.63, -0.05); yellow bowl (0.45, 0.19)


# ---- lexicon --------------------------------------------------------------------------------------
def test_words_are_classified_with_their_meaning():
    words = lx.tokenize("Could you please put the grey cube on top of the violet one?")
    assert [(w.terminal, w.meaning) for w in words] == [
        ("PUT", "put"), ("THE", "the"), ("COLOR", "gray"), ("NOUN", "block"), ("ONTOP", "on"), ("THE", "the"),
        ("COLOR", "purple"), ("ONE", "1"), ("QMARK", "?")]
    assert lx.tokenize("put the blocks")[-1].plural and not lx.tokenize("put the block")[-1].plural


@pytest.mark.parametrize("command, word", [("put the red block in the crate", "crate"),
                                           ("put it in the sun-coloured bowl", "sun-coloured"),
                                           ("kindly juggle everything", "juggle")])
def test_an_unknown_word_is_refused_by_name(command, word):
    """"crate" is one edit from "create": read so, the command makes no sense, so the word
    is refused as written."""
    assert f"unknown word '{word}'" in refused(command, THREE)


@pytest.mark.parametrize("command, expected", [
    ("stack the blocks with blue on the botom and red on top",
     "on(red_block, green_block), on(green_block, blue_block)"),
    ("put the red block in the yelow bowl", "in(red_block, yellow_bowl)"),
])
def test_a_long_word_one_typo_from_one_known_word_is_read_as_it(command, expected):
    assert [w.typo for w in lx.tokenize(command) if w.typo]
    assert describe(G.to_spec(command, THREE)) == expected


@pytest.mark.parametrize("command, suggested", [("put the red blok in the bowl", "block"),
                                                ("put the rde block in the bowl", "red"),
                                                ("puut the red block in the bowl", "put"),
                                                ("put it in the bwl", "bowl"),
                                                ("put the red block in the bwol", "bowl")])
def test_a_misspelt_word_is_refused_with_the_word_it_is_one_edit_from(command, suggested):
    with pytest.raises(lx.UnknownWord) as info:
        lx.tokenize(command)
    assert info.value.like == suggested and f"did you mean '{suggested}'?" in str(info.value)


@pytest.mark.parametrize("command", ["put the red block in the basket", "gather the blocks",
                                     "put the gren block in the bowl",  # gren: green or grey
                                     "put the harm blocks in the bowl"])  # not "arm": a first letter kept
def test_no_suggestion_when_no_one_word_is_one_edit_away(command):
    with pytest.raises(lx.UnknownWord) as info:
        lx.tokenize(command)
    assert info.value.like == "" and "did you mean" not in str(info.value)


def test_filler_and_contractions():
    assert [w.text for w in lx.tokenize("hey robot, go ahead and put it down, thanks") if w.text != ","] == \
        ["put", "it"]
    assert [w.terminal for w in lx.tokenize("don't touch it")] == ["DONT", "TOUCH", "IT"]
    assert lx.tokenize("move it 5cm to the left")[2:4] == [lx.Word("NUMBER", "5", "5"), lx.Word("UNIT", "cm", "cm")]


def test_scene_concepts_are_nouns():
    assert lx.tokenize("put the cylinders away", {"cylinder"})[2] == lx.Word("NOUN", "cylinder", "cylinders", True)
    with pytest.raises(GroundingError, match="unknown word 'pyramidion'"):
        lx.tokenize("put the pyramidion away", {"cylinder"})


# ---- the parser -------------------------------------------------------------------------------------
def _shape(node) -> tuple | str:
    """A tree as nested tuples (rule, children...), tokens as (type, value)."""
    if hasattr(node, "data"):
        return (str(node.data), *(_shape(c) for c in node.children))
    return f"{node.type}:{node}"


def _plain(words):
    """Every reading by lark's own Earley parser, without the speed-ups."""
    text = (grammar.resources.files(grammar.__package__).joinpath("commands.lark").read_text())
    plain = Lark(text, parser="earley", lexer=grammar._WordLexer, ambiguity="explicit", propagate_positions=True,
                 start=["start", "continuation"])
    grammar._WordLexer.lookahead.next_type = words[0].terminal
    return {_shape(t) for t in CollapseAmbiguities().transform(plain.parse(list(enumerate(words)), start="start"))}


@pytest.mark.parametrize("command", ["put the block in the bowl on the left",
                                     "stack the blocks with the blue one on top",
                                     "put each block in the bowl of the same colour"])
def test_lookahead_and_indexing_keep_every_reading(command):
    words = lx.tokenize(command)
    grammar.clear_cache()
    ours = {_shape(t) for t in grammar.parse(words)}
    assert ours == _plain(words)


def test_memoised_parses_are_rebound_to_the_new_words():
    grammar.clear_cache()
    first = G.to_spec("put the red block in the bowl", THREE)
    second = G.to_spec("place the green block in the bowl", THREE)  # same word classes: a memo hit
    assert task_to_json(first)["goals"][0]["object"] == "red_block"
    assert task_to_json(second)["goals"][0]["object"] == "green_block"


def test_a_command_is_split_at_then():
    grammar.clear_cache()
    trees = grammar.parse(lx.tokenize("put the red block in the bowl, then the green one"))
    for tree in trees:  # two steps, the second elided, a part break between them
        assert [c.data for c in tree.children[0].children] == ["step", "part_break", "elided"]


def test_where_the_command_stops_making_sense():
    assert "cannot read 'on' after" in refused("put the red block in the bowl on on", THREE)


# ---- quantities and reference -------------------------------------------------------------------
def test_quantities():
    blocks = {"red_block", "green_block", "blue_block"}
    assert {g["object"] for g in goals("put all the blocks in the bowl", THREE)} == blocks
    assert {g["object"] for g in goals("put each block in the bowl", THREE)} == blocks
    (one,) = goals("put a block in the bowl", THREE)
    assert set(one["object"]["one_of"]) == blocks and "distinct" not in one["object"]
    two = goals("put two blocks in the bowl", THREE)
    assert len(two) == 2 and all(set(g["object"]["one_of"]) == blocks for g in two)
    assert two[0]["object"]["distinct"] == two[1]["object"]["distinct"]
    assert "needs two" in refused("put both blocks in the bowl", THREE)
    assert "asked for 4" in refused("put four blocks in the bowl", THREE)
    assert "how many" in refused("put a few blocks in the bowl", THREE)
    assert "ambiguous" in refused("put the block in the bowl", THREE)


def test_reference_it_them_one_and_the_rest():
    assert goals("pick up the green block and drop it in the bowl", THREE) == [
        {"relation": "in", "object": "green_block", "container": "yellow_bowl"}]
    assert goals("put the red block on the green one", THREE)[0]["support"] == "green_block"
    rest = goals("put the red block on the blue block and the rest in the bowl", THREE)
    assert {"relation": "in", "object": "green_block", "container": "yellow_bowl"} in rest
    assert "refer" in refused("put it in the bowl", THREE)  # nothing before "it"
    # a session's previous command: "it" is what it moved
    later = RulesGrounder(Discourse(("blue_block",), "block"))
    assert task_to_json(later.to_spec("now put it in the bowl", THREE))["goals"][0]["object"] == "blue_block"
    assert {g["object"] for g in task_to_json(later.to_spec("put the other blocks in the bowl", THREE))["goals"]} \
        == {"red_block", "green_block"}


# ---- attributes, superlatives, ordinals --------------------------------------------------------------
def test_superlatives_relative_to_hand_robot_object_and_place():
    def first(command):
        return goals(command, THREE)[0]["object"]
    assert first("put the block closest to the hand in the bowl") == "red_block"  # hand at (0.40, 0)
    assert first("put the block farthest from you in the bowl") == "blue_block"
    assert first("put the block nearest the bowl in the bowl") == "green_block"
    assert first("put the block closest to the top right corner in the bowl") == "blue_block"
    assert first("put the leftmost block in the bowl") == "green_block"
    assert first("put the rightmost block in the bowl") == "red_block"
    assert first("put the second block from the left in the bowl") == "blue_block"
    assert first("put the second closest block to the bowl in the bowl") == "blue_block"  # 0.300 m, red 0.310 m


def test_ties_and_orders_that_cannot_be_told_are_refused():
    level = tabletop([block("red", 0.50, 0.10), block("green", 0.50, -0.10)])
    assert "level" in refused("put the topmost block in the middle", level)
    assert "same size" in refused("put the biggest block in the middle", THREE)
    assert "from where" in refused("put the second block in the bowl", THREE)
    tower = bl.tower_scene()  # red on green on blue, a yellow block nearer the robot
    assert goals("put the top block in the bowl", tower)[0]["object"] == "red_block"  # farthest and highest


# ---- relative clauses ------------------------------------------------------------------------------------
def test_relative_clauses():
    bowls = bl.in_bowls()  # red block in the red bowl, blue block in the green bowl
    assert goals("put the block that is in the green bowl on the green block", bowls)[0]["object"] == "blue_block"
    assert goals("put the yellow block in the bowl that has the blue block", bowls)[0]["container"] == "green_bowl"
    assert goals("put the yellow block in the bowl containing the red block", bowls)[0]["container"] == "red_bowl"
    assert "no bowl is empty" in refused("put the green block in the empty bowl", bowls)
    assert goals("put the block to the left of the blue block in the bowl", THREE)[0]["object"] == "green_block"
    stack = bl.stack_scene()
    assert goals("put the block under the red block in the middle", stack)[0]["object"] == "green_block"


# ---- relations and places ------------------------------------------------------------------------------
def test_places_and_offsets():
    assert goals("put the red block in the top right corner", THREE)[0]["place"] == "top right corner"
    assert goals("move the red block 10 cm to the left", THREE)[0]["place"] == [0.45, -0.02]
    assert goals("put the red block a bit behind the green block", THREE)[0]["place"] == \
        {"of": "green_block", "direction": "above", "distance": "a bit"}
    assert goals("put the red block between the green and blue blocks", THREE)[0]["place"] == [0.59, 0.015]
    spots = goals("put the red block next to the bowl", THREE)[0]["place"]["one_of"]
    assert {s["direction"] for s in spots} == {"left", "right", "above", "below"}
    assert "covered by yellow_bowl" in refused("put the red block in the bottom left corner", THREE)
    assert "which corner" in refused("put the red block in the corner", THREE)


def test_different_corners_leave_out_those_under_a_bowl():
    corners = goals("put the blocks in different corners", THREE)
    assert all(set(g["place"]["one_of"]) == {"top left corner", "top right corner", "bottom right corner"}
               for g in corners)
    assert "cannot go in 2 different corners" in refused("put the three blocks in two different corners", THREE)


# ---- patterns ------------------------------------------------------------------------------------------------
def test_towers():
    tower = goals("stack the blocks with the red one at the bottom", THREE)
    assert len(tower) == 2 and tower[-1]["support"] == "red_block"
    assert tower[0]["support"]["var"] == tower[1]["object"]["var"]  # the middle level, shared
    assert "same size" in refused("stack the blocks from largest to smallest", THREE)
    assert goals("stack the red block on the green block on the blue block", THREE) == [
        {"relation": "on", "object": "red_block", "support": "green_block"},
        {"relation": "on", "object": "green_block", "support": "blue_block"}]
    assert "cannot be on itself" in refused("stack the red block on the red block", THREE)


def test_lines_matching_and_the_pyramid():
    line = goals("line up the blocks along the bottom side", THREE)
    assert {p["index"] for p in line[0]["place"]["one_of"]} == {0, 1, 2}
    matching = bl.matching_scene()
    assert {(g["object"], g["container"]) for g in goals("sort the blocks into the bowls by colour", matching)} == {
        ("red_block", "red_bowl"), ("green_block", "green_bowl"), ("blue_block", "blue_bowl")}
    mismatched = goals("put each block in a bowl of a different colour", matching)
    assert all(g["object"].split("_")[0] not in str(g["container"]) for g in mismatched)
    assert len(goals("build a pyramid", bl.SCENES["pyramid-flat"]())) == 6
    assert "only the 3-2-1" in refused("build a 4-3-2-1 pyramid", bl.SCENES["pyramid-flat"]())


# ---- negation and restriction, sequencing -------------------------------------------------------------------
def test_negation_and_restriction():
    def movers(command):
        return {g["object"] for g in goals(command, THREE)}
    assert movers("put all blocks in the bowl except the red one") == {"green_block", "blue_block"}
    assert movers("put every block other than the green one in the bowl") == {"red_block", "blue_block"}
    assert movers("put the blocks that are not blue in the bowl") == {"red_block", "green_block"}
    assert movers("put all blocks in the bowl but leave the blue one where it is") == {"red_block", "green_block"}
    assert movers("put only the red block in the bowl") == {"red_block"}
    assert "nothing to do" in refused("leave the red block where it is", THREE)
    assert "both to be moved and to be left" in refused("put the red block in the bowl but don't touch the red block",
                                                        THREE)


def test_sequencing_is_a_conjunction_and_contradictions_are_refused():
    seq = goals("first put the green block on the blue block, then put the red block on it", THREE)
    assert seq == [{"relation": "on", "object": "green_block", "support": "blue_block"},
                   {"relation": "on", "object": "red_block", "support": "green_block"}]
    assert "cannot both" in refused("put the red block in the bowl and after that put it in the middle", THREE)
    assert "one task per command" in refused("put the red block in the bowl, then build a pyramid", THREE)


def test_a_genuinely_ambiguous_command_is_refused():
    """Red stands on blue, blue next to the bowl: "put the red block on the blue block next
    to the bowl" could mean on(red, blue) (the blue block next to the bowl) or red next to
    the bowl (the red block on the blue one): equally simple readings, different goals."""
    blue = block("blue", 0.45, 0.05)
    scene = tabletop([blue, stacked("red", blue), block("green", 0.62, -0.15)], [("yellow", 0.45, 0.19)])
    assert "ambiguous" in refused("put the red block on the blue block next to the bowl", scene)


# ---- cleaning and questions -------------------------------------------------------------------------------------
def test_cleaning():
    board = bl.SCENES["clean-board"]()
    for command in ("wipe the writing off the board", "use the eraser to clean the whiteboard",
                    "get rid of the scribbles", "erase the board with the eraser"):
        assert goals(command, board) == [{"relation": "clean", "object": "board", "tool": "eraser"}]
    assert "not the table" in refused("clean the table", board)


def test_how_many_is_answered_other_questions_refused():
    assert refused("how many blocks are there?", THREE).startswith("there are 3 blocks")
    assert refused("how many red blocks do you see", THREE).startswith("there is 1 red block: red_block")
    assert "is a question" in refused("where is the red block?", THREE)


# ---- equivalence of tasks -------------------------------------------------------------------------------------
def test_same_task_up_to_order_and_names():
    a = parse_task({"goals": [
        {"relation": "on", "object": "blue_block", "support": {"one_of": ["r", "g"], "var": "x", "distinct": "t"}},
        {"relation": "on", "object": {"one_of": ["r", "g"], "var": "x", "distinct": "t"},
         "support": {"one_of": ["r", "g"], "var": "y", "distinct": "t"}}]})
    b = parse_task({"goals": [
        {"relation": "on", "object": {"one_of": ["g", "r"], "var": "m", "distinct": "q"},
         "support": {"one_of": ["g", "r"], "distinct": "q"}},
        {"relation": "on", "object": "blue_block", "support": {"one_of": ["g", "r"], "var": "m", "distinct": "q"}}]})
    assert same_task(a, b)
    c = parse_task({"goals": [
        {"relation": "on", "object": "blue_block", "support": {"one_of": ["r", "g"], "distinct": "t"}},
        {"relation": "on", "object": {"one_of": ["r", "g"], "distinct": "t"},
         "support": {"one_of": ["r", "g"], "distinct": "t"}}]})
    assert not same_task(a, c)  # without the shared var the middle level is not one block


@pytest.mark.parametrize("previous, follow_up, expected", [
    ("put the red block in the bowl", "and the green one too", [("in", "green_block", "yellow_bowl")]),
    ("put the red block in the bowl", "do the same with the blue block", [("in", "blue_block", "yellow_bowl")]),
    ("put the red block in the bowl", "same for the green block", [("in", "green_block", "yellow_bowl")]),
    ("stack the red block on the green block", "now the blue one", [("on", "blue_block", "green_block")]),
])
def test_a_follow_up_repeats_the_previous_commands_step(previous, follow_up, expected):
    grounder = RulesGrounder(Discourse(("red_block",), "block", previous))
    got = task_to_json(normal_form(grounder.to_spec(follow_up, THREE)))["goals"]
    assert [(g["relation"], g["object"], g.get("container") or g.get("support")) for g in got] == expected


@pytest.mark.parametrize("command, reason", [("the green one", "what should happen to 'the green one'"),
                                             ("do the same with the blue block", "the same as which command")])
def test_a_follow_up_with_nothing_before_it_is_refused(command, reason):
    assert reason in refused(command, THREE)


BEFORE = Discourse(("red_block", "green_block"), "block", "put the red and green blocks in the bowl",
                   (("red_block", "at", (0.45, -0.12)), ("green_block", "on", "blue_block")))


@pytest.mark.parametrize("command, expected", [
    ("put the red block back", [("at", "red_block", [0.45, -0.12])]),
    ("put them back where they were", [("at", "red_block", [0.45, -0.12]), ("on", "green_block", "blue_block")]),
    ("undo that", [("at", "red_block", [0.45, -0.12]), ("on", "green_block", "blue_block")]),
    ("put the red block back in the bowl", [("in", "red_block", "yellow_bowl")]),  # "back" before a destination
])
def test_back_and_undo_return_objects_where_the_command_before_found_them(command, expected):
    got = task_to_json(normal_form(RulesGrounder(BEFORE).to_spec(command, THREE)))["goals"]
    assert sorted((g["relation"], g["object"], g.get("place") or g.get("support") or g.get("container"))
                  for g in got) == sorted(expected)


@pytest.mark.parametrize("discourse, command, reason", [
    (BEFORE, "put the blue block back", "blue_block was not moved by the command before"),
    (None, "put the red block back", "back where?"),
    (None, "undo that", "nothing to undo"),
])
def test_back_with_nothing_to_return_to_is_refused(discourse, command, reason):
    with pytest.raises(GroundingError, match=reason):
        RulesGrounder(discourse).ground(command, THREE)


def test_a_colour_nothing_seen_has_is_the_one_block_whose_colour_was_not_seen():
    """A block hidden under another is perceived without its colour ("unknown_block"): "gray
    is on blue" with no gray object seen means that block; with a gray one in view, or two
    blocks unseen, it does not."""
    hidden = block("unknown", 0.55, 0.05)
    scene = tabletop([hidden, stacked("yellow", hidden), block("blue", 0.45, -0.12)])
    assert describe(G.to_spec("put the gray block on the blue block", scene)) == "on(unknown_block, blue_block)"
    assert "no red block" in refused("put the red block on the blue block", tabletop(
        [hidden, stacked("yellow", hidden), block("blue", 0.45, -0.12), block("unknown", 0.62, 0.1, suffix="_2")]))
    in_view = tabletop([hidden, stacked("yellow", hidden), block("blue", 0.45, -0.12), block("gray", 0.62, 0.1)])
    assert describe(G.to_spec("put the gray block on the blue block", in_view)) == "on(gray_block, blue_block)"

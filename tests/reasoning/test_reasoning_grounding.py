"""The rules grounder's command language: the paper's families (same goals and ids as the
campaigns use), open choices for indefinites, refusals. The tabletop language and the
paraphrase corpus are tested in tests/language/."""
import pytest
import reasoning_scenes as scenes

from bt_arbrain.grounding import GroundingError, RulesGrounder
from bt_arbrain.types import ExecutionRecord

G = RulesGrounder()


def targets(command, scene):
    return sorted(g.target for g in G.ground(command, scene).goals)


@pytest.mark.parametrize("command, expected", [
    ("put all blocks in the bowl", ["blue_block", "green_block", "red_block"]),
    ("Put every cube into the bowl.", ["blue_block", "green_block", "red_block"]),
    ("put the red and blue blocks in the bowl", ["blue_block", "red_block"]),
    ("place the red block and the green block into the bowl", ["green_block", "red_block"]),
    ("move every block except the green one into the bowl", ["blue_block", "red_block"]),
    ("transfer all the blocks other than the red and blue ones to the bowl", ["green_block"]),
    ("drop the blue cube in the bowl", ["blue_block"]),
    ("please pick up the red block and put it in the bowl", ["red_block"]),
    ("bring red, green and blue blocks into the bowl", ["blue_block", "green_block", "red_block"]),
    ("put the red one in the bowl", ["red_block"]),
    ("put everything in the bowl", ["blue_block", "green_block", "red_block"]),
    ("put the remaining blocks into the bowl", ["blue_block", "green_block", "red_block"]),
    ("fill the bowl with the blocks", ["blue_block", "green_block", "red_block"]),
    ("I want all blocks in the bowl", ["blue_block", "green_block", "red_block"]),
    ("move the green block into the white bowl", ["green_block"]),
    ("place the block closest to you in the bowl", ["red_block"]),
    ("put the red block in the bowl and then the blue block", ["blue_block", "red_block"]),
    ("put the blocks in the bowl except the red one", ["blue_block", "green_block"]),
])
def test_pick_place_commands(command, expected):
    scene = scenes.pick_place()
    assert targets(command, scene) == expected
    task = G.ground(command, scene)
    assert task.family == "pick-place"
    for goal in task.goals:
        assert goal.relation == "in" and goal.params == {"region": "bowl"}
        assert goal.verify.name == "in_region" and goal.verify.args["object"] == goal.target
        assert goal.id == f"in:{goal.target}:bowl"


@pytest.mark.parametrize("command, n", [("put a block in the bowl", 1), ("put two blocks in the bowl", 2),
                                        ("put any two of the blocks into the bowl", 2)])
def test_indefinites_leave_the_choice_to_selection(command, n):
    """"a block", "two blocks": open goals over every block (one distinct group), decided
    by selection's cost, not by a fixed rule such as "the nearest to the hand"."""
    task = G.ground(command, scenes.pick_place())
    assert task.family == "tabletop" and len(task.goals) == n
    for goal in task.goals:
        assert goal.target == "" and goal.params["region"] == "bowl"
        choice = goal.choices["object"]
        assert set(choice.options) == {"red_block", "green_block", "blue_block"}
        assert bool(choice.distinct) == (n > 1)


def test_duplicate_colours_need_counts_or_plurals():
    scene = scenes.pick_place([scenes.block("red", 0.45, 0.0), scenes.block("red", 0.6, 0.1, suffix="_2"),
                               scenes.block("blue", 0.5, -0.2)])
    assert targets("put the red blocks in the bowl", scene) == ["red_block", "red_block_2"]
    (one,) = G.ground("put one red block in the bowl", scene).goals
    assert one.choices["object"].options == ("red_block", "red_block_2")
    with pytest.raises(GroundingError, match="ambiguous"):
        G.ground("put the red block in the bowl", scene)


@pytest.mark.parametrize("command", [
    "build a pyramid", "stack the bricks into a 3-2-1 pyramid", "make a pyramid out of the six bricks",
    "assemble the bricks as a pyramid", "put the bricks into a pyramid", "stack the bricks",
])
def test_pyramid_commands(command):
    task = G.ground(command, scenes.pyramid("irregular"))
    assert task.family == "pyramid"
    assert [g.params["slot"] for g in task.goals] == ["L0_0", "L0_1", "L0_2", "L1_0", "L1_1", "L2_0"]
    l1 = task.goals[3]
    assert l1.target == "" and l1.params["supports"] == ["L0_0", "L0_1"]
    assert l1.tolerance == {"pos": 0.01, "yaw": 0.26} and len(l1.params["pose"]) == 4


@pytest.mark.parametrize("command", ["clean the whiteboard", "wipe the board", "erase the white board",
                                     "clean the board with the eraser", "please wipe off the board"])
def test_clean_commands(command):
    task = G.ground(command, scenes.clean_board())
    assert task.family == "clean-board"
    (goal,) = task.goals
    assert (goal.target, goal.relation) == ("board", "clean")
    assert goal.params["tool"] == "eraser" and goal.params["min_progress"] == 0.9


@pytest.mark.parametrize("scene, command, reason", [
    ("pick", "put the purple block in the bowl", "no purple block"),
    ("pick", "move every block except the purple one into the bowl", "no purple block"),
    ("pick", "put the red block in the crate", "unknown word 'crate'"),
    ("pick", "put the red block", "destination"),
    ("pick", "sing a song", "unknown word 'sing'"),
    ("pick", "put the fluffy block in the bowl", "unknown word 'fluffy'"),
    ("pick", "put five blocks in the bowl", "asked for 5"),
    ("pick", "put the bowl in the bowl", "cannot be carried"),
    ("pick", "put the red block in the bowl and clean the board", "one task"),
    ("pick", "move every block except the red green and blue ones into the bowl", "nothing is left"),
    ("pyr", "build a tower", "no block"),
    ("pyr", "build a 4-3-2-1 pyramid", "only the 3-2-1"),
    ("few", "build a pyramid", "needs 6 more bricks"),
    ("noarea", "build a pyramid", "pyramid_area"),
    ("pyr", "build a pyramid from the red bricks", "colour"),
    ("board", "clean the table", "only clean the board, not the table"),
    ("board", "clean the board with the sponge", "sponge"),
    ("pick", "clean the board", "no board in the scene"),
    ("pick", "how many blocks are there?", "there are 3 blocks"),
])
def test_refusals(scene, command, reason):
    built = {"pick": scenes.pick_place, "pyr": lambda: scenes.pyramid("flat"),
             "few": lambda: scenes.pyramid("flat", n_bricks=5), "noarea": lambda: scenes.pyramid(with_area=False),
             "board": scenes.clean_board}[scene]()
    with pytest.raises(GroundingError, match=reason):
        G.ground(command, built)


def test_verified_goals_are_not_grounded_again():
    scene = scenes.pick_place()
    record = ExecutionRecord(verified_goals=["in:red_block:bowl"])
    assert targets("put all blocks in the bowl", scene) == ["blue_block", "green_block", "red_block"]
    assert sorted(g.target for g in G.ground("put all blocks in the bowl", scene, record).goals) == \
        ["blue_block", "green_block"]
    done = ExecutionRecord(verified_goals=[f"in:{c}_block:bowl" for c in ("red", "green", "blue")])
    assert G.ground("put all blocks in the bowl", scene, done).goals == []


def test_bricks_hidden_inside_the_verified_structure_are_not_required():
    # Five bricks in view: the sixth sits in verified slot L0_1 (a camera above may not see it).
    scene = scenes.pyramid("flat", n_bricks=5)
    record = ExecutionRecord(verified_goals=["at_slot:L0_1"])
    task = G.ground("build a pyramid", scene, record)
    assert sorted(g.params["slot"] for g in task.goals) == ["L0_0", "L0_2", "L1_0", "L1_1", "L2_0"]
    with pytest.raises(GroundingError, match="needs 6 more bricks, the scene has 5 free"):
        G.ground("build a pyramid", scene, ExecutionRecord())


def test_a_task_whose_object_carries_another_is_composed_as_a_tabletop_task():
    """Named blocks into one bowl are the paper's pick-place task, unless one of them has a
    block on top: only the tabletop composer sets that one aside first."""
    green = scenes.block("green", 0.58, -0.10)
    stack = scenes.tabletop([green, scenes.stacked("red", green), scenes.block("blue", 0.45, -0.20)],
                            [("blue", 0.62, 0.18)])
    assert G.ground("put the blue block in the bowl", stack).family == "pick-place"
    assert G.ground("put the green block in the bowl", stack).family == "tabletop"


def test_a_swap_is_read_against_the_scene_it_was_first_grounded_in():
    """Half-way through a swap, the red block stands where the blue one was: read again
    from that scene, "swap the red and blue blocks" would ask for something else. A replan
    reads it from the record's first scene, so it asks for the same goals (same ids)."""
    start = scenes.tabletop([scenes.block("red", 0.45, 0.10), scenes.block("blue", 0.60, -0.12)])
    first = G.ground("swap the red and blue blocks", start)
    assert {(g.target, tuple(g.params["point"])) for g in first.goals} == \
        {("red_block", (0.60, -0.12)), ("blue_block", (0.45, 0.10))}
    halfway = scenes.tabletop([scenes.block("red", 0.60, -0.12), scenes.block("blue", 0.38, 0.20)])
    record = ExecutionRecord(verified_goals=[first.goals[0].id], first_scene=start)
    again = G.ground("swap the red and blue blocks", halfway, record)
    assert [g.id for g in again.goals] == [first.goals[1].id]
    drifted = G.ground("swap the red and blue blocks", halfway)  # without the first scene
    assert {g.id for g in drifted.goals} != {g.id for g in first.goals}


@pytest.mark.parametrize("command", ["move the tower to the bottom right corner", "put the yellow block on the tower"])
def test_the_tower_is_the_one_that_stood_when_the_command_was_given(command):
    """A replan reads the command again: half-way through, the tower is taken apart (or has
    grown), but "the tower" is still the one the command was given about."""
    blue = scenes.block("blue", 0.45, 0.1)
    green = scenes.stacked("green", blue)
    start = scenes.tabletop([blue, green, scenes.block("yellow", 0.6, -0.1)])
    first = G.ground(command, start)
    if "move" in command:  # the green block set aside, the blue one still where it was
        later = scenes.tabletop([blue, scenes.block("green", 0.62, 0.2), scenes.block("yellow", 0.6, -0.1)])
    else:  # the yellow block already on top
        later = scenes.tabletop([blue, green, scenes.stacked("yellow", green)])
    again = G.ground(command, later, ExecutionRecord(first_scene=start))
    assert [g.id for g in again.goals] == [g.id for g in first.goals]

"""Tabletop composition on hand-built scenes: each relation, dependent goals in the right
order with the clearing moves they need, open roles assigned at the optimum (checked
against an exhaustive search), and tasks no arrangement can meet refused with the reason."""
from __future__ import annotations

import math

import pytest
import reasoning_scenes as scenes

from bt_arbrain.composition import CompositionError, compose
from bt_arbrain.composition.common import PALM_REACH
from bt_arbrain.goal_language import parse_task
from bt_arbrain.grounding import GivenTaskGrounder, GroundingError
from bt_arbrain.selection import PAPER_COST, Feasibility, plan, search
from bt_arbrain.selection.evaluate import EvaluatedProblem
from bt_arbrain.types import ExecutionRecord

CORNERS = ["top left corner", "top right corner", "bottom left corner", "bottom right corner"]


def three_blocks(bowls=(("yellow", 0.45, -0.2),)):
    return scenes.tabletop([scenes.block("red", 0.45, 0.1), scenes.block("green", 0.55, -0.1),
                            scenes.block("blue", 0.62, 0.15)], list(bowls))


#: Three bowls, none covering a corner of the workspace (corners are places).
BOWLS_CLEAR_OF_CORNERS = [("yellow", 0.525, -0.23), ("red", 0.78, -0.02), ("green", 0.525, 0.25)]


def planned(scene, *goals, record=None):
    return plan("test", scene, record, GivenTaskGrounder(parse_task({"goals": list(goals)})))


def picks(result) -> list[str]:
    return [a.target for a in result.sequence.actions if a.kind == "close"]


def released(result, obj: str) -> list[float]:
    """Where the last release of `obj` puts it: the place its Release checks [x, y, z]."""
    release = [a for a in result.sequence.actions if a.kind == "release" and a.target == obj][-1]
    return release.xi.get("place") or release.xi["region"]


def on(obj, support):
    return {"relation": "on", "object": obj, "support": support}


def test_block_on_block_rests_on_its_top():
    scene = three_blocks()
    result = planned(scene, on("red_block", "green_block"))
    assert picks(result) == ["red_block"]
    x, y, z = released(result, "red_block")
    green = scene.objects["green_block"].position
    assert math.dist((x, y), green[:2]) < 1e-9 and z == pytest.approx(0.06)  # 4 cm block on a 4 cm block
    goal = result.task.goals[0]
    assert goal.id == "on:red_block:green_block" and goal.verify.name == "on_support"


def test_block_in_a_coloured_bowl_and_at_a_named_place():
    scene = three_blocks()
    result = planned(scene, {"relation": "in", "object": "blue_block", "container": "yellow_bowl"},
                     {"relation": "at", "object": "red_block", "place": "top left corner"})
    assert sorted(picks(result)) == ["blue_block", "red_block"]
    assert released(result, "blue_block") == "yellow_bowl"
    assert released(result, "red_block")[:2] == pytest.approx([0.65, 0.23])


def test_a_place_beside_an_object_is_beyond_its_edge():
    scene = three_blocks()
    result = planned(scene, {"relation": "at", "object": "red_block",
                             "place": {"of": "yellow_bowl", "direction": "left", "distance": 0.05}})
    x, y, _ = released(result, "red_block")
    bowl = scene.objects["yellow_bowl"]
    assert x == pytest.approx(bowl.position[0]) and y == pytest.approx(bowl.position[1] + bowl.extent[1] / 2 + 0.05)


def test_a_tower_is_built_bottom_up_with_its_unnamed_levels_assigned():
    scene = three_blocks()
    x = {"one_of": ["red_block", "green_block"], "var": "x", "distinct": "t"}
    y = {"one_of": ["red_block", "green_block"], "var": "y", "distinct": "t"}
    result = planned(scene, on("blue_block", x), on(x, y))
    assert picks(result)[-1] == "blue_block" and len(picks(result)) == 2  # the base stays, blue goes last
    bindings = result.sequence.bindings
    top, middle = result.task.goals
    assert bindings[middle.id]["support"] != bindings[middle.id]["object"]
    assert bindings[top.id] == {"support": bindings[middle.id]["object"]}
    base = scene.objects[bindings[middle.id]["support"]].position
    assert released(result, "blue_block")[:2] == pytest.approx(base[:2])
    assert released(result, "blue_block")[2] == pytest.approx(0.10)  # third level: 2 blocks below


def test_a_tower_whose_base_role_has_no_var_still_uses_each_block_once():
    """The grammar grounder leaves the base of "a tower of the four blocks, red on top" an
    open role without a var (no other goal shares it): it is still the tower's base, chosen
    once and left in place, never also a level (tabletop seeds 10, 23, 36 put the base on itself)."""
    scene = scenes.tabletop([scenes.block("red", 0.45, 0.1), scenes.block("green", 0.55, -0.1),
                             scenes.block("blue", 0.62, 0.15), scenes.block("yellow", 0.40, -0.15)])
    rest = ["green_block", "blue_block", "yellow_block"]
    x = {"one_of": rest, "var": "x", "distinct": "t"}
    y = {"one_of": rest, "var": "y", "distinct": "t"}
    result = planned(scene, on("red_block", x), on(x, y), on(y, {"one_of": rest, "distinct": "t"}))
    assert len(picks(result)) == 3 and len(set(picks(result))) == 3 and picks(result)[-1] == "red_block"
    bindings = result.sequence.bindings
    _, middle, bottom = result.task.goals
    base = bindings[bottom.id]["support"]
    assert base not in picks(result)
    assert len({base, bindings[bottom.id]["object"], bindings[middle.id]["object"]}) == 3
    assert released(result, "red_block")[:2] == pytest.approx(scene.objects[base].position[:2])
    assert released(result, "red_block")[2] == pytest.approx(0.14)  # fourth level: 3 blocks below


def test_an_open_support_is_never_one_a_goal_moves():
    """"red on green or blue, and green to a corner": green would leave from under red, so
    the support is blue; with blue moved too, nothing is left to stack on."""
    scene = three_blocks()
    corner = {"relation": "at", "object": "green_block", "place": "top left corner"}
    either = {"one_of": ["green_block", "blue_block"]}
    result = planned(scene, on("red_block", either), corner)
    red_goal = next(g for g in result.task.goals if g.target == "red_block")
    assert result.sequence.bindings[red_goal.id] == {"support": "blue_block"}
    blue_away = {"relation": "at", "object": "blue_block", "place": "top right corner"}
    with pytest.raises(CompositionError, match="itself to be moved"):
        planned(scene, on("red_block", either), corner, blue_away)


def test_the_sussman_anomaly_sets_c_aside_then_builds_from_the_bottom():
    a, b = scenes.block("yellow", 0.45, 0.15), scenes.block("cyan", 0.60, -0.10)
    c = scenes.stacked("orange", a)  # C on A
    scene = scenes.tabletop([a, b, c])
    result = planned(scene, on("yellow_block", "cyan_block"), on("cyan_block", "orange_block"))
    assert picks(result) == ["orange_block", "cyan_block", "yellow_block"]  # C off A, B on C, A on B
    spot = released(result, "orange_block")
    assert released(result, "cyan_block")[:2] == pytest.approx(spot[:2])
    # C becomes the tower's base: it is set aside beyond the palm's reach of A and B, which
    # the fingers still go down to grasp (the palm would knock the tower over; seed 64).
    for later in (a, b):
        assert math.dist(spot[:2], scene.objects[later.id].position[:2]) >= PALM_REACH[0]
    assert released(result, "yellow_block")[2] == pytest.approx(0.10)


def test_a_block_standing_on_a_target_point_is_moved_out_of_the_way():
    corner = (0.65, 0.23)
    scene = scenes.tabletop([scenes.block("red", 0.45, 0.1), scenes.block("gray", *corner)])
    result = planned(scene, {"relation": "at", "object": "red_block", "place": "top left corner"})
    assert picks(result) == ["gray_block", "red_block"]
    assert math.dist(released(result, "gray_block")[:2], corner) > 0.08


def test_a_distractor_on_one_of_the_places_everyone_needs_is_set_aside():
    """Three blocks to three different corners of three: the gray block standing on the
    free one must go, and only it (the blocks' own goals do not count as in the way)."""
    corner = (0.40, -0.23)  # bottom right
    scene = scenes.tabletop([scenes.block("red", 0.45, 0.1), scenes.block("green", 0.55, -0.1),
                             scenes.block("blue", 0.62, 0.15), scenes.block("gray", *corner)])
    goals = [{"relation": "at", "object": b, "place": {"one_of": CORNERS[1:], "distinct": "c"}}
             for b in ("red_block", "green_block", "blue_block")]
    result = planned(scene, *goals)
    assert picks(result)[0] == "gray_block"
    assert math.dist(released(result, "gray_block")[:2], corner) > 0.08
    assert sorted(v["place"] for v in result.sequence.bindings.values()) == sorted(CORNERS[1:])


def test_a_place_under_a_bowl_is_not_offered_and_a_named_one_is_refused():
    scene = three_blocks([("green", 0.62, 0.20)])  # covers the top left corner (0.65, 0.23)
    with pytest.raises(CompositionError, match="the top left corner is under green_bowl"):
        planned(scene, {"relation": "at", "object": "red_block", "place": "top left corner"})
    result = planned(scene, {"relation": "at", "object": "red_block", "place": {"one_of": CORNERS[:2]}})
    assert list(result.sequence.bindings.values())[0]["place"] == "top right corner"
    with pytest.raises(CompositionError, match="2 goals need a place each among 2, but the top left corner is under"):
        planned(scene, *({"relation": "at", "object": b, "place": {"one_of": CORNERS[:2], "distinct": "c"}}
                         for b in ("red_block", "blue_block")))


def test_a_block_on_one_to_be_moved_goes_first_when_it_has_its_own_goal():
    red = scenes.block("red", 0.45, 0.1)
    green = scenes.stacked("green", red)
    scene = scenes.tabletop([red, green, scenes.block("blue", 0.6, -0.1)], [("yellow", 0.45, -0.2)])
    result = planned(scene, {"relation": "in", "object": "red_block", "container": "yellow_bowl"},
                     {"relation": "at", "object": "green_block", "place": "middle"})
    assert picks(result) == ["green_block", "red_block"]


def at(obj, place):
    return {"relation": "at", "object": obj, "place": place}


def test_goals_waiting_on_each_other_in_a_ring_set_one_member_aside_first():
    """A swap: each block's point is where the other stands, so neither can go first. One
    is set aside (the prefix), the other takes its point, then it takes the other's."""
    red, blue = (0.45, 0.10), (0.60, -0.12)
    scene = scenes.tabletop([scenes.block("red", *red), scenes.block("blue", *blue), scenes.block("green", 0.5, 0.2)])
    result = planned(scene, at("red_block", list(blue)), at("blue_block", list(red)))
    first, *rest = picks(result)
    assert len(rest) == 2 and set(rest) == {"red_block", "blue_block"} and first == rest[-1]
    aside = released(result, first)  # the first release of it is the set-aside spot
    aside = [a for a in result.sequence.actions if a.kind == "release" and a.target == first][0].xi["place"]
    assert min(math.dist(aside[:2], p) for p in (red, blue)) > 0.08
    assert released(result, "red_block")[:2] == pytest.approx(blue)
    assert released(result, "blue_block")[:2] == pytest.approx(red)


def test_a_three_way_ring_also_sets_one_aside_and_a_stack_swapped_is_inverted():
    a, b, c = (0.45, 0.10), (0.60, -0.12), (0.50, -0.22)
    scene = scenes.tabletop([scenes.block("red", *a), scenes.block("blue", *b), scenes.block("green", *c)])
    result = planned(scene, at("red_block", list(b)), at("blue_block", list(c)), at("green_block", list(a)))
    assert len(picks(result)) == 4
    red = scenes.block("red", 0.45, 0.1)
    green = scenes.stacked("green", red)  # green on red: swapped, red goes on green where red stood
    scene = scenes.tabletop([red, green, scenes.block("blue", 0.6, -0.1)])
    result = planned(scene, at("green_block", [0.45, 0.1]), on("red_block", "green_block"))
    assert picks(result)[-2:] == ["green_block", "red_block"]
    assert released(result, "red_block")[:2] == pytest.approx((0.45, 0.1))


def test_a_tower_whose_open_base_has_a_place_is_built_there_on_one_of_its_candidates():
    """"Build a tower of the blocks at the top left corner, red on top": the base is open and
    has a place of its own; each candidate is tried as the base, moved there, the others on
    it (the composer used to take the base's var for an object id)."""
    scene = three_blocks(bowls=())
    rest = ["green_block", "blue_block"]
    x = {"one_of": rest, "var": "x", "distinct": "t"}
    y = {"one_of": rest, "var": "y", "distinct": "t"}
    result = planned(scene, on("red_block", x), on(x, y), at(y, "top left corner"))
    bindings = result.sequence.bindings
    _, middle, base_goal = result.task.goals
    base = bindings[base_goal.id]["object"]
    assert base in rest and bindings[middle.id] == {"object": next(b for b in rest if b != base), "support": base}
    assert picks(result)[0] == base and picks(result)[-1] == "red_block" and len(picks(result)) == 3
    assert released(result, base)[:2] == pytest.approx((0.65, 0.23))
    assert released(result, "red_block")[:2] == pytest.approx((0.65, 0.23))


def test_a_tower_moved_is_taken_down_from_the_top_and_rebuilt_at_its_place():
    blue = scenes.block("blue", 0.45, 0.1)
    green = scenes.stacked("green", blue)
    red = scenes.stacked("red", green)
    scene = scenes.tabletop([blue, green, red, scenes.block("yellow", 0.6, -0.1)])
    result = planned(scene, at("blue_block", "bottom right corner"), on("green_block", "blue_block"),
                     on("red_block", "green_block"))
    assert picks(result) == ["red_block", "green_block", "blue_block", "green_block", "red_block"]
    assert released(result, "red_block")[:2] == pytest.approx((0.40, -0.23))


@pytest.mark.parametrize("case", ["corners", "any two in the bowl", "mismatched bowls"])
def test_open_roles_are_assigned_at_the_optimum(case):
    scene = three_blocks(BOWLS_CLEAR_OF_CORNERS)
    blocks = ["red_block", "green_block", "blue_block"]
    if case == "corners":
        goals = [{"relation": "at", "object": b, "place": {"one_of": CORNERS, "distinct": "c"}} for b in blocks]
    elif case == "any two in the bowl":
        goals = [{"relation": "in", "object": {"one_of": blocks, "distinct": "b"}, "container": "yellow_bowl"}] * 2
    else:
        others = {b: [f"{c}_bowl" for c in ("yellow", "red", "green") if c != b.split("_")[0]] for b in blocks}
        goals = [{"relation": "in", "object": b, "container": {"one_of": others[b], "distinct": "bowl"}}
                 for b in blocks]
    result = planned(scene, *goals)
    task = GivenTaskGrounder(parse_task({"goals": goals})).ground("test", scene)
    reference = min(search.exhaustive(EvaluatedProblem(p, PAPER_COST, Feasibility())).cost
                    for p in compose(task, scene))
    assert result.sequence.cost == pytest.approx(reference, rel=1e-9)
    values = [list(b.values())[0] for b in result.sequence.bindings.values()] if case != "any two in the bowl" else \
        [b["object"] for b in result.sequence.bindings.values()]
    assert len(values) == len(set(values)) == len(goals)  # all different, as the group asks


def test_verified_goals_narrow_the_open_roles_of_the_rest():
    scene = three_blocks()
    goals = [{"relation": "at", "object": b, "place": {"one_of": CORNERS[:3], "distinct": "c"}}
             for b in ("red_block", "green_block", "blue_block")]
    grounder = GivenTaskGrounder(parse_task({"goals": goals}))
    first = grounder.ground("test", scene).goals[0]
    record = ExecutionRecord(verified_goals=[first.id], bindings={first.id: {"place": "top left corner"}})
    rest = grounder.ground("test", scene, record).goals
    assert len(rest) == 2 and all(g.choices["place"].options == ("top right corner", "bottom left corner")
                                  for g in rest)


@pytest.mark.parametrize("goals, reason", [
    ([on("red_block", "red_block")], "cannot be on itself"),
    ([{"relation": "at", "object": b, "place": {"one_of": CORNERS[:2], "distinct": "c"}}
      for b in ("red_block", "green_block", "blue_block")], "3 choices must all differ"),
    ([on("red_block", "green_block"), on("blue_block", "green_block")], "can hold one object on top"),
    ([on("red_block", "green_block"), on("green_block", "red_block")], "cannot loop"),
    ([{"relation": "in", "object": "red_block", "container": "green_block"}], "not a container"),
    ([on("yellow_bowl", "red_block")], "yellow_bowl is a bowl, which cannot be moved"),
    ([{"relation": "at", "object": "red_block", "place": "top left corner"}, on("red_block", "green_block")],
     "cannot meet both"),
])
def test_tasks_no_arrangement_can_meet_are_refused(goals, reason):
    with pytest.raises(GroundingError, match=reason):
        planned(three_blocks(), *goals)


def test_a_tower_taller_than_the_arm_can_stack_is_refused():
    colors = ["red", "green", "blue", "yellow", "orange", "purple", "pink", "cyan"]
    scene = scenes.tabletop([scenes.block(c, 0.40 + 0.04 * k, -0.25 + 0.065 * k) for k, c in enumerate(colors)])
    tower = [on(f"{a}_block", f"{b}_block") for a, b in zip(colors[1:], colors[:-1])]
    with pytest.raises(CompositionError, match="a tower of 8 would reach 32 cm"):
        planned(scene, *tower)


def test_into_a_bowl_from_under_a_stack_is_a_tabletop_task_that_clears_the_stack_first():
    """Named blocks into one bowl are the paper's pick-and-place family, unless something
    rests on one of them: that composer does not clear stacks, the tabletop one does."""
    green = scenes.block("green", 0.55, -0.1)
    scene = scenes.tabletop([scenes.block("blue", 0.45, 0.1), green, scenes.stacked("red", green)],
                            [("yellow", 0.45, -0.2)])
    goal = {"relation": "in", "object": "green_block", "container": "yellow_bowl"}
    result = planned(scene, goal)
    assert result.task.family == "tabletop"
    assert picks(result) == ["red_block", "green_block"]
    alone = planned(scenes.tabletop([scenes.block("green", 0.55, -0.1)], [("yellow", 0.45, -0.2)]), goal)
    assert alone.task.family == "pick-place"


@pytest.mark.parametrize("yaw", [0.0, 0.4, 0.8, 1.2])
def test_a_block_is_picked_out_of_a_bowl_with_the_fingers_closing_along_the_wall(yaw):
    """Pointing at the wall, the pre-shaped fingers of a cube 5 cm off the bowl's axis reach
    into the wall: the grasp yaw points radially instead (the fingers close along y)."""
    bowl_xy = (0.45, -0.2)
    inside = scenes.block("red", bowl_xy[0], bowl_xy[1] + 0.05, yaw, state="in_bowl")
    scene = scenes.tabletop([inside, scenes.block("green", 0.55, 0.1)], [("yellow", *bowl_xy)])
    result = planned(scene, {"relation": "at", "object": "red_block", "place": "middle"})
    grasp = next(a for a in result.sequence.actions if a.kind == "move" and a.target == "red_block")
    grasp_yaw = (grasp.xi["pose"] if "pose" in grasp.xi else grasp.xi["path"][-1])[3]
    radial = math.pi / 2  # the block lies on the bowl's +y side
    assert abs(math.remainder(grasp_yaw - radial, math.pi)) <= math.pi / 4 + 1e-9

"""Composition: the structure of the candidate units per family and per brick state."""
import math

import numpy as np
import pytest
import reasoning_scenes as scenes

from bt_arbrain import skills
from bt_arbrain.composition import CompositionError, compose
from bt_arbrain.composition.common import PREGRASP_MARGIN, top_z
from bt_arbrain.composition.pick_place import drop_spots
from bt_arbrain.grounding import RulesGrounder
from bt_arbrain.selection import PAPER_COST, Feasibility, plan
from bt_arbrain.selection.evaluate import EvaluatedProblem
from bt_arbrain.types import ActionResult, ExecutionRecord

G = RulesGrounder()


def problems(command, scene):
    return compose(G.ground(command, scene), scene)


def end_pose(move):
    return move.xi["pose"] if "pose" in move.xi else move.xi["path"][-1]


def kinds(actions):
    return [a.kind for a in actions]


def all_actions(problem):
    yield from problem.prefix
    for options in problem.options.values():
        for o in options:
            yield from o.body


@pytest.mark.parametrize("scene, command", [
    (scenes.pick_place(), "put all blocks in the bowl"), (scenes.pyramid("irregular"), "build a pyramid"),
    (scenes.clean_board(), "wipe the board")])
def test_every_composed_action_validates(scene, command):
    for problem in problems(command, scene):
        for action in all_actions(problem):
            skills.get(action.kind).validate(action)
            assert action.verify, f"{action.kind} has no verification"


def test_pick_place_is_the_nominal_seven_action_sequence():
    result = plan("put the red block in the bowl", scenes.pick_place())
    actions = result.sequence.actions
    assert kinds(actions) == ["move", "descend", "close", "lift", "move", "descend", "release"]
    assert {a.goal for a in actions} == {"in:red_block:bowl"}
    move, descend, close, lift, transport, lower, release = actions
    assert close.kappa["width"] == pytest.approx(0.04)
    assert move.xi["pose"][2] == pytest.approx(lift.xi["z"]) == pytest.approx(transport.xi["pose"][2])
    assert descend.xi["z"] == pytest.approx(0.02)
    bowl = scenes.bowl_region()
    assert np.linalg.norm(np.array(transport.xi["pose"][:2]) - bowl["center"][:2]) < bowl["radius"]
    assert lower.xi["z"] < bowl["center"][2]  # released inside the bowl, below the rim
    names = {c.name for c in release.verify}
    assert {"gripper_open", "object_released", "in_region"} <= names
    # It lets go opening only as far as for the grasp: the fingers do not sweep into neighbours.
    assert release.kappa["width"] == pytest.approx(0.04 + PREGRASP_MARGIN)
    assert {c.name for c in close.verify} == {"object_held"} and {c.name for c in lift.verify} == {"object_lifted"}
    # 4-fold symmetry: the grasp yaw is the block's yaw turned by 90 deg steps, closest to the hand (yaw 0)
    assert abs(move.xi["pose"][3]) <= math.pi / 4 + 1e-9
    assert math.remainder(move.xi["pose"][3] - 0.3, math.pi / 2) == pytest.approx(0.0, abs=1e-9)


def _corners(x, y, yaw, half=0.02):
    c, s = math.cos(yaw), math.sin(yaw)
    return [(x + c * u - s * v, y + s * u + c * v) for u in (-half, half) for v in (-half, half)]


def _apart(a, b, gap):
    """Whether two squares (x, y, yaw) keep `gap` between them (separating axis, sampled
    finely enough for a test: the squares grown by gap/2 do not overlap)."""
    def inside(p, q):
        c, s = math.cos(q[2]), math.sin(q[2])
        u, v = c * (p[0] - q[0]) + s * (p[1] - q[1]), -s * (p[0] - q[0]) + c * (p[1] - q[1])
        return abs(u) < 0.02 + gap and abs(v) < 0.02 + gap
    edge = [(x0 + t * (x1 - x0), y0 + t * (y1 - y0)) for (x0, y0), (x1, y1) in
            zip(_corners(*a), _corners(*a)[1:] + _corners(*a)[:1]) for t in np.linspace(0, 1, 41)]
    return not any(inside(p, b) for p in edge) and not inside(a[:2], b)


@pytest.mark.parametrize("lying", [
    [(0.0, 0.0, 0.7)],                      # a block at the centre, turned 40 deg
    [(0.045, 0.0, 0.3), (-0.045, 0.0, -0.4)],  # two on the ring, turned differently
    [(0.03, 0.02, 0.0)],
])
def test_drop_spots_keep_clear_of_blocks_already_in_the_bowl(lying):
    region = scenes.bowl_region()
    nominal = drop_spots(region, 5, [])
    assert len({s[:2] for s in nominal}) == 5 and len({s[2] for s in nominal}) == 1  # ring of 4 + centre
    cx, cy = region["center"][:2]
    objects = [scenes.block("red", cx + dx, cy + dy, yaw, suffix=f"_{k}") for k, (dx, dy, yaw) in enumerate(lying)]
    spots = drop_spots(region, 2, objects)
    assert len(spots) == 2
    floor_z = nominal[0][2]
    placed = [(cx + dx, cy + dy, yaw) for dx, dy, yaw in lying]
    for spot in spots:
        assert spot.z == pytest.approx(floor_z)  # still on the floor, beside them
        yaw = spot.yaw if spot.yaw is not None else 0.0
        square = (spot.x, spot.y, yaw)
        # released turned as the spot says (any yaw when it says none): clear of every block
        # lying there and of the spot before it, whatever yaw a free spot is released at
        for turn in ([0.0] if spot.yaw is not None else np.linspace(0, math.pi / 2, 7)):
            assert all(_apart((spot.x, spot.y, yaw + turn), other, 0.0099) for other in placed)
        # and wholly inside the wall
        assert max(math.dist(p, (cx, cy)) for p in _corners(*square)) < region["radius"] - 0.004
        placed.append(square)


def test_second_unit_leaves_the_bowl_straight_up():
    actions = plan("put the red and blue blocks in the bowl", scenes.pick_place()).sequence.actions
    retreat = actions[7]
    assert retreat.kind == "move" and len(retreat.xi["path"]) == 2
    assert retreat.xi["path"][0][:2] == pytest.approx(actions[4].xi["pose"][:2])


def _units(problem, brick):
    return [o for (s, b), opts in problem.options.items() if b == brick for o in opts]


def test_flat_brick_goes_straight_to_grasp_and_place():
    (problem,) = problems("build a pyramid", scenes.pyramid("flat"))
    for option in _units(problem, "brick_0"):
        assert kinds(option.body) == ["descend", "close", "lift", "move", "descend", "release"]


@pytest.mark.parametrize("brick, strategies", [("brick_1", {"roll"}), ("brick_2", {"shove", "roll"})])
def test_side_and_vertical_bricks_are_tipped_over_first(brick, strategies):
    scene = scenes.pyramid("irregular")
    problem = problems("build a pyramid", scene)[0]
    options = _units(problem, brick)
    # six slots x strategies x (two directions x two hand yaws)
    assert len(options) == 6 * len(strategies) * 4
    assert {o.pickup.label.split()[0] for o in options} == strategies
    obj = scene.objects[brick]
    for option in options:
        body = kinds(option.body)
        assert body[:4] == ["descend", "push", "move", "release"]
        assert body.index("push") < body.index("close")
        descend, push = option.body[0], option.body[1]
        assert descend.kappa["pregrasp_width"] == 0.0  # the fingers are shut for pushing
        if option.pickup.label.startswith("roll"):
            # Press on the top face: land on it (stop on contact), then drag in contact.
            assert descend.kappa["stop_on_contact"] and push.kappa["press_force"] > 0
            assert descend.xi["z"] < top_z(obj)
        else:
            assert descend.xi["z"] == pytest.approx(0.065) and "press_force" not in push.kappa
        (a, b) = push.xi["path"]
        direction = np.subtract(b[:2], a[:2])
        thin = obj.pose[:2, 2]
        assert abs(np.dot(direction, thin)) == pytest.approx(np.linalg.norm(direction), rel=1e-6)  # along the thin axis


def test_stacked_brick_variants():
    top_first, separate = problems("build a pyramid", scenes.pyramid("irregular"))
    assert top_first.label == "stacks used top-first" and not top_first.prefix
    assert kinds(separate.prefix) == ["move", "descend", "close", "lift", "move", "descend", "release"]
    assert separate.prefix[2].target == "brick_4"
    moved = next(o for o in separate.obstacles if o.id == "brick_4")
    assert moved.state == "flat" and moved.position[2] == pytest.approx(0.015)


def test_selected_pyramid_respects_precedence_and_stack_order():
    result = plan("build a pyramid", scenes.pyramid("irregular"))
    placed = [a.xi["place"] for a in result.sequence.actions if a.kind == "release" and "place" in a.xi]
    slots = [a.goal for a in result.sequence.actions if a.kind == "release" and a.goal and "place" in a.xi]
    assert slots.index("at_slot:L2_0") == len(slots) - 1
    for upper, supports in (("L1_0", ("L0_0", "L0_1")), ("L1_1", ("L0_1", "L0_2"))):
        assert all(slots.index(f"at_slot:{s}") < slots.index(f"at_slot:{upper}") for s in supports)
    closes = [a.target for a in result.sequence.actions if a.kind == "close"]
    if "separate" not in result.report.chosen:
        assert closes.index("brick_4") < closes.index("brick_3")  # the top brick leaves the stack first
    assert len(placed) == 6 + ("separate" in result.report.chosen)


def test_placement_yaw_and_grasp_yaw_use_the_brick_symmetry():
    result = plan("build a pyramid", scenes.pyramid("flat"))
    actions = result.sequence.actions
    for i, a in enumerate(actions):
        if a.kind == "close":
            grasp_yaw = end_pose(actions[i - 2])[3]
            place_yaw = actions[i + 2].xi["pose"][3]
            assert abs(math.remainder(place_yaw, math.pi)) < 1e-9  # the slot yaw (0) or its flip
            assert abs(math.remainder(grasp_yaw - place_yaw, 2 * math.pi)) <= math.pi / 2 + 1e-9


def test_clean_board_strokes_cover_the_residual_within_the_board():
    scene = scenes.clean_board()
    (problem,) = problems("wipe the board", scene)
    options = next(iter(problem.options.values()))
    assert len(options) == 2 * 2 * 4 * 2
    board = scene.regions["board"]
    for option in options:
        body = option.body
        assert kinds(body)[:5] == ["descend", "close", "lift", "move", "descend"] and body[-1].kind == "lift"
        assert body[4].kappa["stop_on_contact"] is True
        wipes = [a for a in body if a.kind == "move" and a.kappa.get("mode") == "contact"]
        assert wipes and all(a.kappa["force"] == 10.0 for a in wipes)
        for a in wipes:
            local = np.linalg.inv(board["pose"]) @ np.array([*a.xi["pose"][:2], board["pose"][2, 3], 1.0])
            assert np.all(np.abs(local[:2]) <= np.array(board["size"]) / 2)
        assert body[-1].verify[-1].name == "board_clean"


def test_clean_board_with_the_eraser_in_hand_skips_the_grasp():
    (problem,) = problems("wipe the board", scenes.clean_board(held=True))
    option = next(iter(problem.options.values()))[0]
    assert kinds(option.body)[:2] == ["move", "descend"]


def test_composition_refuses_what_it_cannot_build():
    scene = scenes.pyramid("flat")
    for b in ("brick_0", "brick_1"):
        scene.objects[b].state = "unknown"
    with pytest.raises(CompositionError, match="only 4 usable bricks.*unknown state"):
        problems("build a pyramid", scene)


def test_a_brick_under_the_palm_of_a_tall_neighbour_gets_slide_pickups():
    scene = scenes.pyramid("flat")
    brick = scene.objects["brick_0"]
    # A stacked brick 9 cm across brick_0's closing axis (its y): under the palm's reach.
    y_axis = brick.pose[:2, 1]
    tall = scenes.brick(6, *(brick.position[:2] + 0.09 * y_axis), 0.0, state="stacked", z_base=0.03)
    scene.objects[tall.id] = tall
    problem = problems("build a pyramid", scene)[0]
    labels = {o.pickup.label for o in _units(problem, "brick_0")}
    slides = [label for label in labels if label.startswith("slide brick_0 away from brick_6")]
    assert len(slides) == 2  # two hand yaws, pushing straight away from brick_6
    option = next(o for o in _units(problem, "brick_0") if o.pickup.label == slides[0])
    descend, push = option.body[0], option.body[1]
    assert descend.kappa["pregrasp_width"] == 0.0 and "press_force" not in push.kappa
    (a, b) = push.xi["path"]
    assert np.dot(np.subtract(b[:2], a[:2]), -y_axis) > 0.06  # away from the neighbour
    # A lone flat brick gets no slide.
    assert not any(o.pickup.label.startswith("slide") for o in _units(problem, "brick_5"))


def test_a_tip_that_lands_against_a_brick_waits_for_it_to_be_used():
    problem = problems("build a pyramid", scenes.pyramid("irregular"))[0]
    # The vertical brick_2 falls onto brick_1 one way and within 1.5 cm of brick_5 the other.
    near = {o.pickup.label.split(" at ")[0]: o.pickup.lands_near for o in _units(problem, "brick_2")}
    assert near["shove brick_2 +thin axis"] == near["roll brick_2 +thin axis"] == {"brick_1"}
    assert near["shove brick_2 -thin axis"] == {"brick_5"}
    ev = EvaluatedProblem(problem, PAPER_COST, Feasibility())
    units = [u for u in ev.units if u.option.resource == "brick_2" and u.option.pickup.lands_near]
    assert units and all(u.option.pickup.lands_near <= u.needs for u in units)


def test_a_tip_that_lands_against_the_pyramid_is_rejected():
    scene = scenes.pyramid("flat")
    x, y = scenes.PYRAMID_XY
    # A side brick 3 cm from the base row: rolled towards it, it would land on the L0_1 slot.
    scene.objects["brick_6"] = scenes.brick(6, x, y + 0.065, 0.0, state="side")
    problem = problems("build a pyramid", scene)[0]
    ev = EvaluatedProblem(problem, PAPER_COST, Feasibility())
    towards = [u for u in ev.units if u.option.resource == "brick_6" and "the pyramid" in u.option.pickup.lands_near]
    away = [u for u in ev.units if u.option.resource == "brick_6" and not u.option.pickup.lands_near]
    assert towards and away
    assert all(u.rejected == "would set brick_6 down against the pyramid" for u in towards)
    assert not any(u.rejected for u in away)


def test_a_tip_that_lands_where_the_hand_would_hit_the_pyramid_serves_only_the_slot_beside_it():
    """Landing clear of the base row is not enough: the brick lies there until it is
    picked, and picked once the row and the first level stand, a finger meets L0_1 and the
    palm (21 cm along the closing axis) the first level (pyramid-irregular seed 109). Such
    a pickup serves only L0_1, which is filled - and so the pickup runs - before them."""
    scene = scenes.pyramid("flat")
    x, y = scenes.PYRAMID_XY
    scene.objects["brick_6"] = scenes.brick(6, x, y + 0.10, 0.0, state="side")
    problem = problems("build a pyramid", scene)[0]
    # brick_6 lies with its width axis up: its thin axis points -y, towards the base row.
    towards = [o for o in _units(problem, "brick_6") if "+thin axis" in o.pickup.label]
    away = [o for o in _units(problem, "brick_6") if "-thin axis" in o.pickup.label]
    assert towards and all(o.pickup.in_the_way_of >= {"L0_1", "L1_0", "L1_1"} for o in towards)
    assert {o.slot for o in towards} == {"L0_1"}
    assert "L2_0" in {o.slot for o in away} and not any(o.pickup.in_the_way_of for o in away)


def _push_dir(option):
    return _push_dir_of(next(x for x in option.body if x.kind == "push"))


def test_a_brick_pushed_one_way_is_tipped_another_way_first():
    """After a push on brick_1 (on its side) that left it still to tip, the preferred plan
    problems tip it in the other direction only; the unrestricted ones rank behind, and
    selection takes a preferred one."""
    scene = scenes.pyramid("irregular")
    task = G.ground("build a pyramid", scene)
    plain = compose(task, scene)
    tried = next(o for o in _units(plain[0], "brick_1") if o.pickup.label.startswith("roll brick_1 +thin"))
    push = next(a for a in tried.body if a.kind == "push")
    record = ExecutionRecord(actions=[ActionResult("push", "brick_1", "FAILURE", xi=dict(push.xi))])
    ranked = compose(task, scene, record)
    preferred, fallback = [p for p in ranked if p.rank == 0], [p for p in ranked if p.rank == 1]
    assert len(preferred) == len(fallback) == len(plain)
    for problem in preferred:
        assert all(np.dot(_push_dir(o), _push_dir(tried)) < -0.9 for o in _units(problem, "brick_1"))
    for problem in fallback:
        assert {round(float(np.dot(_push_dir(o), _push_dir(tried)))) for o in _units(problem, "brick_1")} == {-1, 1}
    result = plan("build a pyramid", scene, record, G)
    pushes = [a for a in result.sequence.actions if a.kind == "push" and a.target == "brick_1"]
    assert pushes and all(np.dot(_push_dir_of(a), _push_dir(tried)) < -0.9 for a in pushes)


def _push_dir_of(action):
    a, b = action.xi["path"]
    d = np.subtract(b[:2], a[:2])
    return d / np.linalg.norm(d)

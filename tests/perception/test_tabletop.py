"""Perception of the tabletop objects on rendered frames, against ground truth: blocks of
all ten colours among every other material, coloured bowls with blocks in and beside them,
towers 2-4 high (seen cold and built in view), a block on a brick, a top lifted off."""
from __future__ import annotations

import numpy as np
import pytest
from perception_worlds import Staged, spread

from bt_arbrain.catalog import BOARD, ERASER, PYRAMID
from bt_arbrain.eval.bench_perception import score_scene
from bt_arbrain.sim import bodies
from bt_arbrain.sim.world import SimObject
from bt_arbrain.types import Relation

POS_TOL = 0.005  # m, as the other perception tests
COLORS = ("red", "pink", "purple", "orange", "brown", "gray", "yellow", "green", "cyan", "blue")


def check(state, staged: Staged, ids: bool = True) -> dict:
    """Every ground-truth object found once, within tolerance, in its state, standing on
    what it stands on, and (ids) under its own id."""
    r = score_scene(state, staged.ground_truth(), staged.regions())
    assert r["matched"] == r["gt"] == r["det"], r
    assert max(r["pos"]) < POS_TOL, r["pos"]
    assert all(r["states"]) and all(r["supports"]), r
    if ids:
        assert all(r["ids"]), sorted(state.objects)
    return r


@pytest.mark.parametrize("shift", [0, 5])
def test_all_ten_colours_among_the_other_materials(shift):
    """Each colour at two places in the view (the layout shifted by five), beside a brick
    (tan) and the eraser (dark), with a white bowl, the white board and the light-blue area
    beyond the workspace: each block found under its colour's id, nothing else taken for one."""
    with Staged() as w:
        spots = spread(12, x=(0.36, 0.69), y=(-0.27, 0.27))
        for k, color in enumerate(COLORS):
            w.block(color, spots[(k + shift) % 12], yaw=0.3 * k)
        w.brick(spots[(10 + shift) % 12], 0.5)
        eraser = bodies.box(w.world.cid, ERASER.size, ERASER.mass, bodies.COLORS["dark"],
                            (*spots[(11 + shift) % 12], ERASER.size[2] / 2), bodies.yaw_quat(1.0))
        w.world.add(SimObject("eraser", eraser, "eraser", ERASER.extent, "dark"))
        # Beyond the workspace's far edge, still in view: bowl, board, area (long sides along y).
        w.bowl("white", (0.84, 0.0))
        board = bodies.board(w.world.cid, BOARD.size, bodies.COLORS["white"], (0.84, 0.30, BOARD.size[2] / 2),
                             bodies.yaw_quat(np.pi / 2))[0]
        w.world.add(SimObject("board", board, "board", np.array(BOARD.size), "white"))
        bodies.marker(w.world.cid, PYRAMID.area_size, bodies.COLORS["lightblue"], (0.84, -0.30, 0.0),
                      bodies.yaw_quat(np.pi / 2))
        state = w.look()
        check(state, w)
        assert {o.attrs["color"] for o in state.of_concept("block")} == set(COLORS)
        assert state.objects["gray_block"].state == "on_table"  # told from the grey table by height
        assert "pyramid_area" in state.regions and "board" in state.regions


def test_coloured_bowls_with_blocks_in_and_beside_them():
    """Four bowls at once (the white one keeps the id "bowl"), each with a block inside --
    of its own colour in two of them -- and a block of its colour beside the red one."""
    with Staged() as w:
        bowls = {c: w.bowl(c, xy) for c, xy in
                 (("red", (0.44, 0.17)), ("gray", (0.64, 0.17)), ("pink", (0.44, -0.17)), ("white", (0.64, -0.17)))}
        inside = {"red": w.block("red", (0.03, -0.02), 0.4, on=bowls["red"]),
                  "gray": w.block("gray", (-0.02, 0.0), 0.2, on=bowls["gray"]),
                  "pink": w.block("blue", (0.0, 0.035), 0.7, on=bowls["pink"]),
                  "white": w.block("brown", (-0.03, -0.03), 0.1, on=bowls["white"])}
        beside = w.block("red", (0.44, 0.17 - 0.125), 0.0)  # 1 cm from the red bowl's rim
        state = w.look()
        check(state, w, ids=False)  # which of two red blocks is "red_block" is arbitrary when first seen
        for block in (*inside.values(), beside):
            seen = min(state.of_concept("block"), key=lambda o: np.linalg.norm(o.position - w.world.pose(block)[:3, 3]))
            inside[block] = seen.id
            assert seen.attrs["color"] == w.world.objects[block].color
        assert {o.id for o in state.of_concept("bowl")} == {"red_bowl", "gray_bowl", "pink_bowl", "bowl"}
        truth = w.regions()
        for bowl_id in bowls.values():
            got, want = state.regions[bowl_id], truth[bowl_id]
            assert np.linalg.norm(np.subtract(got["center"][:2], want["center"][:2])) < POS_TOL
            assert abs(got["center"][2] - want["center"][2]) < 0.003 and got["radius"] == want["radius"]
            assert state.objects[bowl_id].attrs["color"] == w.world.objects[bowl_id].color
        for color in bowls:
            block = inside[inside[color]]  # the perceived id
            assert state.objects[block].state == "in_bowl"
            assert state.objects[block].attrs["support"] == bowls[color]
            assert Relation("in", block, bowls[color]) in state.relations
        beside = state.objects[inside[beside]]
        assert beside.state == "on_table" and beside.attrs["support"] == "table"


def test_tower_standing_in_a_bowl():
    """A 3-tower in a bowl of its bottom block's colour: the bottom is in the bowl, the
    others stacked on it, and all three in the bowl (as the goal language's in() reads)."""
    with Staged() as w:
        bowl = w.bowl("green", (0.45, -0.15))
        bottom = w.block("green", (0.02, 0.01), 0.3, on=bowl)
        middle = w.block("yellow", (0.0, 0.0), 0.5, on=bottom)
        top = w.block("blue", (0.0, 0.0), 0.3, on=middle)
        state = w.look()
        check(state, w)
        assert [state.objects[b].state for b in (bottom, middle, top)] == ["in_bowl", "stacked", "stacked"]
        assert [state.objects[b].attrs["support"] for b in (bottom, middle, top)] == [bowl, bottom, middle]
        assert {r.subject for r in state.related("in", obj=bowl)} == {bottom, middle, top}


@pytest.mark.parametrize("height", [2, 3, 4])
def test_tower_seen_cold_off_centre(height):
    """A tower off the camera's axis seen for the first time: the top from its face, the
    levels below from the top's height, their colours from the side faces perspective shows."""
    with Staged() as w:
        colors = ["orange", "pink", "brown", "purple"][:height]
        below = w.block(colors[0], (0.42, 0.22), 0.2)
        for k, color in enumerate(colors[1:]):
            # Each off the one below by 2 mm and 15 degrees, back and forth, as the arm leaves them.
            sign = 1 if k % 2 == 0 else -1
            below = w.block(color, (0.002 * sign, -0.002 * sign), 0.46 if sign > 0 else 0.2, on=below)
        w.block("red", (0.6, -0.15))
        state = w.look()
        check(state, w)
        hidden = [o for o in state.of_concept("block") if o.attrs.get("inferred")]
        assert len(hidden) == height - 1
        for lower, upper in zip(colors, colors[1:]):
            assert Relation("on", f"{upper}_block", f"{lower}_block") in state.relations
            assert state.objects[f"{upper}_block"].state == "stacked"


@pytest.mark.parametrize("height", [2, 3, 4])
def test_tower_under_the_camera_keeps_identities_from_history(height):
    """A tower built in view right under the camera, where no side face shows: the blocks
    below keep the identities they had when they were seen."""
    with Staged() as w:
        colors = ["gray", "green", "red", "cyan"][:height]
        spots = [(0.60, 0.0), (0.45, 0.2), (0.45, -0.2), (0.65, 0.22)]
        blocks = [w.block(c, xy, 0.1 * k) for k, (c, xy) in enumerate(zip(colors, spots))]
        check(w.look(), w)
        cold = None
        for lower, upper in zip(blocks, blocks[1:]):
            T = w.world.pose(lower)
            w.world.set_pose(upper, T @ np.array([[1, 0, 0, 0.002], [0, 1, 0, 0.0], [0, 0, 1, 0.0405], [0, 0, 0, 1.0]]))
            state = w.look()
            check(state, w)
            cold = w.look(history=False)
        check(cold, w, ids=False)  # the same tower seen cold: positions and count, colours unknown
        assert {o.attrs["color"] for o in cold.of_concept("block") if o.attrs.get("inferred")} == {"unknown"}
        covered = [state.objects[b] for b in blocks[:-1]]
        assert all(o.attrs.get("inferred") and o.attrs.get("occluded") for o in covered)
        assert [o.state for o in covered] == ["on_table"] + ["stacked"] * (height - 2)


def test_top_lifted_off_leaves_no_ghost():
    with Staged() as w:
        bottom = w.block("blue", (0.60, 0.02))
        w.look()
        top = w.block("yellow", (0.0, 0.0), 0.2, on=bottom)
        stacked = w.look()
        assert stacked.objects["blue_block"].attrs.get("occluded")
        w.move(top, (0.45, -0.2), 0.5)
        state = w.look()
        check(state, w)
        assert state.objects["blue_block"].state == "on_table" and not state.objects["blue_block"].attrs.get("inferred")


@pytest.mark.parametrize("brick_state, offset", [("flat", 0.0), ("flat", 0.02), ("side", 0.0)])
def test_block_on_a_brick(brick_state, offset):
    """A block across a brick's middle (its two ends stick out) or at one end of it."""
    with Staged() as w:
        brick = w.brick((0.47, -0.12), 0.4, brick_state)
        block = w.block("green", (offset * np.cos(0.4), offset * np.sin(0.4)), 0.4, on=brick)
        state = w.look()
        check(state, w)
        assert state.objects[block].state == "stacked"
        (brick_id,) = [o.id for o in state.of_concept("brick")]
        assert state.objects[block].attrs["support"] == brick_id
        assert Relation("on", block, brick_id) in state.relations

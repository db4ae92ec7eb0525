"""The injected faults on the real simulator: each fires on its trigger only, does what its
name says, and puts what it moves on a free table spot (the brain's recovery from them is
measured by `arbrain eval --fault ...`, docs/evaluation.md)."""
from __future__ import annotations

import numpy as np

from bt_arbrain import sim
from bt_arbrain.eval.faults import FAULT_KINDS, SPOT_CLEARANCE, placed_objects
from bt_arbrain.eval.protocol import FAULTS
from bt_arbrain.geometry import footprint, footprint_gap, yaw_of


def _schedule(fault: str, scene, seed: int = 0):
    return FAULT_KINDS[fault](scene, np.random.default_rng(seed))


def _settle_in(scene, obj: str, xyzyaw) -> None:
    scene.world.set_xyzyaw(obj, xyzyaw)
    scene.world.settle(0.5)


def _clear_of_everything(scene, obj: str) -> float:
    truth = scene.ground_truth()
    mine = footprint(np.asarray(truth[obj]["pose"]), truth[obj]["extent"])
    return min(footprint_gap(mine, footprint(np.asarray(v["pose"]), v["extent"]))
               for k, v in truth.items() if k != obj and v["concept"] != "table")


def test_every_protocol_fault_has_one_kind():
    assert set(FAULTS) == {"none", *FAULT_KINDS}
    assert all(kind.summary for kind in FAULT_KINDS.values())


def test_a_placed_block_is_taken_out_of_the_bowl_with_one_placement_to_go():
    with sim.make_scene("pick-place", 0, options={"blocks": "3", "bowl": "0.55,0.15"}) as scene:
        fault = _schedule("human-takes-back", scene)
        blocks = scene.referee.required
        _settle_in(scene, blocks[0], (0.55, 0.15, 0.03, 0.0))
        assert placed_objects(scene) == ({blocks[0]: 0}, 3)
        assert fault.tick() == [] and not fault.done  # two placements still to go
        _settle_in(scene, blocks[1], (0.55, 0.2, 0.03, 0.0))
        records = fault.tick()
        assert fault.done and len(records) == 1 and records[0]["object"] in blocks[:2]
        taken = records[0]["object"]
        assert scene.referee.subgoals()[taken] is False
        assert scene.ground_truth()[taken]["state"] == "on_table"
        assert _clear_of_everything(scene, taken) >= SPOT_CLEARANCE - 0.003


def _build(scene, bricks_by_slot: dict[str, str]) -> None:
    for slot, brick in bricks_by_slot.items():
        T = scene.referee.area.slots()[slot]
        _settle_in(scene, brick, (*T[:3, 3], yaw_of(T)))


def test_the_pyramids_upper_level_is_knocked_off_once_it_is_complete():
    with sim.make_scene("pyramid-flat", 0) as scene:
        fault = _schedule("human-knocks-pyramid", scene)
        bricks = scene.referee.bricks()
        _build(scene, dict(zip(["L0_0", "L0_1", "L0_2", "L1_0"], bricks)))
        assert fault.tick() == []  # the second level is not complete yet
        _build(scene, {"L1_1": bricks[4]})
        records = fault.tick()
        assert sorted(r["object"] for r in records) == sorted([bricks[3], bricks[4]])
        subgoals = scene.referee.subgoals()
        assert [subgoals[s] for s in ("L1_0", "L1_1")] == [None, None]
        assert [subgoals[s] for s in ("L0_0", "L0_1", "L0_2")] == bricks[:3]
        for r in records:
            assert scene.ground_truth()[r["object"]]["state"] == "flat"


def test_the_eraser_is_taken_from_the_hand_only_mid_wipe():
    with sim.make_scene("clean-board", 0) as scene:
        fault = _schedule("human-moves-eraser", scene)
        assert fault.tick() == []  # not held, nothing wiped
        scene.referee.ink.cells[:] = False  # as if wiped: the trigger also needs the eraser in the hand
        assert fault.tick() == [] and not fault.done

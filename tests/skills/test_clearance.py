"""Landing clear of the neighbours (skills.clearance): the drift geometry on its own, and
the placing Descend in the simulator -- drifting clear of a neighbour it would land on,
and rising to try again when it lands on one anyway."""
from __future__ import annotations

import numpy as np
import pytest
from py_trees.common import Status
from skill_helpers import act, ctx_of, pick

from bt_arbrain import verification
from bt_arbrain.catalog import BRICK
from bt_arbrain.geometry import footprint, footprint_gap, object_pose, signed_gap, yaw_of
from bt_arbrain.skills.clearance import FIRST_SHIFT, MAX_SHIFT, beside, clear_drift, landing_drift
from bt_arbrain.skills.descend import LAND_WITHIN
from bt_arbrain.types import Condition, ObjectDescriptor, SceneState

EXTENT = np.asarray(BRICK.extent, dtype=float)
LENGTH = float(EXTENT[0])


def brick(obj_id: str, x: float, y: float = 0.0, z: float = 0.015, yaw: float = 0.0) -> ObjectDescriptor:
    return ObjectDescriptor(obj_id, "brick", object_pose((x, y, z), yaw), EXTENT.copy(), "flat")


def outline(obj: ObjectDescriptor) -> np.ndarray:
    return footprint(obj.pose, obj.extent)


def test_no_neighbour_no_drift():
    assert clear_drift(np.zeros(2), 0.0, 0.015, EXTENT, [], 0.005).gap == float("inf")


def test_the_smallest_drift_away_from_a_close_neighbour():
    right = brick("right", LENGTH + 0.002)  # ends 2 mm apart
    drift = clear_drift(np.zeros(2), 0.0, 0.015, EXTENT, [outline(right)], 0.005)
    assert drift.dx == pytest.approx(-0.003) and drift.dy == pytest.approx(0.0)
    assert drift.gap >= 0.005 - 1e-9


def test_a_clear_landing_stays_put():
    far = brick("far", LENGTH + 0.008)
    drift = clear_drift(np.zeros(2), 0.0, 0.015, EXTENT, [outline(far)], 0.005)
    assert (drift.dx, drift.dy) == (0.0, 0.0) and drift.gap == pytest.approx(0.008)


def test_an_overlap_too_deep_to_clear_gets_the_widest_gap_within_the_bound():
    deep = brick("deep", LENGTH - 0.010)  # 10 mm into the landing spot
    drift = clear_drift(np.zeros(2), 0.0, 0.015, EXTENT, [outline(deep)], 0.005)
    assert np.hypot(drift.dx, drift.dy) <= MAX_SHIFT + 1e-9
    assert drift.dx == pytest.approx(-MAX_SHIFT)  # as far off as allowed
    assert drift.gap == pytest.approx(-0.002)  # still 2 mm into it, the least there is


def test_signed_gap():
    a, b = outline(brick("a", 0.0)), outline(brick("b", LENGTH + 0.003))
    assert signed_gap(a, b) == pytest.approx(0.003)
    assert signed_gap(a, outline(brick("c", LENGTH - 0.004))) == pytest.approx(-0.004)


def test_between_two_neighbours_the_drift_centres():
    left, right = brick("left", -LENGTH - 0.001), brick("right", LENGTH + 0.007)
    drift = clear_drift(np.zeros(2), 0.0, 0.015, EXTENT, [outline(left), outline(right)], 0.005)
    own = footprint(object_pose((drift.dx, drift.dy, 0.015), 0.0), EXTENT)
    assert footprint_gap(own, outline(left)) >= 0.004 - 1e-9 and footprint_gap(own, outline(right)) >= 0.004 - 1e-9


def test_what_it_lands_on_is_not_beside_it():
    support = brick("support", 0.0, z=0.015)  # top at 0.03: under a brick landing at 0.045
    level = brick("level", LENGTH + 0.002, z=0.045)
    found = beside([support, level], bottom=0.03, top=0.06)
    assert len(found) == 1 and np.allclose(found[0], outline(level))


def test_a_first_landing_drifts_less_than_a_retry():
    right = brick("right", LENGTH - 0.002)  # 2 mm into the landing spot: 7 mm short of the clearance
    first = clear_drift(np.zeros(2), 0.0, 0.015, EXTENT, [outline(right)], 0.005, FIRST_SHIFT)
    retry = clear_drift(np.zeros(2), 0.0, 0.015, EXTENT, [outline(right)], 0.005, MAX_SHIFT)
    assert first.dx == pytest.approx(-FIRST_SHIFT) and first.gap == pytest.approx(0.001)
    assert retry.dx == pytest.approx(-0.007) and retry.gap >= 0.005 - 1e-9


def test_without_a_perceived_held_object_no_drift():
    scene = SceneState({"right": brick("right", LENGTH)})
    assert landing_drift(None, "held", np.zeros(2), 0.0, 0.015, 0.005).gap == float("inf")
    assert landing_drift(scene, "held", np.zeros(2), 0.0, 0.015, 0.005).gap == float("inf")


def test_landed_near():
    cond = Condition("landed_near", {"z": 0.018, "within": LAND_WITHIN})
    assert verification.evaluate(cond, ctx_of(pose=(0.5, 0.0, 0.020, 0.0)))[0]
    ok, why = verification.evaluate(cond, ctx_of(pose=(0.5, 0.0, 0.045, 0.0)))
    assert not ok and "27 mm above" in why


# ---- in the simulator -------------------------------------------------------------------
def _landing_pair(bench, overlap: float):
    """(held, neighbour, landing xy, neighbour's axis): a brick to pick and a spot whose end
    is `overlap` (m) into another brick's end, with nothing else within 12 cm of it."""
    truth = {k: v["pose"] for k, v in bench.truth().items() if v["concept"] == "brick"}
    for held in sorted(truth):
        for near in sorted(truth):
            for sign in (1.0, -1.0):
                axis = sign * truth[near][:2, 0]
                xy = truth[near][:2, 3] - (LENGTH - overlap) * axis
                others = [T[:2, 3] for k, T in truth.items() if k != near]
                if near != held and 0.4 < np.linalg.norm(xy) < 0.65 and \
                        all(np.linalg.norm(o - xy) > 0.12 for o in others):
                    return held, near, xy, axis
    raise AssertionError("no clear landing spot beside a brick in this scene")


def _held_over(bench, overlap: float, seen_offset: float = 0.0):
    """Pick a brick and hold it above a landing spot whose end is `overlap` (m) into
    another brick's end; the scene the skill reads shows that neighbour `seen_offset` (m)
    farther away along its axis than it is (a perception error)."""
    held, near, (x, y), axis = _landing_pair(bench, overlap)
    T_held, T_near = bench.truth(held)["pose"], bench.truth(near)["pose"]
    runs = bench.run_all(pick(held, T_held, BRICK.size[1], lift_z=0.15))
    assert [r.status for r in runs] == [Status.SUCCESS] * 4
    assert bench.run(act("move", held, xi={"pose": [x, y, 0.12, yaw_of(T_near)]})).status == Status.SUCCESS

    def seen() -> SceneState:
        scene = bench.scene_state()
        moved = scene.objects[near]
        pose = moved.pose.copy()
        pose[:2, 3] += seen_offset * axis
        scene.objects[near] = ObjectDescriptor(near, "brick", pose, moved.extent, moved.state)
        return scene

    bench.ctx.scene = seen
    return held, near, T_near[:3, 3].copy(), axis


PLACE = {"z": 0.018, "clearance": 0.005, "landing_z": 0.015}


def test_a_placing_descent_drifts_clear_of_the_neighbour(skill_bench):
    bench = skill_bench("pyramid-flat", seed=0)
    held, near, start, axis = _held_over(bench, overlap=-0.003)  # ends 3 mm apart: 2 mm short
    run = bench.run(act("descend", held, xi=dict(PLACE)))
    assert run.status == Status.SUCCESS, run.message
    assert run.state.ee_pose[2, 3] <= PLACE["z"] + LAND_WITHIN  # landed on the table
    assert float(np.dot(run.outcome["shift"], axis)) == pytest.approx(-0.002, abs=0.0011)  # away from it
    assert "blocked_landings" not in run.outcome
    assert np.linalg.norm(bench.position(near) - start) < 0.002  # the neighbour untouched


def test_a_blocked_landing_rises_and_tries_again_wider(skill_bench):
    bench = skill_bench("pyramid-flat", seed=0)
    # The neighbour is seen 6 mm farther than it is: the first landing looks clear and is not.
    held, near, start, axis = _held_over(bench, overlap=0.002, seen_offset=0.006)
    run = bench.run(act("descend", held, xi=dict(PLACE)))
    assert run.status == Status.SUCCESS, run.message
    assert run.outcome["blocked_landings"] >= 1
    assert run.state.ee_pose[2, 3] <= PLACE["z"] + LAND_WITHIN  # landed on the table in the end
    assert float(np.dot(run.outcome["shift"], axis)) < -0.003
    assert bench.position(held)[2] < 0.02  # low on the table, not on the neighbour's end

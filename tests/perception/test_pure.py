"""Pure parts of perception: states, ids, relations, the bench's summary keys."""
from __future__ import annotations

import numpy as np
import pytest

from bt_arbrain import catalog
from bt_arbrain.geometry import object_pose
from bt_arbrain.perception.relations import infer_relations
from bt_arbrain.perception.states import block_state, box_rotation, classify_box, orientations
from bt_arbrain.perception.tracking import new_ids
from bt_arbrain.types import ObjectDescriptor


@pytest.mark.parametrize("top, face, expected", [
    (0.03, (0.08, 0.04), "flat"), (0.04, (0.08, 0.03), "side"), (0.08, (0.04, 0.03), "vertical"),
])
def test_brick_orientation_from_top_height_and_face(top, face, expected):
    st = classify_box(catalog.BRICK, top, np.array(face), [0.0])
    assert st.orientation.name == expected and st.support == 0.0
    R = box_rotation(st.orientation, 0.3)
    assert np.allclose(R.T @ R, np.eye(3)) and np.isclose(np.linalg.det(R), 1.0)
    assert np.isclose(abs(R[2, st.orientation.up_axis]), 1.0)


def test_cube_has_one_orientation():
    assert [o.name for o in orientations(catalog.BLOCK)] == ["flat"]


def test_block_states():
    bowl = {"center": [0.5, 0.0, 0.045], "radius": 0.085}
    ee = np.array([0.3, 0.2, 0.1])
    assert block_state(np.array([0.52, 0.01, 0.026]), bowl, None, None, 0.04) == "in_bowl"
    assert block_state(np.array([0.3, 0.2, 0.1]), bowl, ee, 0.039, 0.04) == "held"
    assert block_state(np.array([0.3, 0.2, 0.1]), bowl, ee, 0.08, 0.04) == "on_table"


def test_new_ids_follow_the_contract():
    def take(template: str, color: str, taken: list[str]) -> str:
        return next(new_ids(template, color, set(taken)))

    assert take("{color}_block", "red", []) == "red_block"
    assert take("{color}_block", "red", ["red_block"]) == "red_block_2"
    assert take("brick_{k}", "tan", ["brick_0", "brick_2"]) == "brick_1"
    assert take("bowl", "white", []) == "bowl"


def test_stack_relations():
    size = catalog.BRICK.extent
    lower = ObjectDescriptor("brick_0", "brick", object_pose((0.5, 0.0, 0.015), 0.0), size, "flat")
    upper = ObjectDescriptor("brick_1", "brick", object_pose((0.5, 0.0, 0.045), 0.2), size, "stacked")
    far = ObjectDescriptor("brick_2", "brick", object_pose((0.8, 0.0, 0.015), 0.0), size, "flat")
    rels = {(r.kind, r.subject, r.object) for r in infer_relations({o.id: o for o in (lower, upper, far)})}
    assert ("on", "brick_1", "brick_0") in rels and ("supports", "brick_0", "brick_1") in rels
    assert not any(k in ("on", "supports") and "brick_2" in (s, o) for k, s, o in rels)
    assert ("near", "brick_0", "brick_2") not in rels


def test_bench_summary_keys():
    pytest.importorskip("sim")
    from bt_arbrain.eval.bench_perception import run

    r = run(n_scenes=4, n_stages=1)
    assert set(r) >= {"scenes", "recall", "precision", "pos_err_mm_median", "pos_err_mm_p95", "yaw_err_deg_median",
                      "state_accuracy", "residual_area_err_pts", "ms_per_frame"}
    assert r["recall"] == r["precision"] == 1.0


def test_fragment_completed_under_its_occluder_and_support_test():
    from bt_arbrain.perception.occlusion import Rect, complete_fragment, unsupported_part

    face = (0.08, 0.04)
    # The visible 4 x 4 cm end of a brick lying along x; a brick on top covers x > 0.
    frag = Rect(np.array([-0.02, 0.0]), np.pi / 2, (0.04, 0.04))  # a square does not tell its long axis
    top = Rect(np.array([0.04, 0.0]), 0.0, face)
    full = complete_fragment(frag, face, [top])
    assert full is not None and np.allclose(full.center, [0.0, 0.0], atol=1e-9)
    assert complete_fragment(frag, face, []) is None
    # Centre over the gap between two supports is held; over one support's end it is not.
    left, right = Rect(np.array([-0.044, 0.0]), 0.0, face), Rect(np.array([0.044, 0.0]), 0.0, face)
    assert unsupported_part(Rect(np.zeros(2), 0.0, face), [left, right]) is None
    assert unsupported_part(Rect(np.zeros(2), 0.0, face), [left]) is not None

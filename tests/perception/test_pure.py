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
    bowls = [{"center": [0.5, 0.0, 0.045], "radius": 0.085}, {"center": [0.5, 0.3, 0.045], "radius": 0.085}]
    ee = np.array([0.3, 0.2, 0.1])
    floor = catalog.BOWL.floor_thickness
    assert block_state(np.array([0.52, 0.01, 0.026]), floor, bowls, None, None, 0.04) == "in_bowl"
    assert block_state(np.array([0.5, 0.28, 0.026]), floor, bowls, None, None, 0.04) == "in_bowl"
    assert block_state(np.array([0.52, 0.01, 0.066]), 0.046, bowls, None, None, 0.04) == "stacked"
    assert block_state(np.array([0.3, 0.2, 0.06]), 0.04, bowls, None, None, 0.04) == "stacked"
    assert block_state(np.array([0.3, 0.2, 0.1]), None, bowls, ee, 0.039, 0.04) == "held"
    assert block_state(np.array([0.3, 0.2, 0.02]), 0.0, bowls, ee, 0.08, 0.04) == "on_table"
    assert block_state(np.array([0.3, 0.2, 0.1]), None, bowls, ee, 0.08, 0.04) == "unknown"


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
    from bt_arbrain.eval.bench_perception import run

    r = run(n_scenes=4, n_stages=1, n_tabletop=4)
    keys = {"recall", "precision", "pos_err_mm_median", "pos_err_mm_p95", "yaw_err_deg_median", "state_accuracy",
            "residual_area_err_pts", "id_accuracy", "support_accuracy", "ms_per_frame"}
    assert set(r) >= keys | {"scenes", "tabletop_scenes", "groups"}
    assert r["recall"] == r["precision"] == 1.0
    assert len(r["groups"]) == 4 + 1 + 4 and all(set(g) >= keys for g in r["groups"].values())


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


# -- tabletop: colours, bowls, towers ---------------------------------------------------

def _block(obj_id: str, color: str, xyz, **attrs) -> ObjectDescriptor:
    return ObjectDescriptor(obj_id, "block", object_pose(xyz, 0.0), catalog.BLOCK.extent.copy(), "on_table",
                            attrs={"color": color, **attrs})


def _frame_seeing(height: float):
    """A frame of the overhead camera whose depth shows a flat surface `height` (m) up."""
    from bt_arbrain.types import RGBD

    K = np.array([[800.0, 0, 319.5], [0, 800.0, 239.5], [0, 0, 1]])
    T = np.eye(4)
    T[:3, :3] = [[0, -1, 0], [-1, 0, 0], [0, 0, -1]]
    T[:3, 3] = (0.6, 0.0, 1.2)
    return RGBD(np.zeros((480, 640, 3), np.uint8), np.full((480, 640), 1.2 - height, np.float32), K, T)


def test_palette_shared_by_blocks_and_bowls():
    from bt_arbrain.perception import load_config

    cfg = load_config()
    ten = {"red", "green", "blue", "yellow", "orange", "purple", "pink", "cyan", "brown", "gray"}
    assert set(cfg.concepts["block"].colors) == ten
    assert set(cfg.concepts["bowl"].colors) == ten | {"white"}
    assert cfg.concepts["bowl"].template("white") == "bowl" and cfg.concepts["bowl"].template("red") == "{color}_bowl"
    assert cfg.concepts["block"].stack == 3  # a 4-high tower hides three


def test_unknown_palette_colour_is_an_error(tmp_path):
    from bt_arbrain.perception import PerceptionError, load_config
    from bt_arbrain.perception.concepts import CONCEPTS_FILE

    text = CONCEPTS_FILE.read_text().replace("colors: [red, orange,", "colors: [crimson, orange,", 1)
    (tmp_path / "c.yaml").write_text(text)
    with pytest.raises(PerceptionError, match="crimson"):
        load_config(tmp_path / "c.yaml")


def test_hidden_block_of_unseen_colour_takes_the_identity_that_stood_there():
    from bt_arbrain.perception import load_config
    from bt_arbrain.perception.tracking import assign_ids

    models = load_config().concepts
    previous = {o.id: o for o in (_block("green_block", "green", (0.5, 0.0, 0.02)),
                                  _block("red_block", "red", (0.4, 0.2, 0.02)))}
    # The red block now stands on the green one, which is inferred, colour unseen.
    hidden = _block("", "unknown", (0.503, 0.002, 0.02), inferred=True)
    top = _block("", "red", (0.503, 0.002, 0.06))
    out = assign_ids([hidden, top], models, previous, _frame_seeing(0.08))
    assert set(out) == {"green_block", "red_block"}
    green = out["green_block"]
    assert green.attrs["color"] == "green" and green.attrs["occluded"] and green.attrs["inferred"]
    assert np.allclose(green.position[:2], [0.5, 0.0])  # where it was seen, not the coarser inference


def test_block_seen_again_in_its_colour_replaces_the_unknown_one():
    from bt_arbrain.perception import load_config
    from bt_arbrain.perception.tracking import assign_ids

    previous = {"unknown_block": _block("unknown_block", "unknown", (0.5, 0.0, 0.02), inferred=True)}
    out = assign_ids([_block("", "blue", (0.5, 0.001, 0.02))], load_config().concepts, previous, _frame_seeing(0.04))
    assert set(out) == {"blue_block"}
    # It was the unknown one: its old id stays among its aliases, also once it has moved.
    assert out["blue_block"].attrs["aliases"] == ["unknown_block"]
    moved = assign_ids([_block("", "blue", (0.62, 0.15, 0.02))], load_config().concepts, out, _frame_seeing(0.04))
    assert set(moved) == {"blue_block"} and moved["blue_block"].attrs["aliases"] == ["unknown_block"]


def test_a_block_lifted_off_leaves_no_ghost():
    """Where a block stood on a tower the block below is seen now: not hidden, gone."""
    from bt_arbrain.perception.tracking import occluded

    was_on_top = _block("red_block", "red", (0.6, 0.0, 0.06))
    assert not occluded(was_on_top, _frame_seeing(0.04))  # the block below's top is seen
    assert occluded(was_on_top, _frame_seeing(0.12))  # something stands on it
    assert not occluded(was_on_top, _frame_seeing(0.08))  # its own top


def test_ring_fit_ignores_a_block_of_the_bowls_colour_inside():
    from bt_arbrain.perception.bowls import find_bowls, ring_members

    rng = np.random.default_rng(0)
    b = catalog.BOWL
    r_in, r_out = b.inner_radius, b.inner_radius + b.wall_thickness
    c = np.array([0.5, 0.1])
    a = rng.uniform(0, 2 * np.pi, 4000)
    r = np.sqrt(rng.uniform(0, 1, 4000)) * r_in
    floor = np.c_[c + np.c_[r * np.cos(a), r * np.sin(a)], np.full(4000, b.floor_thickness)]
    a = rng.uniform(0, 2 * np.pi, 1500)
    r = rng.uniform(r_in, r_out, 1500)
    rim = np.c_[c + np.c_[r * np.cos(a), r * np.sin(a)], np.full(1500, b.wall_height)]
    block = np.c_[c + (0.05, 0.0) + rng.uniform(-0.02, 0.02, (600, 2)), np.full(600, 0.046)]  # against the wall
    pts = np.vstack([floor[floor[:, 0] < c[0] + 0.03], rim, block])  # the block hides part of the floor
    (ring,) = find_bowls(pts[:, :2], pts[:, 2])
    assert np.linalg.norm(ring.center - c) < 0.002 and abs(ring.z_rim - b.wall_height) < 0.001
    members = ring_members(pts[:, :2], pts[:, 2], ring)
    assert members[-600:].mean() < 0.1 and members[:-600].mean() > 0.95


def test_two_ends_of_a_brick_under_a_block_are_one_brick():
    from bt_arbrain.perception.separation import separate
    from bt_arbrain.perception.states import face_for_height

    g = np.mgrid[-0.04:0.04:0.0015, -0.02:0.02:0.0015].reshape(2, -1).T
    ends = g[np.abs(g[:, 0]) > 0.02]  # a 4 cm block covers the middle
    labels = separate(ends, np.full(len(ends), 0.03), 0.002, 0.006, lambda t: face_for_height(catalog.BRICK, t), 0.3)
    assert set(labels) == {1}
    # Two bricks end to end (8 mm apart) stay two.
    two = np.vstack([g + (0.044, 0.0), g - (0.044, 0.0)])
    labels = separate(two, np.full(len(two), 0.03), 0.002, 0.006, lambda t: face_for_height(catalog.BRICK, t), 0.3)
    assert len(set(labels)) == 2


def test_a_brick_and_the_visible_part_of_a_covered_one_end_to_end_split_at_their_seam():
    """Touching at one height, 1.5 faces long: a whole face and the rest, not two halves."""
    from bt_arbrain.perception.separation import split_boxes

    g = np.mgrid[-0.04:0.04:0.002, -0.02:0.02:0.002].reshape(2, -1).T
    turn = np.radians(2.0)  # laid by hand: the two are not quite in line
    whole = g @ np.array([[np.cos(turn), np.sin(turn)], [-np.sin(turn), np.cos(turn)]])
    part = g[g[:, 0] < 0.0] + (0.0805, 0.0)  # the rest of this brick is under another
    for pts, n_whole in ((np.vstack([whole, part]), len(whole)), (np.vstack([part * (-1, 1), whole]), len(part))):
        labels = split_boxes(pts, 2, catalog.BRICK.size[:2])
        mask = np.zeros(len(pts), bool)
        mask[n_whole:n_whole + len(whole)] = True
        whole_label = np.bincount(labels[mask]).argmax()
        # Each keeps nearly all of its own points (two halves would give the whole 75 %).
        assert np.mean(labels[mask] == whole_label) > 0.93
        assert np.mean(labels[~mask] != whole_label) > 0.93


def test_color_mask_of_no_pixels_is_empty_not_an_error():
    """A hidden level's side-face window can hold no pixel of the right height under the top
    (tabletop seed 10): the mask is empty and side_color says it cannot tell."""
    from bt_arbrain.perception.segmentation import color_mask
    ranges = np.array([[0, 100, 100, 10, 255, 255]], dtype=np.uint8)
    assert color_mask(np.zeros((0, 1, 3), np.uint8), ranges).shape == (0, 1)

"""Every verification predicate, true and false, on hand-built robot states and scenes."""
from __future__ import annotations

import math

import numpy as np
import pytest
from skill_helpers import ctx_of, scene_with

from bt_arbrain import verification
from bt_arbrain.geometry import rot_z
from bt_arbrain.types import Condition

BOWL = {"bowl": {"center": [0.5, -0.2, 0.045], "radius": 0.085}}
AREA = {"area": {"pose": np.eye(4), "size": [0.2, 0.1]}}
SIDE = np.array([[1, 0, 0], [0, 0, -1], [0, 1, 0]], dtype=float)  # thickness axis horizontal


def check(name, ctx, **args):
    return verification.get(name)(ctx, **args)[0]


@pytest.mark.parametrize(
    "name, args, state, expected",
    [
        ("ee_at_pose", {"pose": [0.45, 0, 0.30, 0]}, {}, True),
        ("ee_at_pose", {"pose": [0.45, 0, 0.31, 0]}, {}, False),
        ("ee_at_pose", {"pose": [0.45, 0, 0.31, 0], "check_z": False}, {}, True),
        ("ee_at_pose", {"pose": [0.45, 0, 0.30, 0.2]}, {}, False),
        ("ee_yaw_at", {"yaw": math.pi / 2}, {"pose": (0.45, 0, 0.3, math.pi / 2 + 0.01)}, True),
        ("ee_yaw_at", {"yaw": math.pi / 2}, {}, False),
        ("ee_yaw_at", {"yaw": math.pi}, {"pose": (0.45, 0, 0.3, -math.pi + 0.01)}, True),  # wraps
        ("depth_reached_or_contact", {"z": 0.30}, {}, True),
        ("depth_reached_or_contact", {"z": 0.10}, {}, False),
        ("depth_reached_or_contact", {"z": 0.10}, {"fz": 8.0}, True),
        ("in_contact", {"min_force": 5.0}, {"fz": 8.0}, True),
        ("in_contact", {"min_force": 5.0}, {"fz": 1.0}, False),
        ("object_held", {"width": 0.04}, {"width": 0.038}, True),
        ("object_held", {"width": 0.04}, {"width": 0.0}, False),  # closed on nothing
        ("object_held", {"width": 0.04}, {"width": 0.075}, False),  # stopped on something else
        ("object_lifted", {"z": 0.30, "width": 0.04}, {"width": 0.039}, True),
        ("object_lifted", {"z": 0.30, "width": 0.04}, {"width": 0.001}, False),  # dropped
        ("object_lifted", {"z": 0.40, "width": 0.04}, {"width": 0.039}, False),  # not high enough
        ("object_lifted", {"z": 0.30}, {"width": 0.02}, True),  # no width: only "not fully closed"
        ("gripper_open", {"width": 0.08}, {"width": 0.079}, True),
        ("gripper_open", {"width": 0.08}, {"width": 0.04}, False),
        ("object_released", {"width": 0.04}, {"width": 0.08}, True),
        ("object_released", {"width": 0.04}, {"width": 0.041}, False),
    ],
)
def test_robot_state_predicates(name, args, state, expected):
    assert check(name, ctx_of(**state), **args) is expected


def test_descend_contact_reported_by_the_action_counts_even_after_the_force_relaxed():
    assert check("depth_reached_or_contact", ctx_of(outcome={"contact": True}), z=0.1)


def test_object_lifted_with_scene_checks_the_object_left_its_place():
    args = dict(z=0.3, width=0.04, object="red_block", origin=[0.5, 0.1, 0.02])
    still = scene_with("red_block", [0.5, 0.1, 0.02])
    gone = scene_with("red_block", [0.45, 0.0, 0.28], state="held")
    assert not check("object_lifted", ctx_of(scene=still, width=0.039), **args)
    assert check("object_lifted", ctx_of(scene=gone, width=0.039), **args)
    assert check("object_lifted", ctx_of(scene=scene_with("other", [0, 0, 0]), width=0.039), **args)  # occluded


def test_object_released_in_region_and_at_place():
    inside = scene_with("red_block", [0.52, -0.18, 0.03], regions=BOWL)
    outside = scene_with("red_block", [0.30, -0.18, 0.02], regions=BOWL)
    held = scene_with("red_block", [0.52, -0.18, 0.10], state="held", regions=BOWL)
    assert check("object_released", ctx_of(scene=inside), object="red_block", region="bowl")
    assert not check("object_released", ctx_of(scene=outside), object="red_block", region="bowl")
    assert not check("object_released", ctx_of(scene=held), object="red_block", region="bowl")
    assert not check("object_released", ctx_of(scene=None), object="red_block", region="bowl")
    assert not check("object_released", ctx_of(scene=inside), object="red_block", region="pool")
    assert check("object_released", ctx_of(scene=inside), object="red_block", place=[0.52, -0.18, 0.03])
    assert not check("object_released", ctx_of(scene=inside), object="red_block", place=[0.52, -0.10, 0.03])


def test_rectangular_regions():
    assert verification.in_region([0.09, 0.04, 0.0], AREA["area"])
    assert not verification.in_region([0.11, 0.0, 0.0], AREA["area"])
    turned = {"pose": np.block([[rot_z(math.pi / 2), np.zeros((3, 1))], [np.zeros((1, 3)), np.ones((1, 1))]]),
              "size": [0.2, 0.1]}
    assert verification.in_region([0.0, 0.09, 0.0], turned) and not verification.in_region([0.09, 0.0, 0.0], turned)


def test_object_tipped_flat():
    ctx = lambda s: ctx_of(scene=s)  # noqa: E731
    assert check("object_tipped_flat", ctx(scene_with("brick_0", [0.5, 0, 0.015], state="flat")), object="brick_0")
    assert not check("object_tipped_flat", ctx(scene_with("brick_0", [0.5, 0, 0.02], state="side")), object="brick_0")
    assert check("object_tipped_flat", ctx(scene_with("brick_0", [0.5, 0, 0.015], state="unknown")), object="brick_0")
    assert not check("object_tipped_flat", ctx(scene_with("brick_0", [0.5, 0, 0.02], "unknown", R=SIDE)),
                     object="brick_0")
    assert not check("object_tipped_flat", ctx(None), object="brick_0")
    assert not check("object_tipped_flat", ctx(scene_with("brick_1", [0.5, 0, 0.015], state="flat")), object="brick_0")


def test_reasons_are_given_both_ways():
    ok, reason = verification.get("object_held")(ctx_of(width=0.0), width=0.04)
    assert not ok and "fully closed" in reason
    ok, reason = verification.evaluate(Condition("object_held", {"width": 0.04}), ctx_of(width=0.039))
    assert ok and "39.0 mm" in reason


def test_bad_condition_arguments_are_caught_before_evaluation():
    with pytest.raises(verification.ConditionArgumentError, match="ee_at_pose"):
        verification.get("ee_at_pose").check_args({"target": [0, 0, 0, 0]})
    with pytest.raises(verification.ConditionArgumentError):
        verification.evaluate(Condition("object_held", {}), ctx_of())


def test_which_conditions_need_a_refreshed_scene():
    assert verification.needs_scene(Condition("object_tipped_flat", {"object": "brick_0"}))
    assert verification.needs_scene(Condition("object_released", {"object": "b", "region": "bowl"}))
    assert not verification.needs_scene(Condition("object_released", {"object": "b"}))
    assert not verification.needs_scene(Condition("ee_at_pose", {"pose": [0, 0, 0, 0]}))

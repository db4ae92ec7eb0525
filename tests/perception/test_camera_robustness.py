"""Perception under a camera that is slightly off: miscalibrated, differently lit, late."""
from __future__ import annotations

import math

import cv2
import numpy as np
import pytest

from bt_arbrain.eval.faults.camera import rotation_xyz
from bt_arbrain.perception import perceive
from bt_arbrain.perception.concepts import load_config
from bt_arbrain.perception.freshness import fresh_frame
from bt_arbrain.perception.table_level import leveled, leveling_rotation
from bt_arbrain.perception.white_balance import balanced, table_gains
from bt_arbrain.sim import make_scene
from bt_arbrain.sim.lighting import Lighting, kelvin_rgb


def xy_errors(scene, state) -> list[float]:
    out = []
    for v in scene.ground_truth().values():
        p = v["pose"][:3, 3]
        out.append(min(float(np.linalg.norm(o.position[:2] - p[:2])) for o in state.objects.values()))
    return out


def test_leveling_rotation_levels_a_tilted_plane():
    R = leveling_rotation(np.array([0.01, -0.02, 0.003]))
    n = np.array([-0.01, 0.02, 1.0])
    np.testing.assert_allclose(R @ (n / np.linalg.norm(n)), [0, 0, 1], atol=1e-12)
    np.testing.assert_allclose(leveling_rotation(np.zeros(3)), np.eye(3))


def test_a_tilted_calibration_is_refined_on_the_table():
    scene = make_scene("tabletop", 2)
    E = np.eye(4)
    E[:3, :3] = rotation_xyz(np.radians([0.5, -0.5, 0.0]))
    E[:3, 3] = [0.0, 0.0, 0.003]
    scene.camera.calibration_error = E
    frame = scene.camera.capture()
    fixed = leveled(frame, load_config().plane)
    # The tilt is gone: the refined pose agrees with the true one to a few hundredths of a degree.
    dR = fixed.T_base_cam[:3, :3].T @ scene.camera.T_base_cam[:3, :3]
    assert math.degrees(math.acos(min(1.0, (np.trace(dR) - 1) / 2))) < 0.05
    assert abs(fixed.T_base_cam[2, 3] - scene.camera.T_base_cam[2, 3]) < 1e-3
    assert max(xy_errors(scene, perceive(frame))) < 0.004
    scene.camera.calibration_error = np.eye(4)
    same = scene.camera.capture()
    assert leveled(same, load_config().plane) is same  # a true calibration is left alone
    scene.close()


@pytest.mark.parametrize("light", [Lighting(color=kelvin_rgb(3500), intensity=0.62, kelvin=3500, shadow=True),
                                   Lighting(direction=(0.3, -0.1, 0.9), color=kelvin_rgb(7500), intensity=1.38,
                                            kelvin=7500)])
def test_objects_keep_their_colours_under_another_light(light):
    scene = make_scene("clean-board", 2)
    scene.camera.lighting = light
    state = perceive(scene.camera.capture())
    assert sorted(o.concept for o in state.objects.values()) == ["board", "eraser"]
    assert max(xy_errors(scene, state)) < 0.01
    scene.close()


@pytest.mark.parametrize("light", [Lighting(direction=(0.36, -0.11, 0.93), color=kelvin_rgb(7400), intensity=1.35,
                                            kelvin=7400),
                                   Lighting(color=kelvin_rgb(4500), intensity=0.64, kelvin=4500)])
def test_the_pyramid_area_is_found_under_a_bright_or_dim_light(light):
    """A bright light overexposes the light-blue area to (204, 255, 255), which reads cyan
    (hue 90): it is still the area, its size measured right, and the bricks are all found."""
    scene = make_scene("pyramid-flat", 8)
    scene.camera.lighting = light
    state = perceive(scene.camera.capture())
    assert "pyramid_area" in state.regions
    np.testing.assert_allclose(state.regions["pyramid_area"]["measured_size"], [0.32, 0.10], atol=0.01)
    assert sum(o.concept == "brick" for o in state.objects.values()) == 6
    scene.close()


def test_table_gains_undo_a_channel_scaling_and_keep_clipped_whites():
    rng = np.random.default_rng(0)
    ref = np.array([121.0, 121.0, 125.0])
    rgb = np.clip(ref * [0.7, 0.8, 0.9] + rng.normal(0, 1, (60, 80, 3)), 0, 255).astype(np.uint8)
    rgb[:5, :5] = 255
    height = np.zeros((60, 80))
    gains = table_gains(rgb, height, ref, 2.0)
    np.testing.assert_allclose(gains, 1 / np.array([0.7, 0.8, 0.9]), rtol=0.02)
    out = balanced(rgb, gains)
    np.testing.assert_allclose(np.median(out[10:, 10:].reshape(-1, 3), axis=0), ref, atol=2)
    assert (out[:5, :5] == 255).all()
    darker = balanced(np.full((4, 4, 3), 250, np.uint8), np.array([0.7, 0.7, 0.7]))
    assert (darker > 200).all()  # near-clipped stays bright: the highlight roll-off
    assert table_gains(rgb, np.full((60, 80), np.nan), ref, 2.0).tolist() == [1.0, 1.0, 1.0]


def test_fresh_frame_waits_out_the_cameras_latency():
    scene = make_scene("pick-place", 1)
    scene.camera.set_latency(0.15, 0.0)
    scene.robot.hold(60)
    asked = scene.robot.time()
    frame = fresh_frame(scene.camera, scene.robot, scene.robot.joint_positions())
    assert frame.stamp >= asked - 1e-9 and scene.robot.time() == pytest.approx(asked + 0.15, abs=0.01)
    scene.close()


def test_one_bright_channel_is_scaled_not_rolled_off():
    """A tan brick under a strong light, (252, 170, 83) as rendered: darkened by the table's
    gains it keeps a tan hue and saturation; an over-exposed light-blue area pixel keeps its
    clipped channels."""
    gains = np.array([0.71, 0.71, 0.71])
    brick = balanced(np.array([[[252, 170, 83]]], np.uint8), gains)
    h, s, _ = cv2.cvtColor(brick, cv2.COLOR_RGB2HSV)[0, 0]
    (lo, hi), = [(r[:3], r[3:]) for r in load_config().concepts["brick"].colors["tan"]]
    assert lo[0] <= h <= hi[0] and lo[1] <= s <= hi[1], (h, s)
    area = balanced(np.array([[[204, 255, 255]]], np.uint8), gains)
    assert area[0, 0, 1] == 255 and area[0, 0, 2] == 255

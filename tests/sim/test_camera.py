"""Camera geometry, metric depth, view coverage, noise and the board's visible ink."""
from __future__ import annotations

import numpy as np
import pytest

from bt_arbrain.catalog import BLOCK
from bt_arbrain.robot import Camera
from bt_arbrain.sim import move_hand
from bt_arbrain.sim.camera import TABLE_M_PER_PX


def _project(frame, point) -> tuple[np.ndarray, float]:
    """Pixel (u, v) and optical-axis depth of a base-frame point."""
    X = np.linalg.inv(frame.T_base_cam) @ np.append(point, 1.0)
    uv = frame.K @ X[:3]
    return uv[:2] / uv[2], float(X[2])


def test_protocol_and_frame_fields(scene_factory):
    s = scene_factory("pick-place", 0)
    assert isinstance(s.camera, Camera)
    s.robot.hold(12)
    f = s.camera.capture()
    assert f.rgb.shape == (480, 640, 3) and f.rgb.dtype == np.uint8
    assert f.depth.shape == (480, 640) and f.depth.dtype == np.float32
    assert f.stamp == pytest.approx(s.world.time)
    R = f.T_base_cam[:3, :3]
    np.testing.assert_allclose(R.T @ R, np.eye(3), atol=1e-12)
    assert R[2, 2] == pytest.approx(-1.0)  # optical axis straight down
    assert f.K[0, 0] * TABLE_M_PER_PX == pytest.approx(f.T_base_cam[2, 3])  # 1.5 mm/px on the table


def test_block_top_centre_projects_to_its_pixel_with_metric_depth(scene_factory):
    s = scene_factory("pick-place", 1)
    f = s.camera.capture()
    for block in s.referee.blocks():
        top = s.world.pose(block)[:3, 3] + (0.0, 0.0, BLOCK.size[2] / 2.0)
        (u, v), z = _project(f, top)
        ui, vi = int(round(u)), int(round(v))
        assert f.depth[vi, ui] == pytest.approx(z, abs=1.5e-3)
        colour = block.split("_")[0]
        channel = {"red": 0, "green": 1, "blue": 2}[colour]
        assert f.rgb[vi, ui].argmax() == channel
        # 5 cm (33 px) away, past any yaw, the table shows again: deeper by the block height.
        around = [f.depth[vi + dv, ui + du] for du, dv in ((33, 0), (-33, 0), (0, 33), (0, -33))]
        assert any(d == pytest.approx(z + BLOCK.size[2], abs=1.5e-3) for d in around)


def test_workspace_is_seen_and_arm_at_home_is_not(scene_factory):
    s = scene_factory("pick-place", 0)
    f, masks = s.camera.capture_with_masks()
    assert "robot" not in masks
    assert {"bowl", "red_block", "green_block", "blue_block"} <= set(masks)
    for x in (0.30, 0.75):
        for y in (-0.32, 0.32):
            (u, v), _ = _project(f, np.array([x, y, 0.0]))
            assert 0 <= u < 640 and 0 <= v < 480
    # The robot's left (+y) is on the image's left, the far side of the table at the top.
    (u_left, v_far), _ = _project(f, np.array([0.70, 0.2, 0.0]))
    (u_right, v_near), _ = _project(f, np.array([0.40, -0.2, 0.0]))
    assert u_left < u_right and v_far < v_near


def test_arm_over_the_table_is_seen(scene_factory):
    s = scene_factory("pick-place", 0)
    move_hand(s.robot, [0.5, 0.0, 0.25, 0.0], seconds=0.5, settle_steps=5)
    _, masks = s.camera.capture_with_masks()
    assert masks["robot"].sum() > 1000


def test_resolution_option_keeps_the_field_of_view(scene_factory):
    small = scene_factory("pick-place", 0, camera="320x240")
    f = small.camera.capture()
    assert f.rgb.shape == (240, 320, 3)
    assert f.K[0, 0] * 2 * TABLE_M_PER_PX == pytest.approx(f.T_base_cam[2, 3])


def test_noise_is_seeded_and_settable(scene_factory):
    a, b = scene_factory("pick-place", 4), scene_factory("pick-place", 4)
    clean = a.camera.capture()
    for s in (a, b):
        s.faults.set_camera_noise(0.002, 5.0)
    fa, fb = a.camera.capture(), b.camera.capture()
    np.testing.assert_array_equal(fa.depth, fb.depth)
    np.testing.assert_array_equal(fa.rgb, fb.rgb)
    assert np.std(fa.depth - clean.depth) == pytest.approx(0.002, rel=0.05)
    with pytest.raises(ValueError):
        a.faults.set_camera_noise(-1.0, 0.0)


def test_ink_is_visible_where_the_grid_says(scene_factory):
    s = scene_factory("clean-board", 3)
    ink = s.referee.ink
    f = s.camera.capture()
    top = ink.top_pose()
    c = ink.model.cell
    gx, gy = ink.cells.shape
    for (i, j) in [(5, 5), (gx - 6, 7), (10, gy - 4), (30, 20)]:
        mask = np.zeros_like(ink.cells)
        mask[i, j] = True
        ink.set(mask)
        f = s.camera.capture()
        centre = top @ np.array([(i + 0.5) * c - 0.15, (j + 0.5) * c - 0.10, 0.0, 1.0])
        (u, v), _ = _project(f, centre[:3])
        assert f.rgb[int(round(v)), int(round(u))].astype(int).sum() < 400  # dark blue ink
        (u2, v2), _ = _project(f, (top @ np.array([(i + 3.5) * c - 0.15, (j + 0.5) * c - 0.10, 0.0, 1.0]))[:3])
        assert f.rgb[int(round(v2)), int(round(u2))].min() > 200  # white board three cells away

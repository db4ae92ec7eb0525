"""RealSenseCamera on a recording the test makes itself (librealsense's software device
and recorder, no camera attached): frames, intrinsics and depth values round-trip."""
from __future__ import annotations

import json

import numpy as np
import pytest


def _librealsense_missing() -> str | None:
    try:
        import pyrealsense2  # noqa: F401
    except ImportError as e:  # not installed, or the system's libusb-1.0 is missing
        return f"pyrealsense2 cannot be imported ({e}); pip install 'bt_arbrain[realsense]' and libusb-1.0"
    return None


pytestmark = pytest.mark.skipif(_librealsense_missing() is not None, reason=str(_librealsense_missing()))


def _frames(n: int, h: int = 48, w: int = 64) -> list[tuple[np.ndarray, np.ndarray]]:
    """A tilted table with a box on it, seen from above, a little closer each frame."""
    rng = np.random.default_rng(0)
    v, u = np.mgrid[0:h, 0:w]
    out = []
    for i in range(n):
        rgb = rng.integers(0, 256, (h, w, 3), dtype=np.uint8)
        depth = (0.9 - 0.01 * i + 0.002 * u + 0.001 * v).astype(np.float32)
        depth[10:20, 30:45] -= 0.05
        depth[0, :5] = 0.0  # no return there
        out.append((rgb, depth))
    return out


@pytest.fixture
def recording(tmp_path):
    from bt_arbrain.hardware.realsense import write_recording

    K = np.array([[61.5, 0.0, 31.2], [0.0, 60.8, 24.7], [0.0, 0.0, 1.0]])
    frames = _frames(4)
    path = tmp_path / "table.db3"
    assert write_recording(path, frames, K) == 4
    return path, frames, K


def test_a_recording_plays_back_frame_by_frame_with_its_intrinsics_and_metric_depth(recording):
    from bt_arbrain.hardware.realsense import CameraUnavailable, RealSenseCamera

    path, frames, K = recording
    T = np.eye(4)
    T[:3, 3] = (0.5, 0.0, 1.2)
    with RealSenseCamera(T, recording=path) as cam:
        assert cam.depth_scale == pytest.approx(0.001, rel=1e-6)
        for rgb, depth in frames:
            f = cam.capture()
            np.testing.assert_array_equal(f.rgb, rgb)
            np.testing.assert_allclose(f.depth, depth, atol=0.0005 + 1e-6)  # z16 counts of 1 mm
            assert f.depth.dtype == np.float32 and np.all(f.depth[0, :5] == 0.0)
            np.testing.assert_allclose(f.K, K, atol=1e-4)
            np.testing.assert_array_equal(f.T_base_cam, T)
        with pytest.raises(CameraUnavailable, match="no frame"):
            cam.capture()


def test_calibration_file_gives_the_pose_and_bad_files_are_refused(tmp_path):
    from bt_arbrain.hardware.realsense import CameraUnavailable, load_calibration

    T = np.eye(4)
    T[:3, :3] = [[0, -1, 0], [-1, 0, 0], [0, 0, -1]]
    T[:3, 3] = (0.5, 0.0, 1.0)
    good = tmp_path / "cam.json"
    good.write_text(json.dumps({"T_base_cam": T.tolist(), "residual_mm": 0.4}))
    np.testing.assert_array_equal(load_calibration(good), T)
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps({"T_base_cam": (2 * T).tolist()}))
    with pytest.raises(CameraUnavailable, match="not a rigid transform"):
        load_calibration(bad)
    with pytest.raises(CameraUnavailable, match="not a camera calibration file"):
        load_calibration(tmp_path / "missing.json")


def test_a_missing_recording_is_a_clear_error(tmp_path):
    from bt_arbrain.hardware.realsense import CameraUnavailable, RealSenseCamera

    with pytest.raises(CameraUnavailable, match="no such recording"):
        RealSenseCamera(np.eye(4), recording=tmp_path / "none.db3")

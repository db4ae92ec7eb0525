"""Eye-to-hand calibration: the solver on synthetic views, and end to end in pybullet
with a ChArUco sheet on the simulated hand and the scene's camera to be found."""
from __future__ import annotations

import math

import cv2
import numpy as np
import pytest

from bt_arbrain.hardware.hand_eye import (
    BoardView,
    CalibrationSettings,
    CharucoSpec,
    backprojection_mm,
    calibrate,
    solve_eye_to_hand,
)
from bt_arbrain.sim import make_scene
from bt_arbrain.sim.calibration_board import BoardOnHand, default_board_mount


def _pose(rvec, t) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3] = cv2.Rodrigues(np.asarray(rvec, float))[0]
    T[:3, 3] = t
    return T


def _errors(T_est: np.ndarray, T_true: np.ndarray) -> tuple[float, float]:
    """(mm, deg) between two poses."""
    cos = (np.trace(T_est[:3, :3].T @ T_true[:3, :3]) - 1.0) / 2.0
    return float(np.linalg.norm(T_est[:3, 3] - T_true[:3, 3]) * 1000.0), math.degrees(math.acos(np.clip(cos, -1, 1)))


def test_the_solver_recovers_a_known_camera_from_noisy_synthetic_views():
    rng = np.random.default_rng(3)
    spec = CharucoSpec()
    K = np.array([[800.0, 0, 319.5], [0, 800.0, 239.5], [0, 0, 1]])
    T_base_cam = _pose([math.pi, 0.02, 0.01], [0.6, 0.01, 1.2])
    T_ee_board = _pose([0.0, 0.0, 0.05], [0.07, -0.08, -0.11])
    hand, views = [], []
    for _ in range(15):
        T = _pose(rng.uniform(-0.4, 0.4, 3) + [math.pi, 0, 0], [0.5, 0, 0.4] + rng.uniform(-0.1, 0.1, 3))
        c = np.linalg.inv(T_base_cam) @ T @ T_ee_board @ np.c_[spec.corners(), np.ones(len(spec.corners()))].T
        uv = (K @ c[:3])[:2] / c[2] + rng.normal(0, 0.2, (2, c.shape[1]))
        ok, rvec, tvec = cv2.solvePnP(spec.corners(), uv.T, K, None)
        hand.append(T)
        views.append(BoardView(_pose(rvec.ravel(), tvec.ravel()), np.arange(len(spec.corners())), uv.T, 0.2))
    result = solve_eye_to_hand(hand, views, K, spec.corners())
    mm, deg = _errors(result.T_base_cam, T_base_cam)
    assert mm < 0.5 and deg < 0.05
    assert result.residual_mm < 0.5 and result.views == 15
    # Where the arm and the camera disagree, the residual says by how much: a 3 mm shift.
    moved = T_base_cam.copy()
    moved[0, 3] += 0.003
    assert backprojection_mm(moved, hand[0] @ T_ee_board, views[0], K, spec.corners()) == pytest.approx(3.0, abs=0.6)


def test_the_simulated_camera_is_found_within_2_mm_and_0_2_degrees_from_20_poses():
    scene = make_scene("pick-place", 0, {})
    try:
        spec = CharucoSpec()
        mount = default_board_mount(spec)
        board = BoardOnHand(scene.world, scene.robot, spec, mount)
        truth = scene.camera.T_base_cam.copy()
        guess = truth.copy()
        guess[:3, 3] += (0.02, -0.02, 0.02)  # as mounted: known to a few centimetres
        result = calibrate(scene.robot, scene.camera, spec, mount, guess, CalibrationSettings(poses=20),
                           on_arrival=board.follow)
        mm, deg = _errors(result.T_base_cam, truth)
        assert result.views >= 16, result.skipped
        assert mm <= 2.0 and deg <= 0.2, (mm, deg)
        # The residual reports the true error (the corners' displacement at the board) within 1 mm.
        x = np.c_[spec.corners(), np.ones(len(spec.corners()))].T
        at_board = np.linalg.inv(truth) @ scene.robot.ee_pose() @ mount @ x
        shift = np.linalg.norm((result.T_base_cam - truth) @ at_board, axis=0)
        assert abs(result.residual_mm - float(np.sqrt(np.mean(shift ** 2))) * 1000.0) <= 1.0
    finally:
        scene.close()

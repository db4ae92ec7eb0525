"""The camera and arm faults of the simulator: each injects what it says, seeded."""
from __future__ import annotations

import numpy as np
import pytest

from bt_arbrain.eval.campaign import trial_spec
from bt_arbrain.eval.faults import FaultSchedule
from bt_arbrain.eval.faults.camera import CALIBRATION_ANGLE, CALIBRATION_OFFSET, DROP_RATE, FRAME_AGE
from bt_arbrain.eval.store import TrialKey
from bt_arbrain.sim import HOME_Q
from bt_arbrain.sim.lighting import DEFAULT_LIGHTING, kelvin_rgb, random_lighting


def schedule(scene, fault: str, seed: int = 3) -> FaultSchedule:
    return FaultSchedule(trial_spec(TrialKey(scene.name, "full", "rules", fault, seed)), scene)


def test_miscalibration_reports_a_pose_off_within_its_bounds_and_seeded(scene_factory):
    poses = []
    for _ in range(2):
        s = scene_factory("pick-place", 3)
        fs = schedule(s, "camera-miscalibration")
        frame = s.camera.capture()
        E = np.linalg.inv(s.camera.T_base_cam) @ frame.T_base_cam
        assert np.abs(E[:3, 3]).max() <= CALIBRATION_OFFSET + 1e-12 and np.abs(E[:3, 3]).max() > 0
        angle = np.arccos(np.clip((np.trace(E[:3, :3]) - 1) / 2, -1, 1))
        assert 0 < angle <= np.sqrt(3) * CALIBRATION_ANGLE
        assert fs.injected[0]["fault"] == "camera-miscalibration" and len(fs.injected[0]["offset_mm"]) == 3
        poses.append(frame.T_base_cam)
    np.testing.assert_array_equal(poses[0], poses[1])


def test_lighting_changes_the_image_and_changes_again_mid_run(scene_factory):
    s = scene_factory("pick-place", 3)
    before = s.camera.capture().rgb.astype(int)
    fs = schedule(s, "lighting")
    assert s.camera.lighting != DEFAULT_LIGHTING
    first = s.camera.capture().rgb.astype(int)
    assert np.abs(first - before).mean() > 2.0
    change = fs.fault.change_at
    s.robot.hold(int(change * 240) + 2)
    fs.tick()
    assert fs.fault.done and len(fs.injected) == 2 and fs.injected[1]["t"] >= change
    assert np.abs(s.camera.capture().rgb.astype(int) - first).mean() > 1.0


def test_random_lighting_stays_within_its_ranges():
    rng = np.random.default_rng(0)
    lights = [random_lighting(rng) for _ in range(200)]
    assert all(0.6 <= li.intensity <= 1.4 and li.direction[2] >= 0.5 - 1e-9 for li in lights)
    assert {li.shadow for li in lights} == {True, False}
    warm, cold = kelvin_rgb(3500), kelvin_rgb(8000)
    assert warm[0] == 1.0 and warm[2] < 0.8 and cold[2] == 1.0 and cold[0] < 1.0
    assert kelvin_rgb(6500) == pytest.approx((1.0, 1.0, 1.0))


def test_latency_delivers_old_frames_and_drops_some(scene_factory):
    s = scene_factory("pick-place", 3)
    schedule(s, "latency")
    r = s.robot
    r.hold(120)
    frame = s.camera.capture()
    assert frame.stamp == pytest.approx(s.world.time - FRAME_AGE, abs=1e-9)
    # The arm moves into view: a frame taken right away still shows it where it was.
    empty = s.camera.capture().rgb
    q = HOME_Q.copy()
    q[1] += 0.5
    q[3] += 0.6
    r.reset(q)
    r.hold(2)
    stale = s.camera.capture()
    r.hold(int(FRAME_AGE * 240) + 2)
    fresh = s.camera.capture()
    def change(frame) -> float:
        return float(np.abs(frame.rgb.astype(int) - empty.astype(int)).mean())

    assert change(stale) < change(fresh)
    stamps = []
    for _ in range(400):
        r.hold(1)
        stamps.append(s.camera.capture().stamp)
    repeats = sum(a == b for a, b in zip(stamps, stamps[1:]))
    assert 0.5 * DROP_RATE * 399 < repeats < 2 * DROP_RATE * 399


def test_correlated_actuation_noise_keeps_its_deviation_and_is_smooth(scene_factory):
    s = scene_factory("pick-place", 3)
    schedule(s, "actuation-noise")
    assert s.robot.actuation_noise_tau > 0
    noise = np.array([s.robot._next_noise() for _ in range(24000)])
    assert noise.std(axis=0) == pytest.approx(np.full(7, 0.002), rel=0.2)
    # Step-to-step change far below white noise's (whose steps are ~1.1 sigma).
    assert np.abs(np.diff(noise, axis=0)).mean() < 0.1 * 0.002


def test_combined_injects_all_four(scene_factory):
    s = scene_factory("pick-place", 3)
    fs = schedule(s, "combined")
    kinds = [r["fault"] for r in fs.injected]
    assert kinds == ["actuation-noise", "camera-miscalibration", "lighting", "perception-noise"]
    assert s.camera.depth_sigma > 0 and s.robot.actuation_noise > 0 and s.camera.lighting != DEFAULT_LIGHTING

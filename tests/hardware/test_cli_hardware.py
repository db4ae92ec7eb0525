"""The command line on hardware: a dead address fails fast with one line and exit 2; a
skill runs alone on the FR3 (franky-sim); the camera is calibrated in simulation."""
from __future__ import annotations

import json
import subprocess
import sys
import time

import pytest
from franka_env import FRANKA_MISSING

ARBRAIN = [sys.executable, "-m", "bt_arbrain.cli"]


def _run(*args: str, timeout: float = 120.0) -> subprocess.CompletedProcess:
    return subprocess.run([*ARBRAIN, *args], capture_output=True, text=True, timeout=timeout)


@pytest.mark.skipif(FRANKA_MISSING is not None, reason=str(FRANKA_MISSING))
@pytest.mark.parametrize("address", ["127.0.0.250", "10.255.255.1"])  # refused; silent (or firewalled)
def test_run_on_a_franka_that_does_not_answer_fails_fast_with_one_line_and_exit_2(tmp_path, address):
    from bt_arbrain.hardware.realsense import CameraUnavailable

    calibration = tmp_path / "cam.json"
    calibration.write_text(json.dumps({"T_base_cam": [[1, 0, 0, 0.5], [0, -1, 0, 0], [0, 0, -1, 1.2], [0, 0, 0, 1]]}))
    try:
        import numpy as np

        from bt_arbrain.hardware.realsense import write_recording

        recording = tmp_path / "empty.db3"
        write_recording(recording, [(np.zeros((8, 8, 3), np.uint8), np.ones((8, 8), np.float32))], np.eye(3))
        camera = f"realsense:{recording}"
    except (ImportError, CameraUnavailable):
        camera = "realsense"
    t0 = time.monotonic()
    done = _run("run", "put all blocks in the bowl", "--robot", "franka", "--robot-ip", address,
                "--camera", camera, "--camera-calibration", str(calibration))
    assert done.returncode == 2
    assert done.stdout == "" and len(done.stderr.strip().splitlines()) == 1 and "Traceback" not in done.stderr
    assert time.monotonic() - t0 < 10.0


def test_hardware_flags_are_checked_before_anything_connects():
    done = _run("run", "put all blocks in the bowl", "--robot", "franka")
    assert done.returncode == 2 and "--robot-ip" in done.stderr
    done = _run("run", "x", "--robot", "franka", "--robot-ip", "127.0.0.250", "--fault", "lighting")
    assert done.returncode == 2 and "only in simulation" in done.stderr
    done = _run("run", "x", "--robot", "franka", "--robot-ip", "127.0.0.250", "--scene-opt", "blocks=3")
    assert done.returncode == 2 and "--scene-opt: only in simulation" in done.stderr
    done = _run("calibrate-camera", "--out", "/no/such/folder/cam.json")
    assert done.returncode == 2 and "no folder" in done.stderr
    done = _run("calibrate-camera", "--out", "cam.json", "--board", "5x4:0.03:0.04")
    assert done.returncode == 2 and "marker < square" in done.stderr


@pytest.mark.skipif(FRANKA_MISSING is not None, reason=str(FRANKA_MISSING))
def test_a_skill_runs_alone_on_the_fr3_from_the_command_line(franky_sim):
    done = _run("skill", "run", "lift", "--xi", "z=0.45", "--robot", "franka", "--robot-ip", franky_sim, "--json")
    assert done.returncode == 0, done.stderr
    result = json.loads(done.stdout.strip().splitlines()[-1])
    assert result["status"] == "SUCCESS" and result["verified"]
    assert [c["condition"] for c in result["checks"]] == ["object_lifted"]


def test_calibrate_camera_in_simulation_writes_the_pose_with_its_residual(tmp_path):
    out = tmp_path / "cam.json"
    done = _run("calibrate-camera", "--out", str(out), "--poses", "8", "--json")
    assert done.returncode == 0, done.stderr
    data = json.loads(out.read_text())
    assert len(data["T_base_cam"]) == 4 and data["views"] >= 6
    assert data["residual_mm"] < 2.0 and data["simulator_true_error_mm"] < 3.0

"""A run's Rerun recording, read back with Rerun's own API: the entities are there, on the
robot clock, over the run's time range; a run without --rerun never imports rerun."""
from __future__ import annotations

import subprocess
import sys

import pytest

from bt_arbrain.eval.campaign import trial_spec
from bt_arbrain.eval.store import TrialKey
from bt_arbrain.eval.trial import RunOptions, run_trial

rerun = pytest.importorskip("rerun", reason="the rerun extra (in dev) is not installed")
from rerun.chunk import RrdReader  # noqa: E402

EXPECTED = {"/world/camera", "/world/camera/rgb", "/world/camera/depth", "/world/camera/segments",
            "/world/plan/waypoints", "/plan/selection", "/world/hand", "/world/hand_path",
            "/hand/gripper_width_m", "/hand/contact_force_n", "/joints/q_rad", "/joints/margin_rad",
            "/joints/limits", "/tree/transitions"}


def read_back(path) -> tuple[set[str], dict[str, tuple[float, float, int]]]:
    """Entity paths, and per entity its robot_time range (s) and row count."""
    store = RrdReader(path).store()
    entities = set(store.schema().entity_paths())
    spans: dict[str, tuple[float, float, int]] = {}
    for chunk in store.stream().to_chunks():
        batch = chunk.to_record_batch()
        if "robot_time" not in batch.schema.names:
            continue
        ns = [v for v in batch.column("robot_time").cast("int64").to_pylist() if v is not None]
        if not ns:
            continue
        lo, hi, n = spans.get(chunk.entity_path, (float("inf"), float("-inf"), 0))
        spans[chunk.entity_path] = (min(lo, min(ns) / 1e9), max(hi, max(ns) / 1e9), n + chunk.num_rows)
    return entities, spans


def test_a_recording_holds_what_the_brain_saw_planned_and_did(tmp_path):
    path = tmp_path / "run.rrd"
    record = run_trial(trial_spec(TrialKey("tabletop", "full", "rules", "none", 1)), RunOptions(rerun_path=str(path)))
    assert record["success"]
    entities, spans = read_back(path)
    assert EXPECTED <= entities, EXPECTED - entities
    # Every perceived object and region got a box (the tabletop seed has a block and two bowls).
    assert sum(e.startswith("/world/objects/") for e in entities) >= 3
    assert any(e.startswith("/world/regions/") for e in entities)
    # Continuous streams cover the run on the robot clock; frames come once per observation.
    t0, t1, n = spans["/hand/contact_force_n"]
    assert t1 - t0 >= 0.9 * record["sim_time_s"] and n > 100
    assert 1 <= spans["/world/camera/rgb"][2] < n
    assert spans["/tree/transitions"][2] >= record["actions_executed"]


def test_an_offline_run_imports_no_optional_backend():
    """An offline trial without --rerun imports neither the LLM SDKs nor rerun nor ray nor
    the hardware libraries."""
    code = ("import sys; from bt_arbrain.eval.campaign import trial_spec; from bt_arbrain.eval.store import TrialKey; "
            "from bt_arbrain.eval.trial import run_trial; "
            "r = run_trial(trial_spec(TrialKey('tabletop', 'full', 'rules', 'none', 1))); assert r['success']; "
            "loaded = [m for m in ('anthropic', 'httpx', 'openai', 'rerun', 'ray', 'pylibfranka', 'pyrealsense2', "
            "'franky_sim', 'mujoco') if m in sys.modules]; "
            "assert not loaded, loaded")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr[-2000:]

"""One seeded end-to-end trial per task family with the offline rules planner, judged by
the simulator's referee (not the brain's belief)."""
from __future__ import annotations

import numpy as np
import pytest

from bt_arbrain.eval.campaign import trial_spec
from bt_arbrain.eval.store import TrialKey
from bt_arbrain.eval.trial import TrialSpec, run_trial
from bt_arbrain.sim.tasks.tabletop import TARGET_CATEGORIES

pytestmark = pytest.mark.slow


@pytest.mark.parametrize("scene, seed", [("pick-place", 0), ("pyramid-flat", 0), ("pyramid-irregular", 0),
                                         ("clean-board", 0)])
def test_family_end_to_end(scene: str, seed: int):
    rec = run_trial(TrialSpec(scene, seed=seed))
    assert rec["success"], rec["failure_reason"]
    assert rec["referee"]["success"] and rec["task_progress"] >= (80.0 if scene == "clean-board" else 100.0)
    assert rec["sticky_grasp"] is False
    kinds = {a["kind"] for a in rec["actions"]}
    assert {"move", "descend", "close", "lift"} <= kinds
    if scene != "clean-board":  # the eraser stays in the hand after wiping
        assert "release" in kinds
    if scene == "pyramid-irregular":
        assert "push" in kinds  # a standing brick was tipped flat before it was placed
    if scene == "clean-board":
        assert rec["referee"]["progress"] > 80.0


@pytest.mark.parametrize("category", ["matching_colors", "different_corners", "tower_3_named_top"])
def test_tabletop_command_end_to_end(category: str):
    """A tabletop command from the family's command set (seed s is category s mod 13), judged
    against the goals the set wrote beside the command, never against the brain's reading."""
    seed = TARGET_CATEGORIES.index(category)
    rec = run_trial(trial_spec(TrialKey("tabletop", "full", "rules", "none", seed)))
    assert rec["judged_against"] == "command set" and rec["referee"]["expected"]["goals"]
    assert rec["success"], rec["failure_reason"]
    assert rec["task_progress"] == 100.0 and not rec["referee"]["subgoals"]["outside"]


def test_record_writes_a_video(tmp_path):
    from bt_arbrain.eval.trial import RunOptions, VideoRecorder

    video = tmp_path / "run.mp4"
    rec = run_trial(TrialSpec("clean-board", seed=1), RunOptions(record_path=str(video)))
    assert rec["success"]
    import imageio.v2 as imageio

    reader = imageio.get_reader(str(video))
    first = np.asarray(reader.get_data(0))
    frames = sum(1 for _ in reader)
    assert frames >= int(rec["sim_time_s"] / 0.2) - 2  # 5 frames per simulated second
    # The spectator's perspective view under a caption band: dark, with white text in it.
    assert first.shape == (480 + VideoRecorder.CAPTION_PX, 640, 3)
    band = first[:VideoRecorder.CAPTION_PX].max(axis=2)
    assert np.median(band) < 60 and (band > 200).sum() > 50

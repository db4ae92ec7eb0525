"""One seeded end-to-end trial per task family with the offline rules planner, judged by
the simulator's referee (not the brain's belief)."""
from __future__ import annotations

import pytest

from bt_arbrain.eval.trial import TrialSpec, run_trial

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


def test_record_writes_a_video(tmp_path):
    from bt_arbrain.eval.trial import RunOptions

    video = tmp_path / "run.mp4"
    rec = run_trial(TrialSpec("clean-board", seed=1), RunOptions(record_path=str(video)))
    assert rec["success"]
    import imageio.v2 as imageio

    reader = imageio.get_reader(str(video))
    frames = sum(1 for _ in reader)
    assert frames >= int(rec["sim_time_s"] / 0.2) - 2  # 5 frames per simulated second

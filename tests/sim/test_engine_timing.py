"""The engine-time counters `arbrain bench trial` splits a trial's wall time with."""
from __future__ import annotations

import time

from bt_arbrain.sim import Spectator, make_scene
from bt_arbrain.sim.timing import ENGINE


def test_steps_and_frames_are_counted_and_timed():
    with make_scene("pick-place", 0) as scene:
        ENGINE.reset()
        t0 = time.perf_counter()
        scene.world.step(240)
        scene.camera.capture()
        Spectator(scene.world).capture()
        wall = time.perf_counter() - t0
        assert ENGINE.steps == 240 and ENGINE.renders >= 2
        assert 0.0 < ENGINE.physics_s and 0.0 < ENGINE.render_s
        assert ENGINE.total_s <= wall  # the engine's share of what was timed, never more
        ENGINE.reset()
        assert ENGINE.total_s == 0.0 and ENGINE.steps == 0


def test_bench_scene_options_are_for_the_trial_bench_only(capsys):
    from bt_arbrain.cli import main

    assert main(["bench", "planning", "--scene-opt", "control_substeps=2"]) == 2
    assert "--scene-opt is for bench trial" in capsys.readouterr().err
    assert main(["bench", "trial", "--scene-opt", "control_substeps"]) == 2  # not KEY=VALUE: nothing runs

"""Round objects (perception/rounds.py): the tabletop scene's cylinders and spheres found as
objects of their own, against the simulator's ground truth; blocks never taken for one;
and a command naming one carried out, judged by an expectation written from the scene."""
from __future__ import annotations

import json

import numpy as np
import pytest

from bt_arbrain.bt import Brain, BrainConfig
from bt_arbrain.eval.trial import TrialSpec, run_trial
from bt_arbrain.grounding import make_grounder
from bt_arbrain.perception.rounds import _roundness
from bt_arbrain.sim import make_scene

DISTRACTORS = {"yellow_cylinder": "cylinder", "purple_sphere": "sphere", "cyan_cylinder": "cylinder",
               "orange_sphere": "sphere"}
OPTIONS = {"blocks": "red,green,blue", "bowls": "red", "distractors": "4"}


@pytest.mark.parametrize("seed", [0, 1])
def test_cylinders_and_spheres_are_found_where_they_are(seed):
    with make_scene("tabletop", seed=seed, options=OPTIONS) as scene:
        brain = Brain(scene.robot, scene.camera, "x", BrainConfig(), make_grounder("rules"))
        brain.perceive_scene()
        seen = brain.state.scene.objects
        for obj_id, concept in DISTRACTORS.items():
            assert obj_id in seen and seen[obj_id].concept == concept, sorted(seen)
            truth = scene.world.pose(obj_id)[:3, 3]
            assert np.linalg.norm(seen[obj_id].position[:2] - truth[:2]) < 0.005
            assert seen[obj_id].state == "on_table"
        blocks = {k for k, o in seen.items() if o.concept == "block"}
        assert blocks == {"red_block", "green_block", "blue_block"}  # none taken for a round object


def test_roundness_tells_a_disc_from_a_square():
    t = np.linspace(0, 2 * np.pi, 200)
    disc = np.c_[np.cos(t), np.sin(t)] * 0.02
    g = np.linspace(-0.02, 0.02, 20)
    square = np.array([(x, y) for x in g for y in g])
    assert _roundness(disc) > 0.95
    assert _roundness(square) == pytest.approx(2 / np.pi, abs=0.02)


@pytest.mark.slow
def test_a_command_naming_a_cylinder_is_carried_out():
    """The referee judges against the expectation written here from the scene's ids, not
    against the brain's grounding."""
    expect = {"goals": [{"relation": "in", "object": "yellow_cylinder", "container": "red_bowl"}]}
    record = run_trial(TrialSpec(scene="tabletop", seed=2, command="put the yellow cylinder in the red bowl",
                                 scene_opts=tuple(OPTIONS.items()), expect=json.dumps(expect),
                                 expect_source="expectation"))
    assert record["success"] and record["judged_against"] == "expectation", record["failure_reason"]

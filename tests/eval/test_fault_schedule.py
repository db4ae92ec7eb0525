"""Where a human disturbance puts an object: clear of every footprint and of the pyramid
area, seeded, keeping how the object rests."""
from __future__ import annotations

import numpy as np
import pytest

from bt_arbrain import sim
from bt_arbrain.eval.faults import SPOT_CLEARANCE, free_spot
from bt_arbrain.geometry import footprint, footprint_gap, yaw_of


@pytest.mark.parametrize("family", ["pyramid-flat", "pick-place"])
def test_free_spot_is_clear_of_objects_and_the_target_area(family):
    with sim.make_scene(family, 3) as scene:
        truth = scene.ground_truth()
        obj = sorted(k for k, v in truth.items() if v["concept"] in ("brick", "block"))[0]
        spot = free_spot(scene, obj, np.random.default_rng(7))
        assert spot == free_spot(scene, obj, np.random.default_rng(7))  # seeded
        scene.faults.move_object(obj, spot)
        moved = scene.ground_truth()[obj]
        assert yaw_of(np.asarray(moved["pose"])) == pytest.approx(spot[3], abs=0.02)
        assert moved["state"] == truth[obj]["state"]  # rests as before
        outline = footprint(np.asarray(moved["pose"]), moved["extent"])
        others = [footprint(np.asarray(v["pose"]), v["extent"]) for k, v in truth.items()
                  if k != obj and v["concept"] != "table"]
        area = scene.regions().get("pyramid_area")
        if area is not None:
            others.append(footprint(np.asarray(area["pose"]), [*area["size"], 0.0]))
        assert len(others) >= 2
        assert min(footprint_gap(outline, o) for o in others) >= SPOT_CLEARANCE - 0.003  # settling

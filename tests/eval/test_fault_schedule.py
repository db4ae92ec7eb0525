"""Where a human disturbance puts an object: clear of every footprint and of the pyramid
area, seeded, keeping how the object rests."""
from __future__ import annotations

import numpy as np
import pytest

from bt_arbrain.eval.fault_schedule import SPOT_CLEARANCE, box_footprint, clear_of, fill, free_spot
from bt_arbrain.geometry import rot_z, yaw_of

sim = pytest.importorskip("sim")


def test_footprint_clearance_is_a_signed_gap():
    hull = box_footprint(np.eye(4), np.array([0.08, 0.04, 0.03]))
    assert sorted(np.round(np.ptp(hull, 0), 3)) == [0.04, 0.08]
    point = np.array([[0.04 + 0.03, 0.0]])  # 3 cm beyond the short side
    assert clear_of(point, hull, 0.029) and not clear_of(point, hull, 0.031)
    assert not clear_of(np.zeros((1, 2)), hull, 0.0)  # inside
    assert len(fill(hull)) > 100  # 8 x 4 cm at 5 mm


@pytest.mark.parametrize("family", ["pyramid-flat", "pick-place"])
def test_free_spot_is_clear_of_objects_and_the_target_area(family):
    with sim.make_scene(family, 3) as scene:
        truth = scene.ground_truth()
        obj = sorted(k for k, v in truth.items() if v["concept"] in ("brick", "block"))[0]
        spot = free_spot(scene, obj, np.random.default_rng(7))
        assert spot == free_spot(scene, obj, np.random.default_rng(7))  # seeded
        pose = np.asarray(truth[obj]["pose"]).copy()
        pose[:3, :3] = rot_z(spot[3] - yaw_of(pose)) @ pose[:3, :3]
        pose[:3, 3] = spot[:3]
        points = fill(box_footprint(pose, np.asarray(truth[obj]["extent"])))
        others = [box_footprint(np.asarray(v["pose"]), np.asarray(v["extent"]))
                  for k, v in truth.items() if k != obj and v["concept"] != "table"]
        area = scene.regions().get("pyramid_area")
        if area is not None:
            others.append(box_footprint(np.asarray(area["pose"]), np.array([*area["size"], 0.0])))
        assert others and all(clear_of(points, h, SPOT_CLEARANCE - 1e-6) for h in others)
        assert spot[2] == pytest.approx(float(pose[2, 3]))

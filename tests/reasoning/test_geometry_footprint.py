"""Top-down box outlines and the gap between them (geometry.footprint, footprint_gap)."""
from __future__ import annotations

import math

import numpy as np
import pytest

from bt_arbrain.geometry import footprint, footprint_gap, object_pose

BRICK = (0.08, 0.04, 0.03)


def outline(x: float, y: float, yaw: float = 0.0, extent=BRICK) -> np.ndarray:
    return footprint(object_pose((x, y, extent[2] / 2), yaw), extent)


def test_footprint_of_a_turned_box_is_its_rotated_rectangle():
    hull = outline(0.5, 0.1, math.pi / 2)
    assert len(hull) == 4
    assert np.allclose(hull.min(0), (0.48, 0.06)) and np.allclose(hull.max(0), (0.52, 0.14))


def test_footprint_of_a_standing_brick_is_its_small_face():
    T = np.eye(4)
    T[:3, :3] = np.column_stack([(0, 0, 1), (1, 0, 0), (0, 1, 0)])  # long axis up
    assert np.allclose(np.ptp(footprint(T, BRICK), axis=0), (0.04, 0.03))


@pytest.mark.parametrize("other, gap", [
    (outline(0.10, 0.0), 0.02),  # end to end
    (outline(0.0, 0.05), 0.01),  # side by side
    (outline(0.08, 0.08), 0.04),  # corner to corner
    (outline(0.05, 0.0, math.pi / 4), 0.0),  # overlapping
    (outline(0.0, 0.0), 0.0),  # the same place
])
def test_gap_between_outlines(other, gap):
    assert footprint_gap(outline(0.0, 0.0), other) == pytest.approx(gap, abs=1e-9)
    assert footprint_gap(other, outline(0.0, 0.0)) == pytest.approx(gap, abs=1e-9)

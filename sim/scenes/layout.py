"""Seeded, non-overlapping placement of object footprints on the table (m, rad).

A footprint is an oriented rectangle in the table plane; two footprints are clear of
each other when their rectangles, each grown by half the clearance, do not overlap
(separating-axis test).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

#: Where objects may be put (m): reachable top-down, in the camera's view.
WORKSPACE_X = (0.35, 0.70)
WORKSPACE_Y = (-0.28, 0.28)
#: Minimum gap between any two objects' footprints (m).
CLEARANCE = 0.025


@dataclass(frozen=True)
class Footprint:
    """An oriented rectangle: centre (x, y), yaw, full side lengths (lx, ly)."""

    x: float
    y: float
    yaw: float
    lx: float
    ly: float

    def corners(self, grow: float = 0.0) -> np.ndarray:
        """(4, 2) corners of the rectangle grown by `grow` on every side."""
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        hx, hy = self.lx / 2.0 + grow, self.ly / 2.0 + grow
        local = np.array([[hx, hy], [-hx, hy], [-hx, -hy], [hx, -hy]])
        return local @ np.array([[c, s], [-s, c]]) + (self.x, self.y)

    def inside(self, x_range: tuple[float, float], y_range: tuple[float, float]) -> bool:
        """Whether the whole rectangle lies in the given box."""
        k = self.corners()
        return bool(k[:, 0].min() >= x_range[0] and k[:, 0].max() <= x_range[1]
                    and k[:, 1].min() >= y_range[0] and k[:, 1].max() <= y_range[1])


def clear(a: Footprint, b: Footprint, clearance: float = CLEARANCE) -> bool:
    """True when a and b are at least `clearance` apart (grown rectangles do not overlap)."""
    ka, kb = a.corners(clearance / 2.0), b.corners(clearance / 2.0)
    for f in (a, b):
        for ang in (f.yaw, f.yaw + math.pi / 2.0):
            axis = np.array([math.cos(ang), math.sin(ang)])
            pa, pb = ka @ axis, kb @ axis
            if pa.max() < pb.min() or pb.max() < pa.min():
                return True
    return False


def place(rng: np.random.Generator, size: tuple[float, float], taken: list[Footprint],
          x_range: tuple[float, float] = WORKSPACE_X, y_range: tuple[float, float] = WORKSPACE_Y,
          yaw_range: tuple[float, float] = (-math.pi, math.pi), tries: int = 2000) -> Footprint:
    """Sample a footprint of `size` with its centre and yaw in the ranges, wholly inside the
    workspace and clear of `taken`; it is appended to `taken`. Raises RuntimeError when
    the table is too full."""
    for _ in range(tries):
        f = Footprint(float(rng.uniform(*x_range)), float(rng.uniform(*y_range)), float(rng.uniform(*yaw_range)),
                      size[0], size[1])
        if f.inside(WORKSPACE_X, WORKSPACE_Y) and all(clear(f, t) for t in taken):
            taken.append(f)
            return f
    raise RuntimeError(f"no free place for a {size[0]:.3f} x {size[1]:.3f} m object after {tries} tries")

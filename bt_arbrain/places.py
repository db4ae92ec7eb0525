"""Named places of the workspace, the brain's side (docs/goal-language.md, "Places").

The workspace rectangle W is where the arm reaches top-down and the camera sees: a
property of the robot cell, configured here (measure it on a real cell and edit
`WORKSPACE`). Directions follow the overhead image with the robot at the bottom: top =
away from the robot (+x), left = the robot's left (+y). The simulator's referee keeps its
own copy of the convention (`sim/places.py`); a test checks that the two agree.

Units: metres, base frame (table top z = 0).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .goal_language import DIRECTIONS, LINE_SIDES, LinePlace, NamedPlace, Place, PointPlace, RelativePlace

#: How far inside W's edges the named places lie (m).
INSET = 0.05
#: A relative place's default gap beyond the reference object's edge, and "a bit" (m).
DEFAULT_GAP = 0.08
A_BIT = 0.05
#: "a lot" is this share of W's extent along the direction's axis.
A_LOT_SHARE = 1.0 / 3.0
#: Unit vectors (x, y) of the directions.
DIRECTION_VECTORS = {"left": (0.0, 1.0), "right": (0.0, -1.0), "above": (1.0, 0.0), "below": (-1.0, 0.0)}
assert set(DIRECTION_VECTORS) == set(DIRECTIONS)


@dataclass(frozen=True)
class Workspace:
    """W: x_range (towards / away from the robot) and y_range (its right / left), m."""

    x_range: tuple[float, float] = (0.35, 0.70)
    y_range: tuple[float, float] = (-0.28, 0.28)

    @property
    def top(self) -> float:
        return self.x_range[1] - INSET

    @property
    def bottom(self) -> float:
        return self.x_range[0] + INSET

    @property
    def left(self) -> float:
        return self.y_range[1] - INSET

    @property
    def right(self) -> float:
        return self.y_range[0] + INSET

    def named(self) -> dict[str, tuple[float, float]]:
        """The nine named places: name -> (x, y)."""
        xs = {"top": self.top, "": (self.top + self.bottom) / 2.0, "bottom": self.bottom}
        ys = {"left": self.left, "": (self.left + self.right) / 2.0, "right": self.right}
        out = {}
        for vx, x in xs.items():
            for vy, y in ys.items():
                if vx and vy:
                    name = f"{vx} {vy} corner"
                elif vx or vy:
                    name = f"{vx or vy} side"
                else:
                    name = "middle"
                out[name] = (x, y)
        return out

    def contains(self, xy: tuple[float, float] | np.ndarray, margin: float = 0.0) -> bool:
        """Whether a point lies in W, at least `margin` (m) inside its edges."""
        return (self.x_range[0] + margin <= xy[0] <= self.x_range[1] - margin
                and self.y_range[0] + margin <= xy[1] <= self.y_range[1] - margin)

    def extent(self, direction: str) -> float:
        """W's size (m) along a direction's axis."""
        lo, hi = self.y_range if direction in ("left", "right") else self.x_range
        return hi - lo

    def line_point(self, place: LinePlace) -> tuple[float, float]:
        """Point `index` of `count` evenly spaced along a side, from its bottom / right end."""
        assert place.along in LINE_SIDES
        named = self.named()
        if place.along in ("left side", "right side"):
            side = "left" if place.along == "left side" else "right"
            a, b = named[f"bottom {side} corner"], named[f"top {side} corner"]
        else:
            side = place.along.split()[0]
            a, b = named[f"{side} right corner"], named[f"{side} left corner"]
        t = (place.index + 0.5) / place.count
        return (a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]))

    def gap(self, direction: str, distance: float | str | None) -> float:
        """A relative place's gap (m) beyond its reference's edge."""
        if distance is None:
            return DEFAULT_GAP
        if distance == "a bit":
            return A_BIT
        if distance == "a lot":
            return A_LOT_SHARE * self.extent(direction)
        return float(distance)


#: The workspace of this cell (the simulated one; measure a real cell's).
WORKSPACE = Workspace()


def offset_point(ref_xy: tuple[float, float] | np.ndarray, ref_half_extent: float, direction: str,
                 gap: float) -> tuple[float, float]:
    """The point `gap` (m) beyond a reference's edge in `direction`, from the reference's
    centre (m) and its half extent along the direction (m; a bowl's outer radius)."""
    dx, dy = DIRECTION_VECTORS[direction]
    reach = ref_half_extent + gap
    return (float(ref_xy[0]) + reach * dx, float(ref_xy[1]) + reach * dy)


def relative_point(ref_xy: tuple[float, float] | np.ndarray, ref_half_extent: float, place: RelativePlace,
                   workspace: Workspace = WORKSPACE) -> tuple[float, float]:
    """The point of a relative place (see offset_point)."""
    return offset_point(ref_xy, ref_half_extent, place.direction, workspace.gap(place.direction, place.distance))


def fixed_point(place: Place, workspace: Workspace = WORKSPACE) -> tuple[float, float] | None:
    """The point of a place that needs no scene (named, explicit, line), else None."""
    if isinstance(place, NamedPlace):
        return workspace.named()[place.name]
    if isinstance(place, PointPlace):
        return (place.x, place.y)
    if isinstance(place, LinePlace):
        return workspace.line_point(place)
    return None


def place_label(place: Place) -> str:
    """A short stable name of a place, for goal ids and tree names."""
    if isinstance(place, NamedPlace):
        return place.name
    if isinstance(place, PointPlace):
        return f"({place.x:.3f}, {place.y:.3f})"
    if isinstance(place, RelativePlace):
        gap = "" if place.distance is None else f" {place.distance}" if isinstance(place.distance, str) \
            else f" {place.distance:.3f} m"
        return f"{place.direction} of {place.of}{gap}"
    return f"{place.along} {place.index + 1}/{place.count}"

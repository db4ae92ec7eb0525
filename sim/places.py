"""Named places of the tabletop, the simulator's own reading of docs/goal-language.md.

Frame: the robot base frame, table top z = 0; units: metres. Directions are those of the
overhead camera image with the robot at the bottom: top = away from the robot (+x),
bottom = towards it (-x), left = the robot's left (+y), right = its right (-y).

- W, the workspace rectangle: where objects are reachable top-down and in the camera's
  view; the same numbers as `scenes/layout.py`'s WORKSPACE_X/Y (a test holds them equal).
- The nine named places lie INSET = 5 cm inside W's edges: the corners, the middles of
  the sides and the middle of W (the "place rectangle" x 0.40-0.65, y -0.23-0.23).
- A relative place `{"of", "direction", "distance"}` lies `distance` beyond the object's
  edge along the direction's axis: centre + sign (half extent along the axis + distance),
  the half extent read from ground truth where the goal is judged (a bowl's outer radius,
  an upright block's half side).
- A line place `{"along", "index", "count"}` is point k of n evenly spaced along a side of
  the place rectangle, counted from the side's bottom end (left and right sides) or right
  end (top and bottom sides), each at the centre of its n-th of the side.

The brain has its own implementation (`bt_arbrain/grounding/`); this one is written from
the document alone, so the two can be checked against each other. It never looks at
what the brain believes.
"""
from __future__ import annotations

from typing import Callable

import numpy as np

from bt_arbrain.goal_language import PLACE_NAMES, LinePlace, NamedPlace, Place, PointPlace, RelativePlace

#: W (m, base frame), as docs/goal-language.md states it. Written here rather than read
#: from scenes/layout.py, whose package imports the scene builders and so the referees,
#: which import this module (tests/sim/test_places.py checks the two agree).
WORKSPACE_X = (0.35, 0.70)
WORKSPACE_Y = (-0.28, 0.28)
#: How far the named places lie inside W's edges (m).
INSET = 0.05
#: The place rectangle: x from the bottom row to the top row, y from the right column to
#: the left one (m; rounded to the micrometre so 0.70 - 0.05 reads 0.65 in reports).
PLACE_X = (round(WORKSPACE_X[0] + INSET, 6), round(WORKSPACE_X[1] - INSET, 6))
PLACE_Y = (round(WORKSPACE_Y[0] + INSET, 6), round(WORKSPACE_Y[1] - INSET, 6))
_ROWS = {"top": PLACE_X[1], "middle": round((PLACE_X[0] + PLACE_X[1]) / 2.0, 6), "bottom": PLACE_X[0]}
_COLUMNS = {"left": PLACE_Y[1], "middle": round((PLACE_Y[0] + PLACE_Y[1]) / 2.0, 6), "right": PLACE_Y[0]}
#: Place name -> (row, column) in _ROWS / _COLUMNS: "top left corner" is the top row's left
#: end, "left side" the middle row's left end, "top side" the top row's middle.
_GRID = {
    "top left corner": ("top", "left"), "top side": ("top", "middle"), "top right corner": ("top", "right"),
    "left side": ("middle", "left"), "middle": ("middle", "middle"), "right side": ("middle", "right"),
    "bottom left corner": ("bottom", "left"), "bottom side": ("bottom", "middle"),
    "bottom right corner": ("bottom", "right"),
}
assert set(_GRID) == set(PLACE_NAMES)
#: (x, y) of every named place (m, base frame).
NAMED_POINTS: dict[str, tuple[float, float]] = {name: (_ROWS[r], _COLUMNS[c]) for name, (r, c) in _GRID.items()}
CORNERS = ("top left corner", "top right corner", "bottom left corner", "bottom right corner")

#: Relative places: direction -> (base axis index, sign along it).
DIRECTION_AXES = {"left": (1, 1.0), "right": (1, -1.0), "above": (0, 1.0), "below": (0, -1.0)}
#: "a bit" (m) and the gap used when no distance is given (m).
A_BIT = 0.05
DEFAULT_DISTANCE = 0.08
#: "a lot" is this share of W's extent along the direction's axis.
A_LOT_SHARE = 1.0 / 3.0

#: Half extent (m) of an object along a base axis (0: x, 1: y) and its centre (x, y), for
#: relative places; `truth.half_extent` and the object's pose supply them from physics.
ObjectGeometry = Callable[[str], tuple[np.ndarray, Callable[[int], float]]]


def named_point(name: str) -> np.ndarray:
    """(x, y) of a named place (m); KeyError lists the names."""
    try:
        return np.array(NAMED_POINTS[name])
    except KeyError:
        raise KeyError(f"unknown place {name!r} (places: {', '.join(PLACE_NAMES)})") from None


def distance_m(distance: float | str | None, axis: int) -> float:
    """A relative place's distance in metres: a number as it is, "a bit" A_BIT, "a lot" a
    third of W's extent along `axis` (0: x 0.117 m, 1: y 0.187 m), None DEFAULT_DISTANCE."""
    if distance is None:
        return DEFAULT_DISTANCE
    if distance == "a bit":
        return A_BIT
    if distance == "a lot":
        lo, hi = (WORKSPACE_X, WORKSPACE_Y)[axis]
        return A_LOT_SHARE * (hi - lo)
    if isinstance(distance, (int, float)):
        return float(distance)
    raise ValueError(f"unknown distance {distance!r} (metres, 'a bit' or 'a lot')")


def relative_point(centre_xy: np.ndarray, half_extent: Callable[[int], float], direction: str,
                   distance: float | str | None = None) -> np.ndarray:
    """(x, y) `distance` beyond an object's edge in `direction`: the object's centre plus
    sign (its half extent along the axis + the distance) along the axis (m)."""
    if direction not in DIRECTION_AXES:
        raise ValueError(f"unknown direction {direction!r} (one of {', '.join(DIRECTION_AXES)})")
    axis, sign = DIRECTION_AXES[direction]
    out = np.array(centre_xy[:2], dtype=float)
    out[axis] += sign * (half_extent(axis) + distance_m(distance, axis))
    return out


def line_point(along: str, index: int, count: int) -> np.ndarray:
    """(x, y) of point `index` of `count` evenly spaced along a side of the place
    rectangle: the centre of the index-th of `count` equal parts, counted from the bottom
    end (left, right side: x = 0.40 + (k + 0.5) 0.25 / n) or from the right end (top,
    bottom side: y = -0.23 + (k + 0.5) 0.46 / n)."""
    if not 0 <= index < count:
        raise ValueError(f"line point {index} of {count} does not exist")
    t = (index + 0.5) / count
    if along in ("left side", "right side"):
        return np.array([PLACE_X[0] + t * (PLACE_X[1] - PLACE_X[0]), named_point(along)[1]])
    if along in ("top side", "bottom side"):
        return np.array([named_point(along)[0], PLACE_Y[0] + t * (PLACE_Y[1] - PLACE_Y[0])])
    raise ValueError(f"a line runs along a side (top/bottom/left/right side), not {along!r}")


def point(place: Place, geometry: ObjectGeometry) -> np.ndarray:
    """(x, y) of any place of the goal language (m, base frame). `geometry(id)` gives a
    reference object's centre and half-extent function (relative places only)."""
    if isinstance(place, NamedPlace):
        return named_point(place.name)
    if isinstance(place, PointPlace):
        return np.array([place.x, place.y])
    if isinstance(place, RelativePlace):
        centre, half = geometry(place.of)
        return relative_point(centre, half, place.direction, place.distance)
    if isinstance(place, LinePlace):
        return line_point(place.along, place.index, place.count)
    raise TypeError(f"not a place: {place!r}")


def workspace_json() -> dict[str, list[float]]:
    """{"x": [lo, hi], "y": [lo, hi]}: W in metres (referee reports)."""
    return {"x": list(WORKSPACE_X), "y": list(WORKSPACE_Y)}


def places_json() -> dict[str, list[float]]:
    """Place name -> [x, y] (m) for the nine named places (referee reports)."""
    return {name: [float(v) for v in xy] for name, xy in NAMED_POINTS.items()}


def describe(place: Place) -> str:
    """A short human label of a place for referee messages."""
    if isinstance(place, NamedPlace):
        return place.name
    if isinstance(place, PointPlace):
        return f"[{place.x:.3f}, {place.y:.3f}]"
    if isinstance(place, RelativePlace):
        gap = "" if place.distance is None else (f"{place.distance:.3f} m " if isinstance(place.distance, float)
                                                 else f"{place.distance} ")
        return f"{gap}{place.direction} of {place.of}"
    if isinstance(place, LinePlace):
        return f"point {place.index + 1} of {place.count} along the {place.along}"
    return repr(place)


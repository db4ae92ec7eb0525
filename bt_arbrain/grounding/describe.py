"""Compact, JSON-ready scene serialisation for LLM prompts (mm-rounded, ids as perception
names them). Large masks are summarised (residual area and inked cells).

What a model needs to write goals in the goal language is all here, under the names the
language uses: object ids with concept and colour ("the bowl of its colour"), every bowl as
a region by its id with centre and inner radius (containers), the nine named places and
the workspace rectangle (places and explicit points), and the perceived relations, e.g.
["on", "red_block", "green_block"] for a stack (what must be uncovered, what is done)."""
from __future__ import annotations

import math
from typing import Any

import numpy as np

from bt_arbrain.geometry import yaw_of
from bt_arbrain.places import WORKSPACE
from bt_arbrain.types import SceneState

from .goals import PYRAMID_REGION, pyramid_slots
from .phrases import color_of


def rounded(values: Any, nd: int = 3) -> list[float]:
    """Values as a flat list of floats rounded to `nd` decimals (mm / mrad at 3)."""
    return [round(float(v), nd) for v in np.asarray(values, dtype=float).ravel()]


def describe_scene(scene: SceneState) -> dict[str, Any]:
    """Objects (id, concept, colour, state, centre m, yaw rad), regions (bowls by id with
    centre and radius, pyramid slots with poses and supports, board residual), the named
    places (name -> [x, y]), the workspace ({"x": [lo, hi], "y": [lo, hi]}, m) and the
    relations ([kind, subject, object], e.g. ["on", "red_block", "green_block"])."""
    objects = [{"id": o.id, "concept": o.concept, **({"color": color_of(o)} if color_of(o) else {}),
                "state": o.state, "position": rounded(o.position), "yaw": round(yaw_of(o.pose), 2)}
               for o in sorted(scene.objects.values(), key=lambda o: o.id)]
    regions: dict[str, Any] = {}
    for name, region in scene.regions.items():
        if "radius" in region:
            regions[name] = {"center": rounded(region["center"]), "radius": round(float(region["radius"]), 3)}
        elif name == PYRAMID_REGION:
            regions[name] = {"slots": [{"slot": s.name, "pose": rounded(s.pose), "supports": list(s.supports)}
                                       for s in pyramid_slots(scene).values()]}
        elif "residual" in region:
            cells = np.argwhere(np.asarray(region["residual"], dtype=bool))
            regions[name] = {"size": rounded(region["size"]),
                             "residual_area": round(float(region.get("residual_area", 0.0)), 4),
                             "inked_cells": int(len(cells))}
        else:
            regions[name] = {k: v for k, v in region.items() if isinstance(v, (int, float, str)) and not
                             (isinstance(v, float) and math.isnan(v))}
    out: dict[str, Any] = {"objects": objects, "regions": regions,
                           "places": {name: rounded(xy) for name, xy in WORKSPACE.named().items()},
                           "workspace": {"x": rounded(WORKSPACE.x_range), "y": rounded(WORKSPACE.y_range)}}
    if scene.relations:
        out["relations"] = [[r.kind, r.subject, r.object] for r in scene.relations]
    return out

"""A person undoing what the robot did, between two commands of a soak: whatever is in the
hand is taken, every object the robot can pick up is set down on a free table spot, and a
board is written on again. The next command then starts from a scattered table, as after
a reset, but on the same world (the arm, its posture and every estimator carry on).

This is the simulator's side, like every fault: the brain is not told, it perceives the
table afresh at the next command.
"""
from __future__ import annotations

from typing import Any

import numpy as np

from bt_arbrain.catalog import NOT_GRASPABLE

from .spots import free_spot

#: The name the soak's records give these moves ("faults_injected" style records).
NAME = "person-undoes"
#: Strokes written on a board when the scene does not say how many it starts with.
DEFAULT_STROKES = 3


def undo_result(scene: Any, rng: np.random.Generator) -> list[dict[str, Any]]:
    """Scatter the scene's graspable objects over free table spots (each clear of the ones
    set down before it; the highest first, so nothing falls off a stack being taken apart)
    and re-ink a board; the records of the moves.
    An object no free spot is found for stays where it is (and is recorded as kept)."""
    records: list[dict[str, Any]] = []
    t = round(float(scene.robot.time()), 3)
    if scene.robot.held_body() is not None:
        scene.faults.slip()  # the person takes it from the fingers
        records.append({"fault": NAME, "t": t, "took_from_hand": True})
    movable = sorted((k for k, o in scene.world.objects.items() if o.concept not in NOT_GRASPABLE),
                     key=lambda k: (-round(float(scene.world.pose(k)[2, 3]), 3), k))
    for obj in movable:
        xyzyaw = free_spot(scene, obj, rng, on_table=True)
        if xyzyaw is None:
            records.append({"fault": NAME, "t": t, "object": obj, "kept": True})
            continue
        scene.faults.move_object(obj, xyzyaw)
        records.append({"fault": NAME, "t": t, "object": obj, "to": [round(v, 4) for v in xyzyaw]})
    ink = getattr(scene.referee, "ink", None)
    if ink is not None:
        ink.draw_strokes(rng, int(scene.options.get("strokes", DEFAULT_STROKES)))
        records.append({"fault": NAME, "t": t, "board": "rewritten", "inked_cells": int(ink.initial.sum())})
    return records

"""Object-state inference z from geometry: box orientation hypotheses and block states.

A box of sides a >= b >= c (catalog order: x long, y, z) can rest on any of its three
face pairs; each orientation shows a known top face and stands a known thickness above
its support. The observed top height and top-face size pick the orientation, and the
support height it implies tells whether it rests on the table or on another object.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

import numpy as np

from .. import catalog
from .bowls import inside

#: Brick orientation name per vertical body axis (catalog axes: x long, y width, z thick).
ORIENTATIONS = {2: "flat", 1: "side", 0: "vertical"}
#: Tolerances (m) that weigh height against face-size evidence (depth is the better cue).
SIGMA_HEIGHT = 0.004
SIGMA_FACE = 0.008
#: A support higher than this (m) above the table is an object, not the table.
SUPPORT_MIN = 0.012


@dataclass(frozen=True)
class Orientation:
    """One resting orientation: name, the body axis pointing up, the top-face size (long,
    short, m) and the thickness (m) the box stands above its support."""

    name: str
    up_axis: int
    face: tuple[float, float]
    thickness: float


def orientations(model: catalog.BoxModel) -> list[Orientation]:
    """The distinct resting orientations of a box (one for a cube)."""
    out: list[Orientation] = []
    size = model.size
    for up, name in ORIENTATIONS.items():
        face = tuple(sorted((size[i] for i in range(3) if i != up), reverse=True))
        if not any(o.face == face and o.thickness == size[up] for o in out):
            out.append(Orientation(name, up, face, size[up]))
    return out


def face_for_height(model: catalog.BoxModel, top: float) -> tuple[float, float]:
    """Expected top face (long, short, m) of a box whose top is at `top` (m) above the
    table: the orientation whose thickness explains the height with a stack of flat
    boxes below it (how bricks pile up)."""
    def residual(o: Orientation) -> float:
        below = max(top - o.thickness, 0.0)
        return abs(below - round(below / model.size[2]) * model.size[2]) + abs(min(top - o.thickness, 0.0))
    return min(orientations(model), key=residual).face


@dataclass(frozen=True)
class BoxState:
    """The chosen orientation and the height (m above the table) of what it rests on."""

    orientation: Orientation
    support: float
    cost: float


def classify_box(model: catalog.BoxModel, top: float, face: np.ndarray, supports: list[float]) -> BoxState:
    """Pick the orientation and support that best explain an observed top height (m) and
    top-face size (long, short, m); `supports` are candidate support heights (m), the
    table (0) included."""
    best: BoxState | None = None
    for o in orientations(model):
        base = top - o.thickness
        support = min(supports, key=lambda s: abs(s - base))
        cost = ((base - support) / SIGMA_HEIGHT) ** 2 + float(np.sum(((face - o.face) / SIGMA_FACE) ** 2))
        if best is None or cost < best.cost:
            best = BoxState(o, support, cost)
    assert best is not None
    return best


def brick_state(state: BoxState) -> str:
    """Brick state z: flat / side / vertical, or stacked when a flat brick rests on an object."""
    if state.support > SUPPORT_MIN and state.orientation.name == "flat":
        return "stacked"
    return state.orientation.name


def box_rotation(orientation: Orientation, yaw: float) -> np.ndarray:
    """3x3 rotation of a box resting in `orientation` whose top face's long side points at
    `yaw` (rad): the up body axis maps to base z, the face's long body axis to yaw."""
    up = orientation.up_axis
    long_axis = min(i for i in range(3) if i != up)  # catalog sizes are sorted, x longest
    R = np.zeros((3, 3))
    R[:, up] = (0.0, 0.0, 1.0)
    R[:, long_axis] = (math.cos(yaw), math.sin(yaw), 0.0)
    third = 3 - up - long_axis
    R[:, third] = np.cross(R[:, (third + 1) % 3], R[:, (third + 2) % 3])
    return R


def block_state(position: np.ndarray, support_height: float | None, bowls: Sequence[dict],
                ee_position: np.ndarray | None, gripper_width: float | None, block_size: float) -> str:
    """Block state z: held (between the closed fingers), in_bowl (resting on the floor of
    a bowl: low support, centre inside its inner radius), stacked (resting on a box:
    support higher than SUPPORT_MIN), on_table (resting on the table or the board), else
    unknown (resting on nothing seen). Positions in m, base frame; support_height in m
    above the table (None: none); bowls: bowl regions."""
    if ee_position is not None and gripper_width is not None and gripper_width < block_size + 0.01:
        if np.linalg.norm(position - ee_position) < block_size:
            return "held"
    if support_height is None:
        return "unknown"
    if support_height > SUPPORT_MIN:
        return "stacked"
    if any(inside(b, position) for b in bowls):
        return "in_bowl"
    return "on_table"

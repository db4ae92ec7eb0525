"""Every object dimension in one place (metres, kilograms).

The simulator builds its scenes from these numbers and the brain uses the same numbers as
its prior object models (a brick's known size lets perception tell flat from side from
vertical). On a real robot, measure your objects and edit this file.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class BoxModel:
    """A rigid box: full side lengths (m) along its own x (long), y, z axes and mass (kg)."""

    size: tuple[float, float, float]
    mass: float

    @property
    def extent(self) -> np.ndarray:
        return np.array(self.size)


#: Pick-and-place block: a 4 cm cube.
BLOCK = BoxModel(size=(0.04, 0.04, 0.04), mass=0.05)
#: Pyramid brick: 8 cm long, 4 cm wide (the grasp axis), 3 cm thick (lying flat).
BRICK = BoxModel(size=(0.08, 0.04, 0.03), mass=0.10)
#: Eraser: grasped across its 4 cm width; its 9 x 4 cm underside wipes the board.
ERASER = BoxModel(size=(0.09, 0.04, 0.03), mass=0.08)


@dataclass(frozen=True)
class BowlModel:
    """An open bowl: inner radius (m), wall height (m), wall and floor thickness (m)."""

    inner_radius: float = 0.085
    wall_height: float = 0.045
    wall_thickness: float = 0.008
    floor_thickness: float = 0.006


BOWL = BowlModel()


@dataclass(frozen=True)
class BoardModel:
    """A whiteboard lying on the table: size (m) and its ink grid (cells along x, y)."""

    size: tuple[float, float, float] = (0.30, 0.20, 0.008)
    grid: tuple[int, int] = (60, 40)  # 5 mm cells

    @property
    def cell(self) -> float:
        """Side of one ink cell (m)."""
        return self.size[0] / self.grid[0]


BOARD = BoardModel()


@dataclass(frozen=True)
class PyramidModel:
    """The 3-2-1 pyramid of bricks, built along the target area's x axis.

    Bricks lie flat with their long axis along the row; `gap` is the spacing between the
    ends of neighbouring bricks in one row (m). Slots are named "L{level}_{index}".
    """

    levels: tuple[int, ...] = (3, 2, 1)
    gap: float = 0.008
    area_size: tuple[float, float] = (0.32, 0.10)  # the marked target area on the table (m)

    def slot_offsets(self) -> dict[str, np.ndarray]:
        """Slot centres relative to the area's centre (m, area frame): x along the row,
        z the brick centre's height above the table."""
        pitch = BRICK.size[0] + self.gap
        offsets: dict[str, np.ndarray] = {}
        for level, count in enumerate(self.levels):
            for i in range(count):
                x = (i - (count - 1) / 2.0) * pitch
                z = BRICK.size[2] * (level + 0.5)
                offsets[f"L{level}_{i}"] = np.array([x, 0.0, z])
        return offsets

    def supports(self) -> dict[str, tuple[str, ...]]:
        """The slots each slot rests on (both must be verified before it is placed)."""
        out: dict[str, tuple[str, ...]] = {}
        for level, count in enumerate(self.levels):
            for i in range(count):
                out[f"L{level}_{i}"] = () if level == 0 else (f"L{level - 1}_{i}", f"L{level - 1}_{i + 1}")
        return out


PYRAMID = PyramidModel()

#: Gripper: maximum opening between the fingers (m), Franka hand.
GRIPPER_MAX_WIDTH = 0.08
#: The parallel-jaw hand's yaw symmetry (rad): turned by half a turn, the fingers swap and
#: it holds a box (every object here) the same way.
GRASP_YAW_PERIOD = math.pi
#: Below this opening (m) the fingers have closed on nothing (fully closed).
GRIPPER_FULLY_CLOSED = 0.004

#: Concepts that are places or surfaces, not things to carry.
NOT_GRASPABLE = ("bowl", "board", "table")

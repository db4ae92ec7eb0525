"""Small pybullet worlds staged object by object for the perception tests: blocks of any
colour, coloured bowls, bricks, towers, with the overhead camera and ground truth in the
format of `Scene.ground_truth()` / `Scene.regions()` (so `bench_perception.score_scene`
checks them). Base frame, metres.
"""
from __future__ import annotations

import math
from typing import Any

import numpy as np

from bt_arbrain.catalog import BLOCK, BOWL, BRICK
from bt_arbrain.geometry import object_pose
from bt_arbrain.perception import perceive
from bt_arbrain.sim import bodies, truth
from bt_arbrain.sim.camera import SimCamera
from bt_arbrain.sim.world import SimObject, SimWorld, quat_from_matrix
from bt_arbrain.types import SceneState

#: Brick rotations per resting state (brick y up: side; brick x up: vertical), and the
#: height of its centre (m).
_BRICK_R = {"flat": np.eye(3), "side": np.array([[1.0, 0, 0], [0, 0, -1.0], [0, 1.0, 0]]),
            "vertical": np.array([[0, 0, -1.0], [0, 1.0, 0], [1.0, 0, 0]])}
_BRICK_Z = {"flat": BRICK.size[2] / 2, "side": BRICK.size[1] / 2, "vertical": BRICK.size[0] / 2}


class _NoRobot:
    """Ground truth asks the robot what it holds: nothing, there is no arm."""

    def held_body(self) -> None:
        return None


class Staged:
    """A world with a table and the overhead camera; objects are added by the methods.

    Ids follow docs/contracts.md: "red_block", "red_block_2", "red_bowl", the white bowl
    "bowl", bricks "brick_k"."""

    def __init__(self) -> None:
        self.world = SimWorld()
        self.camera = SimCamera(self.world)
        self.previous: SceneState | None = None

    def _id(self, stem: str) -> str:
        if stem not in self.world.objects:
            return stem
        return next(f"{stem}_{n}" for n in range(2, 100) if f"{stem}_{n}" not in self.world.objects)

    def block(self, color: str, xy: tuple[float, float], yaw: float = 0.0, on: str | None = None) -> str:
        """A block on the table at xy, or (`on`) on top of another object at its xy offset by `xy`."""
        z = BLOCK.size[2] / 2
        if on is not None:
            T = self.world.pose(on)
            top = T[2, 3] + 0.5 * float(np.abs(T[2, :3]) @ self.world.objects[on].extent)
            if self.world.objects[on].concept == "bowl":
                top = BOWL.floor_thickness
            xy = (T[0, 3] + xy[0], T[1, 3] + xy[1])
            z = top + BLOCK.size[2] / 2
        obj_id = self._id(f"{color}_block")
        uid = bodies.box(self.world.cid, BLOCK.size, BLOCK.mass, bodies.COLORS[color], (xy[0], xy[1], z + 0.0005),
                         bodies.yaw_quat(yaw))
        self.world.add(SimObject(obj_id, uid, "block", BLOCK.extent, color))
        return obj_id

    def bowl(self, color: str, xy: tuple[float, float]) -> str:
        """A bowl standing on the table, its centre at xy."""
        obj_id = self._id("bowl" if color == "white" else f"{color}_bowl")
        uid = bodies.bowl(self.world.cid, BOWL, 0.4, bodies.COLORS[color], (xy[0], xy[1], BOWL.wall_height / 2))
        outer = 2 * (BOWL.inner_radius + BOWL.wall_thickness)
        self.world.add(SimObject(obj_id, uid, "bowl", np.array([outer, outer, BOWL.wall_height]), color))
        return obj_id

    def brick(self, xy: tuple[float, float], yaw: float = 0.0, state: str = "flat") -> str:
        """A tan brick resting on the table in `state` (flat, side, vertical)."""
        obj_id = f"brick_{sum(o.concept == 'brick' for o in self.world.objects.values())}"
        T = object_pose((xy[0], xy[1], _BRICK_Z[state] + 0.0005), yaw)
        T[:3, :3] = T[:3, :3] @ _BRICK_R[state]
        uid = bodies.box(self.world.cid, BRICK.size, BRICK.mass, bodies.COLORS["tan"], T[:3, 3],
                         quat_from_matrix(T[:3, :3]))
        self.world.add(SimObject(obj_id, uid, "brick", BRICK.extent, "tan"))
        return obj_id

    def move(self, obj_id: str, xy: tuple[float, float], yaw: float = 0.0) -> None:
        """Put an object back on the table elsewhere."""
        self.world.set_pose(obj_id, object_pose((xy[0], xy[1], BLOCK.size[2] / 2 + 0.0005), yaw))

    def settle(self, seconds: float = 0.3) -> None:
        self.world.settle(seconds)

    def ground_truth(self) -> dict[str, dict[str, Any]]:
        return truth.describe(self.world, _NoRobot())

    def regions(self) -> dict[str, dict]:
        return truth.regions(self.world)

    def look(self, history: bool = True, **kwargs: Any) -> SceneState:
        """Settle, capture and perceive (every concept) with the last state perceived with
        history as `previous`; history=False perceives cold (and is not remembered)."""
        self.settle()
        state = perceive(self.camera.capture(), previous=self.previous if history else None, **kwargs)
        if history:
            self.previous = state
        return state

    def close(self) -> None:
        self.world.close()

    def __enter__(self) -> "Staged":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def spread(n: int, x: tuple[float, float] = (0.38, 0.67), y: tuple[float, float] = (-0.25, 0.25),
           cols: int = 4) -> list[tuple[float, float]]:
    """n points on a grid across the workspace (rows along x, `cols` along y)."""
    rows = math.ceil(n / cols)
    xs = np.linspace(*x, rows) if rows > 1 else [sum(x) / 2]
    ys = np.linspace(*y, cols)
    return [(float(xs[k // cols]), float(ys[k % cols])) for k in range(n)]

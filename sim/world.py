"""The pybullet world: one physics client, the table, the registry of named objects.

Frames and units: the world frame is the robot base frame (z up, origin on the table
surface below the robot base, the table top is z = 0); metres, radians, seconds.
Physics runs at 240 Hz; `SimWorld.step` is the only place time advances, so step hooks
(ink erasure, scheduled faults) see every step.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Callable

import numpy as np
import pybullet as p
import pybullet_data

from bt_arbrain.geometry import rot_z, yaw_of

from . import bodies
from .timing import ENGINE, clock

#: Physics step (s).
DT = 1.0 / 240.0
#: The table: a static slab whose top face is the plane z = 0 (x from -0.25 to 1.15 m).
TABLE_SIZE = (1.4, 1.4, 0.05)
TABLE_CENTER = (0.45, 0.0, -TABLE_SIZE[2] / 2.0)
TABLE_COLOR = (0.50, 0.50, 0.52, 1.0)
#: Thresholds of "at rest": linear (m/s) and angular (rad/s) speed.
REST_LINEAR = 0.01
REST_ANGULAR = 0.2


@dataclass
class SimObject:
    """A named body: its contract id, concept, full extent along its own axes (m),
    colour name and free attributes; `uid` is the pybullet body id."""

    id: str
    uid: int
    concept: str
    extent: np.ndarray
    color: str
    attrs: dict[str, Any] = field(default_factory=dict)


def matrix_from_pose(pos: Any, quat: Any, cid: int) -> np.ndarray:
    """4x4 transform from a pybullet position and (x, y, z, w) quaternion."""
    T = np.eye(4)
    T[:3, :3] = np.asarray(p.getMatrixFromQuaternion(quat, physicsClientId=cid)).reshape(3, 3)
    T[:3, 3] = pos
    return T


def quat_from_matrix(R: np.ndarray) -> tuple[float, float, float, float]:
    """(x, y, z, w) quaternion of a 3x3 rotation (Shepperd's method, numerically safe)."""
    m = np.asarray(R, dtype=float)
    tr = m[0, 0] + m[1, 1] + m[2, 2]
    if tr > 0.0:
        s = 2.0 * np.sqrt(tr + 1.0)
        w, x, y, z = 0.25 * s, (m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s, (m[1, 0] - m[0, 1]) / s
    elif m[0, 0] > m[1, 1] and m[0, 0] > m[2, 2]:
        s = 2.0 * np.sqrt(1.0 + m[0, 0] - m[1, 1] - m[2, 2])
        w, x, y, z = (m[2, 1] - m[1, 2]) / s, 0.25 * s, (m[0, 1] + m[1, 0]) / s, (m[0, 2] + m[2, 0]) / s
    elif m[1, 1] > m[2, 2]:
        s = 2.0 * np.sqrt(1.0 + m[1, 1] - m[0, 0] - m[2, 2])
        w, x, y, z = (m[0, 2] - m[2, 0]) / s, (m[0, 1] + m[1, 0]) / s, 0.25 * s, (m[1, 2] + m[2, 1]) / s
    else:
        s = 2.0 * np.sqrt(1.0 + m[2, 2] - m[0, 0] - m[1, 1])
        w, x, y, z = (m[1, 0] - m[0, 1]) / s, (m[0, 2] + m[2, 0]) / s, (m[1, 2] + m[2, 1]) / s, 0.25 * s
    return (float(x), float(y), float(z), float(w))


class SimWorld:
    """One pybullet client with the table and the named objects of a scene.

    `cid` is the physics client id (pass it as physicsClientId to raw pybullet calls).
    """

    def __init__(self, gui: bool = False) -> None:
        self.gui = gui
        self.cid: int = p.connect(p.GUI if gui else p.DIRECT)
        p.setAdditionalSearchPath(pybullet_data.getDataPath(), physicsClientId=self.cid)
        p.setGravity(0.0, 0.0, -9.81, physicsClientId=self.cid)
        p.setTimeStep(DT, physicsClientId=self.cid)
        if gui:
            p.configureDebugVisualizer(p.COV_ENABLE_GUI, 0, physicsClientId=self.cid)
            p.resetDebugVisualizerCamera(1.1, 60.0, -40.0, (0.5, 0.0, 0.05), physicsClientId=self.cid)
        self.table_uid = bodies.box(self.cid, TABLE_SIZE, 0.0, TABLE_COLOR, TABLE_CENTER, friction=0.8)
        self.objects: dict[str, SimObject] = {}
        self.robot_uid: int | None = None  # set by SimRobot
        #: Called before every camera render (e.g. to upload a changed board texture).
        self.before_render: list[Callable[[], None]] = []
        self.steps = 0
        #: Every stepSimulation (what-if steps included) advances it and nothing resets it:
        #: what a cache of per-step physics queries (contacts) is keyed on.
        self.generation = 0
        self._hooks: list[tuple[int, Callable[[], None]]] = []

    # -- time -------------------------------------------------------------------------
    @property
    def time(self) -> float:
        """Simulated time since the scene was built (s)."""
        return self.steps * DT

    def reset_clock(self) -> None:
        """Make now t = 0 (done once a scene has settled, before it is handed over)."""
        self.steps = 0

    def add_hook(self, fn: Callable[[], None], every: int = 1) -> None:
        """Call `fn()` after every `every`-th physics step."""
        self._hooks.append((max(1, int(every)), fn))

    def step(self, n: int = 1) -> None:
        """Advance the physics by n steps of DT, running the step hooks."""
        for _ in range(n):
            t0 = clock()
            p.stepSimulation(physicsClientId=self.cid)
            ENGINE.physics_s += clock() - t0
            ENGINE.steps += 1
            self.generation += 1
            self.steps += 1
            for every, fn in self._hooks:
                if self.steps % every == 0:
                    fn()

    def settle(self, seconds: float = 0.5) -> None:
        """Let the world run for `seconds` of simulated time (objects come to rest)."""
        self.step(int(round(seconds / DT)))

    # -- objects ----------------------------------------------------------------------
    def add(self, obj: SimObject) -> SimObject:
        """Register a named object (ids are unique)."""
        if obj.id in self.objects:
            raise ValueError(f"duplicate object id {obj.id!r}")
        self.objects[obj.id] = obj
        return obj

    def uid(self, obj_id: str) -> int:
        """pybullet body id of a named object (KeyError names the unknown id)."""
        try:
            return self.objects[obj_id].uid
        except KeyError:
            raise KeyError(f"no object {obj_id!r} in this scene (have {sorted(self.objects)})") from None

    def pose(self, obj_id: str) -> np.ndarray:
        """4x4 pose of an object's centre in the base frame."""
        pos, quat = p.getBasePositionAndOrientation(self.uid(obj_id), physicsClientId=self.cid)
        return matrix_from_pose(pos, quat, self.cid)

    def set_pose(self, obj_id: str, T: np.ndarray) -> None:
        """Teleport an object to the 4x4 pose T (base frame), at rest."""
        uid = self.uid(obj_id)
        T = np.asarray(T, dtype=float)
        p.resetBasePositionAndOrientation(uid, T[:3, 3].tolist(), quat_from_matrix(T[:3, :3]), physicsClientId=self.cid)
        p.resetBaseVelocity(uid, [0.0, 0.0, 0.0], [0.0, 0.0, 0.0], physicsClientId=self.cid)

    def set_xyzyaw(self, obj_id: str, xyzyaw: Any) -> None:
        """Teleport an object to (x, y, z, yaw) keeping how it rests (its tilt): the new
        orientation is the current one turned about base z so that its yaw becomes `yaw`."""
        x, y, z, yaw = (float(v) for v in xyzyaw)
        T = self.pose(obj_id)
        T[:3, :3] = rot_z(yaw - yaw_of(T)) @ T[:3, :3]
        T[:3, 3] = (x, y, z)
        self.set_pose(obj_id, T)

    def velocity(self, obj_id: str) -> tuple[np.ndarray, np.ndarray]:
        """(linear m/s, angular rad/s) velocity of an object in the base frame."""
        lin, ang = p.getBaseVelocity(self.uid(obj_id), physicsClientId=self.cid)
        return np.asarray(lin), np.asarray(ang)

    def is_resting(self, obj_id: str) -> bool:
        """True when the object moves slower than REST_LINEAR and REST_ANGULAR."""
        lin, ang = self.velocity(obj_id)
        return bool(np.linalg.norm(lin) < REST_LINEAR and np.linalg.norm(ang) < REST_ANGULAR)

    def normal_force(self, uid_a: int, uid_b: int) -> float:
        """Sum of contact normal forces between two bodies (N)."""
        return float(sum(c[9] for c in p.getContactPoints(bodyA=uid_a, bodyB=uid_b, physicsClientId=self.cid)))

    # -- what-if ----------------------------------------------------------------------
    def positions_after(self, obj_ids: list[str], seconds: float) -> dict[str, np.ndarray]:
        """Centres the objects would reach after `seconds` more of physics, without
        changing the world: the state is saved, stepped (no hooks, no clock) and restored."""
        state = p.saveState(physicsClientId=self.cid)
        try:
            for _ in range(int(round(seconds / DT))):
                t0 = clock()
                p.stepSimulation(physicsClientId=self.cid)
                ENGINE.physics_s += clock() - t0
                ENGINE.steps += 1
                self.generation += 1
            return {i: self.pose(i)[:3, 3].copy() for i in obj_ids}
        finally:
            p.restoreState(stateId=state, physicsClientId=self.cid)
            p.removeState(state, physicsClientId=self.cid)

    def close(self) -> None:
        """Disconnect the physics client (idempotent)."""
        if self.cid >= 0:
            p.disconnect(physicsClientId=self.cid)
            self.cid = -1

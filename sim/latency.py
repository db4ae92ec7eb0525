"""What the world looked like a moment ago: the poses of every body over the last few
physics steps, so a camera can render a frame as old as a real camera pipeline delivers it.

A hook on the world records, after each step, the pose of every named object and the
robot's joint positions (a few dozen floats). `rewound(age)` puts the bodies where they
were `age` seconds ago for the duration of a `with` block (for rendering only) and then
restores the exact physics state, velocities and contacts included.
"""
from __future__ import annotations

import collections
import contextlib
from typing import Iterator

import pybullet as p

from .world import DT, SimWorld


class PoseHistory:
    """The last `seconds` (s) of body poses of `world`, recorded after every physics step."""

    def __init__(self, world: SimWorld, seconds: float) -> None:
        self.world = world
        self.steps = max(1, int(round(seconds / DT)))
        self._history: collections.deque = collections.deque(maxlen=self.steps + 1)
        self._record()
        world.add_hook(self._record)

    def _record(self) -> None:
        cid = self.world.cid
        bodies = [(o.uid, p.getBasePositionAndOrientation(o.uid, physicsClientId=cid))
                  for o in self.world.objects.values()]
        joints: list[tuple[int, int, float]] = []
        if self.world.robot_uid is not None:
            uid = self.world.robot_uid
            n = p.getNumJoints(uid, physicsClientId=cid)
            joints = [(uid, j, s[0]) for j, s in enumerate(p.getJointStates(uid, range(n), physicsClientId=cid))]
        self._history.append((self.world.steps, bodies, joints))

    @contextlib.contextmanager
    def rewound(self, age: float) -> Iterator[float]:
        """Inside the block the bodies stand where they were `age` seconds ago (or as far
        back as recorded); yields the simulated time of that moment (s)."""
        back = min(int(round(age / DT)), len(self._history) - 1)
        steps, bodies, joints = self._history[-1 - back]
        cid = self.world.cid
        state = p.saveState(physicsClientId=cid)
        try:
            for uid, (pos, quat) in bodies:
                p.resetBasePositionAndOrientation(uid, pos, quat, physicsClientId=cid)
            for uid, j, q in joints:
                p.resetJointState(uid, j, q, physicsClientId=cid)
            yield steps * DT
        finally:
            p.restoreState(stateId=state, physicsClientId=cid)
            p.removeState(state, physicsClientId=cid)

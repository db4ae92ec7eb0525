"""A spectator's camera for videos: a perspective view of the arm and the table that the
brain never sees (its camera is the overhead `SimCamera`).

The default looks at the table's middle from the front left, a little above the arm's
shoulder, so the arm, what it holds and what it builds are all in view.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pybullet as p

from .timing import ENGINE, clock
from .world import SimWorld


@dataclass(frozen=True)
class SpectatorView:
    """Where the spectator stands: eye and target (m, base frame), vertical field of view
    (deg) and the image size (px)."""

    eye: tuple[float, float, float] = (1.25, 0.75, 0.75)
    target: tuple[float, float, float] = (0.45, 0.0, 0.08)
    fov_deg: float = 50.0
    width: int = 640
    height: int = 480


class Spectator:
    """Renders RGB frames of `view` from one world (tiny renderer, the world's render hooks
    run first so that a board's ink is up to date)."""

    NEAR, FAR = 0.05, 5.0

    def __init__(self, world: SimWorld, view: SpectatorView = SpectatorView()) -> None:
        self.world, self.view = world, view
        self._view = p.computeViewMatrix(view.eye, view.target, (0.0, 0.0, 1.0), physicsClientId=world.cid)
        self._proj = p.computeProjectionMatrixFOV(view.fov_deg, view.width / view.height, self.NEAR, self.FAR,
                                                  physicsClientId=world.cid)

    def capture(self) -> np.ndarray:
        """One RGB frame, uint8 (height, width, 3)."""
        for fn in self.world.before_render:
            fn()
        t0 = clock()
        _, _, rgba, _, _ = p.getCameraImage(self.view.width, self.view.height, self._view, self._proj,
                                            renderer=p.ER_TINY_RENDERER, flags=p.ER_NO_SEGMENTATION_MASK,
                                            physicsClientId=self.world.cid)
        ENGINE.render_s += clock() - t0
        ENGINE.renders += 1
        return np.asarray(rgba, dtype=np.uint8).reshape(self.view.height, self.view.width, 4)[:, :, :3].copy()

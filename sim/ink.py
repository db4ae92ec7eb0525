"""Marker ink on the whiteboard: a boolean grid the camera sees and the eraser wipes.

The grid has catalog.BOARD.grid cells (i along the board's x, j along its y); cell (i, j)
has its centre at board-frame ((i + 0.5) c - lx/2, (j + 0.5) c - ly/2, 0) on the top
surface (c = cell side). The board's top is a textured quad; the texture is rebuilt from
the grid only when a frame is rendered after a change (the tiny renderer ignores
`changeTexture` on a loaded texture, so a fresh texture is loaded instead: ~1.5 ms).
Erasure is checked every ERASE_EVERY physics steps: while the eraser presses on the board
with a normal force above the threshold, the cells under its lowest face are wiped.
"""
from __future__ import annotations

import os
import tempfile

import cv2
import numpy as np
import pybullet as p

from bt_arbrain.catalog import BOARD, ERASER, BoardModel, BoxModel

from .world import SimWorld, matrix_from_pose

#: Minimum eraser-on-board normal force that wipes (N).
ERASE_FORCE = 2.0
#: Check erasure every this many physics steps (60 Hz at 240 Hz physics).
ERASE_EVERY = 4
TEXELS_PER_CELL = 2
BOARD_RGB = (245, 245, 245)
INK_RGB = (30, 40, 150)  # blue-black marker


class InkBoard:
    """The ink grid of one board: `cells` (bool, grid_x x grid_y) is the ink left now,
    `initial` the ink at the start (D_0 of the paper's clean-board progress)."""

    def __init__(self, world: SimWorld, board_uid: int, quad_link: int, eraser_uid: int,
                 model: BoardModel = BOARD, eraser: BoxModel = ERASER, threshold: float = ERASE_FORCE) -> None:
        self.world = world
        self.board_uid = board_uid
        self.quad_link = quad_link
        self.eraser_uid = eraser_uid
        self.model = model
        self._eraser_half = np.asarray(eraser.size) / 2.0
        self.threshold = threshold
        gx, gy = model.grid
        self.cells = np.zeros((gx, gy), dtype=bool)
        self.initial = self.cells.copy()
        c = model.cell
        i, j = np.meshgrid(np.arange(gx), np.arange(gy), indexing="ij")
        # Cell centres in the board-top frame, flattened (N, 3) homogeneous.
        self._centres = np.stack([(i + 0.5) * c - model.size[0] / 2, (j + 0.5) * c - model.size[1] / 2,
                                  np.zeros_like(i, float), np.ones_like(i, float)], axis=-1).reshape(-1, 4)
        self._dirty = True
        world.add_hook(self._check_erase, every=ERASE_EVERY)
        world.before_render.append(self.refresh_texture)

    # -- the grid ---------------------------------------------------------------------
    def set(self, mask: np.ndarray, initial: bool = True) -> None:
        """Replace the ink by a bool mask (grid_x, grid_y); initial=True also makes it D_0."""
        mask = np.asarray(mask, dtype=bool)
        if mask.shape != self.cells.shape:
            raise ValueError(f"ink mask must have shape {self.cells.shape}, got {mask.shape}")
        self.cells = mask.copy()
        if initial:
            self.initial = mask.copy()
        self._dirty = True

    def draw_strokes(self, rng: np.random.Generator, n: int) -> None:
        """Draw n seeded marker strokes (quadratic curves 1.5-2.5 cells thick) as the initial ink."""
        gx, gy = self.cells.shape
        i, j = np.meshgrid(np.arange(gx) + 0.5, np.arange(gy) + 0.5, indexing="ij")
        ink = np.zeros_like(self.cells)
        lo, hi = np.array([3.0, 3.0]), np.array([gx - 3.0, gy - 3.0])  # keep strokes off the rim
        for _ in range(n):
            a, b, m = (lo + rng.random(2) * (hi - lo) for _ in range(3))
            radius = rng.uniform(1.5, 2.5)
            for t in np.linspace(0.0, 1.0, 80):
                q = (1 - t) ** 2 * a + 2 * (1 - t) * t * m + t ** 2 * b
                ink |= (i - q[0]) ** 2 + (j - q[1]) ** 2 <= radius ** 2
        self.set(ink, initial=True)

    @property
    def residual_area(self) -> float:
        """Fraction of the board's cells still inked."""
        return float(self.cells.mean())

    def top_pose(self) -> np.ndarray:
        """4x4 pose of the centre of the board's top surface (x along the long side)."""
        pos, quat = p.getBasePositionAndOrientation(self.board_uid, physicsClientId=self.world.cid)
        T = matrix_from_pose(pos, quat, self.world.cid)
        T[:3, 3] += T[:3, 2] * self.model.size[2] / 2.0
        return T

    # -- wiping -----------------------------------------------------------------------
    def pressing_force(self) -> float:
        """Normal force of the eraser on the board now (N)."""
        return self.world.normal_force(self.eraser_uid, self.board_uid)

    def _check_erase(self) -> None:
        if self.cells.any() and self.pressing_force() > self.threshold:
            self.wipe_under_eraser()

    def wipe_under_eraser(self) -> int:
        """Wipe the cells whose centres lie under the eraser's lowest face; returns how many."""
        pos, quat = p.getBasePositionAndOrientation(self.eraser_uid, physicsClientId=self.world.cid)
        R = matrix_from_pose(pos, quat, self.world.cid)[:3, :3]
        down = int(np.argmax(np.abs(R[2, :])))  # the eraser axis closest to vertical
        a, b = [k for k in range(3) if k != down]
        half = self._eraser_half
        rel = (self.top_pose() @ self._centres.T).T[:, :3] - np.asarray(pos)
        # Compare in the horizontal plane: the face's two axes projected on the board.
        inside = (np.abs(rel @ R[:, a]) <= half[a]) & (np.abs(rel @ R[:, b]) <= half[b])
        hit = inside.reshape(self.cells.shape) & self.cells
        n = int(hit.sum())
        if n:
            self.cells &= ~hit
            self._dirty = True
        return n

    # -- rendering --------------------------------------------------------------------
    def texture(self) -> np.ndarray:
        """The board-top image (H, W, 3 uint8): columns run along board +x and rows along
        board -y (pybullet maps texture row 0 to v = 1)."""
        img = np.where(self.cells.T[::-1, :, None], np.uint8(INK_RGB), np.uint8(BOARD_RGB)).astype(np.uint8)
        return np.repeat(np.repeat(img, TEXELS_PER_CELL, axis=0), TEXELS_PER_CELL, axis=1)

    def refresh_texture(self) -> None:
        """Upload the grid to the board's texture if it changed since the last upload."""
        if not self._dirty:
            return
        fd, path = tempfile.mkstemp(suffix=".png")
        os.close(fd)
        try:
            cv2.imwrite(path, self.texture()[:, :, ::-1])
            tex = p.loadTexture(path, physicsClientId=self.world.cid)
        finally:
            os.remove(path)
        p.changeVisualShape(self.board_uid, self.quad_link, textureUniqueId=tex, rgbaColor=[1, 1, 1, 1],
                            physicsClientId=self.world.cid)
        self._dirty = False

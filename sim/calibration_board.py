"""A printed ChArUco sheet fixed to the simulated hand, for eye-to-hand calibration.

The sheet is a textured quad with no mass and no collision shape, placed at the hand's
true grasp frame times `T_ee_board` whenever the arm has moved (`follow()`), as a board
screwed to the hand would be. Its texture is the board's own image (OpenCV draws it), so
the camera sees what a detector expects: squares, markers and a white margin.
"""
from __future__ import annotations

import tempfile
from pathlib import Path

import cv2
import numpy as np
import pybullet as p

from bt_arbrain.hardware.hand_eye import CharucoSpec

from .robot import SimRobot
from .world import SimWorld, quat_from_matrix

#: Texture resolution (pixels per metre of sheet): finer than the camera's 1-1.5 mm pixels.
TEXTURE_PX_PER_M = 3000.0


def default_board_mount(spec: CharucoSpec) -> np.ndarray:
    """T_ee_board of a sheet lying flat above the hand, facing up when the hand points
    down, its middle 0.17 m ahead of the wrist (the hand's x, away from the arm) so the
    arm hides none of it (m)."""
    T = np.eye(4)
    T[:3, 3] = np.array([0.17, 0.0, -0.11]) - spec.center()
    return T


class BoardOnHand:
    """The sheet in `world`, carried by `robot`'s grasp frame at T_ee_board (4x4)."""

    def __init__(self, world: SimWorld, robot: SimRobot, spec: CharucoSpec, T_ee_board: np.ndarray) -> None:
        self.world, self.robot, self.spec = world, robot, spec
        self.T_ee_board = np.asarray(T_ee_board, float)
        cid = world.cid
        image = cv2.cvtColor(spec.image(TEXTURE_PX_PER_M), cv2.COLOR_GRAY2RGB)
        with tempfile.TemporaryDirectory() as tmp:
            path = Path(tmp) / "charuco.png"
            cv2.imwrite(str(path), image[:, :, ::-1])
            texture = p.loadTexture(str(path), physicsClientId=cid)
        w, h = spec.size
        m = spec.margin
        # The sheet in the board frame (OpenCV's: x along the image's columns, y down its
        # rows, the squares from the origin), texture v running down the image.
        xs, ys = (-m, w - m), (-m, h - m)
        vertices = [[xs[0], ys[0], 0.0], [xs[1], ys[0], 0.0], [xs[1], ys[1], 0.0], [xs[0], ys[1], 0.0]]
        uvs = [[0.0, 1.0], [1.0, 1.0], [1.0, 0.0], [0.0, 0.0]]
        # Both windings, so the sheet shows whichever side the camera is on.
        indices = [0, 1, 2, 0, 2, 3, 0, 2, 1, 0, 3, 2]
        visual = p.createVisualShape(p.GEOM_MESH, vertices=vertices, indices=indices, uvs=uvs,
                                     normals=[[0, 0, -1]] * 4, physicsClientId=cid)
        self.uid = p.createMultiBody(baseMass=0.0, baseVisualShapeIndex=visual, baseCollisionShapeIndex=-1,
                                     physicsClientId=cid)
        p.changeVisualShape(self.uid, -1, textureUniqueId=texture, rgbaColor=[1, 1, 1, 1], physicsClientId=cid)
        self.follow()

    def pose(self) -> np.ndarray:
        """The sheet's true pose T_base_board (4x4) now."""
        return self.robot.ee_pose() @ self.T_ee_board

    def follow(self) -> None:
        """Put the sheet where the hand carries it now."""
        T = self.pose()
        p.resetBasePositionAndOrientation(self.uid, T[:3, 3].tolist(), quat_from_matrix(T[:3, :3]),
                                          physicsClientId=self.world.cid)

    def remove(self) -> None:
        p.removeBody(self.uid, physicsClientId=self.world.cid)


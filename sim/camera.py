"""SimCamera: a fixed overhead RGB-D camera behind the `bt_arbrain.robot.Camera` protocol.

It looks straight down from CAMERA_POSITION. The optical frame has x right, y down, z
forward: image right = base -y, image down = base -x (the top of the image is the far side
of the table), so the robot's left (+y) is on the image's left. At the default 640x480 one
pixel is 1.5 mm on the table; the image covers x in [0.24, 0.96] m and y in [-0.48, 0.48]
m at z = 0, and the arm in its home/observe pose (grasp frame at x = 0.307, z = 0.485) is
outside the view.
"""
from __future__ import annotations

import math
from typing import Any

import numpy as np
import pybullet as p

from bt_arbrain.types import RGBD

from .latency import PoseHistory
from .lighting import DEFAULT_LIGHTING, Lighting
from .timing import ENGINE, clock
from .world import DT, SimWorld

#: Camera centre in the base frame (m).
CAMERA_POSITION = (0.60, 0.0, 1.20)
#: Ground sampling distance on the table at the default resolution (m/px).
TABLE_M_PER_PX = 0.0015
DEFAULT_WIDTH, DEFAULT_HEIGHT = 640, 480
NEAR, FAR = 0.3, 2.0  # clipping planes (m)
RENDERERS = {"tiny": p.ER_TINY_RENDERER, "opengl": p.ER_BULLET_HARDWARE_OPENGL}


def overhead_pose(position: tuple[float, float, float] = CAMERA_POSITION) -> np.ndarray:
    """T_base_cam of the downward optical frame (x = base -y, y = base -x, z = base -z)."""
    T = np.eye(4)
    T[:3, :3] = np.array([[0.0, -1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.0, -1.0]])
    T[:3, 3] = position
    return T


class SimCamera:
    """Renders registered colour + metric depth frames (m along the optical axis).

    Noise (seeded by `rng`, settable at run time): depth_sigma (m) and color_sigma (0-255
    intensity units), both Gaussian per pixel.

    Faults the simulator may set (the brain only sees their effect on the frames):
    `calibration_error` (4x4): frames report T_base_cam @ calibration_error, not the pose
    they were rendered from; `lighting` (sim.lighting.Lighting); `set_latency(age, drop)`:
    each frame shows the world `age` s ago (its stamp says so), and a fraction `drop` of
    captures return the previous frame again.
    """

    def __init__(self, world: SimWorld, width: int = DEFAULT_WIDTH, height: int = DEFAULT_HEIGHT,
                 renderer: str = "tiny", rng: np.random.Generator | None = None,
                 T_base_cam: np.ndarray | None = None) -> None:
        self.world = world
        self.width, self.height = int(width), int(height)
        self.renderer = RENDERERS[renderer]
        self.T_base_cam = overhead_pose() if T_base_cam is None else np.asarray(T_base_cam, dtype=float)
        # Keep the field of view of the default camera whatever the resolution.
        f = (self.T_base_cam[2, 3] / TABLE_M_PER_PX) * self.width / DEFAULT_WIDTH
        # OpenCV convention: integer pixel coordinates are pixel centres, hence (w - 1) / 2.
        self.K = np.array([[f, 0.0, (self.width - 1) / 2.0], [0.0, f, (self.height - 1) / 2.0], [0.0, 0.0, 1.0]])
        # OpenGL cameras look down their -z with y up: flip the optical frame's y and z.
        T_gl = self.T_base_cam @ np.diag([1.0, -1.0, -1.0, 1.0])
        self._view = np.linalg.inv(T_gl).T.reshape(-1).tolist()  # column-major
        fovy = math.degrees(2.0 * math.atan(self.height / 2.0 / f))
        self._proj = p.computeProjectionMatrixFOV(fovy, self.width / self.height, NEAR, FAR,
                                                  physicsClientId=world.cid)
        self.depth_sigma = 0.0
        self.color_sigma = 0.0
        self._rng = rng if rng is not None else np.random.default_rng(0)
        self.calibration_error = np.eye(4)
        self.lighting: Lighting = DEFAULT_LIGHTING
        self.latency = 0.0
        self.drop_rate = 0.0
        self._history: PoseHistory | None = None
        self._last: RGBD | None = None
        self._drop_rng = np.random.default_rng(0)

    @property
    def reported_T_base_cam(self) -> np.ndarray:
        """The calibration the frames carry (the true pose when there is no error)."""
        return self.T_base_cam @ self.calibration_error

    def set_latency(self, age: float, drop_rate: float = 0.0, rng: np.random.Generator | None = None) -> None:
        """Deliver each frame `age` s (>= 0) after the moment it shows, and return the
        previous frame again on a fraction `drop_rate` (0..1) of captures (drawn from `rng`)."""
        if age < 0.0 or not 0.0 <= drop_rate <= 1.0:
            raise ValueError("latency must be >= 0 and the drop rate in [0, 1]")
        self.latency, self.drop_rate = float(age), float(drop_rate)
        if rng is not None:
            self._drop_rng = rng
        if age > 0.0 and (self._history is None or self._history.steps * DT < age - 1e-9):
            self._history = PoseHistory(self.world, age)

    def set_noise(self, depth_sigma: float = 0.0, color_sigma: float = 0.0) -> None:
        """Per-pixel Gaussian noise: depth (m) and colour (0-255 units)."""
        if depth_sigma < 0 or color_sigma < 0:
            raise ValueError("noise sigmas must be >= 0")
        self.depth_sigma, self.color_sigma = float(depth_sigma), float(color_sigma)

    def _render(self, flags: int) -> tuple[Any, ...]:
        for fn in self.world.before_render:
            fn()
        t0 = clock()
        image = p.getCameraImage(self.width, self.height, self._view, self._proj, renderer=self.renderer,
                                 flags=flags, physicsClientId=self.world.cid, **self.lighting.render_args())
        ENGINE.render_s += clock() - t0
        ENGINE.renders += 1
        return image

    def _frame(self, rgba: Any, zbuf: Any, stamp: float | None = None) -> RGBD:
        rgb = np.asarray(rgba, dtype=np.uint8).reshape(self.height, self.width, 4)[:, :, :3]
        d = np.asarray(zbuf, dtype=np.float64).reshape(self.height, self.width)
        # The z-buffer is OpenGL's non-linear depth in [0, 1]; invert the projection.
        depth = (FAR * NEAR / (FAR - (FAR - NEAR) * d)).astype(np.float32)
        if self.depth_sigma > 0.0:
            depth += self._rng.normal(0.0, self.depth_sigma, depth.shape).astype(np.float32)
        if self.color_sigma > 0.0:
            noisy = rgb.astype(np.float32) + self._rng.normal(0.0, self.color_sigma, rgb.shape)
            rgb = np.clip(np.rint(noisy), 0, 255).astype(np.uint8)
        else:
            rgb = rgb.copy()
        return RGBD(rgb=rgb, depth=depth, K=self.K.copy(), T_base_cam=self.reported_T_base_cam,
                    stamp=self.world.time if stamp is None else stamp)

    def capture(self) -> RGBD:
        """One frame; stamp = the simulated time (s) it shows."""
        if self._last is not None and self.drop_rate > 0.0 and self._drop_rng.random() < self.drop_rate:
            return self._last
        if self.latency > 0.0 and self._history is not None:
            with self._history.rewound(self.latency) as then:
                _, _, rgba, zbuf, _ = self._render(p.ER_NO_SEGMENTATION_MASK)
            frame = self._frame(rgba, zbuf, stamp=then)
        else:
            _, _, rgba, zbuf, _ = self._render(p.ER_NO_SEGMENTATION_MASK)
            frame = self._frame(rgba, zbuf)
        self._last = frame
        return frame

    def capture_with_masks(self) -> tuple[RGBD, dict[str, np.ndarray]]:
        """One frame plus the ground-truth mask (bool HxW) of every visible named object,
        and "robot" for the arm (benchmarks and tests only)."""
        _, _, rgba, zbuf, seg = self._render(0)
        uids = np.asarray(seg).reshape(self.height, self.width)  # body id per pixel, -1 background
        masks = {o.id: uids == o.uid for o in self.world.objects.values()}
        if self.world.robot_uid is not None:
            masks["robot"] = uids == self.world.robot_uid
        return self._frame(rgba, zbuf), {k: m for k, m in masks.items() if m.any()}

"""Eye-to-hand calibration: where the fixed camera is in the robot base frame, from a
ChArUco board carried by the hand through N arm poses.

At each pose the board's pose in the camera comes from its corners (OpenCV's ChArUco
detector and a PnP fit), the hand's from the arm's kinematics. OpenCV's
`calibrateHandEye`, given the base in the hand frame (its eye-to-hand form), returns the
camera in the base frame; the board's fixed pose on the hand follows; both are then
refined together on every corner's reprojection. The residual is what a user can check:
each corner's pixel ray cut with the board's plane where the arm says the board is, against
that corner where the arm says it is, RMS in mm (`backprojection_mm`). It measures the
disagreement in the board's plane, on the poses used for the fit.

Poses are planned for spread (positions over a box in front of the camera, the board
tilted up to `tilt` about two axes and turned about its normal), each checked for IK, for
height above the table and for every board corner in view of the camera's rough pose.
Units: m, rad; frames: base (z up), camera optical (x right, y down, z forward).
"""
from __future__ import annotations

import json
import math
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import TYPE_CHECKING, Callable, Sequence

import cv2
import numpy as np

from ..control import CartesianQPController, LinearTrajectory, MotionExecutor, PandaKinematics
from ..geometry import rot_z

if TYPE_CHECKING:
    from ..robot import Camera, Robot

#: OpenCV's hand-eye methods by the names its documentation uses.
METHODS = {"tsai": cv2.CALIB_HAND_EYE_TSAI, "park": cv2.CALIB_HAND_EYE_PARK, "horaud": cv2.CALIB_HAND_EYE_HORAUD,
           "andreff": cv2.CALIB_HAND_EYE_ANDREFF, "daniilidis": cv2.CALIB_HAND_EYE_DANIILIDIS}


@dataclass(frozen=True)
class CharucoSpec:
    """A ChArUco board: squares (columns, rows), square and marker side (m), the ArUco
    dictionary (cv2.aruco's name), and the white margin around it (m) a detector needs."""

    squares: tuple[int, int] = (5, 4)
    square: float = 0.04
    marker: float = 0.03
    dictionary: str = "DICT_4X4_50"
    margin: float = 0.01

    def board(self) -> cv2.aruco.CharucoBoard:
        d = cv2.aruco.getPredefinedDictionary(getattr(cv2.aruco, self.dictionary))
        return cv2.aruco.CharucoBoard(self.squares, self.square, self.marker, d)

    @property
    def size(self) -> tuple[float, float]:
        """The printed sheet (m), margin included."""
        return (self.squares[0] * self.square + 2 * self.margin, self.squares[1] * self.square + 2 * self.margin)

    def image(self, px_per_m: float = 4000.0) -> np.ndarray:
        """The sheet as a grey image (uint8), margin included, for printing or texturing."""
        w, h = (int(round(s * px_per_m)) for s in self.size)
        margin = int(round(self.margin * px_per_m))
        return self.board().generateImage((w, h), marginSize=margin)

    def corners(self) -> np.ndarray:
        """The chessboard corners (N, 3) in the board frame: origin at the board's corner
        (the first square's outer corner), x along columns, y along rows, z out of the
        printed face's back (OpenCV's convention), m."""
        return np.asarray(self.board().getChessboardCorners(), float)

    def center(self) -> np.ndarray:
        """The middle of the squares in the board frame (m)."""
        return np.array([self.squares[0] * self.square / 2.0, self.squares[1] * self.square / 2.0, 0.0])


@dataclass(frozen=True)
class BoardView:
    """One detection: T_cam_board (4x4), the corner ids seen, where they were seen (N, 2
    pixels) and the RMS reprojection error of the PnP fit (pixels)."""

    T_cam_board: np.ndarray
    ids: np.ndarray
    image_points: np.ndarray
    reprojection_px: float


def board_pose(rgb: np.ndarray, K: np.ndarray, spec: CharucoSpec, min_corners: int = 8) -> BoardView | None:
    """The board's pose in the camera from one colour image (undistorted pinhole K), or None
    when fewer than `min_corners` corners are found."""
    gray = cv2.cvtColor(rgb, cv2.COLOR_RGB2GRAY)
    corners, ids, _, _ = cv2.aruco.CharucoDetector(spec.board()).detectBoard(gray)
    if ids is None or len(ids) < min_corners:
        return None
    ids = ids.ravel()
    obj = spec.corners()[ids].astype(np.float64)
    img = corners.reshape(-1, 2).astype(np.float64)
    ok, rvec, tvec = cv2.solvePnP(obj, img, K, None, flags=cv2.SOLVEPNP_IPPE)
    if not ok:
        return None
    rvec, tvec = cv2.solvePnPRefineLM(obj, img, K, None, rvec, tvec)
    proj, _ = cv2.projectPoints(obj, rvec, tvec, K, None)
    err = float(np.sqrt(np.mean(np.sum((proj.reshape(-1, 2) - img) ** 2, axis=1))))
    T = np.eye(4)
    T[:3, :3] = cv2.Rodrigues(rvec)[0]
    T[:3, 3] = tvec.ravel()
    return BoardView(T, ids, img, err)


@dataclass(frozen=True)
class HandEyeResult:
    """T_base_cam and T_ee_board (4x4); residual_mm: RMS distance of every corner placed
    through the camera and through the arm; per_view_mm: that RMS per pose; views: poses
    used; method: OpenCV's method name."""

    T_base_cam: np.ndarray
    T_ee_board: np.ndarray
    residual_mm: float
    per_view_mm: tuple[float, ...]
    views: int
    method: str
    skipped: tuple[str, ...] = field(default=())

    def to_json(self) -> dict:
        return {"T_base_cam": self.T_base_cam.tolist(), "T_ee_board": self.T_ee_board.tolist(),
                "residual_mm": round(self.residual_mm, 4), "per_view_mm": [round(x, 4) for x in self.per_view_mm],
                "views": self.views, "method": self.method, "skipped": list(self.skipped)}


def _mean_pose(poses: Sequence[np.ndarray]) -> np.ndarray:
    """Average of rigid transforms: mean translation, rotation projected back onto SO(3)."""
    R = sum(T[:3, :3] for T in poses)
    u, _, vt = np.linalg.svd(R)
    out = np.eye(4)
    out[:3, :3] = u @ np.diag([1.0, 1.0, np.linalg.det(u @ vt)]) @ vt
    out[:3, 3] = np.mean([T[:3, 3] for T in poses], axis=0)
    return out


def closed_form(T_base_ee: Sequence[np.ndarray], T_cam_board: Sequence[np.ndarray],
                method: str = "park") -> tuple[np.ndarray, np.ndarray]:
    """(T_base_cam, T_ee_board) by OpenCV's hand-eye solver in its eye-to-hand form (the
    base given in the hand frame), from paired hand poses (base frame) and board poses
    (camera frame), at least 3 with rotations about different axes."""
    if method not in METHODS:
        raise ValueError(f"unknown hand-eye method {method!r} (choose from {', '.join(METHODS)})")
    if len(T_base_ee) != len(T_cam_board) or len(T_base_ee) < 3:
        raise ValueError("hand-eye calibration needs at least 3 paired poses")
    T_ee_base = [np.linalg.inv(T) for T in T_base_ee]
    R_cam2base, t_cam2base = cv2.calibrateHandEye(
        [T[:3, :3] for T in T_ee_base], [T[:3, 3] for T in T_ee_base],
        [T[:3, :3] for T in T_cam_board], [T[:3, 3] for T in T_cam_board], method=METHODS[method])
    T_base_cam = np.eye(4)
    T_base_cam[:3, :3], T_base_cam[:3, 3] = R_cam2base, t_cam2base.ravel()
    T_ee_board = _mean_pose([np.linalg.inv(Tb) @ T_base_cam @ Tc for Tb, Tc in zip(T_base_ee, T_cam_board)])
    return T_base_cam, T_ee_board


def solve_eye_to_hand(T_base_ee: Sequence[np.ndarray], views: Sequence[BoardView], K: np.ndarray,
                      corners: np.ndarray, method: str = "park") -> HandEyeResult:
    """The fixed camera's pose: OpenCV's closed form, then refined on every corner's
    reprojection (`refine`), with the back-projection residual (`backprojection_mm`)."""
    T_base_cam, T_ee_board = closed_form(T_base_ee, [v.T_cam_board for v in views], method)
    T_base_cam, T_ee_board = refine(T_base_cam, T_ee_board, T_base_ee, views, K, corners)
    per_view = [backprojection_mm(T_base_cam, Tb @ T_ee_board, v, K, corners) for Tb, v in zip(T_base_ee, views)]
    residual = float(np.sqrt(np.mean(np.square(per_view))))
    return HandEyeResult(T_base_cam, T_ee_board, residual, tuple(per_view), len(views), f"{method}+reprojection")


def backprojection_mm(T_base_cam: np.ndarray, T_base_board: np.ndarray, view: BoardView, K: np.ndarray,
                      corners: np.ndarray) -> float:
    """RMS distance (mm) between each corner seen, its pixel's ray cut with the board's
    plane where the arm says the board is, and that corner where the arm says it is: how
    far apart camera and arm place the board, in the board's plane."""
    T_cam_board = np.linalg.inv(T_base_cam) @ T_base_board
    n, o = T_cam_board[:3, 2], T_cam_board[:3, 3]
    rays = np.linalg.solve(K, np.c_[view.image_points, np.ones(len(view.image_points))].T)
    hit = rays * ((n @ o) / (n @ rays))
    truth = (T_cam_board @ np.c_[corners[view.ids], np.ones(len(view.ids))].T)[:3]
    return float(np.sqrt(np.mean(np.sum((hit - truth) ** 2, axis=0)))) * 1000.0


def _exp(r: np.ndarray, t: np.ndarray) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3] = cv2.Rodrigues(np.asarray(r, float))[0]
    T[:3, 3] = t
    return T


def _log(T: np.ndarray) -> np.ndarray:
    return np.r_[cv2.Rodrigues(T[:3, :3])[0].ravel(), T[:3, 3]]


def refine(T_base_cam: np.ndarray, T_ee_board: np.ndarray, T_base_ee: Sequence[np.ndarray],
           views: Sequence[BoardView], K: np.ndarray, corners: np.ndarray,
           iterations: int = 30) -> tuple[np.ndarray, np.ndarray]:
    """T_base_cam and T_ee_board (4x4) refined together to minimise every view's corner
    reprojection error (pixels), from the closed-form solution: the closed form fits each
    view's PnP pose, whose depth is the least certain direction, while the corners
    themselves are what the camera measured (Levenberg-Marquardt, numeric Jacobian)."""
    uv = [v.image_points for v in views]
    pts = [np.c_[corners[v.ids], np.ones(len(v.ids))].T for v in views]

    def residuals(x: np.ndarray) -> np.ndarray:
        cam_from_base = np.linalg.inv(_exp(x[:3], x[3:6]))
        board = _exp(x[6:9], x[9:12])
        out = []
        for Tb, P, m in zip(T_base_ee, pts, uv):
            c = (cam_from_base @ Tb @ board @ P)[:3]
            proj = (K @ c)[:2] / c[2]
            out.append((proj.T - m).ravel())
        return np.concatenate(out)

    x = np.r_[_log(T_base_cam), _log(T_ee_board)]
    r = residuals(x)
    damping = 1e-3
    for _ in range(iterations):
        J = np.empty((r.size, x.size))
        for k in range(x.size):
            step = np.zeros_like(x)
            step[k] = 1e-7
            J[:, k] = (residuals(x + step) - r) / 1e-7
        H, g = J.T @ J, J.T @ r
        dx = -np.linalg.solve(H + damping * np.diag(np.diag(H)), g)
        r_new = residuals(x + dx)
        if r_new @ r_new < r @ r:
            x, r, damping = x + dx, r_new, damping * 0.3
            if np.linalg.norm(dx) < 1e-10:
                break
        else:
            damping *= 10.0
    return _exp(x[:3], x[3:6]), _exp(x[6:9], x[9:12])


def plan_poses(n: int, kin: PandaKinematics, camera_guess: np.ndarray, K: np.ndarray, image_size: tuple[int, int],
               spec: CharucoSpec, T_ee_board: np.ndarray, center: Sequence[float] = (0.50, 0.0, 0.40),
               half_extent: Sequence[float] = (0.10, 0.15, 0.08), tilt: float = math.radians(25.0),
               min_height: float = 0.25, seed: int = 0, q_seed: np.ndarray | None = None) -> list[np.ndarray]:
    """N hand poses (4x4, base frame) for the calibration: spread over a box around
    `center` (m, +- half_extent), the hand pointing down tilted up to `tilt` (rad) about x
    and y and turned about z; each reachable by IK, at least `min_height` above the table
    and with the whole sheet 20 px inside the image of the rough camera pose. Raises
    ValueError when fewer than n such poses are found."""
    rng = np.random.default_rng(seed)
    w, h = spec.size
    m = spec.margin
    # The sheet's outline, not only its inner corners: every marker must be in the image.
    corners = np.array([[-m, -m, 0, 1], [w - m, -m, 0, 1], [w - m, h - m, 0, 1], [-m, h - m, 0, 1]], float).T
    cam_from_base = np.linalg.inv(camera_guess)
    down = np.diag([1.0, -1.0, -1.0])
    poses: list[np.ndarray] = []
    q_prev = q_seed
    for _ in range(200 * n):
        if len(poses) == n:
            break
        T = np.eye(4)
        T[:3, 3] = np.asarray(center) + rng.uniform(-1.0, 1.0, 3) * np.asarray(half_extent)
        yaw = rng.uniform(-math.pi / 4, math.pi / 4)
        tilt_xy = cv2.Rodrigues(np.array([rng.uniform(-tilt, tilt), rng.uniform(-tilt, tilt), 0.0]))[0]
        T[:3, :3] = tilt_xy @ rot_z(yaw) @ down
        if T[2, 3] < min_height:
            continue
        uv = K @ (cam_from_base @ T @ T_ee_board @ corners)[:3]
        if np.any(uv[2] <= 0):
            continue
        uv = uv[:2] / uv[2]
        if uv.min() < 20 or np.any(uv[0] > image_size[0] - 20) or np.any(uv[1] > image_size[1] - 20):
            continue
        q = kin.ik(T, q_prev)
        if q is None:
            continue
        poses.append(T)
        q_prev = q
    if len(poses) < n:
        raise ValueError(f"found only {len(poses)} of {n} calibration poses in view and in reach")
    return poses


def write_calibration(path: str | Path, result: HandEyeResult, **extra: object) -> None:
    """The calibration file `RealSenseCamera` and `--camera-calibration` read."""
    Path(path).write_text(json.dumps({**result.to_json(), **extra}, indent=2) + "\n")


@dataclass(frozen=True)
class CalibrationSettings:
    """poses: how many views; method: OpenCV's hand-eye method; settle: s held still before
    each capture; speed: m/s of the hand between poses; seed: of the pose plan."""

    poses: int = 20
    method: str = "park"
    settle: float = 0.5
    speed: float = 0.15
    seed: int = 0


def calibrate(robot: "Robot", camera: "Camera", spec: CharucoSpec, T_ee_board_guess: np.ndarray,
              camera_guess: np.ndarray, settings: CalibrationSettings = CalibrationSettings(),
              on_arrival: Callable[[], None] = lambda: None,
              progress: Callable[[int, int], None] = lambda done, total: None) -> HandEyeResult:
    """Carry the board through planned poses, detect it at each, and solve.

    camera_guess: a rough T_base_cam (from the mounting, within a few cm and degrees) used
    only to keep the board in view; T_ee_board_guess likewise for the board on the hand.
    on_arrival: called once the hand is still at a pose, before the capture (a simulator
    moves its board there). Views where the board is not found are skipped and named in
    the result.
    """
    kin = PandaKinematics.for_robot(robot)
    frame = camera.capture()
    h, w = frame.depth.shape
    targets = plan_poses(settings.poses, kin, camera_guess, frame.K, (w, h), spec, T_ee_board_guess,
                         seed=settings.seed, q_seed=robot.joint_positions())
    ctrl = CartesianQPController(kin, robot.control_period)
    hand, views, skipped = [], [], []
    q_cmd = robot.joint_positions()
    for i, target in enumerate(targets):
        ex = MotionExecutor(robot, ctrl, LinearTrajectory(kin.fk(q_cmd), target, v_max=settings.speed),
                            q_start=q_cmd)
        while not ex.step():
            pass
        q_cmd = ex.q_command
        for _ in range(int(round(settings.settle / robot.control_period))):
            robot.command(q_cmd)
        on_arrival()
        view = board_pose(camera.capture().rgb, frame.K, spec)
        if view is None:
            skipped.append(f"pose {i}: board not found")
        else:
            hand.append(kin.fk(robot.joint_positions()))
            views.append(view)
        progress(i + 1, len(targets))
    result = solve_eye_to_hand(hand, views, frame.K, spec.corners(), settings.method)
    return replace(result, skipped=tuple(skipped))

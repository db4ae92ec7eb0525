"""`RealSenseCamera`: the `Camera` protocol on an Intel RealSense, live or from a recording.

Frames come from librealsense (pyrealsense2, extra `[realsense]`): depth aligned to the
colour stream, in metres (the device's depth scale applied), with the colour stream's
intrinsics as K. The camera's pose in the robot base frame comes from a calibration file
(`arbrain calibrate-camera` writes one; `load_calibration` reads it). A recording plays
back frame by frame, not in real time, so a run on it is repeatable.

`write_recording` makes a recording without a camera (librealsense's software device
wrapped in its recorder): for tests, and for turning simulated frames into a file that the
real camera's code path plays.

Needs the system library libusb-1.0 for the import (Debian: libusb-1.0-0).
"""
from __future__ import annotations

import datetime
import json
import queue
import threading
from pathlib import Path
from typing import Any, Iterable, Sequence

import numpy as np

from ..types import RGBD

#: Depth units written by `write_recording` (m per z16 count): 1 mm, the D400 default.
DEPTH_UNIT = 0.001
#: How long to wait for a frame (ms) before a recording counts as finished.
FRAME_TIMEOUT_MS = 2000


class CameraUnavailable(ValueError):
    """The camera or recording cannot be opened, or the calibration file is unusable."""


def _librealsense() -> Any:
    try:
        import pyrealsense2
    except ImportError as e:
        raise CameraUnavailable(f"--camera realsense needs pyrealsense2 (pip install 'bt_arbrain[realsense]') and "
                                f"the system's libusb-1.0 ({e})") from None
    return pyrealsense2


def load_calibration(path: str | Path) -> np.ndarray:
    """T_base_cam (4x4, the colour camera's optical frame in the base frame) from a
    calibration JSON file ({"T_base_cam": 4x4 list, ...})."""
    try:
        data = json.loads(Path(path).read_text())
        T = np.array(data["T_base_cam"], float)
    except (OSError, ValueError, KeyError, TypeError) as e:
        raise CameraUnavailable(f"{path}: not a camera calibration file ({e})") from None
    if T.shape != (4, 4) or not np.allclose(T[3], [0, 0, 0, 1]) or \
            not np.allclose(T[:3, :3] @ T[:3, :3].T, np.eye(3), atol=1e-6):
        raise CameraUnavailable(f"{path}: T_base_cam is not a rigid transform")
    return T


def _registered(profile: Any, rs: Any) -> bool:
    """Whether a pipeline profile's depth stream already matches its colour stream pixel for
    pixel: equal intrinsics and identity extrinsics between them."""
    return _streams_registered(profile.get_stream(rs.stream.depth), profile.get_stream(rs.stream.color))


def _streams_registered(depth_profile: Any, color_profile: Any) -> bool:
    depth = depth_profile.as_video_stream_profile()
    color = color_profile.as_video_stream_profile()
    a, b = depth.get_intrinsics(), color.get_intrinsics()
    if (a.width, a.height) != (b.width, b.height) or not np.allclose(_intrinsics_matrix(a), _intrinsics_matrix(b)):
        return False
    ext = depth.get_extrinsics_to(color)
    return bool(np.allclose(ext.rotation, np.eye(3).ravel()) and np.allclose(ext.translation, 0.0))


def _intrinsics_matrix(intr: Any) -> np.ndarray:
    return np.array([[intr.fx, 0.0, intr.ppx], [0.0, intr.fy, intr.ppy], [0.0, 0.0, 1.0]])


#: Frames a recording's player may run ahead of the reader, per stream (it then waits).
PLAYBACK_QUEUE = 8


class _SensorPlayback:
    """A registered recording played stream by stream, frame by frame. Playback is taken off
    real time before anything streams, and each sensor's frames wait in a bounded queue that
    the player blocks on: no frame is dropped, and neither stream runs ahead of the other.
    (Through a pipeline, playback starts in real time, and under load a depth frame came
    paired with the wrong colour frame, or none came.)"""

    def __init__(self, rs: Any, path: Path) -> None:
        self._device = rs.context().load_device(str(path))
        self._device.as_playback().set_real_time(False)
        self._closing = threading.Event()
        self.profiles: dict[Any, Any] = {}
        self._queues: dict[Any, queue.Queue] = {}
        self._sensors = []
        for sensor in self._device.query_sensors():
            for profile in sensor.get_stream_profiles():
                if profile.stream_type() in (rs.stream.depth, rs.stream.color):
                    self.profiles[profile.stream_type()] = profile
                    self._sensors.append((sensor, profile))
        if set(self.profiles) != {rs.stream.depth, rs.stream.color}:
            raise CameraUnavailable(f"{path}: the recording needs a depth and a colour stream")
        self.depth_scale = float(self._device.first_depth_sensor().get_depth_scale())

    def start(self) -> None:
        """Start every stream, then play: a stream started after playback began would miss
        the frames played before it."""
        playback = self._device.as_playback()
        playback.pause()
        for sensor, profile in self._sensors:
            frames: queue.Queue = queue.Queue(maxsize=PLAYBACK_QUEUE)
            self._queues[profile.stream_type()] = frames
            sensor.open(profile)
            sensor.start(lambda frame, frames=frames: self._keep(frame, frames))
        playback.resume()

    def _keep(self, frame: Any, frames: queue.Queue) -> None:
        frame.keep()  # frames are pooled by librealsense; this one must outlive the callback
        while not self._closing.is_set():
            try:
                frames.put(frame, timeout=0.05)
                return
            except queue.Full:
                continue

    def next(self, rs: Any, timeout: float) -> tuple[Any, Any] | None:
        """The next (depth, colour) pair, or None when the recording has ended."""
        try:
            depth = self._queues[rs.stream.depth].get(timeout=timeout)
            color = self._queues[rs.stream.color].get(timeout=timeout)
        except queue.Empty:
            return None
        return depth.as_depth_frame(), color.as_video_frame()

    def close(self) -> None:
        self._closing.set()
        for sensor, _ in self._sensors:
            if self._queues:
                sensor.stop()
                sensor.close()
        self._queues.clear()


class RealSenseCamera:
    """A RealSense colour + depth camera fixed in the base frame at `T_base_cam` (4x4).

    recording: a file made by librealsense's recorder (played back frame by frame), or
    None for the first camera connected (streams of width x height at fps).
    """

    def __init__(self, T_base_cam: np.ndarray, recording: str | Path | None = None, width: int = 640,
                 height: int = 480, fps: int = 30) -> None:
        rs = _librealsense()
        self.T_base_cam = np.array(T_base_cam, float)
        self._rs = rs
        self._player: _SensorPlayback | None = None
        self._pipe: Any = None
        if recording is not None:
            if not Path(recording).is_file():
                raise CameraUnavailable(f"{recording}: no such recording")
            try:
                player = _SensorPlayback(rs, Path(recording))
            except RuntimeError as e:
                raise CameraUnavailable(f"{recording}: {str(e).strip()}") from None
            color = player.profiles[rs.stream.color].as_video_stream_profile()
            if color.format() != rs.format.rgb8:
                raise CameraUnavailable(f"{recording}: the colour stream is {color.format()}, not rgb8")
            if _streams_registered(player.profiles[rs.stream.depth], player.profiles[rs.stream.color]):
                player.start()
                self._player, self.depth_scale, self._align = player, player.depth_scale, None
                return
        config = rs.config()
        if recording is not None:
            config.enable_device_from_file(str(recording), repeat_playback=False)
        else:
            config.enable_stream(rs.stream.depth, width, height, rs.format.z16, fps)
            config.enable_stream(rs.stream.color, width, height, rs.format.rgb8, fps)
        self._pipe = rs.pipeline()
        try:
            profile = self._pipe.start(config)
        except RuntimeError as e:
            raise CameraUnavailable(f"realsense: {str(e).strip() or 'no camera'}") from None
        try:
            self._configure(profile, recording is not None, rs)
        except (RuntimeError, CameraUnavailable) as e:
            self._pipe.stop()
            raise CameraUnavailable(f"realsense: {str(e).strip()}") from None

    def _configure(self, profile: Any, playing: bool, rs: Any) -> None:
        """Depth scale, alignment, and (for a recording) frame-by-frame playback from its start."""
        device = profile.get_device()
        if playing:
            # The pipeline starts playing in real time; frames it delivers before playback
            # is switched to frame by frame may be a depth frame or two ahead of colour (seen
            # under load). Pause, switch, drop what came, and start again from the beginning.
            playback = device.as_playback()
            playback.pause()
            playback.set_real_time(False)
            while self._pipe.poll_for_frames():
                pass
            playback.seek(datetime.timedelta(0))
            playback.resume()
        color = profile.get_stream(rs.stream.color).as_video_stream_profile()
        if color.format() != rs.format.rgb8:
            raise CameraUnavailable(f"the colour stream is {color.format()}, not rgb8")
        self.depth_scale = float(device.first_depth_sensor().get_depth_scale())
        # Depth is aligned to colour unless the two streams are registered already (same
        # intrinsics, no offset): librealsense's aligner would only punch rounding holes.
        # Lens distortion is not applied: K is the colour stream's pinhole, so a camera
        # whose colour intrinsics report non-zero `coeffs` needs its frames undistorted first.
        self._align = None if _registered(profile, rs) else rs.align(rs.stream.color)

    def capture(self) -> RGBD:
        """The next frame: RGB (H, W, 3) uint8, depth (H, W) float32 m aligned to it (0 where
        unknown), K of the colour stream, the calibrated pose, stamp in s."""
        if self._player is not None:
            pair = self._player.next(self._rs, FRAME_TIMEOUT_MS / 1000.0)
            if pair is None:
                raise CameraUnavailable("realsense: no frame (the recording has ended)")
            depth, color = pair
        else:
            ok, frames = self._pipe.try_wait_for_frames(FRAME_TIMEOUT_MS)
            if not ok:
                raise CameraUnavailable("realsense: no frame (the recording has ended or the camera stopped)")
            if self._align is not None:
                frames = self._align.process(frames)
            depth, color = frames.get_depth_frame(), frames.get_color_frame()
        if not depth or not color:
            raise CameraUnavailable("realsense: a frame came without depth or colour")
        rgb = np.array(np.asanyarray(color.get_data()), np.uint8)
        z = np.asanyarray(depth.get_data()).astype(np.float32) * np.float32(self.depth_scale)
        K = _intrinsics_matrix(color.profile.as_video_stream_profile().intrinsics)
        return RGBD(rgb=rgb, depth=z, K=K, T_base_cam=self.T_base_cam.copy(), stamp=color.get_timestamp() / 1000.0)

    def close(self) -> None:
        if self._player is not None:
            self._player.close()
        if self._pipe is not None:
            self._pipe.stop()

    def __enter__(self) -> "RealSenseCamera":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def write_recording(path: str | Path, frames: Iterable[tuple[np.ndarray, np.ndarray]], K: np.ndarray,
                    fps: int = 30) -> int:
    """Record (rgb uint8 (H, W, 3), depth float32 m (H, W)) frames, registered with one
    pinhole K, into `path` (librealsense wants the .db3 suffix) as a camera would: a depth
    stream in DEPTH_UNIT z16 counts and a colour stream, identity extrinsics between them.
    Returns the frames written."""
    rs = _librealsense()
    frames = list(frames)
    if not frames:
        raise ValueError("no frames to record")
    h, w = frames[0][1].shape
    intr = rs.intrinsics()
    intr.width, intr.height = w, h
    intr.fx, intr.fy, intr.ppx, intr.ppy = float(K[0, 0]), float(K[1, 1]), float(K[0, 2]), float(K[1, 2])
    intr.model, intr.coeffs = rs.distortion.none, [0.0] * 5
    device = rs.software_device()
    sensors, profiles = [], []
    for uid, (name, kind, fmt, bpp) in enumerate((("Depth", rs.stream.depth, rs.format.z16, 2),
                                                 ("Color", rs.stream.color, rs.format.rgb8, 3))):
        sensor = device.add_sensor(name)
        stream = rs.video_stream()
        stream.type, stream.index, stream.uid = kind, 0, uid
        stream.width, stream.height, stream.fps, stream.bpp, stream.fmt = w, h, fps, bpp, fmt
        stream.intrinsics = intr
        profiles.append(sensor.add_video_stream(stream))
        sensors.append(sensor)
    sensors[0].add_read_only_option(rs.option.depth_units, DEPTH_UNIT)
    same = rs.extrinsics()
    same.rotation, same.translation = [1.0, 0, 0, 0, 1.0, 0, 0, 0, 1.0], [0.0, 0.0, 0.0]
    profiles[0].register_extrinsics_to(profiles[1], same)
    recorder = rs.recorder(str(path), device)
    sink = rs.frame_queue(len(frames) * 2 + 2)
    for sensor, profile in zip(sensors, profiles):
        sensor.open(profile)
        sensor.start(sink)
    for n, (rgb, depth) in enumerate(frames):
        counts = np.clip(np.nan_to_num(depth, nan=0.0) / DEPTH_UNIT, 0, 65535).round().astype(np.uint16)
        for sensor, profile, pixels, bpp in ((sensors[0], profiles[0], counts, 2),
                                             (sensors[1], profiles[1], np.ascontiguousarray(rgb, np.uint8), 3)):
            frame = rs.software_video_frame()
            frame.pixels, frame.bpp, frame.stride = pixels, bpp, w * bpp
            frame.timestamp, frame.domain, frame.frame_number = n * 1000.0 / fps, rs.timestamp_domain.hardware_clock, n
            frame.profile = profile.as_video_stream_profile()
            sensor.on_video_frame(frame)
    for sensor in sensors:
        sensor.stop()
        sensor.close()
    del recorder  # the file is complete once the recorder is released
    return len(frames)


def camera_spec(text: str) -> tuple[str, str | None]:
    """`--camera` values: "sim" (the simulated scene's), "realsense" (live) or
    "realsense:FILE" (a recording). Returns (kind, file or None)."""
    kind, _, file = text.partition(":")
    if kind not in CAMERA_KINDS or (kind == "sim" and file):
        raise ValueError(f"--camera: expected sim, realsense or realsense:FILE, got {text!r}")
    return kind, file or None


CAMERA_KINDS: Sequence[str] = ("sim", "realsense")

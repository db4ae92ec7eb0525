"""A Rerun recording of a run: what the brain saw, what it planned, what the arm did.

    arbrain run "build a pyramid" --scene pyramid-flat --rerun run.rrd
    rerun run.rrd                                   # or stream live: --rerun-connect ADDR

The recorder is an observer of the run (a post-tick handler of the tree) and reads the
brain's state after every tick; no brain code imports rerun, and a run without `--rerun`
never imports it (the `rerun` extra: `pip install bt_arbrain[rerun]`). Everything is logged
on the robot's clock, the timeline "robot_time" (s).

Entity paths: the table in docs/visualisation.md, "Rerun recordings" (camera frames and
segments under world/camera, perceived boxes under world/objects, regions, the plan's
waypoints and selection text, the hand, gripper, force and joint series, the tree's
transitions as a text log).
"""
from __future__ import annotations

import math
import time
from typing import Any, Sequence

import numpy as np
import py_trees

from bt_arbrain import skills
from bt_arbrain.bt.log import Transitions
from bt_arbrain.hand import HandState

#: Box colours by concept (RGB); other concepts are grey.
CONCEPT_COLORS = {"block": (230, 120, 40), "brick": (200, 60, 60), "bowl": (60, 140, 220), "eraser": (90, 90, 90),
                  "board": (235, 235, 235)}
OTHER_COLOR = (150, 150, 150)
#: Hand path points kept in the strip (older ones are dropped from it).
PATH_POINTS = 4000
#: The path grows by a point only after the hand moved this far (m).
PATH_STEP = 0.002
#: The whole strip is logged again at most this often (s, robot time): logging it every
#: tick would write the path's length squared.
PATH_PERIOD_S = 1.0
#: The per-tick streams (hand, gripper, force, joints) are buffered and sent as columns
#: every this many seconds of wall time: each send costs the SDK's encoder far more than its
#: rows do. Measured on pyramid-irregular seed 2: sending every 30 ticks (about 1 s of robot
#: time) added 2.4 s to a 9.6 s run, every 600 ticks 0.5 s. A live viewer lags by as much.
FLUSH_EVERY_S = 2.0
#: The arm is sampled every this many ticks (10 Hz at 8 control periods of 1/240 s a
#: tick): reading the contact force queries every contact point, the recording's main cost
#: after the SDK's sends.
ARM_EVERY_TICKS = 3


def quaternion_xyzw(R: np.ndarray) -> list[float]:
    """The unit quaternion [x, y, z, w] of a rotation matrix (Shepperd's method)."""
    m = np.asarray(R, dtype=float)
    t = float(np.trace(m))
    if t > 0.0:
        s = math.sqrt(t + 1.0) * 2.0
        q = [(m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s, (m[1, 0] - m[0, 1]) / s, 0.25 * s]
    else:
        i = int(np.argmax(np.diag(m)))
        j, k = (i + 1) % 3, (i + 2) % 3
        s = math.sqrt(1.0 + m[i, i] - m[j, j] - m[k, k]) * 2.0
        q = [0.0, 0.0, 0.0, (m[k, j] - m[j, k]) / s]
        q[i] = 0.25 * s
        q[j] = (m[j, i] + m[i, j]) / s
        q[k] = (m[k, i] + m[i, k]) / s
    return [float(v) for v in q]


def open_recording(path: str | None = None, connect: str | None = None, application_id: str = "bt_arbrain") -> Any:
    """A Rerun RecordingStream writing the .rrd file `path` and/or streaming to the viewer
    at `connect` (an address such as rerun+http://127.0.0.1:9876/proxy)."""
    import rerun as rr  # an optional backend: imported only when recording

    rec = rr.RecordingStream(application_id)
    if path:
        rec.save(path)
    if connect:
        rec.connect_grpc(connect)
    rec.log("world", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
    return rec


def close_recording(rec: Any) -> None:
    """Flush a RecordingStream and end it."""
    rec.flush()
    rec.disconnect()


class RerunRecorder:
    """Logs one run (one brain, one runner) to a Rerun RecordingStream (`open_recording`;
    a session's commands share one). Call it after every tick (`Runner.observe`), and
    `finish()` when the run is over."""

    def __init__(self, brain: Any, runner: Any, rec: Any) -> None:
        import rerun as rr  # an optional backend: imported only when recording

        self.rr = rr
        self.brain, self.runner = brain, runner
        self.rec = rec
        self.transitions = Transitions()
        self.visitor = self.transitions.visitor  # the runner adds it to the tree's visitors
        self._scene: Any = None
        self._plan: Any = None
        self._path: list[np.ndarray] = []
        self._path_logged = -np.inf
        self._objects: set[str] = set()
        self._buffer: dict[str, list[Any]] = {k: [] for k in ("t", "xyz", "R", "width", "force", "q")}
        self._ticks = 0
        self._flushed = time.perf_counter()
        limits = brain.kinematics.limits
        self._lower, self._upper = np.asarray(limits.hard_lower), np.asarray(limits.hard_upper)
        self.rec.log("joints/limits", rr.TextDocument("\n".join(
            f"joint {k}: [{lo:.4f}, {hi:.4f}] rad" for k, (lo, hi) in enumerate(zip(self._lower, self._upper), 1))),
            static=True)
        names = [f"j{k}" for k in range(1, len(self._lower) + 1)]
        for series in ("joints/q_rad", "joints/margin_rad"):
            self.rec.log(series, rr.SeriesLines(names=names), static=True)

    # ---- the post-tick handler ---------------------------------------------------------
    def __call__(self, tree: py_trees.trees.BehaviourTree) -> None:
        """Log what changed since the last tick and the arm's state now."""
        rr, rec = self.rr, self.rec
        rec.set_time("robot_time", duration=float(self.brain.robot.time()))
        scene = self.brain.state.scene
        if scene is not None and scene is not self._scene:
            self._scene = scene
            self.observation(getattr(self.brain, "last_frame", None), scene)
        plan = getattr(self.runner, "plan", None)
        if plan is not None and plan is not self._plan:
            self._plan = plan
            self.plan(plan)
        if self._ticks % ARM_EVERY_TICKS == 0:
            self.arm()
        self._ticks += 1
        for change in self.transitions.changed(tree):
            rec.log("tree/transitions", rr.TextLog(
                f"{change['node']}: {change['from']} -> {change['to']}"
                + (f" ({change['feedback']})" if change["feedback"] else ""),
                level="ERROR" if change["to"] == "FAILURE" else "INFO"))

    def finish(self) -> None:
        """Send what is buffered and log the whole path once more (its last second too)."""
        self.flush_arm()
        if len(self._path) > 1:
            self.rec.log("world/hand_path", self.rr.LineStrips3D([np.array(self._path)]))

    # ---- what the brain saw --------------------------------------------------------------
    def observation(self, frame: Any, scene: Any) -> None:
        """The frame (when the brain kept it), its segments, the objects and the regions."""
        rr, rec = self.rr, self.rec
        if frame is not None:
            T = np.asarray(frame.T_base_cam, dtype=float)
            h, w = frame.depth.shape
            rec.log("world/camera", rr.Transform3D(translation=T[:3, 3], mat3x3=T[:3, :3]))
            rec.log("world/camera", rr.Pinhole(image_from_camera=np.asarray(frame.K), width=w, height=h,
                                               camera_xyz=rr.ViewCoordinates.RDF))
            rec.log("world/camera/rgb", rr.Image(frame.rgb))
            rec.log("world/camera/depth", rr.DepthImage(np.nan_to_num(frame.depth, nan=0.0), meter=1.0))
            labels = np.zeros((h, w), dtype=np.uint16)
            classes = []
            for k, obj in enumerate(sorted(scene.objects.values(), key=lambda o: o.id), 1):
                if obj.mask is not None and obj.mask.shape == (h, w):
                    labels[obj.mask] = k
                    classes.append((k, obj.id, CONCEPT_COLORS.get(obj.concept, OTHER_COLOR)))
            rec.log("world/camera/segments", rr.AnnotationContext(classes))
            rec.log("world/camera/segments", rr.SegmentationImage(labels))
        for gone in self._objects - set(scene.objects):  # no longer perceived: no box
            rec.log(f"world/objects/{gone}", rr.Clear(recursive=False))
        self._objects = set(scene.objects)
        for obj in scene.objects.values():
            pose = np.asarray(obj.pose, dtype=float)
            rec.log(f"world/objects/{obj.id}", rr.Boxes3D(
                centers=[pose[:3, 3]], half_sizes=[np.asarray(obj.extent, dtype=float) / 2.0],
                quaternions=[rr.Quaternion(xyzw=quaternion_xyzw(pose[:3, :3]))],
                colors=[CONCEPT_COLORS.get(obj.concept, OTHER_COLOR)], labels=[f"{obj.id} ({obj.state})"]))
        for name, region in scene.regions.items():
            self.region(name, region)

    def region(self, name: str, region: dict[str, Any]) -> None:
        """A region as a flat box (pose + size), a circle (centre + radius), and the board's
        residual ink as a grid image."""
        rr, rec = self.rr, self.rec
        if "pose" in region and "size" in region:
            pose = np.asarray(region["pose"], dtype=float)
            lx, ly = (float(v) for v in list(region["size"])[:2])
            rec.log(f"world/regions/{name}", rr.Boxes3D(
                centers=[pose[:3, 3]], half_sizes=[[lx / 2, ly / 2, 0.001]],
                quaternions=[rr.Quaternion(xyzw=quaternion_xyzw(pose[:3, :3]))], labels=[name]))
        elif "center" in region and "radius" in region:
            c, r = np.asarray(region["center"], dtype=float), float(region["radius"])
            a = np.linspace(0.0, 2.0 * math.pi, 49)
            ring = np.stack([c[0] + r * np.cos(a), c[1] + r * np.sin(a), np.full_like(a, c[2])], axis=1)
            rec.log(f"world/regions/{name}", rr.LineStrips3D([ring], labels=[name]))
        if "residual" in region:
            residual = np.asarray(region["residual"], dtype=bool)
            rec.log("board/residual", rr.Image((~residual * 255).astype(np.uint8)))

    # ---- what it planned ---------------------------------------------------------------
    def plan(self, result: Any) -> None:
        """The selected sequence's waypoints from the hand's state now, and the selection's
        choice, cost and rejections as text."""
        rr, rec = self.rr, self.rec
        points = waypoints_of(self.brain.skill_ctx.hand, result.sequence.actions)
        rec.log("world/plan/waypoints", rr.LineStrips3D([points] if len(points) > 1 else [], colors=[(40, 200, 90)]))
        report = result.report
        lines = [f"# Plan: {result.sequence.label or report.chosen or 'selected sequence'}",
                 f"{len(result.sequence.actions)} actions, predicted cost {float(result.sequence.cost):.1f} s "
                 f"({report.mode}, {report.method or 'explicit'}, {report.candidates} candidates)", ""]
        rejected = list(report.rejected) + [r for r in report.ranking if r.get("rejected")]
        if rejected:
            lines.append("## Rejected")
            lines += [f"- {r.get('candidate', '?')}: {r.get('reason') or r.get('rejected')}" for r in rejected]
        rec.log("plan/selection", rr.TextDocument("\n".join(lines), media_type=rr.MediaType.MARKDOWN))

    # ---- what the arm did --------------------------------------------------------------
    def arm(self) -> None:
        """The hand's pose and path, the gripper, the contact force, the joints: buffered,
        sent every FLUSH_EVERY_S of wall time (`flush_arm`)."""
        state = self.brain.robot_state()
        T = np.asarray(state.ee_pose, dtype=float)
        now = float(self.brain.robot.time())
        b = self._buffer
        b["t"].append(now)
        b["xyz"].append(T[:3, 3].copy())
        b["R"].append(T[:3, :3].copy())
        b["width"].append(float(state.gripper_width))
        b["force"].append(float(np.asarray(state.force)[2]))
        b["q"].append(np.asarray(state.q, dtype=float).copy())
        if time.perf_counter() - self._flushed >= FLUSH_EVERY_S:
            self.flush_arm()
        if not self._path or np.linalg.norm(self._path[-1] - T[:3, 3]) >= PATH_STEP:
            self._path.append(T[:3, 3].copy())
            self._path = self._path[-PATH_POINTS:]
        if len(self._path) > 1 and now - self._path_logged >= PATH_PERIOD_S:
            self.rec.log("world/hand_path", self.rr.LineStrips3D([np.array(self._path)]))
            self._path_logged = now

    def flush_arm(self) -> None:
        """Send the buffered per-tick streams as columns on the robot_time timeline."""
        b = self._buffer
        self._flushed = time.perf_counter()
        if not b["t"]:
            return
        rr, rec = self.rr, self.rec
        times = [rr.TimeColumn("robot_time", duration=np.array(b["t"]))]
        q = np.array(b["q"])
        rec.send_columns("world/hand", indexes=times,
                         columns=rr.Transform3D.columns(translation=np.array(b["xyz"]), mat3x3=np.array(b["R"])))
        rec.send_columns("hand/gripper_width_m", indexes=times, columns=rr.Scalars.columns(scalars=b["width"]))
        rec.send_columns("hand/contact_force_n", indexes=times, columns=rr.Scalars.columns(scalars=b["force"]))
        rec.send_columns("joints/q_rad", indexes=times, columns=rr.Scalars.columns(scalars=q))
        rec.send_columns("joints/margin_rad", indexes=times,
                         columns=rr.Scalars.columns(scalars=np.minimum(q - self._lower, self._upper - q)))
        for values in b.values():
            values.clear()


def waypoints_of(start: HandState, actions: Sequence[Any]) -> np.ndarray:
    """(N, 3) hand positions (m, base frame) a sequence passes through from `start`."""
    points = [np.asarray(start.pose[:3], dtype=float)]
    state = start
    for a in actions:
        skill = skills.get(a.kind)
        points += [np.asarray(wp[:3], dtype=float) for wp in skill.waypoints(state, a)]
        state = skill.predict(state, a)
    return np.array(points)


__all__ = ["CONCEPT_COLORS", "RerunRecorder", "close_recording", "open_recording", "quaternion_xyzw", "waypoints_of"]

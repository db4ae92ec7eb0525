"""Seeded faults of a trial, injected from the simulator side (the brain is not told).

The schedule watches the simulator every physics step and fires each fault once, when
its trigger holds; what it did is recorded in `injected` (the trial's record).
"""
from __future__ import annotations

from typing import Any

import numpy as np

from ..geometry import footprint, footprint_gap, rot_z, yaw_of

#: Table area (m, base frame) a disturbed object may be put in: x range, y range.
SPOT_X = (0.38, 0.65)
SPOT_Y = (-0.25, 0.25)
#: Least gap (m) between a disturbed object's footprint and any other footprint or the
#: task's target region: a person puts it down where it is clear, not against the build.
SPOT_CLEARANCE = 0.04


class FaultSchedule:
    """The faults of one trial.

    human-disturbance: once the first object has been placed, move another (not yet
    handled) object to a seeded free spot (see free_spot); grasp-slip: open the gripper
    once, 0.4 s into the first transport; perception-noise: depth sigma 2 mm and colour
    sigma 4 from the start; actuation-noise: joint command noise sigma 2 mrad.
    """

    def __init__(self, spec: Any, scene: Any) -> None:
        self.spec = spec
        self.scene = scene
        self.rng = np.random.default_rng(10_000 + spec.seed)
        self.injected: list[dict[str, Any]] = []
        self._carry_since: float | None = None
        self._start_progress = scene.referee.progress()
        if spec.fault == "perception-noise":
            scene.faults.set_camera_noise(0.002, 4.0)
            self.injected.append({"fault": "perception-noise", "depth_sigma_m": 0.002, "color_sigma": 4.0})
        elif spec.fault == "actuation-noise":
            scene.faults.actuation_noise = 0.002
            self.injected.append({"fault": "actuation-noise", "sigma_rad": 0.002})

    def tick(self) -> None:
        if self.injected and self.spec.fault in ("human-disturbance", "grasp-slip"):
            return
        if self.spec.fault == "grasp-slip":
            self._maybe_slip()
        elif self.spec.fault == "human-disturbance":
            self._maybe_disturb()

    def _held(self) -> str | None:
        uid = self.scene.robot.held_body()
        return next((k for k, o in self.scene.world.objects.items() if o.uid == uid), None) if uid is not None else None

    def _maybe_slip(self) -> None:
        robot = self.scene.robot
        held = self._held()
        now = robot.time()
        if held is None:
            self._carry_since = None
            return
        self._carry_since = self._carry_since if self._carry_since is not None else now
        if now - self._carry_since > 0.4 and robot.ee_pose()[2, 3] > 0.08:
            self.scene.faults.slip()
            self.injected.append({"fault": "grasp-slip", "t": round(now, 3), "object": held})

    def _maybe_disturb(self) -> None:
        if self.scene.referee.progress() <= self._start_progress or self._held() is not None:
            return
        candidates = unplaced_objects(self.scene)
        if not candidates:
            return
        obj = candidates[int(self.rng.integers(len(candidates)))]
        xyzyaw = free_spot(self.scene, obj, self.rng)
        if xyzyaw is None:
            return
        self.scene.faults.move_object(obj, xyzyaw)
        self.injected.append({"fault": "human-disturbance", "t": round(self.scene.robot.time(), 3), "object": obj,
                              "to": [round(v, 4) for v in xyzyaw]})


def unplaced_objects(scene: Any) -> list[str]:
    """Objects the task still has to handle (ground truth): blocks on the table, bricks not
    in any slot."""
    truth = scene.ground_truth()
    if scene.family == "pick-place":
        return sorted(k for k, v in truth.items() if v["concept"] == "block" and v["state"] == "on_table")
    if scene.family == "pyramid":
        slots = [np.asarray(T)[:3, 3] for T in scene.referee.area.slots().values()]
        return sorted(k for k, v in truth.items() if v["concept"] == "brick"
                      and min(np.linalg.norm(np.asarray(v["pose"])[:3, 3] - p) for p in slots) > 0.03)
    return []


def free_spot(scene: Any, obj: str, rng: np.random.Generator,
              clearance: float = SPOT_CLEARANCE) -> list[float] | None:
    """A seeded table spot (x, y, z, yaw) for `obj`, keeping how it rests, whose footprint
    is at least `clearance` (m) from every other object's footprint and from the pyramid
    area; None when 400 tries find none."""
    truth = scene.ground_truth()
    pose = np.asarray(truth[obj]["pose"])
    extent = np.asarray(truth[obj]["extent"])
    keep_out = [footprint(np.asarray(v["pose"]), v["extent"]) for k, v in truth.items()
                if k != obj and v["concept"] != "table"]
    area = scene.regions().get("pyramid_area")
    if area is not None:
        keep_out.append(footprint(np.asarray(area["pose"]), [*area["size"], 0.0]))
    for _ in range(400):
        x, y, yaw = rng.uniform(SPOT_X[0], SPOT_X[1]), rng.uniform(SPOT_Y[0], SPOT_Y[1]), rng.uniform(-np.pi, np.pi)
        moved = pose.copy()  # as SimWorld.set_xyzyaw will put it
        moved[:3, :3] = rot_z(yaw - yaw_of(pose)) @ pose[:3, :3]
        moved[:2, 3] = (x, y)
        outline = footprint(moved, extent)
        if all(footprint_gap(outline, other) >= clearance for other in keep_out):
            return [float(x), float(y), float(pose[2, 3]), float(yaw)]
    return None

"""The Brain: what the tree's nodes share in one run (robot, camera, S_t, G_t, M_t).

It is the only place that wires perception, reasoning, control and skills together, so
every node stays a thin adapter. It sees the world only through `Robot` and `Camera`.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Sequence

import numpy as np

from bt_arbrain import verification
from bt_arbrain.composition import CompositionError
from bt_arbrain.control import PandaKinematics
from bt_arbrain.errors import ArbrainError
from bt_arbrain.grounding import Grounder, GroundingError, bind_goal, make_single_call_planner
from bt_arbrain.perception import perceive
from bt_arbrain.perception.freshness import fresh_frame
from bt_arbrain.robot import Camera, Robot
from bt_arbrain.selection import Feasibility, PlanResult, SelectionError, SelectionReport, ik_reachable, plan
from bt_arbrain.selection.cost import PAPER_COST, CostModel, sequence_cost
from bt_arbrain.skills.context import SkillContext
from bt_arbrain.types import (
    RGBD,
    Condition,
    ExecutionRecord,
    GroundedGoal,
    GroundedTask,
    RobotState,
    RunState,
    SceneState,
)

#: A verified pyramid slot is undone only when plainly empty: no brick centre within
#: SLOT_GONE (m) of it, and nothing within SLOT_COVER (m, xy) of it more than SLOT_COVER_Z
#: (m) higher, which could hide one (a brick of the next level).
SLOT_GONE = 0.03
SLOT_COVER = 0.06
SLOT_COVER_Z = 0.02
#: The ablations a run may be asked for (`arbrain run --variant`).
ABLATIONS = ("full", "no-state-inference", "no-cost-selection", "open-loop", "single-call")


@dataclass
class BrainConfig:
    """Run settings. ablation: one of ABLATIONS (the paper's component ablations);
    observe_pose: [x, y, z, yaw] (m, rad, base frame) where the arm is out of the camera's
    view; clear_height (m): rise to this height before crossing the workspace;
    steps_per_tick: control periods a running skill advances per tick; time_limit_s:
    robot-clock seconds a run may take; seed: for the seeded-random selection ablation;
    llm_options: given to an LLM backend (e.g. an injected client in tests); cost_model:
    what selection minimises (the paper's α by default, `selection.cost_model`)."""

    planner: str = "rules"
    ablation: str = "full"
    observe_pose: tuple[float, float, float, float] = (0.25, 0.0, 0.45, 0.0)
    clear_height: float = 0.22
    steps_per_tick: int = 8
    time_limit_s: float = 900.0
    seed: int = 0
    llm_options: dict[str, Any] = field(default_factory=dict)
    cost_model: CostModel = PAPER_COST


class PlanningFailed(ArbrainError, RuntimeError):
    """Grounding, composition or selection found no plan; the message says why."""


class Brain:
    """Shared state of one run: `state` holds S_t, G_t and M_t (a RunState the run-level
    guards read); the methods perceive, plan and verify."""

    def __init__(self, robot: Robot, camera: Camera, command: str, config: BrainConfig,
                 grounder: Grounder | None) -> None:
        self.robot = robot
        self.camera = camera
        self.command = command
        self.config = config
        self.grounder = grounder
        self.kinematics = PandaKinematics.for_robot(robot)
        self.feasibility = Feasibility(ik_reachable(self.kinematics))  # caches IK across replans
        self.skill_ctx = SkillContext.create(robot, self.kinematics, steps_per_tick=config.steps_per_tick,
                                             perceive=self.perceive_scene, scene=lambda: self.state.scene)
        self.state = RunState()
        self.last_frame: RGBD | None = None  # the frame S_t was perceived from
        self._last_failure = ""

    # ---- the run state, by name --------------------------------------------------------
    @property
    def scene(self) -> SceneState | None:
        """S_t: the latest perceived scene."""
        return self.state.scene

    @property
    def task(self) -> GroundedTask | None:
        """G_t as first grounded: its goals define "complete"."""
        return self.state.task

    @property
    def active_task(self) -> GroundedTask | None:
        """The latest grounding (unverified goals only)."""
        return self.state.active_task

    @property
    def record(self) -> ExecutionRecord:
        """M_t: the verified goals, the actions run, the replans."""
        return self.state.record

    # ---- sensing -----------------------------------------------------------------
    def robot_state(self) -> RobotState:
        """Proprioception now (joints, gripper, end-effector pose by FK, force, clock)."""
        return self.skill_ctx.robot_state()

    def perceive_scene(self) -> SceneState:
        """Capture a frame taken no earlier than now (the arm holds while an older one comes)
        and refresh S_t, keeping object identities from the last one."""
        frame = fresh_frame(self.camera, self.robot, self.skill_ctx.hold_command())
        scene = perceive(frame, self.robot_state(), previous=self.state.scene)
        self.last_frame = frame
        if self.config.ablation == "no-state-inference":
            for obj in scene.objects.values():  # the ablation: every brick believed flat
                if obj.concept == "brick":
                    obj.state = "flat"
        self.state.scene = scene
        return scene

    def yield_arm(self) -> None:
        """After a failed action, hold the arm where it is measured rather than where it was
        last commanded: a motion that stalled against an object would otherwise keep
        pressing on it through the position controller."""
        q = self.robot.joint_positions()
        self.skill_ctx.q_command = q
        self.robot.command(q)

    # ---- reasoning ---------------------------------------------------------------
    def make_plan(self) -> PlanResult:
        """Ground, compose and select from the current scene and record (no motion).

        Raises PlanningFailed with the grounding / composition / selection reason."""
        if self.state.scene is None:
            raise PlanningFailed("no scene perceived yet")
        self.recheck_verified()
        if self.state.record.first_scene is None:
            self.state.record.first_scene = self.state.scene
        mode = "first" if self.config.ablation == "no-cost-selection" else "cost"
        try:
            if self.config.ablation == "single-call":
                result = self._single_call()
            else:
                result = plan(self.command, self.state.scene, self.state.record, self.grounder, mode=mode,
                              feasibility=self.feasibility, model=self.config.cost_model, seed=self.config.seed)
        except (GroundingError, CompositionError, SelectionError) as exc:
            raise PlanningFailed(str(exc)) from None
        self.state.task = self.state.task or result.task
        self.state.active_task = result.task
        return result

    def _single_call(self) -> PlanResult:
        """The single-call ablation: one LLM call from command and scene to the whole action
        sequence, costed but neither grounded into goals nor composed and selected. With no
        goals to verify, the run ends when the sequence does (the referee judges)."""
        planner = make_single_call_planner(self.config.planner, **self.config.llm_options)
        sequence = planner.plan(self.command, self.state.scene, self.state.record)
        sequence.cost, terms = sequence_cost(self.config.cost_model, self.skill_ctx.hand, sequence.actions)
        sequence.terms = {"d": terms.d, "theta": terms.theta, "g": terms.g}
        return PlanResult(GroundedTask(self.command, "single-call", []), sequence, SelectionReport("single-call"))

    def plan_installed(self, bindings: dict[str, dict[str, str]] | None = None) -> None:
        """A new plan starts: it was made from the latest scene, has touched nothing, has
        not failed, and decided these open roles of its goals."""
        self.state.planned_scene = self.state.scene
        self.state.touched = set()
        self.state.plan_failed = False
        self.state.bindings = dict(bindings or {})

    # ---- verification --------------------------------------------------------------
    def condition_context(self) -> verification.ConditionContext:
        """What a predicate sees now (the latest scene; no new perception)."""
        return verification.ConditionContext(robot=self.robot_state(), scene=self.state.scene,
                                             hand=self.skill_ctx.hand, task=self.state.active_task,
                                             outcome=self.skill_ctx.outcome, run=self.state)

    def check(self, name: str, args: dict[str, Any]) -> tuple[bool, str]:
        """Evaluate a verification predicate now; a failure is noted as the last one."""
        ok, reason = verification.evaluate(Condition(name, args), self.condition_context())
        if not ok:
            self.note_failure(f"{name}: {reason}")
        return ok, reason

    def bound_goal(self, goal_id: str) -> GroundedGoal | None:
        """A goal with its open roles as the record (verified goals) or the installed plan
        decided them; None for an unknown goal."""
        goal = self.state.goal(goal_id)
        binding = self.state.record.bindings.get(goal_id) or self.state.bindings.get(goal_id)
        return bind_goal(goal, binding) if goal is not None and goal.choices and binding else goal

    def verify_goal(self, goal_id: str) -> tuple[bool, str]:
        """Decide a grounded goal from the refreshed scene; record it (and the values its
        open roles took) when verified."""
        goal = self.bound_goal(goal_id)
        if goal is None or goal.verify is None:
            return False, f"goal {goal_id!r} has no verification condition"
        ok, reason = verification.evaluate(goal.verify, self.condition_context())
        if ok:
            self.state.record.mark_verified(goal_id)
            if goal_id in self.state.bindings:
                self.state.record.bindings[goal_id] = dict(self.state.bindings[goal_id])
        else:
            self.note_failure(f"goal {goal_id} not verified: {reason}")
        return ok, reason

    def recheck_verified(self) -> list[str]:
        """Un-verify, and return, the verified goals the latest scene plainly contradicts:
        their object is seen (not inferred or occluded) and the goal's check fails, e.g. a
        block knocked back out of the bowl, or it is not seen at all; a goal without a named
        object (a pyramid slot) when its spot is plainly empty (`_slot_plainly_empty`), e.g.
        the upper level knocked off. A slot merely out of view or a little off stays verified."""
        undone = []
        scene = self.state.scene
        for goal_id in list(self.state.record.verified_goals):
            goal = self.bound_goal(goal_id)
            if goal is None or goal.verify is None or scene is None:
                continue
            if not goal.target and goal.verify.name == "at_slot":
                if self._slot_plainly_empty(goal.verify.args["pose"]):
                    reason = f"no brick within {SLOT_GONE * 1000:.0f} mm of {goal.verify.args.get('slot', goal_id)}"
                    self.state.record.unmark_verified(goal_id)
                    self.note_failure(f"goal {goal_id} undone: {reason}")
                    undone.append(goal_id)
                continue
            obj = scene.objects.get(goal.target)
            if obj is not None and (obj.attrs.get("inferred") or obj.attrs.get("occluded")):
                continue
            # Not seen at all (perception keeps what something seen above could hide, flagged
            # occluded): it is gone from where it was verified, e.g. pushed over a bowl's rim.
            ok, reason = (False, f"{goal.target} is no longer seen") if obj is None else \
                verification.evaluate(goal.verify, self.condition_context())
            if not ok:
                self.state.record.unmark_verified(goal_id)
                self.note_failure(f"goal {goal_id} undone: {reason}")
                undone.append(goal_id)
        return undone

    def _slot_plainly_empty(self, pose: Sequence[float]) -> bool:
        """No brick's centre within SLOT_GONE of the slot's [x, y, z], and nothing seen above
        the slot that could hide one (an object within SLOT_COVER (m, xy) of it, higher)."""
        assert self.state.scene is not None
        target = np.asarray(pose[:3], dtype=float)
        for obj in self.state.scene.objects.values():
            if obj.concept == "brick" and float(np.linalg.norm(obj.position - target)) < SLOT_GONE:
                return False
            if (float(np.linalg.norm(obj.position[:2] - target[:2])) < SLOT_COVER
                    and obj.position[2] > target[2] + SLOT_COVER_Z):
                return False
        return True

    def note_failure(self, message: str) -> None:
        """Remember why the latest check or action failed (the replan's reason)."""
        self._last_failure = message

    def last_failure(self) -> str:
        return self._last_failure

    def task_complete(self) -> bool:
        """Every goal of G_t is verified from observation."""
        return self.state.complete()

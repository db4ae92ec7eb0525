"""The Brain: the run-time state the tree's nodes share (robot, camera, S_t, G_t, M_t).

It is the only place that wires perception, reasoning, control and skills together, so
every node stays a thin adapter. It sees the world only through `Robot` and `Camera`.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from bt_arbrain.robot import Camera, Robot
from bt_arbrain.types import ExecutionRecord, GroundedTask, RobotState, SceneState


@dataclass
class BrainConfig:
    """Run settings. observe_pose: [x, y, z, yaw] (m, rad, base frame) where the arm is out
    of the camera's view; steps_per_tick: control periods a running skill advances per tick."""

    planner: str = "rules"
    variant: str = "full"
    max_replans: int = 8
    observe_pose: tuple[float, float, float, float] = (0.25, 0.0, 0.45, 0.0)
    clear_height: float = 0.22  # m: rise to this height before crossing the workspace
    steps_per_tick: int = 8
    time_limit_s: float = 900.0
    seed: int = 0  # for the seeded-random selection ablation
    llm_options: dict[str, Any] = field(default_factory=dict)  # e.g. an injected client for tests


class PlanningFailed(RuntimeError):
    """Grounding, composition or selection found no plan; the message says why."""


class Brain:
    """Shared state of one run: the latest scene S_t, the task G_t and the record M_t."""

    def __init__(self, robot: Robot, camera: Camera, command: str, config: BrainConfig, grounder: Any) -> None:
        from bt_arbrain.control import PandaKinematics
        from bt_arbrain.selection import Feasibility, ik_reachable
        from bt_arbrain.skills.context import SkillContext

        self.robot = robot
        self.camera = camera
        self.command = command
        self.config = config
        self.grounder = grounder
        self.kinematics = PandaKinematics(robot.urdf_path(), ee_frame=robot.ee_frame)
        self.feasibility = Feasibility(ik_reachable(self.kinematics))  # caches IK across replans
        self.skill_ctx = SkillContext.create(robot, self.kinematics, steps_per_tick=config.steps_per_tick,
                                             perceive=self.perceive_scene)
        self.scene: SceneState | None = None
        self.task: GroundedTask | None = None  # G_t as first grounded: its goals define "complete"
        self.active_task: GroundedTask | None = None  # the latest grounding (unverified goals only)
        self.record = ExecutionRecord()
        self.plan_failed = False  # latched by the runner when the guarded plan fails
        self.planned_scene: SceneState | None = None  # S_t the installed plan was made from
        self.touched: set[str] = set()  # objects the installed plan's actions have acted on
        self.blackboard: dict[str, Any] = {}  # port values ("{key}" in tree files)
        self._last_failure = ""

    # ---- sensing -----------------------------------------------------------------
    def robot_state(self) -> RobotState:
        q = self.robot.joint_positions()
        return RobotState(q=q, gripper_width=self.robot.gripper_width(), ee_pose=self.kinematics.fk(q),
                          force=self.robot.contact_force(), stamp=self.robot.time())

    def perceive_scene(self) -> SceneState:
        """Capture a frame and refresh S_t, keeping object identities from the last one."""
        from bt_arbrain.perception import perceive

        rgbd = self.camera.capture()
        scene = perceive(rgbd, self.robot_state(), previous=self.scene)
        if self.config.variant == "no-state-inference":
            for obj in scene.objects.values():  # the ablation: every brick believed flat
                if obj.concept == "brick":
                    obj.state = "flat"
        self.scene = scene
        return scene

    def yield_arm(self) -> None:
        """After a failed action, hold the arm where it is measured rather than where it was
        last commanded: a motion that stalled against an object would otherwise keep
        pressing on it through the position controller."""
        q = self.robot.joint_positions()
        self.skill_ctx.q_command = q
        self.robot.command(q)

    # ---- reasoning ---------------------------------------------------------------
    def make_plan(self) -> Any:
        """Ground, compose and select from the current scene and record (no motion).

        Raises PlanningFailed with the grounding / composition / selection reason."""
        from bt_arbrain.composition import CompositionError
        from bt_arbrain.grounding import GroundingError
        from bt_arbrain.selection import SelectionError, plan

        if self.scene is None:
            raise PlanningFailed("no scene perceived yet")
        self.recheck_verified()
        variant = "no-cost-selection" if self.config.variant == "no-cost-selection" else "full"
        try:
            if self.config.variant == "single-call":
                result = self._single_call()
            else:
                result = plan(self.command, self.scene, self.record, self.grounder, variant=variant,
                              feasibility=self.feasibility, seed=self.config.seed)
        except (GroundingError, CompositionError, SelectionError) as exc:
            raise PlanningFailed(str(exc)) from None
        self.task = self.task or result.task
        self.active_task = result.task
        return result

    def _single_call(self) -> Any:
        """The single-call ablation: one LLM call from command and scene to the whole action
        sequence, costed but neither grounded into goals nor composed and selected. With no
        goals to verify, the run ends when the sequence does (the referee judges)."""
        from bt_arbrain.grounding import make_single_call_planner
        from bt_arbrain.selection.cost import CostModel, sequence_cost
        from bt_arbrain.selection.planner import PlanResult
        from bt_arbrain.selection.select import SelectionReport

        planner = make_single_call_planner(self.config.planner, **self.config.llm_options)
        sequence = planner.plan(self.command, self.scene, self.record)
        sequence.cost, terms = sequence_cost(CostModel(), self.skill_ctx.hand, sequence.actions)
        sequence.terms = {"d": terms.d, "theta": terms.theta, "g": terms.g}
        return PlanResult(GroundedTask(self.command, "single-call", []), sequence, SelectionReport("single-call"))

    def plan_installed(self) -> None:
        """A new plan starts: it was made from the latest scene and has touched nothing."""
        self.planned_scene = self.scene
        self.touched = set()

    # ---- verification --------------------------------------------------------------
    def condition_context(self) -> Any:
        from bt_arbrain.skills.conditions import ConditionContext

        return ConditionContext(robot=self.robot_state(), scene=self.scene, hand=self.skill_ctx.hand,
                                task=self.active_task, outcome=self.skill_ctx.outcome)

    def check(self, name: str, args: dict[str, Any]) -> tuple[bool, str]:
        """Evaluate a verification predicate now (run-level guards first, then skills')."""
        from bt_arbrain.skills import conditions

        from .conditions import BRAIN_CONDITIONS

        if name in BRAIN_CONDITIONS:
            ok, reason = BRAIN_CONDITIONS[name](self, **args)
        else:
            ok, reason = conditions.get(name)(self.condition_context(), **args)
        if not ok:
            self.note_failure(f"{name}: {reason}")
        return ok, reason

    def verify_goal(self, goal_id: str) -> tuple[bool, str]:
        """Decide a grounded goal from the refreshed scene; record it when verified."""
        from bt_arbrain.skills import conditions

        goals = [*(self.active_task.goals if self.active_task else []), *(self.task.goals if self.task else [])]
        goal = next((g for g in goals if g.id == goal_id), None)
        if goal is None or goal.verify is None:
            return False, f"goal {goal_id!r} has no verification condition"
        ok, reason = conditions.evaluate(goal.verify, self.condition_context())
        if ok:
            self.record.mark_verified(goal_id)
        else:
            self.note_failure(f"goal {goal_id} not verified: {reason}")
        return ok, reason

    def recheck_verified(self) -> list[str]:
        """Un-verify, and return, the verified goals the latest scene plainly contradicts:
        their object is seen (not inferred or occluded) and the goal's check fails, e.g. a
        block knocked back out of the bowl. Goals without a named object (a pyramid slot,
        whose brick may be hidden under the next level) are kept."""
        from bt_arbrain.skills import conditions

        undone = []
        goals = {g.id: g for g in [*(self.task.goals if self.task else []),
                                   *(self.active_task.goals if self.active_task else [])]}
        for goal_id in list(self.record.verified_goals):
            goal = goals.get(goal_id)
            obj = self.scene.objects.get(goal.target) if goal is not None and self.scene is not None else None
            if obj is None or goal.verify is None or obj.attrs.get("inferred") or obj.attrs.get("occluded"):
                continue
            ok, reason = conditions.evaluate(goal.verify, self.condition_context())
            if not ok:
                self.record.unmark_verified(goal_id)
                self.note_failure(f"goal {goal_id} undone: {reason}")
                undone.append(goal_id)
        return undone

    def note_failure(self, message: str) -> None:
        self._last_failure = message

    def last_failure(self) -> str:
        return self._last_failure

    def task_complete(self) -> bool:
        return self.task is not None and bool(self.task.goals) and all(
            self.record.is_verified(g.id) for g in self.task.goals
        )

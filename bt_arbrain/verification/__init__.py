"""Verification conditions nu: named, typed predicates over what the robot measures.

    from bt_arbrain import verification
    ok, reason = verification.evaluate(Condition("object_held", {"width": 0.04}), ctx)
    verification.get("ee_at_pose").signature()

One registry (`registry.py`) serves the plan's guards (each skill's conditions), the goals'
checks v_k and the run-level guards of the root tree. A predicate reads a
`ConditionContext` only: proprioception, the latest refreshed scene, the hand belief, the
last action's outcome and the run's state — never simulator ground truth.
"""
from . import arm, goals, grasp, run  # noqa: F401  (importing a module registers its predicates)
from .context import ConditionContext
from .observed import in_region
from .registry import (
                       ConditionArgumentError,
                       Predicate,
                       Result,
                       UnknownConditionError,
                       all_predicates,
                       evaluate,
                       get,
                       needs_scene,
                       predicate,
)

__all__ = ["ConditionArgumentError", "ConditionContext", "Predicate", "Result", "UnknownConditionError",
           "all_predicates", "evaluate", "get", "in_region", "needs_scene", "predicate"]

"""The node types of tree files, one class each with its manifest (`arbrain tree nodes`).

Importing this package registers them; the YAML builder looks them up by name.
"""
from .blackboard import SetBlackboard
from .composites import Parallel, Selector, Sequence
from .decorators import Inverter, Retry, SubTree, Timeout
from .goals import GoalsStillHold, TaskComplete, VerifyGoal
from .guard import Guard
from .perceive import Observe, Perceive, rise, rise_to_clearance
from .placeholders import GoalActions, PlanSlot
from .replan import DEFAULT_MAX_REPLANS, Replan
from .skill import SkillNode

__all__ = ["DEFAULT_MAX_REPLANS", "GoalActions", "GoalsStillHold", "Guard", "Inverter", "Observe", "Parallel",
           "Perceive", "PlanSlot", "Replan", "Retry", "Selector", "Sequence", "SetBlackboard", "SkillNode", "SubTree",
           "TaskComplete", "Timeout", "VerifyGoal", "rise", "rise_to_clearance"]

"""Stage 1 of the cerebellum: grounding Gamma(L, S_t, M_t) -> GroundedTask.

    from bt_arbrain.grounding import make_grounder
    task = make_grounder("rules").ground("put all blocks in the bowl", scene, record)

Grounders: "rules" (offline, the default), "anthropic" (Claude, tool use), "openai" (any
OpenAI-compatible chat endpoint). Every result passes `validate_task`.
"""
from .base import Grounder, GroundingError
from .factory import GROUNDERS, make_grounder
from .given import GivenTaskGrounder
from .goals import SlotSpec, bind_goal, make_goal, pyramid_slots
from .resolve import resolve_task
from .rules import RulesGrounder
from .schema import TASK_SCHEMA, task_from_json, task_to_json
from .sequence_schema import sequence_from_json, sequence_schema
from .single_call import SingleCallPlanner, make_single_call_planner
from .validate import validate_task

__all__ = ["GROUNDERS", "TASK_SCHEMA", "GivenTaskGrounder", "Grounder", "GroundingError", "RulesGrounder",
           "SingleCallPlanner", "SlotSpec", "bind_goal", "make_goal", "resolve_task", "make_grounder",
           "make_single_call_planner", "pyramid_slots", "sequence_from_json", "sequence_schema", "task_from_json",
           "task_to_json", "validate_task"]

"""Prefrontal cortex: cost model, feasibility, search and selection of a* = argmin J.

    from bt_arbrain.selection import plan, select, CostModel, Feasibility, ik_reachable
"""
from .cost import (
                   COST_MODELS,
                   PAPER_COST,
                   CostModel,
                   LinearCostModel,
                   PerSkillCostModel,
                   SkillTime,
                   cost_model,
                   sequence_cost,
                   sequence_terms,
)
from .feasibility import Feasibility, Workspace, ik_reachable
from .planner import PlanResult, plan
from .select import MODES, SelectionError, SelectionReport, select

__all__ = ["COST_MODELS", "MODES", "PAPER_COST", "CostModel", "Feasibility", "LinearCostModel", "PerSkillCostModel",
           "PlanResult", "SelectionError", "SelectionReport", "SkillTime", "Workspace", "cost_model", "ik_reachable",
           "plan", "select", "sequence_cost", "sequence_terms"]

"""Prefrontal cortex: cost model, feasibility, search and selection of a* = argmin J.

    from bt_arbrain.selection import plan, select, CostModel, Feasibility, ik_reachable
"""
from .cost import CostModel, sequence_cost, sequence_terms
from .feasibility import Feasibility, Workspace, ik_reachable
from .planner import PlanResult, plan
from .select import MODES, SelectionError, SelectionReport, select

__all__ = ["MODES", "CostModel", "Feasibility", "PlanResult", "SelectionError", "SelectionReport",
           "Workspace", "ik_reachable", "plan", "select", "sequence_cost", "sequence_terms"]

"""The atomic action library A_atom (paper, Methodology): one module per action.

    from bt_arbrain import skills
    Move = skills.get("move")               # UnknownSkillError (a KeyError) lists known names
    Move.validate(action)                   # SkillParameterError on bad xi / kappa
    Move.cost_terms(hand, action)           # CostTerms(d m, theta rad, g count)
    Move.predict(hand, action)              # the HandState it ends in
    Move.verification(action)               # [Condition(name, args)] -> bt_arbrain.verification
    Move.behaviour(action, ctx)             # a py_trees Behaviour (needs a SkillContext)

A new skill joins with one module defining a `Skill` subclass decorated with `@register`
and one import line below (see docs/skills.md; `push` is the worked example).
"""
from bt_arbrain.hand import HandState
from bt_arbrain.params import Param

from .base import CostTerms, Skill, SkillParameterError
from .registry import UnknownSkillError, all_skills, describe, get, names, register

# Importing a skill module registers it; the order is the library's listing order.
# isort: off
from . import move, descend, rotate, close, lift, release  # noqa: E402,F401  (the paper's six, in its order)
from . import push  # noqa: E402,F401  (a new action: one module, no brain change)
# isort: on

__all__ = [
    "CostTerms", "HandState", "Param", "Skill", "SkillParameterError", "UnknownSkillError",
    "all_skills", "describe", "get", "names", "register",
]

"""Family command sets: commands written beside the goals they expect (the referee's side).

Each family's set is seeded: a seed and a category give one trial (scene options, the
command, the expected goals in the goal language). Nothing here reads the brain's
grounding; the expectation is what a careful person means by the sentence.
"""
from .tabletop import CATEGORIES, TARGET_CATEGORIES, Category, TabletopTrial, tabletop_trial, tabletop_trials

__all__ = ["CATEGORIES", "TARGET_CATEGORIES", "Category", "TabletopTrial", "tabletop_trial", "tabletop_trials"]

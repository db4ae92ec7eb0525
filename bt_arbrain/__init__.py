"""bt_arbrain: ActionReasoning 2.0 as a behaviour-tree executor.

The hierarchy (paper, Methodology): perception -> grounding -> composition -> selection ->
verified execution. See docs/ for each part.
"""
__version__ = "0.1.0"

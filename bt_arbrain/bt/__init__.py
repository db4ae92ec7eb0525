"""Behaviour-tree layer: plan compiler, tree YAML, node types and their manifests, ports,
guards, replanning, live view, transition log, runner (docs/trees.md).

    from bt_arbrain.bt import Brain, BrainConfig, Runner, load_tree
"""
from .brain import ABLATIONS, Brain, BrainConfig, PlanningFailed
from .compiler import compile_plan, trees_dir
from .log import TransitionLog
from .manifest import NodeManifest, node_types
from .runner import Runner, RunOutcome
from .spec import NodeSpec, TreeError
from .view import TreeView
from .yaml_io import dump_tree, load_tree, outline, save_tree

__all__ = ["ABLATIONS", "Brain", "BrainConfig", "NodeManifest", "NodeSpec", "PlanningFailed", "RunOutcome", "Runner",
           "TransitionLog", "TreeError", "TreeView", "compile_plan", "dump_tree", "load_tree", "node_types", "outline",
           "save_tree", "trees_dir"]

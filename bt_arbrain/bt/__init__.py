"""Behaviour-tree layer: plan compiler, tree YAML, guards, replanning, live view, runner."""

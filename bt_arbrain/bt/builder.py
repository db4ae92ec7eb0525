"""NodeSpec -> live py_trees behaviours, through the node classes' manifests."""
from __future__ import annotations

from itertools import count

import py_trees

from . import nodes  # noqa: F401  (registers the node types)
from .context import BuildContext
from .manifest import node_type
from .spec import NodeSpec, fail


def build(spec: NodeSpec, ctx: BuildContext) -> py_trees.behaviour.Behaviour:
    """The behaviour tree of a validated spec: each node's class builds it from its spec
    and its built children. A SubTree's children are built in a blackboard scope of their
    own (its remap links the two)."""
    return _build(spec, ctx, count(1))


def _build(spec: NodeSpec, ctx: BuildContext, subtrees: count) -> py_trees.behaviour.Behaviour:
    cls = node_type(spec.type)
    if cls is None:
        raise fail(spec, "type", f"unknown node type {spec.type!r}")
    inner = ctx
    if spec.type == "SubTree":
        inner = ctx.within(ctx.scope.enter(f"sub{next(subtrees)}", dict(spec.params.get("remap") or {}), spec.where))
    children = [_build(child, inner, subtrees) for child in spec.children]
    return cls.build(spec, children, ctx)

"""Tree YAML: load (with file:line for every error), include, remap, and save.

The file is parsed by PyYAML's SafeLoader (`yaml.compose`, the node graph behind
`yaml.safe_load`) so that every mapping keeps its line number; scalars are built by the
safe constructor only. Format: docs/trees.md.
"""
from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml

from .registry import NODE_TYPES, PORT, TreeError, validate
from .spec import NodeSpec

_STRUCTURE_KEYS = ("type", "name", "children", "child")
_MAX_INCLUDE_DEPTH = 16


def load_tree(path: str | Path) -> NodeSpec:
    """Load, expand includes and validate a tree file; TreeError on any problem."""
    spec = _load_file(Path(path), depth=0)
    validate(spec)
    return spec


def _load_file(path: Path, depth: int) -> NodeSpec:
    if depth > _MAX_INCLUDE_DEPTH:
        raise TreeError(f"{path}: include: includes nested deeper than {_MAX_INCLUDE_DEPTH} (a cycle?)")
    try:
        text = path.read_text()
    except OSError as exc:
        raise TreeError(f"{path}: cannot read tree file ({exc.strerror})") from None
    try:
        doc = yaml.compose(text, Loader=yaml.SafeLoader)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        line = f":{mark.line + 1}" if mark else ""
        raise TreeError(f"{path}{line}: yaml: {getattr(exc, 'problem', exc)}") from None
    if not isinstance(doc, yaml.MappingNode):
        raise TreeError(f"{path}:1: root: a tree file is a mapping with a 'root' key")
    top = {k.value: (k, v) for k, v in doc.value}
    if "root" not in top:
        raise TreeError(f"{path}:{doc.start_mark.line + 1}: root: missing the 'root' key")
    return _node(top["root"][1], path, depth)


def _where(path: Path, node: yaml.Node) -> str:
    return f"{path}:{node.start_mark.line + 1}"


def _node(ynode: yaml.Node, path: Path, depth: int) -> NodeSpec:
    if not isinstance(ynode, yaml.MappingNode):
        raise TreeError(f"{_where(path, ynode)}: node: a tree node is a mapping with a 'type'")
    fields: dict[str, tuple[yaml.Node, yaml.Node]] = {}
    for k, v in ynode.value:
        if k.value in fields:
            raise TreeError(f"{_where(path, k)}: {k.value}: duplicate key")
        fields[k.value] = (k, v)
    if "type" not in fields:
        raise TreeError(f"{_where(path, ynode)}: type: missing node type")
    type_name = _plain(fields["type"][1])
    source = _where(path, ynode)
    params = {key: _plain(v) for key, (_, v) in fields.items() if key not in _STRUCTURE_KEYS}
    name = _plain(fields["name"][1]) if "name" in fields else ""
    if type_name == "SubTree":
        return _include(params, path, source, depth, name)
    children: list[NodeSpec] = []
    if "children" in fields:
        seq = fields["children"][1]
        if not isinstance(seq, yaml.SequenceNode):
            raise TreeError(f"{_where(path, seq)}: children: expected a list of nodes")
        children = [_node(c, path, depth) for c in seq.value]
    if "child" in fields:
        children.append(_node(fields["child"][1], path, depth))
    return NodeSpec(str(type_name), str(name), params, children, source)


def _include(params: dict[str, Any], path: Path, source: str, depth: int, name: str) -> NodeSpec:
    """Expand a SubTree: load the included file and rename its ports by `remap`."""
    stub = NodeSpec("SubTree", name, params, [], source)
    validate(stub)
    target = (path.parent / params["include"]).resolve()
    if not target.exists():
        raise TreeError(f"{source}: include: file not found: {params['include']}")
    inner = _load_file(target, depth + 1)
    remap = params.get("remap") or {}
    for key, value in remap.items():
        if not isinstance(value, str):
            raise TreeError(f"{source}: remap.{key}: expected an outer blackboard key, got {value!r}")
    for node in inner.walk():
        node.params = {k: _remap(v, remap) for k, v in node.params.items()}
    if name:
        inner.name = name
    return inner


def _remap(value: Any, remap: dict[str, str]) -> Any:
    if isinstance(value, str):
        m = PORT.match(value)
        return "{" + remap.get(m.group(1), m.group(1)) + "}" if m else value
    if isinstance(value, dict):
        return {k: _remap(v, remap) for k, v in value.items()}
    if isinstance(value, list):
        return [_remap(v, remap) for v in value]
    return value


_CONSTRUCTOR = yaml.SafeLoader("")


def _plain(node: yaml.Node) -> Any:
    """A YAML node as plain Python data, built by the safe constructor."""
    return _CONSTRUCTOR.construct_object(node, deep=True)


def dump_tree(spec: NodeSpec, command: str = "") -> str:
    """YAML text of a spec; `load_tree` of it gives an equal spec. `command` is kept so
    `arbrain exec` can ground the same goals the plan was made for."""
    header = "# bt_arbrain tree (docs/trees.md)\n"
    data: dict[str, Any] = {"command": command} if command else {}
    data["root"] = spec.to_data()
    return header + yaml.safe_dump(data, sort_keys=False, default_flow_style=None, width=100)


def save_tree(spec: NodeSpec, path: str | Path, command: str = "") -> None:
    Path(path).write_text(dump_tree(spec, command))


def read_command(path: str | Path) -> str:
    """The `command` a saved tree was compiled for ("" when it names none)."""
    data = yaml.safe_load(Path(path).read_text())
    command = data.get("command", "") if isinstance(data, dict) else ""
    return command if isinstance(command, str) else ""


def outline(spec: NodeSpec, unicode: bool = True) -> str:
    """A static view of a tree file: one line per node with its type and key parameters."""
    branch, last, pipe, gap = ("├── ", "└── ", "│   ", "    ") if unicode else ("+-- ", "`-- ", "|   ", "    ")
    lines: list[str] = []

    def visit(node: NodeSpec, prefix: str, tail: str) -> None:
        shown = {k: v for k, v in node.params.items() if k in ("memory", "condition", "kind", "target", "goal", "seconds",
                                                                "attempts", "max_replans", "policy")}
        extra = " ".join(f"{k}={v}" for k, v in shown.items())
        label = f"{node.type}" + (f" \"{node.name}\"" if node.name else "") + (f" [{extra}]" if extra else "")
        lines.append(prefix + tail + label)
        child_prefix = "" if not tail else prefix + (gap if tail == last else pipe)
        for i, child in enumerate(node.children):
            visit(child, child_prefix, last if i == len(node.children) - 1 else branch)

    visit(spec, "", "")
    return "\n".join(lines)


__all__ = ["load_tree", "dump_tree", "save_tree", "read_command", "outline", "TreeError", "NODE_TYPES"]

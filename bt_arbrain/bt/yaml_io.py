"""Tree YAML: load (with file:line for every error), include, and save.

The file is parsed by a safe loader (`safe_yaml.compose`, the node graph behind
`yaml.safe_load`, libyaml's where PyYAML has it) so that every mapping keeps its line
number; scalars are built by the safe constructor only. A SubTree stays a node of the spec, the included file's root its
child. Format: docs/trees.md.
"""
from __future__ import annotations

import re
from pathlib import Path
from typing import Any

import yaml

from .. import safe_yaml
from . import nodes  # noqa: F401  (registers the node types the files name)
from .manifest import node_type
from .spec import NodeSpec, TreeError
from .validation import check_flow, validate

_STRUCTURE_KEYS = ("type", "name", "children", "child")
_FILE_KEYS = ("root", "command", "ports")
_MAX_INCLUDE_DEPTH = 16


def load_tree(path: str | Path) -> NodeSpec:
    """Load, include and validate a tree file, its data flow included (a file's declared
    input `ports` count as written); TreeError on any problem."""
    spec = _load_file(Path(path), depth=0)
    validate(spec)
    check_flow(spec, provided=frozenset(spec.ports))
    return spec


def _load_file(path: Path, depth: int) -> NodeSpec:
    if depth > _MAX_INCLUDE_DEPTH:
        raise TreeError(f"{path}: include: includes nested deeper than {_MAX_INCLUDE_DEPTH} (a cycle?)")
    try:
        text = path.read_text()
    except OSError as exc:
        raise TreeError(f"{path}: cannot read tree file ({exc.strerror})") from None
    try:
        doc = safe_yaml.compose(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        line = f":{mark.line + 1}" if mark else ""
        raise TreeError(f"{path}{line}: yaml: {getattr(exc, 'problem', exc)}") from None
    if not isinstance(doc, yaml.MappingNode):
        raise TreeError(f"{path}:1: root: a tree file is a mapping with a 'root' key")
    top = {k.value: (k, v) for k, v in doc.value}
    if "root" not in top:
        raise TreeError(f"{path}:{doc.start_mark.line + 1}: root: missing the 'root' key")
    for key, (knode, _) in top.items():
        if key not in _FILE_KEYS:
            raise TreeError(f"{_where(path, knode)}: {key}: unknown top-level key (known: {', '.join(_FILE_KEYS)})")
    root = _node(top["root"][1], path, depth)
    if "ports" in top:
        ports = _construct(top["ports"][1], path, "ports")
        if not isinstance(ports, dict) or not all(isinstance(k, str) and k.isidentifier() for k in ports):
            raise TreeError(f"{_where(path, top['ports'][1])}: ports: a mapping of input port names to descriptions")
        root.ports = {k: str(v or "") for k, v in ports.items()}
    return root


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
    type_name = _construct(fields["type"][1], path, "type")
    source = _where(path, ynode)
    params = {key: _construct(v, path, key) for key, (_, v) in fields.items() if key not in _STRUCTURE_KEYS}
    name = _construct(fields["name"][1], path, "name") if "name" in fields else ""
    if type_name == "SubTree":
        if "children" in fields or "child" in fields:
            raise TreeError(f"{source}: child: a SubTree's child is the file it includes")
        return _include(params, path, source, depth, str(name))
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
    """A SubTree node whose child is the included file's root (its keys scoped apart)."""
    stub = NodeSpec("SubTree", name, params, [], source)
    include = params.get("include")
    if not isinstance(include, str):
        raise TreeError(f"{source}: include: expected the path of a tree file, got {include!r}")
    target = (path.parent / include).resolve()
    if not target.exists():
        raise TreeError(f"{source}: include: file not found: {include}")
    stub.children = [_load_file(target, depth + 1)]
    return stub


_CONSTRUCTOR = yaml.SafeLoader("")


def _construct(node: yaml.Node, path: Path, key: str) -> Any:
    """A YAML node as plain Python data, built by the safe constructor: a tag it does not
    know (!!python/object, ...) is a TreeError naming it, for a tree file is data."""
    try:
        return _CONSTRUCTOR.construct_object(node, deep=True)
    except yaml.constructor.ConstructorError as exc:
        mark = exc.problem_mark or node.start_mark
        found = re.search(r"tag '([^']+)'", exc.problem or "")
        tag = (found.group(1) if found else node.tag).replace("tag:yaml.org,2002:", "!!")
        raise TreeError(f"{path}:{mark.line + 1}: {key}: the tag {tag} is not allowed: a tree file is plain data "
                        f"(numbers, strings, lists, mappings)") from None


def dump_tree(spec: NodeSpec, command: str = "") -> str:
    """YAML text of a spec; `load_tree` of it gives an equal spec. `command` is kept so
    `arbrain exec` can ground the same goals the plan was made for."""
    header = "# bt_arbrain tree (docs/trees.md)\n"
    data: dict[str, Any] = {"command": command} if command else {}
    if spec.ports:
        data["ports"] = dict(spec.ports)
    data["root"] = to_data(spec)
    return header + yaml.safe_dump(data, sort_keys=False, default_flow_style=None, width=100)


def to_data(spec: NodeSpec) -> dict[str, Any]:
    """The YAML mapping of a node (see docs/trees.md); a SubTree is written as its include."""
    data: dict[str, Any] = {"type": spec.type}
    if spec.name:
        data["name"] = spec.name
    data.update(spec.params)
    cls = node_type(spec.type)
    if spec.children and spec.type != "SubTree":
        if cls is not None and cls.manifest.arity == "decorator":
            data["child"] = to_data(spec.children[0])
        else:
            data["children"] = [to_data(c) for c in spec.children]
    return data


def save_tree(spec: NodeSpec, path: str | Path, command: str = "") -> None:
    Path(path).write_text(dump_tree(spec, command))


def read_command(path: str | Path) -> str:
    """The `command` a saved tree was compiled for ("" when it names none)."""
    data = safe_yaml.load(Path(path).read_text())
    command = data.get("command", "") if isinstance(data, dict) else ""
    return command if isinstance(command, str) else ""


#: The parameters an outline shows beside a node's type and name.
OUTLINED_PARAMS = ("memory", "condition", "kind", "target", "goal", "seconds", "attempts", "max_replans", "policy",
                   "include")


def outline(spec: NodeSpec, unicode: bool = True) -> str:
    """A static view of a tree file: one line per node with its type and key parameters."""
    branch, last, pipe, gap = ("├── ", "└── ", "│   ", "    ") if unicode else ("+-- ", "`-- ", "|   ", "    ")
    lines: list[str] = []

    def visit(node: NodeSpec, prefix: str, tail: str) -> None:
        shown = {k: v for k, v in node.params.items() if k in OUTLINED_PARAMS}
        extra = " ".join(f"{k}={v}" for k, v in shown.items())
        label = f"{node.type}" + (f" \"{node.name}\"" if node.name else "") + (f" [{extra}]" if extra else "")
        lines.append(prefix + tail + label)
        child_prefix = "" if not tail else prefix + (gap if tail == last else pipe)
        for i, child in enumerate(node.children):
            visit(child, child_prefix, last if i == len(node.children) - 1 else branch)

    visit(spec, "", "")
    return "\n".join(lines)


__all__ = ["dump_tree", "load_tree", "outline", "read_command", "save_tree", "to_data"]

"""The package's layering, read from the source: no import circles (module-level imports
and imports inside functions alike), imports inside functions only for heavy optional
backends, and the brain never importing the simulator or pybullet."""
from __future__ import annotations

import ast
from collections import defaultdict
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
#: Repository folders and the package names they install as (pyproject's package-dir).
PACKAGES = {"bt_arbrain": ROOT / "bt_arbrain", "bt_arbrain.sim": ROOT / "sim", "bt_arbrain.skills": ROOT / "skills"}
#: What may be imported inside a function, and why: optional backends that are slow to
#: import or not installed everywhere, used only on the paths that need them.
LAZY_ALLOWED = {
    "anthropic": "LLM backend, 1-3 s to import",
    "httpx": "HTTP client of the OpenAI-compatible backend",
    "imageio": "video writer, only with --record",
    "rerun": "Rerun recordings (an optional extra), only with --rerun",
    "ray": "Ray campaigns (an optional extra), only with --ray",
    "pylibfranka": "the Franka arm (an optional extra), only with --robot franka",
    "pyrealsense2": "the RealSense camera (an optional extra), only with --camera realsense",
    "imageio.v2": "video writer, only with --record",
    "matplotlib": "plots of a campaign report",
    "matplotlib.pyplot": "plots of a campaign report",
    "daqp": "QP solver backend: only the chosen one is imported",
    "osqp": "QP solver backend: only the chosen one is imported",
    "scipy.sparse": "the OSQP backend's matrices",
    "qpsolvers": "QP solver backend: only the chosen one is imported",
}
#: (module, import) pairs justified by what the module is for.
LAZY_PAIRS = {("bt_arbrain.sim._quiet", "pybullet")}  # imported with its banner sent to /dev/null
#: The command line loads each subcommand's module when that subcommand runs, so
#: `arbrain --help` and `arbrain tree validate` do not pay for pybullet and pinocchio.
LAZY_MODULES = {"bt_arbrain.cli", "bt_arbrain.cli_hardware"}
#: The brain: everything but the simulator, the evaluation harness and the command line.
NOT_BRAIN = ("bt_arbrain.sim", "bt_arbrain.eval", "bt_arbrain.cli")


def modules() -> dict[str, Path]:
    out = {}
    for package, folder in PACKAGES.items():
        for path in folder.rglob("*.py"):
            parts = list(path.relative_to(folder).with_suffix("").parts)
            if parts[-1] == "__init__":
                parts = parts[:-1]
            out[".".join([package, *parts])] = path
    return out


MODULES = modules()


def _resolve(module: str, node: ast.ImportFrom) -> list[str]:
    """The project modules an import-from names (a submodule, else the package)."""
    if node.level:
        base = module.split(".") if MODULES[module].name == "__init__.py" else module.split(".")[:-1]
        base = base[: len(base) - (node.level - 1)]
        target = ".".join(base + ([node.module] if node.module else []))
    else:
        target = node.module or ""
    out = []
    for alias in node.names:
        if f"{target}.{alias.name}" in MODULES:
            out.append(f"{target}.{alias.name}")
        elif target in MODULES:
            out.append(target)
    return out


def imports() -> tuple[dict[str, set[str]], list[tuple[str, str, int]], dict[str, set[str]]]:
    """(project import graph, function-level imports (module, imported, line), every
    top-level name each module imports, third-party included)."""
    graph: dict[str, set[str]] = defaultdict(set)
    lazy: list[tuple[str, str, int]] = []
    external: dict[str, set[str]] = defaultdict(set)

    def visit(module: str, node: ast.AST, in_function: bool) -> None:
        for child in ast.iter_child_nodes(node):
            inner = in_function or isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef))
            if isinstance(child, ast.Import):
                for alias in child.names:
                    external[module].add(alias.name)
                    if in_function:
                        lazy.append((module, alias.name, child.lineno))
                    target = alias.name
                    while target and target not in MODULES:
                        target = target.rpartition(".")[0]
                    if target:
                        graph[module].add(target)
            elif isinstance(child, ast.ImportFrom):
                name = ("." * child.level) + (child.module or "")
                external[module].add(name)
                if in_function:
                    lazy.append((module, name, child.lineno))
                graph[module].update(_resolve(module, child))
            visit(module, child, inner)

    for module, path in MODULES.items():
        visit(module, ast.parse(path.read_text()), False)
        graph[module].discard(module)
    return graph, lazy, external


def cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """Strongly connected components with more than one module (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on: set[str] = set()
    out: list[list[str]] = []

    def strong(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in graph.get(v, ()):
            if w not in index:
                strong(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    for v in sorted(MODULES):
        if v not in index:
            strong(v)
    return out


def package_of(module: str) -> str:
    """bt_arbrain.grounding.rules -> bt_arbrain.grounding; top-level modules stay."""
    parts = module.split(".")
    return ".".join(parts[:3]) if parts[:2] in (["bt_arbrain", "sim"], ["bt_arbrain", "skills"]) and len(parts) > 2 \
        else ".".join(parts[:2])


GRAPH, LAZY, EXTERNAL = imports()


def test_no_module_imports_itself_round_a_circle():
    assert cycles(GRAPH) == []


def test_no_two_parts_of_the_brain_import_each_other():
    """Package level: grounding and composition, say, may not lean on each other."""
    packages: dict[str, set[str]] = defaultdict(set)
    for module, deps in GRAPH.items():
        packages[package_of(module)].update(package_of(d) for d in deps if package_of(d) != package_of(module))
    assert cycles(packages) == []


def test_imports_inside_functions_are_only_heavy_optional_backends():
    unjustified = [f"{m}:{line}: {name}" for m, name, line in LAZY
                   if m not in LAZY_MODULES and name not in LAZY_ALLOWED and (m, name) not in LAZY_PAIRS]
    assert unjustified == []


def test_the_brain_never_imports_the_simulator_or_pybullet():
    brain = [m for m in MODULES if not m.startswith(NOT_BRAIN)]
    offending = [(m, name) for m in brain for name in EXTERNAL[m]
                 if name.split(".")[0] == "pybullet" or name.startswith("bt_arbrain.sim")
                 or any(d.startswith("bt_arbrain.sim") for d in GRAPH[m])]
    assert offending == []

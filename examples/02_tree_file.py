"""Load a tree file, validate it and show it; then break it and read the error.

Tree files are data: every node type is declared once (its manifest) and files are
checked against the manifests before anything runs. Errors say file:line: key: reason.

    python examples/02_tree_file.py
"""
from __future__ import annotations

import tempfile
from pathlib import Path

from bt_arbrain.bt import TreeError, load_tree, node_types, outline, trees_dir


def main() -> None:
    root = load_tree(trees_dir() / "root.yaml")
    print(outline(root))
    used = {node.type for node in root.walk()}
    for cls in node_types():
        if cls.manifest.name in used:
            print("\n" + cls.manifest.describe())
    with tempfile.TemporaryDirectory() as folder:
        broken = Path(folder) / "broken.yaml"
        broken.write_text("root:\n  type: Sequence\n  memory: true\n  children:\n"
                          "    - type: Skill\n      kind: teleport\n")
        try:
            load_tree(broken)
        except TreeError as exc:
            print(f"\n{exc}")


if __name__ == "__main__":
    main()

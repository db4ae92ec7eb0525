"""The code version a trial record carries: the package version and a digest of the source
and data files that define a trial (the brain, the simulator, the skills, the trees), so a
campaign folder never silently mixes results of different code."""
from __future__ import annotations

import hashlib
from functools import lru_cache
from pathlib import Path

import bt_arbrain
from bt_arbrain import sim, skills, trees

#: File kinds whose content defines what a trial does.
SOURCES = ("*.py", "*.yaml", "*.json", "*.lark")


@lru_cache(maxsize=1)
def code_version() -> str:
    """"<package version>+<12 hex digits>": the digest of every source file's path and
    content in the installed package (the same for a checkout and its wheel)."""
    digest = hashlib.sha256()
    parts = [Path(p.__file__).resolve().parent for p in (sim, skills, trees)]  # hashed on their own
    for package in (bt_arbrain, sim, skills, trees):
        root = Path(package.__file__).resolve().parent
        for pattern in SOURCES:
            for path in sorted(root.rglob(pattern)):
                inside_a_part = package is bt_arbrain and any(path.is_relative_to(part) for part in parts)
                if "__pycache__" in path.parts or inside_a_part:
                    continue
                digest.update(f"{package.__name__}/{path.relative_to(root).as_posix()}\n".encode())
                digest.update(path.read_bytes())
    return f"{bt_arbrain.__version__}+{digest.hexdigest()[:12]}"

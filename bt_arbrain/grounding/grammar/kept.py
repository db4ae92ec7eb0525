"""An object built once and kept on disk between runs, in the user's cache folder.

Used for the built command parser (`grammar.parser`): building it costs about 0.15 s of
every run's time to its first motion, unpickling it a few milliseconds. A kept file is
named by a hash of everything the object was built from, written atomically, and
anything wrong with it (missing, unreadable, of another type) means building it again;
a folder that cannot be written only means the next run builds it too.

Modules are pickled by name (lark's lexer configuration holds the `re` module).
"""
from __future__ import annotations

import gc
import hashlib
import importlib
import io
import os
import pickle
import tempfile
import types
from pathlib import Path
from typing import Any, Callable, TypeVar

T = TypeVar("T")


def cache_dir() -> Path:
    """$XDG_CACHE_HOME/bt_arbrain, else ~/.cache/bt_arbrain."""
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "bt_arbrain"


def kept_path(name: str, sources: tuple[str, ...]) -> Path:
    """The file that keeps `name` built from `sources` (any change to one is another file)."""
    key = hashlib.sha256("\0".join(sources).encode()).hexdigest()[:16]
    return cache_dir() / f"{name}-{key}.pickle"


def load_or_build(name: str, sources: tuple[str, ...], build: Callable[[], T], kind: type) -> T:
    """The object kept for (name, sources) when it reads back as a `kind`; else `build()`,
    kept for the next run."""
    path = kept_path(name, sources)
    collecting = gc.isenabled()
    gc.disable()  # unpickling makes many small objects, none of them garbage: no collections
    try:
        obj = _Unpickler(io.BytesIO(path.read_bytes())).load()
        if isinstance(obj, kind):
            return obj
    except Exception:  # noqa: BLE001 - any unreadable file is built again
        pass
    finally:
        if collecting:
            gc.enable()
    obj = build()
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        with tempfile.NamedTemporaryFile(dir=path.parent, delete=False, suffix=".tmp") as tmp:
            _Pickler(tmp, protocol=pickle.HIGHEST_PROTOCOL).dump(obj)
        os.replace(tmp.name, path)
    except OSError:  # a read-only home: the next run builds it again
        pass
    return obj


class _Pickler(pickle.Pickler):
    def persistent_id(self, obj: Any) -> Any:
        return ("module", obj.__name__) if isinstance(obj, types.ModuleType) else None


class _Unpickler(pickle.Unpickler):
    def persistent_load(self, pid: Any) -> Any:
        kind, name = pid
        if kind != "module":
            raise pickle.UnpicklingError(f"unknown persistent id {kind!r}")
        return importlib.import_module(name)

"""Loads the concept models of `concepts.yaml` (colour ranges, heights, catalog priors)."""
from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path
from typing import Any, Iterable

import numpy as np

from .. import catalog, safe_yaml
from .errors import PerceptionError

CONCEPTS_FILE = Path(__file__).with_name("concepts.yaml")
KINDS = ("box", "bowl", "board", "ink", "area", "round")


@dataclass(frozen=True)
class ConceptModel:
    """One concept: how to find it (HSV ranges per colour name, height band in m above the
    table) and what it is (kind, catalog box model for boxes, id template and per-colour
    id exceptions, yaw symmetry, how many boxes of its kind it may hide beneath it)."""

    name: str
    kind: str
    id_template: str
    colors: dict[str, np.ndarray]  # colour name -> (n_ranges, 6) [h,s,v lo, h,s,v hi]
    height: tuple[float, float]
    model: catalog.BoxModel | None = None
    symmetry: int = 1
    ids: dict[str, str] = field(default_factory=dict)
    stack: int = 0

    def template(self, color: str) -> str:
        """The id template of an instance of this colour ("{color}_bowl", or "bowl" for white)."""
        return self.ids.get(color, self.id_template)


@dataclass(frozen=True)
class PerceptionConfig:
    """The whole concept file: plane-fit and segmentation settings plus concept models;
    white_balance: the table's reference colour ("table_rgb", RGB 0-255) and the largest
    per-channel gain ("max_gain"), or None to take frames as they come."""

    plane: dict[str, float]
    segmentation: dict[str, float]
    concepts: dict[str, ConceptModel]
    white_balance: dict[str, Any] | None = None

    def resolve(self, names: Iterable[str] | None) -> list[ConceptModel]:
        """Concept models for `names` (all when None); PerceptionError on an unknown name."""
        if names is None:
            return list(self.concepts.values())
        names = list(names)
        unknown = sorted(set(names) - set(self.concepts))
        if unknown:
            raise PerceptionError(f"unknown concept(s) {unknown}; known: {sorted(self.concepts)}")
        return [self.concepts[n] for n in dict.fromkeys(names)]


def _ranges(raw: Any) -> np.ndarray:
    return np.asarray(raw, dtype=np.uint8).reshape(-1, 6)


def _colors(name: str, raw: Any, palette: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """A concept's colours: a list of palette names, or a mapping name -> ranges."""
    if isinstance(raw, dict):
        return {c: _ranges(r) for c, r in raw.items()}
    missing = [c for c in raw if c not in palette]
    if missing:
        raise PerceptionError(f"concept {name!r}: colour(s) {missing} not in the palette {sorted(palette)}")
    return {c: palette[c] for c in raw}


def _concept(name: str, raw: dict[str, Any], palette: dict[str, np.ndarray]) -> ConceptModel:
    kind = raw["kind"]
    if kind not in KINDS:
        raise PerceptionError(f"concept {name!r}: kind {kind!r} not in {KINDS}")
    model = getattr(catalog, raw["model"]) if "model" in raw else None
    if kind == "box" and not isinstance(model, catalog.BoxModel):
        raise PerceptionError(f"concept {name!r}: a box needs a catalog BoxModel, got {raw.get('model')!r}")
    lo, hi = raw["height"]
    return ConceptModel(name, kind, raw["id"], _colors(name, raw["colors"], palette), (float(lo), float(hi)), model,
                        int(raw.get("symmetry", 1)), {str(k): str(v) for k, v in (raw.get("ids") or {}).items()},
                        int(raw.get("stack", 0)))


@lru_cache(maxsize=4)
def load_config(path: str | Path = CONCEPTS_FILE) -> PerceptionConfig:
    """Parse a concept file (safe YAML, data only); cached per path."""
    raw = safe_yaml.load(Path(path).read_text())
    palette = {c: _ranges(r) for c, r in (raw.get("palette") or {}).items()}
    concepts = {name: _concept(name, c, palette) for name, c in raw["concepts"].items()}
    balance = raw.get("white_balance")
    return PerceptionConfig(dict(raw["plane"]), dict(raw["segmentation"]), concepts,
                            dict(balance) if balance else None)

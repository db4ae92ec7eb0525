"""The campaign's trial store: one JSON record per line in `trials.jsonl`.

Records are appended as trials finish and forced to disk, so an interrupted campaign keeps
every finished trial; a record is identified by its `TrialKey`.
"""
from __future__ import annotations

import json
import os
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Iterator

TRIALS_FILE = "trials.jsonl"


@dataclass(frozen=True)
class TrialKey:
    """What identifies one trial of a campaign; the field names match `trial.TrialSpec`."""

    scene: str
    variant: str
    planner: str
    fault: str
    seed: int
    cost: str = "paper"  # the cost model selection minimises (selection.cost_model)

    @classmethod
    def of(cls, record: dict[str, Any]) -> "TrialKey":
        """The key of a trial record (KeyError when a field is missing; records from before
        the cost model was a choice were selected under the paper's)."""
        return cls(record["scene"], record["variant"], record["planner"], record["fault"], int(record["seed"]),
                   record.get("cost", "paper"))

    def fields(self) -> dict[str, Any]:
        return {"scene": self.scene, "variant": self.variant, "planner": self.planner,
                "fault": self.fault, "seed": self.seed, "cost": self.cost}


def _jsonable(value: Any) -> Any:
    # Trial records may carry numpy scalars or arrays; store them as plain numbers / lists.
    if hasattr(value, "tolist"):
        return value.tolist()
    raise TypeError(f"not JSON serialisable: {type(value).__name__}")


def append_record(path: Path, record: dict[str, Any]) -> None:
    """Append one record as a JSON line and fsync, so a crash right after loses nothing."""
    line = json.dumps(record, default=_jsonable, sort_keys=True)
    with open(path, "a+b") as f:
        # A process killed mid-write leaves a partial last line; start on a fresh line so the
        # partial one stays a single unreadable line instead of corrupting this record.
        if f.tell() > 0:
            f.seek(-1, os.SEEK_END)
            if f.read(1) != b"\n":
                f.write(b"\n")
        f.write(line.encode() + b"\n")
        f.flush()
        os.fsync(f.fileno())


def iter_jsonl(path: Path) -> Iterator[dict[str, Any]]:
    """The JSON objects of a JSONL file, skipping (with a warning) lines that do not parse."""
    with open(path, encoding="utf-8") as f:
        for lineno, line in enumerate(f, 1):
            if not line.strip():
                continue
            try:
                obj = json.loads(line)
            except json.JSONDecodeError:
                print(f"warning: {path}:{lineno}: skipping an unreadable line", file=sys.stderr)
                continue
            if isinstance(obj, dict):
                yield obj


def load_records(path: Path) -> dict[TrialKey, dict[str, Any]]:
    """The stored trials by key; a missing file is an empty store; the last record of a key wins."""
    if not path.exists():
        return {}
    return {TrialKey.of(r): r for r in iter_jsonl(path)}


def records_in(out_dir: str | Path) -> list[dict[str, Any]]:
    """The records stored in `out_dir`, one per trial."""
    return list(load_records(Path(out_dir) / TRIALS_FILE).values())

"""Doubles shared between two processes, one writing and one reading, without a lock.

A sequence lock: the writer makes a counter odd, writes, makes it even again; a reader
copies the block and keeps the copy only if the counter was even and unchanged around it.
Neither side ever waits for the other. That matters for the 1 kHz stream: with a lock, a
brain process descheduled while holding it made the stream miss its period (measured
against franky-sim: about 20 late commands in 10 000 with the brain idle).
"""
from __future__ import annotations

from contextlib import contextmanager
from typing import Any, Iterator

import numpy as np


class SharedBlock:
    """`size` doubles in shared memory (`raw`: a multiprocessing RawArray of size + 1, the
    first element the sequence counter). Make one with `create`, hand `raw` to the other
    process, and wrap it there with `SharedBlock(raw)`."""

    def __init__(self, raw: Any) -> None:
        self.raw = raw
        self._all = np.frombuffer(raw, dtype=np.float64)
        self._seq = self._all[:1]
        self._data = self._all[1:]

    @classmethod
    def create(cls, ctx: Any, size: int) -> "SharedBlock":
        return cls(ctx.RawArray("d", size + 1))

    @contextmanager
    def writing(self) -> Iterator[np.ndarray]:
        """The block to write into (the writer's side only); readers see all of it or none."""
        self._seq[0] += 1.0
        try:
            yield self._data
        finally:
            self._seq[0] += 1.0

    def snapshot(self, tries: int = 100) -> np.ndarray | None:
        """A consistent copy, or None when the writer was mid-write on every try (it was
        descheduled there: the caller keeps its last copy rather than wait)."""
        for _ in range(tries):
            before = self._seq[0]
            if before % 2.0 == 0.0:
                copy = self._data.copy()
                if self._seq[0] == before:
                    return copy
        return None

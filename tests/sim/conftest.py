"""Shared fixtures for the simulator tests (headless, DIRECT)."""
from __future__ import annotations

from typing import Iterator

import pytest

from bt_arbrain.sim import Scene, make_scene


@pytest.fixture
def scene_factory() -> Iterator:
    """make_scene(...) whose scenes are closed after the test."""
    made: list[Scene] = []

    def make(name: str, seed: int = 0, **options: str) -> Scene:
        s = make_scene(name, seed, {k: str(v) for k, v in options.items()})
        made.append(s)
        return s

    yield make
    for s in made:
        s.close()

"""Fixtures for the hardware layer: a Franka-protocol simulator (franky-sim, MuJoCo behind
it) started as a subprocess on a loopback address of its own per test worker, and the
robots the contract suite runs on.

franky-sim must run in another process than its client (in one process they deadlock) and
serves one client at a time, so each test connects and closes its own FrankaRobot.
"""
from __future__ import annotations

from typing import Iterator

import pytest
from franka_env import FRANKA_MISSING, loopback_for_worker, start_franky_sim, stop


@pytest.fixture(scope="session")
def franky_sim(tmp_path_factory: pytest.TempPathFactory) -> Iterator[str]:
    """The address of a running franky-sim (skips, with the reason, where it cannot run)."""
    if FRANKA_MISSING:
        pytest.skip(FRANKA_MISSING)
    address = loopback_for_worker(11)
    proc = start_franky_sim(address, tmp_path_factory.mktemp("franky_sim") / "server.log")
    try:
        yield address
    finally:
        stop(proc)

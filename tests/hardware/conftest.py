"""Fixtures for the hardware layer: a Franka-protocol simulator (franky-sim, MuJoCo behind
it) started as a subprocess on a loopback address of its own per test worker, and the
robots the contract suite runs on.

franky-sim must run in another process than its client (in one process they deadlock) and
serves one client at a time, so each test connects and closes its own FrankaRobot.
"""
from __future__ import annotations

import os
import subprocess
import sys
import time
from typing import Iterator

import pytest
from franka_env import FRANKA_MISSING

START_TIMEOUT_S = 60.0


def _loopback_for_worker() -> str:
    """127.0.0.10, or 127.0.0.(11 + N) under pytest-xdist's worker gwN: libfranka's ports
    are fixed, so each server needs an address of its own (and not a franky-sim a user
    may have running on 127.0.0.1)."""
    worker = os.environ.get("PYTEST_XDIST_WORKER", "")
    return f"127.0.0.{11 + int(worker[2:])}" if worker.startswith("gw") else "127.0.0.10"


@pytest.fixture(scope="session")
def franky_sim(tmp_path_factory: pytest.TempPathFactory) -> Iterator[str]:
    """The address of a running franky-sim (skips, with the reason, where it cannot run)."""
    if FRANKA_MISSING:
        pytest.skip(FRANKA_MISSING)
    address = _loopback_for_worker()
    log = tmp_path_factory.mktemp("franky_sim") / "server.log"
    code = ("import sys; from franky_sim.run_server import main; "
            f"sys.argv = ['franky-sim', '-s', 'mujoco', '--hostname', '{address}']; main()")
    with open(log, "w") as out:
        proc = subprocess.Popen([sys.executable, "-u", "-c", code], stdout=out, stderr=subprocess.STDOUT)
    deadline = time.monotonic() + START_TIMEOUT_S
    while "as the robot IP address" not in log.read_text():
        if proc.poll() is not None or time.monotonic() > deadline:
            proc.kill()
            pytest.fail("franky-sim did not start: " + log.read_text()[-500:])
        time.sleep(0.1)
    try:
        yield address
    finally:
        proc.terminate()
        try:
            proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            proc.kill()

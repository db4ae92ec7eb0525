"""What the hardware tests share: whether the Franka stack is installed, starting a
franky-sim server, and bringing its arm home."""
from __future__ import annotations

import importlib.util
import os
import subprocess
import sys
import time
from pathlib import Path

import pytest

from bt_arbrain.eval.bench_franka import FRANKY_SIM_START

#: Why the Franka tests cannot run, or None.
FRANKA_MISSING = next((f"{m} is not installed (pip install 'bt_arbrain[franka]' franky-sim)"
                       for m in ("pylibfranka", "franky_sim") if importlib.util.find_spec(m) is None), None)


def home(arm) -> None:
    """Stream the arm back to franky-sim's power-on posture (the server outlives each test)."""
    arm.go_to(FRANKY_SIM_START)


START_TIMEOUT_S = 60.0


def loopback_for_worker(base: int) -> str:
    """127.0.0.(base - 1), or 127.0.0.(base + N) under pytest-xdist's worker gwN:
    libfranka's ports are fixed, so each server needs an address of its own (and not a
    franky-sim a user may have running on 127.0.0.1)."""
    worker = os.environ.get("PYTEST_XDIST_WORKER", "")
    return f"127.0.0.{base + int(worker[2:])}" if worker.startswith("gw") else f"127.0.0.{base - 1}"


def start_franky_sim(address: str, log: Path) -> subprocess.Popen:
    """A franky-sim server on `address`, its output in `log`, once it listens (fails the
    test with its output when it does not start)."""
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
    return proc


def stop(proc: subprocess.Popen) -> None:
    proc.terminate()
    try:
        proc.wait(timeout=10)
    except subprocess.TimeoutExpired:
        proc.kill()

"""What the hardware tests share: whether the Franka stack is installed, and franky-sim's
arm at power-on."""
from __future__ import annotations

import importlib.util

import numpy as np

#: Why the Franka tests cannot run, or None.
FRANKA_MISSING = next((f"{m} is not installed (pip install 'bt_arbrain[franka]' franky-sim)"
                       for m in ("pylibfranka", "franky_sim") if importlib.util.find_spec(m) is None), None)
#: franky-sim's arm at power-on (rad): elbow bent 90 degrees, hand down.
FRANKY_SIM_START = np.array([0.0, 0.0, 0.0, -1.57, 0.0, 1.57, 0.785])


def home(arm, seconds: float = 3.0) -> None:
    """Stream the arm back to FRANKY_SIM_START (the server outlives each test)."""
    for _ in range(int(seconds / arm.control_period)):
        arm.command(FRANKY_SIM_START)
        if np.max(np.abs(arm.commanded() - FRANKY_SIM_START)) < 1e-6:
            break

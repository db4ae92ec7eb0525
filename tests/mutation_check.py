"""Mutation check: break one judging part at a time and show that a test catches it.

Each mutation makes a check always pass (the referee's stability, its at-rest test, the
run-level guards supports_verified and holding_consistent); the tests named beside it must
then fail. Run it by hand (it edits the source in place and restores it):

    .venv/bin/python tests/mutation_check.py

It prints one line per mutation: caught (a test failed) or MISSED.
"""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

#: (name, file, the text to replace, its always-passing replacement, tests to run)
MUTATIONS = [
    ("referee stable() always true", "sim/referee.py",
     "    if not arm_clear(world, ids):\n        return False\n    before",
     "    return True\n    before", ["tests/sim/test_referee.py"]),
    ("referee at-rest test always true", "sim/world.py",
     "        return bool(np.linalg.norm(lin) < REST_LINEAR and np.linalg.norm(ang) < REST_ANGULAR)",
     "        return True", ["tests/sim/test_referee.py"]),
    ("supports_verified always true", "bt_arbrain/verification/run.py",
     '    if missing:\n        return False, f"supports not verified',
     '    if False:\n        return False, f"supports not verified', ["tests/bt/test_run_conditions.py"]),
    ("holding_consistent always true", "bt_arbrain/verification/run.py",
     "    if width < GRIPPER_FULLY_CLOSED:\n        return False, f\"{held} slipped",
     "    if False:\n        return False, f\"{held} slipped", ["tests/bt/test_run_conditions.py"]),
]


def main() -> int:
    missed = 0
    for name, file, old, new, tests in MUTATIONS:
        path = ROOT / file
        source = path.read_text()
        if source.count(old) != 1:
            print(f"{name}: cannot apply (the code changed: update the mutation)")
            missed += 1
            continue
        path.write_text(source.replace(old, new))
        try:
            run = subprocess.run([sys.executable, "-m", "pytest", "-q", "-x", "-p", "no:cacheprovider", *tests],
                                 cwd=ROOT, capture_output=True, text=True)
        finally:
            path.write_text(source)
        failed = [line for line in run.stdout.splitlines() if line.startswith("FAILED")]
        if run.returncode != 0 and failed:
            print(f"{name}: caught by {failed[0].split()[1]}")
        else:
            missed += 1
            print(f"{name}: MISSED")
    return 1 if missed else 0


if __name__ == "__main__":
    sys.exit(main())

"""Import pybullet without its build-time banner.

pybullet's C extension prints "pybullet build time: ..." on import. Command-line errors
must be one line on stderr and --json output one object, so the banner is sent to
/dev/null at the file-descriptor level while the module loads.
"""
from __future__ import annotations

import os
import sys


def quiet_import_pybullet() -> None:
    if "pybullet" in sys.modules:
        return
    sys.stdout.flush()
    sys.stderr.flush()
    saved = os.dup(1), os.dup(2)
    devnull = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(devnull, 1)
        os.dup2(devnull, 2)
        import pybullet  # noqa: F401
    finally:
        os.dup2(saved[0], 1)
        os.dup2(saved[1], 2)
        for fd in (*saved, devnull):
            os.close(fd)

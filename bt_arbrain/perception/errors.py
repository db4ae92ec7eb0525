"""The one error perception raises for input it cannot interpret."""
from __future__ import annotations


class PerceptionError(ValueError):
    """A frame or a request perception cannot interpret (no depth, mismatched sizes, no
    valid depth, no table plane where calibration puts it, an unknown concept)."""

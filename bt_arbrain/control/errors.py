"""The one exception the controller raises."""
from __future__ import annotations

from bt_arbrain.errors import ArbrainError


class ControlError(ArbrainError, RuntimeError):
    """A safe stop: the command that would have been sent is unsafe (infeasible QP, NaN,
    a joint limit, a force bound, a tracking fault). The caller must hold the current q;
    nothing has been commanded for the failed step."""

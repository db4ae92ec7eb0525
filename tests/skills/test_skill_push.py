"""Push (the new action): specification (pure) and tipping bricks in the simulator."""
from __future__ import annotations

import pytest

import skills
from skills.base import HandState
from skill_helpers import HOME, act

Push = skills.get("push")
PATH = [[0.5, -0.08, 0.065, 0.0], [0.5, 0.02, 0.065, 0.0]]


def test_push_spec():
    a = act("push", "brick_0", xi={"path": PATH})
    Push.validate(a)
    assert Push.predict(HOME, a) == HandState((0.5, 0.02, 0.065, 0.0), "closed", "")
    terms = Push.cost_terms(HOME, a)
    assert terms.g == 1 and terms.d == pytest.approx(
        ((0.05**2 + 0.08**2 + 0.235**2) ** 0.5) + 0.1)
    assert Push.cost_terms(HandState(HOME.pose, "closed"), a).g == 0  # already closed
    assert [c.name for c in Push.verification(a)] == ["object_tipped_flat"]

"""Close: specification (pure) and execution in the simulator."""
from __future__ import annotations

import skills
from skills.base import HandState
from skill_helpers import HOME, act

Close = skills.get("close")


def test_close_spec():
    a = act("close", "red_block", kappa={"width": 0.04})
    Close.validate(a)
    assert Close.predict(HOME, a) == HandState(HOME.pose, "closed", "red_block")
    assert Close.cost_terms(HOME, a) == skills.CostTerms(0.0, 0.0, 1)
    (cond,) = Close.verification(a)
    assert cond.name == "object_held" and cond.args == {"width": 0.04, "object": "red_block"}

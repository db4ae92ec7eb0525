"""Release: specification (pure) and execution in the simulator."""
from __future__ import annotations

import skills
from skills.base import HandState
from skill_helpers import act

Release = skills.get("release")


def test_release_spec():
    start = HandState((0.5, -0.2, 0.08, 0.0), "closed", "red_block")
    a = act("release", "red_block", xi={"region": "bowl"}, kappa={"width": 0.07})
    Release.validate(a)
    assert Release.predict(start, a) == HandState(start.pose, "open", "")
    assert Release.cost_terms(start, a) == skills.CostTerms(0.0, 0.0, 1)
    gripper, released = Release.verification(a)
    assert gripper.args == {"width": 0.07}
    assert released.args == {"object": "red_block", "region": "bowl"}

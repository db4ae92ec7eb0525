"""Descend: specification (pure) and execution in the simulator."""
from __future__ import annotations

import pytest

import skills
from skill_helpers import HOME, act

Descend = skills.get("descend")


def test_descend_spec():
    a = act("descend", xi={"z": 0.02}, kappa={"contact_force": 4.0})
    Descend.validate(a)
    assert Descend.predict(HOME, a).pose == (0.45, 0.0, 0.02, 0.0)
    assert Descend.cost_terms(HOME, a).d == pytest.approx(0.28)
    (cond,) = Descend.verification(a)
    assert cond.name == "depth_reached_or_contact" and cond.args == {"z": 0.02, "contact_force": 4.0}

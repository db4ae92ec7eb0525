"""The library's registry, its text description and the parameter checks shared by all skills."""
from __future__ import annotations

import pytest
from skill_helpers import HOME, act

from bt_arbrain import skills, verification
from bt_arbrain.hand import HandState
from bt_arbrain.skills.base import Skill
from bt_arbrain.types import CORE_ACTION_KINDS, AtomicAction, Condition


def test_core_six_and_push_are_registered_in_order():
    assert skills.names()[:6] == CORE_ACTION_KINDS
    assert "push" in skills.names()
    assert [s.name for s in skills.all_skills()] == list(skills.names())


def test_unknown_skill_is_a_key_error_listing_known_names():
    with pytest.raises(KeyError) as exc:
        skills.get("jump")
    assert "jump" in str(exc.value) and "move" in str(exc.value) and "push" in str(exc.value)


def test_unknown_condition_lists_known_names():
    with pytest.raises(KeyError) as exc:
        verification.get("levitating")
    assert "ee_at_pose" in str(exc.value)


def test_every_declared_condition_is_registered():
    for skill in skills.all_skills():
        for name in skill.condition_names:
            assert verification.get(name).name == name


def test_register_refuses_a_second_class_under_a_taken_name():
    class Impostor(Skill):
        name = "move"
        summary = "not the real move"

        @classmethod
        def predict(cls, start, action):
            return start

        @classmethod
        def behaviour(cls, action, ctx, name=""):
            raise NotImplementedError

    with pytest.raises(ValueError, match="already registered"):
        skills.register(Impostor)
    assert skills.get("move") is not Impostor


def test_describe_lists_every_skill_with_units_costs_and_conditions():
    text = skills.describe()
    for skill in skills.all_skills():
        assert f"{skill.name}:" in text
    assert "[m]" in text and "[N]" in text and "object_held(" in text and "g = 1" in text


@pytest.mark.parametrize(
    "action, message",
    [
        (act("descend"), "missing parameter xi.z"),
        (act("descend", xi={"z": "low"}), "finite number"),
        (act("descend", xi={"z": float("nan")}), "finite number"),
        (act("descend", xi={"z": 2.0}), "outside"),
        (act("descend", xi={"z": 0.1, "depth": 0.1}), "unknown parameter xi.depth"),
        (act("descend", xi={"z": 0.1}, kappa={"stop_on_contact": "yes"}), "true or false"),
        (act("move", xi={"pose": [0.4, 0.0, 0.2]}), r"\[x, y, z, yaw\]"),
        (act("move", xi={}), "exactly one of xi.pose or xi.path"),
        (act("move", xi={"pose": [0.4, 0, 0.2, 0], "path": [[0.4, 0, 0.2, 0]]}), "exactly one"),
        (act("move", xi={"path": []}), "non-empty"),
        (act("move", xi={"pose": [0.4, 0, 0.2, 0]}, kappa={"mode": "fly"}), "one of free, contact"),
        (act("move", xi={"pose": [0.4, 0, 0.2, 0]}, kappa={"force": 10.0}), "mode='contact'"),
        (act("close"), "missing parameter kappa.width"),
        (act("close", kappa={"width": 0.2}), "outside"),
        (act("release", xi={"place": [0.1, 0.2]}), r"\[x, y, z\]"),
        (act("push", xi={"path": [[0.5, 0, 0.065, 0], [0.5, 0.1, 0.08, 0]]}), "horizontal"),
        (act("push", xi={"path": [[0.5, 0, 0.01, 0], [0.5, 0.1, 0.01, 0]]}), "below"),
        (AtomicAction("lift", xi={"z": 0.2}), None),
    ],
)
def test_bad_parameters_raise_skill_parameter_error(action, message):
    skill = skills.get(action.kind)
    if message is None:
        skill.validate(action)
        return
    with pytest.raises(skills.SkillParameterError, match=message):
        skill.validate(action)


def test_wrong_kind_is_rejected():
    with pytest.raises(skills.SkillParameterError, match="given to skill"):
        skills.get("move").validate(act("lift", xi={"z": 0.2}))


def test_action_conditions_replace_defaults_of_the_same_name_and_extend_the_rest():
    custom = Condition("ee_at_pose", {"pose": [0.5, 0, 0.2, 0], "pos_tol": 0.01})
    extra = Condition("in_contact", {"min_force": 1.0})
    a = act("move", xi={"pose": [0.5, 0, 0.2, 0]}, verify=[extra, custom])
    assert skills.get("move").verification(a) == [custom, extra]


def test_costs_of_a_pick_and_place_sequence_add_up():
    seq = [
        act("move", xi={"pose": [0.5, 0.1, 0.10, 0.0]}),
        act("descend", xi={"z": 0.02}),
        act("close", "red_block", kappa={"width": 0.04}),
        act("lift", "red_block", xi={"z": 0.15}),
        act("move", xi={"pose": [0.5, -0.2, 0.15, 0.0]}),
        act("descend", xi={"z": 0.06}),
        act("release", "red_block", xi={"region": "bowl"}),
    ]
    hand, total = HOME, skills.CostTerms()
    for a in seq:
        skill = skills.get(a.kind)
        skill.validate(a)
        total = total + skill.cost_terms(hand, a)
        hand = skill.predict(hand, a)
    expected_d = (0.05**2 + 0.1**2 + 0.2**2) ** 0.5 + 0.08 + 0.13 + 0.3 + 0.09
    assert total.d == pytest.approx(expected_d)
    assert total.theta == 0.0 and total.g == 2
    assert hand == HandState((0.5, -0.2, 0.06, 0.0), "open", "")

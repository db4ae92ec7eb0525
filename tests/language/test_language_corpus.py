"""The paraphrase corpus (tests/language/corpus.yaml) as tests: every groundable command
grounds to its expected goals (same goals up to order and naming), every refusal is
refused with its reason. Hand-built scenes, no simulator."""
from __future__ import annotations

import pytest

from bt_arbrain.eval.bench_language import SCENES, Entry, judge, load_corpus
from bt_arbrain.grounding import RulesGrounder

ENTRIES = load_corpus()
GROUNDER = RulesGrounder()
_BUILT: dict[str, object] = {}


def scene(name: str):
    """A corpus scene, built once (grounding never changes a scene)."""
    if name not in _BUILT:
        _BUILT[name] = SCENES[name]()
    return _BUILT[name]


def _id(entry: Entry) -> str:
    return f"{entry.scene}: {entry.command}"


def test_the_corpus_covers_the_issue():
    groundable = [e for e in ENTRIES if e.expected is not None]
    refusals = [e for e in ENTRIES if e.expected is None]
    assert len(groundable) >= 400 and len(refusals) >= 80
    scenes = {e.scene for e in groundable}
    assert {"pick-place", "pyramid-flat", "pyramid-irregular", "clean-board"} <= scenes  # the paper's families
    assert len(scenes - {"pick-place", "pick-place-5", "pick-place-dupes", "pyramid-flat", "pyramid-irregular",
                         "pyramid-few", "clean-board"}) >= 8  # and tabletop worlds
    relations = {g.relation for e in groundable for g in e.expected.goals}
    assert relations == {"in", "on", "at", "at_slot", "clean"}
    commands = [(e.scene, e.command) for e in ENTRIES]
    assert len(commands) == len(set(commands)), "a command is listed twice on one scene"


@pytest.mark.parametrize("entry", [e for e in ENTRIES if e.expected is not None], ids=_id)
def test_groundable_commands_ground_to_their_goals(entry: Entry):
    verdict, got = judge(entry, scene(entry.scene), GROUNDER.ground)
    assert verdict == "grounded_correct", got


@pytest.mark.parametrize("entry", [e for e in ENTRIES if e.expected is None], ids=_id)
def test_refusals_are_refused_with_their_reason(entry: Entry):
    verdict, got = judge(entry, scene(entry.scene), GROUNDER.ground)
    assert verdict == "refused_rightly", f"{got} (expected a refusal matching {entry.refusal!r})"

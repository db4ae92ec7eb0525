"""The LLM grounders over the language corpus through their recorded replies (the
commands the recordings answer), offline: the real client code on recorded API JSON."""
from __future__ import annotations

import pytest

from bt_arbrain.eval import bench_language as bl


@pytest.mark.parametrize("planner", ["anthropic", "openai"])
def test_recorded_replies_over_the_corpus(planner):
    result = bl.run(planner=planner, replay=True)
    recorded = [e for e in bl.load_corpus() if planner in e.recorded]
    assert result["n"] == len(recorded) >= 5
    # Both recorded "different corners" replies offer the corner under the yellow bowl's
    # rim (a block set down there lands in the bowl): the one wrong grounding of each.
    assert [w["command"] for w in result["wrong"]] == ["put the blocks in different corners"]
    assert result["grounded_correct"] == result["groundable"] - 1
    assert result["refused_wrongly"] == 0


def test_a_planner_that_is_not_configured_is_skipped_with_the_reason(monkeypatch):
    monkeypatch.delenv("ANTHROPIC_API_KEY", raising=False)
    result = bl.run(planner="anthropic")
    assert "skipped" in result and "ANTHROPIC_API_KEY" in result["skipped"] and "--replay" in result["skipped"]

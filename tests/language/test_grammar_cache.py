"""The grammar read once and kept on disk (`grammar.read_grammar`): the parser built from
the kept grammar parses every corpus command exactly as the one built from the text, and
a missing, corrupt or unwritable cache only means reading the text again."""
from __future__ import annotations

from importlib import resources

import pytest
from lark.load_grammar import Grammar

from bt_arbrain.eval import bench_language as bl
from bt_arbrain.grounding import grammar
from bt_arbrain.grounding import lexicon as lx

TEXT = resources.files(grammar.__name__).joinpath("commands.lark").read_text()


@pytest.fixture
def cache_home(tmp_path, monkeypatch):
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    grammar.parser.cache_clear()
    grammar.clear_cache()
    yield tmp_path / "bt_arbrain"
    grammar.parser.cache_clear()
    grammar.clear_cache()


def _readings(commands: list[str]) -> list[list[str] | str]:
    grammar.parser.cache_clear()
    grammar.clear_cache()
    out: list[list[str] | str] = []
    for command in commands:
        try:
            out.append([str(t) for t in grammar.parse(lx.tokenize(command))])
        except Exception as exc:  # noqa: BLE001 - a refusal is part of what must match
            out.append(f"{type(exc).__name__}: {exc}")
    return out


def test_the_kept_grammar_parses_as_the_text(cache_home):
    commands = [e.command for e in bl.load_corpus()][::3]
    from_text = _readings(commands)  # no cache yet: read from the text, then kept
    kept = list(cache_home.glob("commands-*.grammar.pickle"))
    assert len(kept) == 1
    assert _readings(commands) == from_text  # built from the kept grammar
    assert sum(isinstance(r, list) for r in from_text) > len(commands) // 2  # mostly parses, not all refusals


def test_a_corrupt_cache_is_read_again(cache_home):
    grammar.read_grammar(TEXT)
    (kept,) = cache_home.glob("commands-*.grammar.pickle")
    kept.write_bytes(b"not a pickle")
    assert isinstance(grammar.read_grammar(TEXT), Grammar)
    assert isinstance(grammar.read_grammar(TEXT), Grammar)
    assert kept.read_bytes() != b"not a pickle"  # rewritten


def test_another_text_is_another_file(cache_home):
    grammar.read_grammar(TEXT)
    grammar.read_grammar(TEXT + "\n// a comment\n")
    assert len(list(cache_home.glob("commands-*.grammar.pickle"))) == 2


def test_an_unwritable_cache_still_parses(tmp_path, monkeypatch):
    blocked = tmp_path / "file"
    blocked.write_text("a file where the cache folder would be")
    monkeypatch.setenv("XDG_CACHE_HOME", str(blocked))
    assert isinstance(grammar.read_grammar(TEXT), Grammar)

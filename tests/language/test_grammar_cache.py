"""The command parser built once and kept on disk (`grammar.kept`): the kept parser parses
every corpus command exactly as one built from the text, and a missing, corrupt or
unwritable cache only means building it again."""
from __future__ import annotations

from importlib import resources

import pytest
from lark import Lark

from bt_arbrain.eval import bench_language as bl
from bt_arbrain.grounding import grammar
from bt_arbrain.grounding import lexicon as lx
from bt_arbrain.grounding.grammar import kept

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
    grammar.parser.cache_clear()  # the next parse takes the parser from disk, or builds it
    grammar.clear_cache()
    out: list[list[str] | str] = []
    for command in commands:
        try:
            out.append([str(t) for t in grammar.parse(lx.tokenize(command))])
        except Exception as exc:  # noqa: BLE001 - a refusal is part of what must match
            out.append(f"{type(exc).__name__}: {exc}")
    return out


def test_the_kept_parser_parses_as_one_built_from_the_text(cache_home):
    commands = [e.command for e in bl.load_corpus()][::3]
    built = _readings(commands)  # no cache yet: built from the text, then kept
    (kept_file,) = cache_home.glob("commands-parser-*.pickle")
    stamp = kept_file.stat().st_mtime_ns
    assert _readings(commands) == built  # unpickled from the kept file
    assert kept_file.stat().st_mtime_ns == stamp  # read, not written again
    assert sum(isinstance(r, list) for r in built) > len(commands) // 2  # mostly parses, not all refusals


def test_a_corrupt_file_is_built_again(cache_home):
    grammar.parser()
    (kept_file,) = cache_home.glob("commands-parser-*.pickle")
    kept_file.write_bytes(b"not a pickle")
    grammar.parser.cache_clear()
    assert isinstance(grammar.parser(), Lark)
    assert kept_file.read_bytes() != b"not a pickle"  # rewritten


def test_a_file_of_another_type_is_built_again(cache_home):
    assert kept.load_or_build("thing", ("a",), lambda: [1, 2], list) == [1, 2]
    assert kept.load_or_build("thing", ("a",), lambda: {"fresh": True}, dict) == {"fresh": True}


def test_other_sources_are_another_file(cache_home):
    kept.load_or_build("commands-parser", (TEXT,), lambda: grammar.build_parser(TEXT), Lark)
    kept.load_or_build("commands-parser", (TEXT + "\n// a comment\n",),
                       lambda: grammar.build_parser(TEXT + "\n// a comment\n"), Lark)
    assert len(list(cache_home.glob("commands-parser-*.pickle"))) == 2


def test_an_unwritable_cache_still_parses(tmp_path, monkeypatch):
    blocked = tmp_path / "file"
    blocked.write_text("a file where the cache folder would be")
    monkeypatch.setenv("XDG_CACHE_HOME", str(blocked))
    grammar.parser.cache_clear()
    try:
        assert grammar.parse(lx.tokenize("put all blocks in the bowl"))
    finally:
        grammar.parser.cache_clear()

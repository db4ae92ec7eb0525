"""The tree files docs/trees.md shows are the ones in examples/trees/, they validate, and
they run as written; every node type is in the docs' table."""
from __future__ import annotations

import re
from pathlib import Path

import pytest
import yaml

from bt_arbrain.bt import load_tree, node_types
from bt_arbrain.eval.trial import RunOptions, TrialSpec, run_trial

ROOT = Path(__file__).resolve().parents[2]
DOC = (ROOT / "docs" / "trees.md").read_text()
FILES = dict(re.findall(r"```yaml\n# file: (\S+)\n(.*?)```", DOC, flags=re.S))


def test_the_docs_show_the_example_files():
    assert set(FILES) == {"reach.yaml", "two_reaches.yaml"}
    for name, text in FILES.items():
        assert yaml.safe_load(text) == yaml.safe_load((ROOT / "examples" / "trees" / name).read_text()), name


@pytest.fixture
def doc_files(tmp_path: Path) -> Path:
    for name, text in FILES.items():
        (tmp_path / name).write_text(text)
    return tmp_path


def test_the_docs_examples_validate(doc_files: Path):
    assert load_tree(doc_files / "reach.yaml").ports == {"pose": "[x, y, z, yaw] of the grasp frame to reach "
                                                                 "(m, rad, base frame)"}
    spec = load_tree(doc_files / "two_reaches.yaml")
    assert [n.type for n in spec.children] == ["SetBlackboard", "SetBlackboard", "SubTree", "SubTree", "Observe"]


@pytest.mark.slow
def test_the_docs_examples_run_as_written(doc_files: Path):
    spec = TrialSpec("pick-place", seed=0, command="put all blocks in the bowl", scene_opts=(("blocks", "1"),))
    record = run_trial(spec, RunOptions(tree_file=str(doc_files / "two_reaches.yaml")))
    assert [a["kind"] for a in record["actions"]] == ["move", "move", "lift", "move"]
    assert all(a["status"] == "SUCCESS" for a in record["actions"])
    assert record["failure_reason"] == "plan finished without verified goals"  # a plan with no goals: nothing verified


def test_every_node_type_is_in_the_docs_table():
    table = {m.group(1) for m in re.finditer(r"^\| `(\w+)` \|", DOC, flags=re.M)}
    assert {cls.manifest.name for cls in node_types()} == table

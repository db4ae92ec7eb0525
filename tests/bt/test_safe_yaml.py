"""`safe_yaml`: libyaml's loader (where PyYAML has it) gives the same data and the same
line marks as PyYAML's Python SafeLoader, and refuses what the safe loader refuses."""
from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from bt_arbrain import safe_yaml

ROOT = Path(__file__).resolve().parents[2]
FILES = sorted((ROOT / "trees").rglob("*.yaml")) + [ROOT / "bt_arbrain" / "perception" / "concepts.yaml"]


def _marks(node: yaml.Node) -> list[tuple[str, int, int]]:
    out = [(type(node).__name__, node.start_mark.line, node.start_mark.column)]
    if isinstance(node, yaml.MappingNode):
        for key, value in node.value:
            out += _marks(key) + _marks(value)
    elif isinstance(node, yaml.SequenceNode):
        for item in node.value:
            out += _marks(item)
    return out


@pytest.mark.parametrize("path", FILES, ids=lambda p: p.name)
def test_same_data_and_marks_as_the_python_loader(path):
    text = path.read_text()
    assert safe_yaml.load(text) == yaml.load(text, Loader=yaml.SafeLoader)
    assert _marks(safe_yaml.compose(text)) == _marks(yaml.compose(text, Loader=yaml.SafeLoader))


def test_python_objects_are_refused():
    with pytest.raises(yaml.YAMLError):
        safe_yaml.load("!!python/object/apply:os.system ['true']")


def test_libyaml_is_used_when_present():
    assert safe_yaml.LOADER is getattr(yaml, "CSafeLoader", yaml.SafeLoader)

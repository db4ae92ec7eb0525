"""Ports both ways: keys read and written through py_trees blackboard clients, SubTree
scopes and remapping, and a flow that cannot work refused before the first tick."""
from __future__ import annotations

from pathlib import Path

import py_trees
import pytest
from py_trees.common import Status

from bt_arbrain import sim
from bt_arbrain.bt import Brain, BrainConfig, TreeError, load_tree
from bt_arbrain.bt.builder import build
from bt_arbrain.bt.context import BuildContext
from bt_arbrain.grounding import make_grounder


@pytest.fixture(scope="module")
def brain():
    scene = sim.make_scene("pick-place", seed=0, options={"blocks": "1"})
    yield Brain(scene.robot, scene.camera, "put all blocks in the bowl", BrainConfig(), make_grounder("rules"))
    scene.close()


def write(folder: Path, name: str, text: str) -> Path:
    path = folder / name
    path.write_text(text)
    return path


def tick_until_done(root: py_trees.behaviour.Behaviour, limit: int = 50) -> Status:
    tree = py_trees.trees.BehaviourTree(root)
    for _ in range(limit):
        tree.tick()
        if root.status in (Status.SUCCESS, Status.FAILURE):
            break
    return root.status


GRIPPER_SUBTREE = """\
ports:
  w: the least opening (m)
root:
  type: Guard
  name: open enough?
  condition: gripper_open
  args: {width: "{w}", tol: 0.001}
"""


def test_a_guard_reads_what_set_blackboard_wrote_through_a_remap(tmp_path, brain):
    write(tmp_path, "open.yaml", GRIPPER_SUBTREE)
    outer = write(tmp_path, "outer.yaml", """\
root:
  type: Sequence
  memory: true
  children:
    - type: SetBlackboard
      value: 0.02
      output_key: "{narrow}"
    - type: SetBlackboard
      value: 0.5
      output_key: "{wide}"
    - type: SubTree
      include: open.yaml
      remap: {w: narrow}
    - type: Inverter
      child:
        type: SubTree
        include: open.yaml
        remap: {w: wide}
""")
    root = build(load_tree(outer), BuildContext.for_run(brain))
    assert tick_until_done(root) == Status.SUCCESS
    guards = [n for n in root.iterate() if n.name == "open enough?"]
    assert [g.feedback_message.split(" (")[0] for g in guards] == [
        "gripper open", "gripper at 80.0 mm, expected 500.0 mm"]
    # Each SubTree instance has its own scope: the two guards read different keys.
    keys = [next(iter(g.ports.client.remappings.values())) for g in guards]
    assert keys[0].endswith("/narrow") and keys[1].endswith("/wide") and keys[0] != keys[1]


def test_keys_inside_a_subtree_are_private_to_it(tmp_path, brain):
    write(tmp_path, "inner.yaml", """\
root:
  type: Sequence
  memory: true
  children:
    - type: SetBlackboard
      value: 0.01
      output_key: "{w}"
    - type: Guard
      condition: gripper_open
      args: {width: "{w}"}
""")
    outer = write(tmp_path, "outer.yaml", """\
root:
  type: Sequence
  memory: true
  children:
    - type: SubTree
      include: inner.yaml
    - type: SetBlackboard
      value: "{w}"
      output_key: "{copy}"
""")
    with pytest.raises(TreeError, match=r"outer.yaml:7: value: reads \{w\}, which nothing in the tree writes"):
        load_tree(outer)


def test_a_key_nobody_writes_is_refused_with_file_and_line(tmp_path):
    bad = write(tmp_path, "bad.yaml", "root:\n  type: Guard\n  condition: gripper_open\n  args: {width: '{w}'}\n")
    with pytest.raises(TreeError) as err:
        load_tree(bad)
    assert str(err.value).startswith(f"{bad}:2: args.width: reads {{w}}, which nothing in the tree writes")


def test_an_included_files_declared_port_must_be_remapped(tmp_path):
    write(tmp_path, "open.yaml", GRIPPER_SUBTREE)
    outer = write(tmp_path, "outer.yaml", "root:\n  type: SubTree\n  include: open.yaml\n")
    with pytest.raises(TreeError, match="outer.yaml:2: remap: open.yaml declares input port 'w'"):
        load_tree(outer)


def test_a_literal_that_does_not_fit_its_reader_is_refused(tmp_path):
    bad = write(tmp_path, "bad.yaml", """\
root:
  type: Sequence
  memory: true
  children:
    - type: SetBlackboard
      value: wide
      output_key: "{w}"
    - type: Guard
      condition: gripper_open
      args: {width: "{w}"}
""")
    with pytest.raises(TreeError, match=r"bad.yaml:8: args.width: reads \{w\}, but .*bad.yaml:5 writes 'wide': "
                                        r"width must be a finite number"):
        load_tree(bad)


def test_structural_parameters_take_no_ports(tmp_path):
    bad = write(tmp_path, "bad.yaml", "root:\n  type: Sequence\n  memory: '{m}'\n  children:\n"
                                      "    - type: TaskComplete\n")
    with pytest.raises(TreeError, match="bad.yaml:2: memory: takes a literal value, not a blackboard key"):
        load_tree(bad)


def test_a_reader_ticked_before_its_writer_fails_with_the_reason(tmp_path, brain):
    early = write(tmp_path, "early.yaml", """\
root:
  type: Sequence
  memory: true
  children:
    - type: Guard
      condition: gripper_open
      args: {width: "{w}"}
    - type: SetBlackboard
      value: 0.02
      output_key: "{w}"
""")
    root = build(load_tree(early), BuildContext.for_run(brain))
    assert tick_until_done(root) == Status.FAILURE
    assert root.children[0].feedback_message == "blackboard key 'w' has not been written yet"


def test_outputs_are_written_where_the_file_connects_them(tmp_path, brain):
    tree = write(tmp_path, "seen.yaml", """\
root:
  type: Sequence
  memory: true
  children:
    - type: Perceive
      objects: "{seen}"
    - type: SetBlackboard
      value: "{seen}"
      output_key: "{copy}"
""")
    root = build(load_tree(tree), BuildContext.for_run(brain))
    assert tick_until_done(root) == Status.SUCCESS
    copy = root.children[1]
    assert copy.ports.client.get("copy") == ["bowl", "red_block"]

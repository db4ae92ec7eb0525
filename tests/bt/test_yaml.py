"""Tree YAML: shipped files load, broken files fail with file:line and the key, and a
compiled plan survives a save/load round trip."""
from __future__ import annotations

from pathlib import Path

import pytest

from bt_arbrain.bt.compiler import compile_plan, trees_dir
from bt_arbrain.bt.spec import TreeError
from bt_arbrain.bt.yaml_io import dump_tree, load_tree, outline, read_command, save_tree
from bt_arbrain.types import Condition, GroundedGoal, GroundedTask


@pytest.mark.parametrize("path", sorted(trees_dir().glob("*.yaml")), ids=lambda p: p.name)
def test_every_shipped_tree_loads(path: Path) -> None:
    spec = load_tree(path)
    assert spec.type in ("Selector", "Sequence")
    assert sum(1 for _ in spec.walk()) >= 3


BROKEN = {
    "unknown_type": ("root:\n  type: Sequence\n  memory: true\n  children:\n    - type: Dance\n", 5, "type"),
    "bad_memory": ("root:\n  type: Selector\n  memory: maybe\n  children:\n    - type: TaskComplete\n", 2, "memory"),
    "missing_memory": ("root:\n  type: Sequence\n  children:\n    - type: TaskComplete\n", 2, "memory"),
    "unknown_skill": ("root:\n  type: Sequence\n  memory: true\n  children:\n    - type: Skill\n      kind: teleport\n",
                      5, "kind"),
    "missing_param": ("root:\n  type: Sequence\n  memory: true\n  children:\n    - type: Skill\n      kind: move\n"
                      "      xi: {}\n", 5, "xi/kappa"),
    "mistyped_param": ("root:\n  type: Sequence\n  memory: true\n  children:\n    - type: Skill\n      kind: lift\n"
                       "      xi: {z: high}\n", 5, "xi/kappa"),
    "unknown_guard": ("root:\n  type: Sequence\n  memory: true\n  children:\n    - type: Guard\n"
                      "      condition: feels_right\n", 5, "condition"),
    "missing_include": ("root:\n  type: Sequence\n  memory: true\n  children:\n    - type: SubTree\n"
                        "      include: nowhere.yaml\n", 5, "include"),
    "decorator_arity": ("root:\n  type: Inverter\n  children:\n    - type: TaskComplete\n    - type: TaskComplete\n",
                        2, "child"),
    "unknown_param": ("root:\n  type: Sequence\n  memory: true\n  speed: 3\n  children:\n    - type: TaskComplete\n",
                      2, "speed"),
    "not_yaml": ("root:\n  type: Sequence\n   memory: [\n", 3, "yaml"),
    "no_root": ("tree:\n  type: Sequence\n", 1, "root"),
}


@pytest.mark.parametrize("case", sorted(BROKEN))
def test_broken_files_report_file_line_and_key(case: str, tmp_path: Path) -> None:
    text, line, key = BROKEN[case]
    path = tmp_path / f"{case}.yaml"
    path.write_text(text)
    with pytest.raises(TreeError) as err:
        load_tree(path)
    message = str(err.value)
    assert message.startswith(f"{path}:{line}: {key}:"), message
    assert "\n" not in message


def test_include_with_remap(tmp_path: Path) -> None:
    """A SubTree stays a node of the tree, the included file's root its child; the remap
    is kept for the builder (each SubTree instance has its own blackboard scope)."""
    (tmp_path / "inner.yaml").write_text(
        "ports: {w: expected width (m)}\nroot:\n  type: Guard\n  condition: object_held\n  args: {width: '{w}'}\n")
    (tmp_path / "outer.yaml").write_text(
        "root:\n  type: Sequence\n  memory: false\n  children:\n    - type: SetBlackboard\n      value: 0.04\n"
        "      output_key: '{block_width}'\n    - type: SubTree\n      name: held?\n"
        "      include: inner.yaml\n      remap: {w: block_width}\n")
    spec = load_tree(tmp_path / "outer.yaml")
    sub = spec.children[1]
    assert sub.type == "SubTree" and sub.name == "held?" and sub.params["remap"] == {"w": "block_width"}
    guard = sub.children[0]
    assert guard.type == "Guard" and guard.params["args"] == {"width": "{w}"}
    assert guard.source.endswith("inner.yaml:3") and guard.ports == {"w": "expected width (m)"}


def test_include_cycle_is_an_error(tmp_path: Path) -> None:
    (tmp_path / "a.yaml").write_text("root:\n  type: SubTree\n  include: a.yaml\n")
    with pytest.raises(TreeError, match="include"):
        load_tree(tmp_path / "a.yaml")


def test_compiled_plan_round_trip(small_plan, tmp_path: Path) -> None:
    sequence, task = small_plan
    spec = compile_plan(sequence, task)
    path = tmp_path / "plan.yaml"
    save_tree(spec, path, command=task.command)
    assert load_tree(path) == spec
    assert read_command(path) == task.command
    assert dump_tree(load_tree(path), task.command) == path.read_text()


GOLDEN = """\
Sequence "Plan" [memory=True]
+-- Sequence "red_block in bowl" [memory=True]
|   +-- Guard "scene as planned?" [condition=scene_as_planned]
|   +-- Skill "01 move red_block to (0.500, 0.100, 0.120, +0.00)" [kind=move target=red_block goal=red_block_in_bowl]
|   +-- Guard "ee_at_pose?" [condition=ee_at_pose]
|   +-- Skill "02 descend red_block z=0.020" [kind=descend target=red_block goal=red_block_in_bowl]
|   +-- Guard "depth_reached_or_contact?" [condition=depth_reached_or_contact]
|   +-- Skill "03 close red_block width=0.040" [kind=close target=red_block goal=red_block_in_bowl]
|   +-- Guard "object_held?" [condition=object_held]
|   +-- Skill "04 lift red_block z=0.150" [kind=lift target=red_block goal=red_block_in_bowl]
|   +-- Guard "object_lifted?" [condition=object_lifted]
|   +-- Skill "05 move bowl to (0.450, -0.150, 0.150, +0.00)" [kind=move target=bowl goal=red_block_in_bowl]
|   +-- Guard "ee_at_pose?" [condition=ee_at_pose]
|   +-- Skill "06 descend bowl z=0.070" [kind=descend target=bowl goal=red_block_in_bowl]
|   +-- Guard "depth_reached_or_contact?" [condition=depth_reached_or_contact]
|   +-- Skill "07 release red_block width=0.080" [kind=release target=red_block goal=red_block_in_bowl]
|   +-- Guard "gripper_open?" [condition=gripper_open]
|   +-- Guard "object_released?" [condition=object_released]
|   +-- Observe "observe red_block"
|   `-- VerifyGoal "red_block in bowl?" [goal=red_block_in_bowl]
`-- GoalsStillHold "goals still hold?\""""


def test_golden_outline_of_a_small_plan(small_plan) -> None:
    sequence, task = small_plan
    assert outline(compile_plan(sequence, task), unicode=False) == GOLDEN


def test_open_loop_plan_has_no_guards(small_plan) -> None:
    sequence, task = small_plan
    spec = compile_plan(sequence, task, verify=False)
    types = {n.type for n in spec.walk()}
    assert "Skill" in types and not types & {"Guard", "Observe", "VerifyGoal", "GoalsStillHold"}


def test_a_goal_that_needs_no_action_is_still_verified(small_plan) -> None:
    sequence, task = small_plan
    done = GroundedGoal("blue_block_in_bowl", "blue_block", "in", {"region": "bowl"}, {"pos": 0.02},
                        Condition("in_region", {"object": "blue_block", "region": "bowl"}))
    task = GroundedTask(task.command, task.family, [*task.goals, done])
    blocks = compile_plan(sequence, task).children
    assert [b.name for b in blocks] == ["red_block in bowl", "blue_block_in_bowl already?", "goals still hold?"]
    assert [(n.type, n.params.get("goal")) for n in blocks[1].children] == [
        ("Observe", None), ("VerifyGoal", "blue_block_in_bowl")]

"""Ports and a SubTree remap: one subtree file used twice, each time on another key.

`trees/reach.yaml` declares an input port `pose`; `trees/two_reaches.yaml` writes two
poses with SetBlackboard and includes reach.yaml twice, remapping `pose` to each. The
blackboard data flow is checked before the first tick: a key read that nothing writes is
an error with file:line. The tree runs as the plan of `arbrain exec`.

    python examples/05_ports_and_subtree.py
    arbrain exec examples/trees/two_reaches.yaml --scene pick-place --command "put all blocks in the bowl" --show-tree
"""
from __future__ import annotations

import tempfile
from pathlib import Path

from bt_arbrain.bt import TreeError, load_tree, outline
from bt_arbrain.eval.trial import RunOptions, TrialSpec, run_trial

HERE = Path(__file__).parent / "trees"


def main() -> None:
    spec = load_tree(HERE / "two_reaches.yaml")
    print(outline(spec))
    with tempfile.TemporaryDirectory() as folder:
        typo = Path(folder) / "typo.yaml"  # reads {rihgt}: nothing writes it
        typo.write_text((HERE / "two_reaches.yaml").read_text().replace("remap: {pose: right}", "remap: {pose: rihgt}")
                        .replace("include: reach.yaml", f"include: {HERE / 'reach.yaml'}"))
        try:
            load_tree(typo)
        except TreeError as exc:
            print(f"\n{exc}")
    record = run_trial(TrialSpec("pick-place", seed=0, command="put all blocks in the bowl",
                                 scene_opts=(("blocks", "1"),)), RunOptions(tree_file=str(HERE / "two_reaches.yaml")))
    moves = [a for a in record["actions"] if a["kind"] == "move"]
    print(f"\nran {len(record['actions'])} actions ({len(moves)} moves) in {record['sim_time_s']:.1f} s of robot time; "
          f"the brain: {record['failure_reason'] or 'done'}")


if __name__ == "__main__":
    main()

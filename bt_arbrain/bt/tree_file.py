"""A tree file given to `exec`, made ready to run: a root tree (it has a PlanSlot) or a plan.

Its literal target poses are checked for reachability first, so an unreachable pose is
refused before the first tick (a TreeError naming the node's line), not met halfway
through a plan.
"""
from __future__ import annotations

from pathlib import Path

from ..geometry import pose_from_xyzyaw
from .brain import Brain
from .ports import is_port
from .spec import NodeSpec, TreeError
from .yaml_io import load_tree


def prepare_tree_file(path: str, brain: Brain) -> tuple[Path | None, NodeSpec | None]:
    """(root tree file, None) for a file with a PlanSlot, else (None, its spec as the plan).
    Raises TreeError when the file is invalid or names an unreachable pose."""
    spec = load_tree(path)
    check_reachable(spec, brain)
    if any(n.type == "PlanSlot" for n in spec.walk()):
        return Path(path), None
    return None, spec


def check_reachable(spec: NodeSpec, brain: Brain) -> None:
    """Every literal target pose of the tree's skills reachable by IK from where the arm is."""
    q0 = brain.robot.joint_positions()
    for node in spec.walk():
        xi = (node.params.get("xi") or {}) if node.type == "Skill" else {}
        poses = [xi["pose"]] if "pose" in xi else list(xi.get("path", []))
        for pose in poses:
            if isinstance(pose, list) and not any(is_port(v) for v in pose) and \
                    brain.kinematics.ik(pose_from_xyzyaw(pose), q0) is None:
                raise TreeError(f"{node.source}: xi: unreachable target pose {pose}")

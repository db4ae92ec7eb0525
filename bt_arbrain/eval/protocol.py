"""The evaluation protocol's vocabulary (paper, "Evaluation Protocol and Metrics").

Names of scenes, variants and faults as the trial runner spells them, their display labels
as the paper's tables spell them, and the paper's trial counts. Data only.
"""
from __future__ import annotations

#: Scenes in the order of the paper's tables, with the condition names the tables use.
CONDITION_LABELS: dict[str, str] = {
    "clean-board": "Clean Board",
    "pick-place": "Pick-and-Place",
    "pyramid-flat": "Pyramid–Flat",
    "pyramid-irregular": "Pyramid–Irregular",
}
PAPER_SCENES: tuple[str, ...] = tuple(CONDITION_LABELS)
#: Every scene a trial may run in: the paper's four and the tabletop family (its command
#: set gives each seed a command and what it expects; sim/tasks/tabletop.py).
SCENES: tuple[str, ...] = (*PAPER_SCENES, "tabletop")

#: Trials per condition in the paper: N = 10 for Clean Board and Pick-and-Place,
#: N = 5 for each Pyramid Stacking condition.
DEFAULT_TRIALS: dict[str, int] = {
    "clean-board": 10,
    "pick-place": 10,
    "pyramid-flat": 5,
    "pyramid-irregular": 5,
    "tabletop": 26,  # two seeds of each of its 13 target categories (seed s: category s mod 13)
}

#: Brain variants (component ablations) and their labels in the ablation table.
VARIANT_LABELS: dict[str, str] = {
    "full": "Full",
    "no-state-inference": "No state inference",
    "no-cost-selection": "No cost-based selection",
    "single-call": "Single LLM call",
    "open-loop": "Open loop (no verification)",
}
VARIANTS: tuple[str, ...] = tuple(VARIANT_LABELS)

#: Injected faults (none in the paper's tables; its qualitative figures show a human disturbance).
FAULT_LABELS: dict[str, str] = {
    "none": "none",
    "human-disturbance": "human disturbance",
    "human-takes-back": "placed object taken back",
    "human-knocks-pyramid": "pyramid's upper level knocked off",
    "human-moves-eraser": "eraser taken mid-wipe",
    "grasp-slip": "grasp slip",
    "double-slip": "two grasp slips",
    "perception-noise": "perception noise",
    "actuation-noise": "actuation noise",
    "actuation-noise-white": "white actuation noise",
    "camera-miscalibration": "camera miscalibration",
    "lighting": "lighting",
    "latency": "camera latency",
    "combined": "combined",
}
FAULTS: tuple[str, ...] = tuple(FAULT_LABELS)

PLANNERS: tuple[str, ...] = ("rules", "anthropic", "openai")


def check_names(kind: str, names: tuple[str, ...] | list[str], known: tuple[str, ...]) -> None:
    """Raise ValueError naming the first unknown entry of `names` (kind: "scene", ...)."""
    for name in names:
        if name not in known:
            raise ValueError(f"unknown {kind} {name!r}; expected one of {', '.join(known)}")


def order_index(name: str, known: tuple[str, ...]) -> int:
    """Sort key placing known names in protocol order and unknown ones after them."""
    return known.index(name) if name in known else len(known)

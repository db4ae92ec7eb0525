"""Seeded faults of a trial, injected from the simulator side (the brain is not told):
noise from the start, grasp slips, and what a person does to the scene (docs/evaluation.md,
"Faults"). One module per kind; `FaultSchedule` runs the one a trial names."""
from .base import Fault
from .schedule import FAULT_KINDS, SEED_OFFSET, FaultSchedule
from .spots import SPOT_CLEARANCE, free_spot, placed_objects, unplaced_objects

__all__ = ["FAULT_KINDS", "SEED_OFFSET", "SPOT_CLEARANCE", "Fault", "FaultSchedule", "free_spot", "placed_objects",
           "unplaced_objects"]

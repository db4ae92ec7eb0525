"""What composition hands to selection: a plan problem, not a list of every sequence.

A task's candidate set C_t is implicit: fill every slot (a bowl drop spot, a pyramid slot,
the board) with one resource (a block, a brick, the eraser) in an order that respects slot
precedence, choosing one Option per step. An Option is the body of one unit (e.g. Descend
-> Close -> Lift -> Move -> Descend -> Release) that starts at its `entry` pose; selection
joins units with an approach Move (`PlanProblem.connect`). Enumerating orders x
assignments x options gives the explicit candidates; selection searches them by DP.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

from bt_arbrain.hand import HandState
from bt_arbrain.types import AtomicAction, ObjectDescriptor

from .common import approach

Pose = tuple[float, float, float, float]


@dataclass(frozen=True)
class Pickup:
    """The start of a unit, shared by every slot the object may go to: from `entry` the
    actions that end with the object held above its old place (reorientation included).
    lands_near: what a reorientation or slide would set the object down against (object
    ids, or a region such as the pyramid): the movable ones must be used first, any other
    rules the pickup out. in_the_way_of: the slots (names) whose brick the hand would hit
    at the grasp, were they built by then (composition offers the pickup only for a slot
    those are built on, which selection fills after it)."""

    label: str
    entry_state: HandState
    actions: tuple[AtomicAction, ...]
    yaw: float  # rad, the hand's yaw while holding the object
    lands_near: frozenset[str] = frozenset()
    in_the_way_of: frozenset[str] = frozenset()


@dataclass(frozen=True)
class Option:
    """One way to fill `slot` with `resource`: the body actions, run from `entry_state`
    (the hand at `entry` = [x, y, z, yaw], base frame, m / rad), ending in `exit`. When the
    body starts with a shared `pickup` (its actions first), selection evaluates that part
    once; shared actions carry goal "", stamped with `goal` in the selected plan.

    Tokens make the all-different constraints of a task: an option consumes `tokens`
    (default: its resource, the object it moves; also e.g. a drop spot, a distinct place,
    the top of a support) and may be chosen only once `needs` are consumed (the drop spot
    before it, the object it lands on). `binding` is what the option decides of its goal's
    open roles (role -> value); `binding_from` names roles whose value is the resource of
    another slot (a tower level's support is the block below)."""

    slot: str
    resource: str
    label: str
    entry_state: HandState
    body: tuple[AtomicAction, ...]
    exit: HandState
    goal: str = ""
    pickup: Pickup | None = None
    tokens: frozenset[str] = frozenset()
    needs: frozenset[str] = frozenset()
    binding: tuple[tuple[str, str], ...] = ()
    binding_from: tuple[tuple[str, str], ...] = ()

    @property
    def entry(self) -> Pose:
        return self.entry_state.pose  # type: ignore[return-value]

    @property
    def consumes(self) -> frozenset[str]:
        """What choosing this option uses up: its tokens, its resource among them."""
        return self.tokens | {self.resource}


@dataclass(frozen=True)
class Slot:
    """A place to fill; `requires`: slots that must be filled (and verified) before it."""

    name: str
    requires: frozenset[str] = frozenset()


@dataclass
class PlanProblem:
    """One way to compose a grounded task (composition may offer several).

    start: the hand when the first unit begins (after `prefix`); slots in canonical order;
    options per (slot, resource); safe_z: transport height (m) of every approach;
    yaw_period: the symmetry period (rad) shared by all options' grasp yaws (pi/2 for cubes,
    pi for bricks), so exit yaws modulo it are equivalent; obstacles: the objects as they
    stand when the first unit begins; movable: resources whose boxes vanish once used;
    initial: the hand before `prefix` (None: no prefix, `start`).
    """

    family: str
    label: str
    start: HandState
    slots: list[Slot]
    options: dict[tuple[str, str], list[Option]]
    safe_z: float
    yaw_period: float = 2.0 * math.pi
    prefix: list[AtomicAction] = field(default_factory=list)
    obstacles: list[ObjectDescriptor] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)
    initial: HandState | None = None
    #: Preference: selection takes a feasible problem of the lowest rank, the cheapest
    #: within it (rank 1: one that repeats a way that already failed on an object).
    rank: int = 0

    @property
    def resources(self) -> list[str]:
        return sorted({r for _, r in self.options})

    @property
    def movable(self) -> frozenset[str]:
        return frozenset(self.resources)

    def connect(self, start: HandState, option: Option, checked: bool = True) -> AtomicAction:
        """The approach Move from `start` to the option's entry (through safe_z);
        checked=False skips validation (costing candidates only, never for execution)."""
        return approach(start, option.entry, self.safe_z, option.resource, option.goal, checked)

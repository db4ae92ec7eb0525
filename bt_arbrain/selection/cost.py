"""Execution-time cost of a plan: J = sum over its actions of c(kind, d, theta, g) (s).

d: end-effector translation (m), theta: absolute yaw rotation (rad), g: gripper operations,
all from `Skill.cost_terms` while the hand state is chained through `Skill.predict`.

Two models answer c:
- `LinearCostModel`, the paper's: c = a_d d + a_theta theta + a_g g for every action, with
  its real-robot calibration a_d = 27.39 s/m, a_theta = 2.72 s/rad, a_g = 1.23 s
  (`PAPER_COST`);
- `PerSkillCostModel`, fitted by `arbrain calibrate --per-skill` from logged executions:
  c = c0_k + a_d,k d + a_theta,k theta + a_g,k g with coefficients per skill kind k
  (a Descend, which slows down to touch, is not a Move).
`cost_model("paper" | "calibrated" | FILE.json)` gives the one `--cost` names.
"""
from __future__ import annotations

import json
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any, Iterable, Mapping, Protocol

from bt_arbrain import skills
from bt_arbrain.hand import HandState
from bt_arbrain.skills import CostTerms
from bt_arbrain.types import AtomicAction

#: The calibrated model shipped with the package: fitted on this simulator's executions
#: (`arbrain calibrate --per-skill`, docs/evaluation.md, "Cost model").
CALIBRATED_FILE = Path(__file__).with_name("calibrated_cost.json")


class CostModel(Protocol):
    """What selection asks of a cost model."""

    #: "paper", "calibrated" or the file it came from (recorded with each trial).
    name: str

    def action_cost(self, kind: str, terms: CostTerms) -> float:
        """Predicted execution time (s) of one action of skill `kind` with these terms."""
        ...

    @property
    def approach_s_per_m(self) -> float:
        """A lower bound on the seconds per metre of an approach Move (the search's
        admissible bound on what is still to come)."""
        ...


@dataclass(frozen=True)
class LinearCostModel:
    """Coefficients converting the terms to seconds: a_d = 1 / mean speed (s/m),
    a_theta = 1 / mean yaw rate (s/rad), a_g = mean gripper operation time (s); the same
    for every skill. Defaults: the paper's real-robot calibration."""

    alpha_d: float = 27.39
    alpha_theta: float = 2.72
    alpha_g: float = 1.23
    name: str = "paper"

    def of(self, terms: CostTerms) -> float:
        """c (s) of one action's (or a sequence's summed) terms."""
        return self.alpha_d * terms.d + self.alpha_theta * terms.theta + self.alpha_g * terms.g

    def action_cost(self, kind: str, terms: CostTerms) -> float:
        return self.of(terms)

    @property
    def approach_s_per_m(self) -> float:
        return self.alpha_d


@dataclass(frozen=True)
class SkillTime:
    """One skill's time model: t = intercept_s + alpha_d d + alpha_theta theta + alpha_g g
    (s; intercept_s: the time every action of the kind takes whatever it does, settling
    and verification)."""

    alpha_d: float = 0.0
    alpha_theta: float = 0.0
    alpha_g: float = 0.0
    intercept_s: float = 0.0

    def of(self, terms: CostTerms) -> float:
        return self.intercept_s + self.alpha_d * terms.d + self.alpha_theta * terms.theta + self.alpha_g * terms.g


@dataclass(frozen=True)
class PerSkillCostModel:
    """A SkillTime per skill kind; `fallback` for kinds the fit has not seen (fitted on every
    action together)."""

    skills: Mapping[str, SkillTime]
    fallback: SkillTime
    name: str = "calibrated"
    fit: Mapping[str, Any] = field(default_factory=dict)  # how it was fitted (r2, n, ...), for the record

    def action_cost(self, kind: str, terms: CostTerms) -> float:
        return self.skills.get(kind, self.fallback).of(terms)

    @property
    def approach_s_per_m(self) -> float:
        return self.skills.get("move", self.fallback).alpha_d

    def to_dict(self) -> dict[str, Any]:
        return {"model": "per-skill", "skills": {k: asdict(v) for k, v in sorted(self.skills.items())},
                "fallback": asdict(self.fallback), "fit": dict(self.fit)}

    @classmethod
    def from_dict(cls, data: Mapping[str, Any], name: str = "calibrated") -> "PerSkillCostModel":
        """The model of a `to_dict` (or `arbrain calibrate --per-skill --json`) object;
        ValueError when it is not one."""
        try:
            if data.get("model") != "per-skill":
                raise ValueError("not a per-skill cost model (write one with arbrain calibrate --per-skill)")
            skill_times = {str(k): SkillTime(**{f: float(x) for f, x in v.items()}) for k, v in data["skills"].items()}
            fallback = SkillTime(**{f: float(x) for f, x in data["fallback"].items()})
        except (AttributeError, KeyError, TypeError) as exc:
            raise ValueError(f"not a per-skill cost model ({exc})") from None
        coefficients = [*skill_times.values(), fallback]
        if any(min(asdict(c).values()) < 0 for c in coefficients):
            raise ValueError("a cost model's coefficients must be >= 0 (times cannot be negative)")
        return cls(skill_times, fallback, name, dict(data.get("fit", {})))


#: The paper's model (α_d = 27.39 s/m, α_θ = 2.72 s/rad, α_g = 1.23 s).
PAPER_COST = LinearCostModel()
#: What --cost accepts besides a file.
COST_MODELS = ("paper", "calibrated")


def cost_model(which: str) -> CostModel:
    """The model `--cost` names: "paper", "calibrated" (the packaged fit) or a JSON file
    written by `arbrain calibrate --per-skill --out FILE`. ValueError (one line) otherwise."""
    if which == "paper":
        return PAPER_COST
    path = CALIBRATED_FILE if which == "calibrated" else Path(which)
    try:
        data = json.loads(path.read_text())
    except OSError as exc:
        raise ValueError(f"--cost: {which!r} is neither {' nor '.join(COST_MODELS)} nor a readable file "
                         f"({exc.strerror})") from None
    except json.JSONDecodeError as exc:
        raise ValueError(f"{path}: not JSON (line {exc.lineno}: {exc.msg})") from None
    try:
        return PerSkillCostModel.from_dict(data, name=which)
    except ValueError as exc:
        raise ValueError(f"{path}: {exc}") from None


def sequence_terms(start: HandState, actions: Iterable[AtomicAction]) -> CostTerms:
    """Summed (d, theta, g) of a sequence run from `start`."""
    return sequence_cost(PAPER_COST, start, actions)[1]


def sequence_cost(model: CostModel, start: HandState, actions: Iterable[AtomicAction]) -> tuple[float, CostTerms]:
    """J (s) and the summed terms of a sequence run from `start`, each action costed by its kind."""
    total, cost = CostTerms(), 0.0
    state = start
    for a in actions:
        skill = skills.get(a.kind)
        terms = skill.cost_terms(state, a)
        total, cost = total + terms, cost + model.action_cost(a.kind, terms)
        state = skill.predict(state, a)
    return cost, total

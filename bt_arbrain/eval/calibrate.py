"""Fit the cost model's coefficients from logged executions (paper, eqs. action_cost and
cost_coefficients).

Model, per executed atomic action h:   t_h ≈ α_d d_h + α_θ θ_h + α_g g_h  (+ c_0 if asked)
t_h: the action's simulated duration (s); d_h: end-effector translation (m); θ_h: absolute yaw
rotation (rad); g_h: gripper open/close operations (count). The coefficients are fitted by
non-negative least squares, then read as the paper does: v̄ = 1/α_d, ω̄ = 1/α_θ, t̄_g = α_g.
The optional constant c_0 (seconds per action) absorbs per-action overhead that none of the
three terms explains (settling, verification, perception refresh); the paper's model has none.

`calibrate_per_skill` fits the same form with c_0, once per skill kind (a Descend slows to
touch, a Close waits for the fingers: one speed for all of them fits poorly), and reports the
fit where it is used: per action (R², pooled over kinds), per plan (the median relative
error of a trial's summed prediction against its executed time) and two-fold
cross-validated (fitted on even-numbered records, checked on odd ones, and back). The
result is a `selection.PerSkillCostModel` (`--cost FILE`).
"""
from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Iterable

import numpy as np

from bt_arbrain.eval.progress import terminal_bar
from bt_arbrain.eval.reference import PAPER_ALPHA
from bt_arbrain.eval.store import iter_jsonl
from bt_arbrain.selection.cost import PAPER_COST, CostModel, PerSkillCostModel, SkillTime
from bt_arbrain.skills import CostTerms

TERMS = ("d", "theta", "g")
COEFFICIENTS = ("alpha_d", "alpha_theta", "alpha_g")


@dataclass(frozen=True)
class ActionSample:
    """One executed action: its kind, cost terms (m, rad, count) and measured duration (s)."""

    kind: str
    d: float
    theta: float
    g: float
    time_s: float

    @property
    def terms(self) -> CostTerms:
        """The cost terms a model prices (g back to a count of operations)."""
        return CostTerms(self.d, self.theta, int(round(self.g)))


def _sample(entry: dict[str, Any]) -> ActionSample | None:
    """An action entry {"kind", "sim_time_s", "terms": {"d","theta","g"}} as a sample; None for
    actions that did not complete (their time does not measure the full motion) or lack data."""
    if entry.get("status", "SUCCESS") != "SUCCESS":
        return None
    terms = entry.get("terms") or {}
    try:
        values = [float(terms.get(t, 0.0)) for t in TERMS] + [float(entry["sim_time_s"])]
    except (KeyError, TypeError, ValueError):
        return None
    if not all(math.isfinite(v) for v in values):
        return None
    return ActionSample(str(entry.get("kind", "")), *values)


def action_samples(objects: Iterable[dict[str, Any]]) -> list[ActionSample]:
    """The executed actions of trial records (their "actions" lists) and/or bare action entries."""
    samples = []
    for obj in objects:
        entries = obj["actions"] if isinstance(obj.get("actions"), list) else [obj] if "terms" in obj else []
        samples.extend(s for s in map(_sample, entries) if s is not None)
    return samples


def nnls(A: np.ndarray, b: np.ndarray) -> np.ndarray:
    """argmin ||A x - b|| subject to x >= 0, exactly, by trying every passive set.

    The NNLS optimum is the unconstrained fit on its set of non-zero coefficients, so the best
    non-negative subset fit is it; with at most four unknowns the 16 subsets are cheap.
    """
    p = A.shape[1]
    best, best_res = np.zeros(p), float(b @ b)
    for k in range(1, p + 1):
        for cols in itertools.combinations(range(p), k):
            x_s = np.linalg.lstsq(A[:, cols], b, rcond=None)[0]
            if np.any(x_s < 0):
                continue
            x = np.zeros(p)
            x[list(cols)] = x_s
            res = float(np.sum((A @ x - b) ** 2))
            if res < best_res - 1e-12:
                best, best_res = x, res
    return best


def _finite_or_none(x: float) -> float | None:
    return x if math.isfinite(x) else None


@dataclass(frozen=True)
class CalibrationResult:
    """Fitted coefficients (α_d s/m, α_θ s/rad, α_g s, intercept s/action) and fit quality.

    r2 is the ordinary (centred) coefficient of determination; rmse_s the residual RMS (s);
    unidentified lists terms that were zero in every sample (their α is meaningless: 0).
    """

    alpha_d: float
    alpha_theta: float
    alpha_g: float
    intercept_s: float
    r2: float
    rmse_s: float
    n: int
    fit_intercept: bool
    unidentified: tuple[str, ...] = ()
    rmse_by_kind: dict[str, float] = field(default_factory=dict)

    @property
    def v_bar(self) -> float:
        """Mean translational speed v̄ = 1/α_d (m/s; inf when α_d = 0)."""
        return 1.0 / self.alpha_d if self.alpha_d > 0 else math.inf

    @property
    def omega_bar(self) -> float:
        """Mean yaw speed ω̄ = 1/α_θ (rad/s; inf when α_θ = 0)."""
        return 1.0 / self.alpha_theta if self.alpha_theta > 0 else math.inf

    @property
    def t_g(self) -> float:
        """Mean gripper operation time t̄_g = α_g (s)."""
        return self.alpha_g

    def versus_paper(self) -> dict[str, dict[str, float]]:
        """Each fitted α beside the paper's real-robot value, with their ratio (fitted / paper)."""
        return {name: {"fitted": getattr(self, name), "paper": ref, "ratio": getattr(self, name) / ref}
                for name, ref in PAPER_ALPHA.items()}

    def to_dict(self) -> dict[str, Any]:
        return {
            "model": "t = alpha_d*d + alpha_theta*theta + alpha_g*g" + (" + c0" if self.fit_intercept else ""),
            **{name: getattr(self, name) for name in COEFFICIENTS},
            "intercept_s": self.intercept_s,
            # JSON has no infinity: an unmeasured speed (α = 0) is null.
            "v_bar_m_per_s": _finite_or_none(self.v_bar), "omega_bar_rad_per_s": _finite_or_none(self.omega_bar),
            "t_g_s": self.t_g, "r2": _finite_or_none(self.r2), "rmse_s": self.rmse_s, "n": self.n,
            "unidentified": list(self.unidentified), "rmse_by_kind": dict(self.rmse_by_kind),
            "paper": self.versus_paper(),
        }


def calibrate(records: Iterable[dict[str, Any]], fit_intercept: bool = False) -> CalibrationResult:
    """Fit the cost coefficients to the executed actions of `records` (see `action_samples`).

    Raises ValueError when there are fewer usable actions than unknowns.
    """
    samples = action_samples(records)
    n_unknowns = len(TERMS) + int(fit_intercept)
    if len(samples) < n_unknowns:
        raise ValueError(f"calibration needs at least {n_unknowns} executed actions, got {len(samples)}")
    X = np.array([[s.d, s.theta, s.g] for s in samples])
    t = np.array([s.time_s for s in samples])
    A = np.hstack([X, np.ones((len(samples), 1))]) if fit_intercept else X
    coef = nnls(A, t)
    resid = t - A @ coef
    ss_tot = float(np.sum((t - t.mean()) ** 2))
    r2 = 1.0 - float(resid @ resid) / ss_tot if ss_tot > 0 else float("nan")
    kinds = sorted({s.kind for s in samples})
    by_kind = {k: float(np.sqrt(np.mean([r ** 2 for r, s in zip(resid, samples) if s.kind == k])))
               for k in kinds}
    return CalibrationResult(
        alpha_d=float(coef[0]), alpha_theta=float(coef[1]), alpha_g=float(coef[2]),
        intercept_s=float(coef[3]) if fit_intercept else 0.0, r2=r2,
        rmse_s=float(np.sqrt(np.mean(resid ** 2))), n=len(samples), fit_intercept=fit_intercept,
        unidentified=tuple(name for name, col in zip(TERMS, X.T) if not np.any(col)),
        rmse_by_kind=by_kind,
    )


def calibrate_from_files(paths: Iterable[str | Path], fit_intercept: bool = False) -> dict[str, Any]:
    """Calibrate from JSONL files (campaign `trials.jsonl`, or `arbrain run --log` files whose
    lines are trial records or action entries); the result as a JSON-ready dict."""
    return calibrate(_read(paths), fit_intercept=fit_intercept).to_dict()


# ---- per skill ---------------------------------------------------------------------------
#: Fewest actions of a kind for it to get its own fit (fewer: the fallback prices it).
MIN_PER_KIND = 8


def _fit_skill(samples: list[ActionSample]) -> SkillTime:
    """NNLS of t = c0 + a_d d + a_theta theta + a_g g on one kind's samples (a term that is
    zero in every sample is left at 0)."""
    A = np.array([[s.d, s.theta, s.g, 1.0] for s in samples])
    t = np.array([s.time_s for s in samples])
    used = [j for j in range(4) if np.any(A[:, j])]
    coef = np.zeros(4)
    coef[used] = nnls(A[:, used], t)
    return SkillTime(alpha_d=float(coef[0]), alpha_theta=float(coef[1]), alpha_g=float(coef[2]),
                     intercept_s=float(coef[3]))


def fit_per_skill(samples: list[ActionSample]) -> PerSkillCostModel:
    """A SkillTime per kind with at least MIN_PER_KIND samples, and one over all samples as
    the fallback. ValueError with fewer than four samples in all."""
    if len(samples) < 4:
        raise ValueError(f"calibration needs at least 4 executed actions, got {len(samples)}")
    kinds = sorted({s.kind for s in samples})
    per_kind = {k: _fit_skill(group) for k in kinds
                if len(group := [s for s in samples if s.kind == k]) >= MIN_PER_KIND}
    return PerSkillCostModel(per_kind, _fit_skill(samples))


def _r2(predicted: np.ndarray, executed: np.ndarray) -> float:
    ss_tot = float(np.sum((executed - executed.mean()) ** 2))
    return 1.0 - float(np.sum((executed - predicted) ** 2)) / ss_tot if ss_tot > 0 else float("nan")


def plans_of(records: Iterable[dict[str, Any]]) -> list[list[ActionSample]]:
    """Each trial record's executed actions, for the trials whose every action completed
    (what was executed is then the plan, start to end); bare action lines are no plan."""
    plans = []
    for r in records:
        entries = r.get("actions") if isinstance(r.get("actions"), list) else None
        if not entries or any(e.get("status", "SUCCESS") != "SUCCESS" for e in entries):
            continue
        samples = action_samples([r])
        if len(samples) == len(entries):
            plans.append(samples)
    return plans


@dataclass(frozen=True)
class FitQuality:
    """How well a model predicts executed time: per action (R², RMSE s, n) and per plan
    (median and 90th percentile of |predicted - executed| / executed over `plans` plans)."""

    r2: float
    rmse_s: float
    n: int
    plan_median_rel_error: float
    plan_p90_rel_error: float
    plans: int

    def to_dict(self) -> dict[str, Any]:
        return {"r2": _finite_or_none(self.r2), "rmse_s": self.rmse_s, "n": self.n,
                "plan_median_rel_error": _finite_or_none(self.plan_median_rel_error),
                "plan_p90_rel_error": _finite_or_none(self.plan_p90_rel_error), "plans": self.plans}


def quality(model: CostModel, samples: list[ActionSample], plans: list[list[ActionSample]]) -> FitQuality:
    """The FitQuality of `model` on these actions and plans."""
    def predict(s: ActionSample) -> float:
        return model.action_cost(s.kind, s.terms)

    predicted = np.array([predict(s) for s in samples])
    executed = np.array([s.time_s for s in samples])
    rel = np.array([abs(sum(map(predict, p)) - sum(s.time_s for s in p)) / sum(s.time_s for s in p)
                    for p in plans if sum(s.time_s for s in p) > 0])
    return FitQuality(_r2(predicted, executed), float(np.sqrt(np.mean((predicted - executed) ** 2))), len(samples),
                      float(np.median(rel)) if rel.size else float("nan"),
                      float(np.percentile(rel, 90)) if rel.size else float("nan"), int(rel.size))


def calibrate_per_skill(records: Iterable[dict[str, Any]]) -> dict[str, Any]:
    """Fit a PerSkillCostModel to the records' executed actions; the model's dict (what
    `--cost FILE` reads) with its fit quality in-sample, cross-validated and, beside it, the
    paper's model on the same actions."""
    records = list(records)
    samples = action_samples(records)
    model = fit_per_skill(samples)
    halves = [[r for i, r in enumerate(records) if i % 2 == k] for k in (0, 1)]
    folds = []
    for train, test in (halves, halves[::-1]):
        train_samples, test_samples = action_samples(train), action_samples(test)
        if len(train_samples) >= 4 and test_samples:
            folds.append(quality(fit_per_skill(train_samples), test_samples, plans_of(test)))
    plans = plans_of(records)
    fit = {"in_sample": quality(model, samples, plans).to_dict(),
           "cross_validated": [f.to_dict() for f in folds],
           "paper_alpha_on_same_actions": quality(PAPER_COST, samples, plans).to_dict(),
           "per_kind": {k: {"n": sum(s.kind == k for s in samples),
                            "rmse_s": float(np.sqrt(np.mean([(model.action_cost(k, s.terms)
                                                              - s.time_s) ** 2 for s in samples if s.kind == k])))}
                        for k in sorted({s.kind for s in samples})},
           "records": len(records)}
    return PerSkillCostModel(model.skills, model.fallback, fit=fit).to_dict()


def calibrate_per_skill_from_files(paths: Iterable[str | Path]) -> dict[str, Any]:
    """`calibrate_per_skill` of the records in JSONL files (as `calibrate_from_files`)."""
    return calibrate_per_skill(_read(paths))


def _read(paths: Iterable[str | Path]) -> list[dict[str, Any]]:
    """Every JSON line of the files, with a bar per file on a terminal (campaign files run
    to tens of megabytes)."""
    paths = list(paths)
    bar = terminal_bar(len(paths))
    objects = []
    for p in paths:
        objects += list(iter_jsonl(Path(p)))
        bar.advance()
    bar.close()
    return objects

"""The paper's metrics over trial records ("Evaluation Protocol and Metrics").

SR = 100/N Σ s_r (percent, with n_s/N); TP as mean ± sample standard deviation (ddof = 1,
0 for N = 1) over all trials; completion time (simulated seconds) over successful trials
only, None ("--" in tables) when none succeeded. Beside them: mean wall time, mean replans,
and how well the selected plan's predicted cost J matched the executed time.
"""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import Any, Iterable

from bt_arbrain.eval.protocol import FAULTS, PLANNERS, SCENES, VARIANTS, order_index

#: Records are grouped into conditions by these fields.
GROUP_FIELDS = ("scene", "variant", "planner", "fault")
GroupKey = tuple[str, str, str, str]

_Z95 = 1.959964  # standard normal quantile for a two-sided 95 % interval


def mean_sd(values: Iterable[float]) -> tuple[float, float]:
    """Mean and sample standard deviation (ddof = 1; 0 for a single value). ValueError if empty."""
    xs = [float(v) for v in values]
    if not xs:
        raise ValueError("mean_sd of no values")
    mean = sum(xs) / len(xs)
    if len(xs) == 1:
        return mean, 0.0
    return mean, math.sqrt(sum((x - mean) ** 2 for x in xs) / (len(xs) - 1))


def wilson_interval(successes: int, n: int, z: float = _Z95) -> tuple[float, float]:
    """Wilson score interval of a success rate, in percent: better than p ± z·se at small N
    (it stays inside [0, 100] and is not degenerate at 0/N or N/N)."""
    if n <= 0:
        return 0.0, 100.0
    p = successes / n
    denom = 1 + z * z / n
    centre = (p + z * z / (2 * n)) / denom
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / denom
    return 100 * max(centre - half, 0.0), 100 * min(centre + half, 1.0)


def _number(value: Any) -> float | None:
    """A finite float, or None for missing / null / non-finite values."""
    if value is None:
        return None
    x = float(value)
    return x if math.isfinite(x) else None


@dataclass(frozen=True)
class ConditionStats:
    """The metrics of one condition (scene, variant, planner, fault) over its N trials.

    Percentages in %, times in seconds (time_*: simulated robot time, wall_*: wall clock).
    """

    scene: str
    variant: str
    planner: str
    fault: str
    n: int
    n_success: int
    sr_pct: float
    sr_ci95_pct: tuple[float, float]
    tp_mean: float
    tp_sd: float
    n_time: int  # successful trials with a completion time
    time_mean_s: float | None  # None when no trial succeeded ("--")
    time_sd_s: float | None
    wall_mean_s: float
    replans_mean: float
    cost_ratio_mean: float | None  # mean executed sim time / predicted plan cost J, successes only
    n_cost_ratio: int
    n_errors: int  # trials that raised or whose process died

    @property
    def group(self) -> GroupKey:
        return self.scene, self.variant, self.planner, self.fault

    def to_dict(self) -> dict[str, Any]:
        d = asdict(self)
        d["sr_ci95_pct"] = list(self.sr_ci95_pct)
        return d


def condition_stats(group: GroupKey, records: list[dict[str, Any]]) -> ConditionStats:
    """The metrics of one condition's records (at least one)."""
    n = len(records)
    successes = [r for r in records if r.get("success")]
    tp_mean, tp_sd = mean_sd(_number(r.get("task_progress")) or 0.0 for r in records)
    times = [t for t in (_number(r.get("sim_time_s")) for r in successes) if t is not None]
    time_mean, time_sd = mean_sd(times) if times else (None, None)
    pairs = [(_number(r.get("sim_time_s")), _number(r.get("plan_cost_s"))) for r in successes]
    ratios = [t / c for t, c in pairs if t is not None and c is not None and c > 0]
    return ConditionStats(
        *group, n=n, n_success=len(successes), sr_pct=100.0 * len(successes) / n,
        sr_ci95_pct=wilson_interval(len(successes), n), tp_mean=tp_mean, tp_sd=tp_sd,
        n_time=len(times), time_mean_s=time_mean, time_sd_s=time_sd,
        wall_mean_s=mean_sd(_number(r.get("wall_time_s")) or 0.0 for r in records)[0],
        replans_mean=mean_sd(_number(r.get("replans")) or 0.0 for r in records)[0],
        cost_ratio_mean=mean_sd(ratios)[0] if ratios else None, n_cost_ratio=len(ratios),
        n_errors=sum(1 for r in records if r.get("error")),
    )


def group_key(record: dict[str, Any]) -> GroupKey:
    """The condition a record belongs to."""
    return tuple(str(record[f]) for f in GROUP_FIELDS)  # type: ignore[return-value]


def protocol_order(group: GroupKey) -> tuple[int, str, int, str, int, str, int, str]:
    """Sort key of a condition: scene, variant, planner, fault in protocol order."""
    scene, variant, planner, fault = group
    return (order_index(scene, SCENES), scene, order_index(variant, VARIANTS), variant,
            order_index(planner, PLANNERS), planner, order_index(fault, FAULTS), fault)


def summarize(records: Iterable[dict[str, Any]]) -> list[ConditionStats]:
    """Metrics per condition, in the paper's order (scene, then variant, planner, fault)."""
    groups: dict[GroupKey, list[dict[str, Any]]] = {}
    for r in records:
        groups.setdefault(group_key(r), []).append(r)
    return [condition_stats(g, groups[g]) for g in sorted(groups, key=protocol_order)]


def with_faults(stats: list[ConditionStats]) -> list[ConditionStats]:
    """The conditions of every (scene, variant, planner) that was run with an injected fault,
    fault-free row included, so each fault is read against its own baseline."""
    faulted = {(s.scene, s.variant, s.planner) for s in stats if s.fault != "none"}
    return [s for s in stats if (s.scene, s.variant, s.planner) in faulted]


def by_category(records: Iterable[dict[str, Any]]) -> list[tuple[str, ConditionStats]]:
    """Metrics per (condition, command-set category) for records that name a category (the
    tabletop family's commands), sorted by condition then category; empty when none do."""
    groups: dict[tuple[GroupKey, str], list[dict[str, Any]]] = {}
    for r in records:
        if r.get("category"):
            groups.setdefault((group_key(r), str(r["category"])), []).append(r)
    keys = sorted(groups, key=lambda k: (protocol_order(k[0]), k[1]))
    return [(category, condition_stats(group, groups[(group, category)])) for group, category in keys]


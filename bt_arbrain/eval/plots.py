"""PNG plots of a campaign: SR and TP per condition, one bar per variant (or per fault).

SR bars carry 95 % Wilson intervals, TP bars ± one sample standard deviation. Figures are
built on `matplotlib.figure.Figure` directly (Agg canvas), so no pyplot global state and no
display is involved.
"""
from __future__ import annotations

from pathlib import Path
from typing import Callable

import numpy as np
from matplotlib.figure import Figure

from bt_arbrain.eval.metrics import ConditionStats, with_faults
from bt_arbrain.eval.protocol import CONDITION_LABELS, FAULT_LABELS, VARIANT_LABELS

#: (value, lower error, upper error) of one bar, in percent.
Bar = tuple[float, float, float]


def sr_bar(s: ConditionStats) -> Bar:
    lo, hi = s.sr_ci95_pct
    # max(0, .): at 0 % or 100 % the Wilson bound meets the estimate up to rounding noise.
    return s.sr_pct, max(0.0, s.sr_pct - lo), max(0.0, hi - s.sr_pct)


def tp_bar(s: ConditionStats) -> Bar:
    return s.tp_mean, s.tp_sd, s.tp_sd


def bar_series(stats: list[ConditionStats], label: Callable[[ConditionStats], str],
               bar: Callable[[ConditionStats], Bar]) -> tuple[list[str], dict[str, dict[str, Bar]]]:
    """Scenes (x categories, in order of appearance) and {series label: {scene: bar}}."""
    scenes = list(dict.fromkeys(s.scene for s in stats))
    series: dict[str, dict[str, Bar]] = {}
    for s in stats:
        series.setdefault(label(s), {})[s.scene] = bar(s)
    return scenes, series


def grouped_bar_chart(path: Path, scenes: list[str], series: dict[str, dict[str, Bar]],
                      ylabel: str, title: str) -> Path:
    """Write a grouped bar chart with asymmetric error bars (percent axis, 0-100)."""
    fig = Figure(figsize=(max(6.0, 1.8 * len(scenes) + 2), 4.0), dpi=120)
    ax = fig.add_subplot()
    x = np.arange(len(scenes))
    width = 0.8 / max(len(series), 1)
    for i, (name, bars) in enumerate(series.items()):
        vals = [bars.get(sc, (np.nan, 0.0, 0.0)) for sc in scenes]
        ax.bar(x + (i - (len(series) - 1) / 2) * width, [v[0] for v in vals], width,
               yerr=np.array([[v[1] for v in vals], [v[2] for v in vals]]), capsize=3, label=name)
    ax.set_xticks(x, [CONDITION_LABELS.get(sc, sc) for sc in scenes])
    ax.set_ylim(0, 110)
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.grid(axis="y", alpha=0.3)
    ax.legend(fontsize="small", loc="upper left", bbox_to_anchor=(1.0, 1.0))
    fig.tight_layout()
    fig.savefig(path, format="png")
    return path


def _variant_label(s: ConditionStats) -> str:
    return f"{VARIANT_LABELS.get(s.variant, s.variant)} [{s.planner}]"


def _fault_label(s: ConditionStats) -> str:
    return f"{FAULT_LABELS.get(s.fault, s.fault)} [{s.variant}, {s.planner}]"


def write_plots(stats: list[ConditionStats], out_dir: Path) -> list[Path]:
    """sr_by_variant.png / tp_by_variant.png over fault-free conditions, and
    sr_by_fault.png / tp_by_fault.png when any fault was injected; returns the paths written."""
    panels = [("variant", [s for s in stats if s.fault == "none"], _variant_label),
              ("fault", with_faults(stats), _fault_label)]
    written = []
    for name, subset, label in panels:
        if not subset:
            continue
        for metric, bar, ylabel in (("sr", sr_bar, "SR (%) ± 95% Wilson CI"), ("tp", tp_bar, "TP (%) mean ± sd")):
            scenes, series = bar_series(subset, label, bar)
            written.append(grouped_bar_chart(out_dir / f"{metric}_by_{name}.png", scenes, series,
                                             ylabel, f"{metric.upper()} per condition and {name}"))
    return written

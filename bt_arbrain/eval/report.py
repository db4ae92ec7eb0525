"""Campaign reports: summary.md (the paper's table layouts), summary.csv, summary.json, plots.

Everything is derived from `out_dir/trials.jsonl`, so reports can be rewritten at any time
(also mid-campaign, from the trials finished so far).
"""
from __future__ import annotations

import csv
import json
import math
from collections import Counter
from pathlib import Path
from typing import Any

from bt_arbrain.eval.calibrate import calibrate
from bt_arbrain.eval.metrics import (
    ConditionStats,
    GroupKey,
    by_category,
    group_key,
    protocol_order,
    summarize,
    with_faults,
)
from bt_arbrain.eval.plots import write_plots
from bt_arbrain.eval.protocol import CONDITION_LABELS, FAULT_LABELS, SCENES, VARIANT_LABELS
from bt_arbrain.eval.reference import (
    ABLATION_TABLE,
    COMPARISON_TABLE,
    PAPER_ALPHA,
    PUBLISHED_ABLATION,
    PUBLISHED_COMPARISON,
    SOURCE_LABEL,
    PublishedRow,
    published,
)
from bt_arbrain.eval.store import TRIALS_FILE, records_in

OURS_LABEL = "this campaign (simulation)"


# ---- cell formats (as the paper prints them) ------------------------------------------------

def fmt_pct(x: float) -> str:
    """A percentage without its sign: "100", "33.3"."""
    return f"{x:.0f}" if abs(x - round(x)) < 1e-9 else f"{x:.1f}"


def fmt_sr_comparison(n_success: int, n: int) -> str:
    """SR cell of the comparison table: "80; 4/5"."""
    return f"{fmt_pct(100.0 * n_success / n)}; {n_success}/{n}"


def fmt_sr_ablation(n_success: int, n: int) -> str:
    """SR cell of the ablation table: "4/5 (80)"."""
    return f"{n_success}/{n} ({fmt_pct(100.0 * n_success / n)})"


def fmt_mean_sd(mean: float, sd: float) -> str:
    """"96.67 ± 7.45"."""
    return f"{mean:.2f} ± {sd:.2f}"


def fmt_time(mean: float | None, sd: float | None, n_time: int) -> str:
    """Completion time over successes: "--" for none, the bare mean for one, else mean ± sd."""
    if mean is None:
        return "--"
    if n_time < 2 or sd is None:
        return _seconds(mean)
    return f"{_seconds(mean)} ± {sd:.2f}"


def _seconds(x: float) -> str:
    # One decimal unless the second one carries information (the paper prints 171.3 and 354.75).
    text = f"{x:.2f}"
    return text[:-1] if text.endswith("0") else text


def fmt_optional(x: float | None, digits: int = 2) -> str:
    return "--" if x is None else f"{x:.{digits}f}"


def markdown_table(headers: list[str], rows: list[list[str]]) -> str:
    """A GitHub-flavoured markdown table."""
    lines = ["| " + " | ".join(headers) + " |", "|" + "|".join("---" for _ in headers) + "|"]
    lines += ["| " + " | ".join(cell.replace("|", "\\|") for cell in row) + " |" for row in rows]
    return "\n".join(lines)


# ---- tables --------------------------------------------------------------------------------

def _ours_method(s: ConditionStats) -> str:
    return f"bt_arbrain [{VARIANT_LABELS.get(s.variant, s.variant)}, planner={s.planner}]"


def _scenes_of(stats: list[ConditionStats]) -> list[str]:
    present = {s.scene for s in stats}
    return [sc for sc in SCENES if sc in present] + sorted(present - set(SCENES))


def _condition_cell(rows: list[list[str]], scene: str) -> str:
    # Like the paper's \multirow: the condition is named on its first row only.
    return CONDITION_LABELS.get(scene, scene) if not rows else ""


def _published_time(p: PublishedRow) -> str:
    return fmt_time(p.time_mean_s, p.time_sd_s, 2 if p.time_sd_s is not None else 1)


def comparison_table(stats: list[ConditionStats]) -> str:
    """Table tab:baseline_compare's layout: our full system (no faults) beside the published rows."""
    ours = [s for s in stats if s.variant == "full" and s.fault == "none"]
    rows: list[list[str]] = []
    for scene in _scenes_of(stats):
        group: list[list[str]] = []
        for s in (s for s in ours if s.scene == scene):
            group.append([_condition_cell(group, scene), _ours_method(s), OURS_LABEL,
                          fmt_sr_comparison(s.n_success, s.n), fmt_time(s.time_mean_s, s.time_sd_s, s.n_time),
                          fmt_mean_sd(s.tp_mean, s.tp_sd)])
        for p in published(PUBLISHED_COMPARISON, scene):
            group.append([_condition_cell(group, scene), p.method, SOURCE_LABEL, fmt_sr_comparison(p.n_success, p.n),
                          _published_time(p), fmt_mean_sd(p.tp_mean, p.tp_sd)])
        rows += group
    return markdown_table(["Condition", "Method", "Source", "SR (%; n_s/N)", "Time (s)", "TP (%)"], rows)


def ablation_table(stats: list[ConditionStats]) -> str:
    """Table tab:component_ablation's layout: our variants (no faults) beside the published rows."""
    ours = [s for s in stats if s.fault == "none"]
    rows: list[list[str]] = []
    for scene in _scenes_of(stats):
        group: list[list[str]] = []
        for s in (s for s in ours if s.scene == scene):
            group.append([_condition_cell(group, scene), _ours_method(s), OURS_LABEL,
                          fmt_sr_ablation(s.n_success, s.n), fmt_mean_sd(s.tp_mean, s.tp_sd)])
        for p in published(PUBLISHED_ABLATION, scene):
            group.append([_condition_cell(group, scene), p.method, SOURCE_LABEL,
                          fmt_sr_ablation(p.n_success, p.n), fmt_mean_sd(p.tp_mean, p.tp_sd)])
        rows += group
    return markdown_table(["Condition", "Variant", "Source", "SR n_s/N (%)", "TP (%)"], rows)


def fault_table(stats: list[ConditionStats]) -> str | None:
    """Fault rows beside their fault-free row (same scene, variant, planner); None without faults."""
    rows = [[CONDITION_LABELS.get(s.scene, s.scene), VARIANT_LABELS.get(s.variant, s.variant), s.planner,
             FAULT_LABELS.get(s.fault, s.fault), fmt_sr_ablation(s.n_success, s.n),
             fmt_time(s.time_mean_s, s.time_sd_s, s.n_time), fmt_mean_sd(s.tp_mean, s.tp_sd),
             f"{s.replans_mean:.2f}"]
            for s in with_faults(stats)]
    if not rows:
        return None
    return markdown_table(["Condition", "Variant", "Planner", "Fault", "SR n_s/N (%)", "Time (s)", "TP (%)",
                           "Replans (mean)"], rows)


def category_table(records: list[dict[str, Any]]) -> str | None:
    """Per command-set category (tabletop): SR, TP, time, replans; None when no record has one."""
    rows = [[CONDITION_LABELS.get(s.scene, s.scene), FAULT_LABELS.get(s.fault, s.fault), category,
             fmt_sr_ablation(s.n_success, s.n), fmt_mean_sd(s.tp_mean, s.tp_sd),
             fmt_time(s.time_mean_s, s.time_sd_s, s.n_time), f"{s.replans_mean:.2f}"]
            for category, s in by_category(records)]
    if not rows:
        return None
    return markdown_table(["Condition", "Fault", "Category", "SR n_s/N (%)", "TP (%)", "Time (s)",
                           "Replans (mean)"], rows)


def efficiency_table(stats: list[ConditionStats]) -> str:
    """Wall time, replans, and executed time / predicted plan cost J for every condition."""
    rows = [[CONDITION_LABELS.get(s.scene, s.scene), VARIANT_LABELS.get(s.variant, s.variant), s.planner,
             FAULT_LABELS.get(s.fault, s.fault), str(s.n), f"{s.wall_mean_s:.1f}", f"{s.replans_mean:.2f}",
             fmt_optional(s.cost_ratio_mean) + (f" (n={s.n_cost_ratio})" if s.n_cost_ratio else ""),
             str(s.n_errors)]
            for s in stats]
    return markdown_table(["Condition", "Variant", "Planner", "Fault", "N", "Wall (s, mean)", "Replans (mean)",
                           "Executed / planned time", "Errors"], rows)


def failure_table(records: list[dict[str, Any]], top: int = 3) -> str | None:
    """The most frequent failure reasons per condition; None when every trial succeeded."""
    by_condition: dict[GroupKey, Counter[str]] = {}
    for r in records:
        if not r.get("success"):
            by_condition.setdefault(group_key(r), Counter())[str(r.get("failure_reason") or "(no reason given)")] += 1
    rows = [[CONDITION_LABELS.get(c[0], c[0]), VARIANT_LABELS.get(c[1], c[1]), c[2], FAULT_LABELS.get(c[3], c[3]),
             "; ".join(f"{reason} ×{k}" for reason, k in counts.most_common(top))]
            for c, counts in sorted(by_condition.items(), key=lambda item: protocol_order(item[0]))]
    return markdown_table(["Condition", "Variant", "Planner", "Fault", "Failure reasons"], rows) if rows else None


def calibration_section(records: list[dict[str, Any]]) -> tuple[str, dict[str, Any] | None]:
    """Cost-model calibration from the campaign's executed actions (markdown, JSON-ready dict)."""
    try:
        fit = calibrate(records)
    except ValueError as exc:
        return f"Not computed: {exc}.", None
    rows = [[name, f"{getattr(fit, name):.3f}", f"{ref:.2f}"] for name, ref in PAPER_ALPHA.items()]
    text = (markdown_table(["Coefficient", "Fitted (simulation)", "Paper (real robot)"], rows)
            + f"\n\nModel t = α_d·d + α_θ·θ + α_g·g per executed action, non-negative least squares; "
              f"n = {fit.n} actions, R² = {fit.r2:.3f}, RMSE = {fit.rmse_s:.3f} s.")
    if fit.unidentified:
        text += f" Terms never exercised (coefficient not identifiable): {', '.join(fit.unidentified)}."
    return text, fit.to_dict()


# ---- files ---------------------------------------------------------------------------------

def summary_markdown(records: list[dict[str, Any]], stats: list[ConditionStats], calibration_md: str,
                     plots: list[Path]) -> str:
    """The whole summary.md."""
    parts = [
        "# Evaluation summary",
        f"{len(records)} trials from `{TRIALS_FILE}`. SR: percent of successful trials (n_s/N); TP: task "
        "progress from the simulator's referee, mean ± sample standard deviation (ddof = 1) over all "
        "trials; Time: simulated completion time over successful trials only (\"--\": none succeeded).",
        f"Rows whose Source reads \"{SOURCE_LABEL}\" are the paper's figures (Table `{COMPARISON_TABLE}` "
        f"and Table `{ABLATION_TABLE}`); they are not comparable experiments, only a reading aid.",
        f"## Comparison (layout of Table `{COMPARISON_TABLE}`)", comparison_table(stats),
        f"## Component ablation (layout of Table `{ABLATION_TABLE}`)", ablation_table(stats),
    ]
    faults = fault_table(stats)
    if faults:
        parts += ["## Injected faults", faults]
    categories = category_table(records)
    if categories:
        parts += ["## Tabletop commands by category",
                  "Each seed's command comes from the family's command set (seed s: category s mod 13), "
                  "judged against the goals the set wrote beside it.", categories]
    parts += ["## Efficiency and plan-cost accuracy",
              "Executed / planned time: mean over successful trials of sim_time_s / plan_cost_s "
              "(1.0: the selected plan's cost J predicted the executed time exactly).",
              efficiency_table(stats), "## Cost-model calibration", calibration_md]
    failures = failure_table(records)
    if failures:
        parts += ["## Failure reasons", failures]
    parts += ["## Plots", "\n".join(f"![{p.stem}]({p.name})" for p in plots) or "None."]
    return "\n\n".join(parts) + "\n"


def _flat_row(s: ConditionStats) -> dict[str, Any]:
    row = s.to_dict()
    row["sr_ci95_lo_pct"], row["sr_ci95_hi_pct"] = row.pop("sr_ci95_pct")
    return row


def write_csv(path: Path, stats: list[ConditionStats]) -> Path:
    """One row per condition of this campaign (published rows live in summary.json)."""
    rows = [_flat_row(s) for s in stats]
    with open(path, "w", newline="", encoding="utf-8") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows({k: "" if v is None else v for k, v in row.items()} for row in rows)
    return path


def _finite(obj: Any) -> Any:
    # Strict JSON has no NaN / Infinity; write them as null.
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    if isinstance(obj, dict):
        return {k: _finite(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_finite(v) for v in obj]
    return obj


def summary_dict(records: list[dict[str, Any]], stats: list[ConditionStats],
                 calibration: dict[str, Any] | None) -> dict[str, Any]:
    """summary.json's content."""
    def pub(rows: tuple[PublishedRow, ...]) -> list[dict[str, Any]]:
        return [{**vars(r), "sr_pct": r.sr_pct} for r in rows]

    return _finite({
        "n_trials": len(records),
        "conditions": [s.to_dict() for s in stats],
        "categories": [{"category": c, **s.to_dict()} for c, s in by_category(records)],
        "calibration": calibration,
        "published": {"label": SOURCE_LABEL, "comparison": pub(PUBLISHED_COMPARISON),
                      "ablation": pub(PUBLISHED_ABLATION), "paper_alpha": PAPER_ALPHA},
    })


def write_reports(out_dir: str | Path) -> dict[str, Any]:
    """Write summary.md, summary.csv, summary.json and the plots from out_dir/trials.jsonl.

    Returns {"markdown", "csv", "json", "plots": [...]} paths. Raises FileNotFoundError when
    out_dir holds no trial records.
    """
    out = Path(out_dir)
    records = records_in(out)
    if not records:
        raise FileNotFoundError(f"no trial records in {out / TRIALS_FILE}")
    stats = summarize(records)
    calibration_md, calibration = calibration_section(records)
    plots = write_plots(stats, out)
    paths: dict[str, Any] = {"markdown": out / "summary.md", "csv": out / "summary.csv",
                             "json": out / "summary.json", "plots": plots}
    paths["markdown"].write_text(summary_markdown(records, stats, calibration_md, plots), encoding="utf-8")
    write_csv(paths["csv"], stats)
    paths["json"].write_text(json.dumps(summary_dict(records, stats, calibration), indent=2, allow_nan=False),
                             encoding="utf-8")
    return paths

"""The paper's published figures, as data, for side-by-side reading with our campaigns.

These are real-robot results reported by the paper's authors ("ActionReasoning 2.0",
Table `tab:baseline_compare` and Table `tab:component_ablation`); they were **not
reproduced here** and our simulated trials are not the same experiment.
"""
from __future__ import annotations

from dataclasses import dataclass

SOURCE_LABEL = "published real-robot results, not reproduced here"
COMPARISON_TABLE = "tab:baseline_compare"
ABLATION_TABLE = "tab:component_ablation"

#: The paper's execution-time coefficients (Experimental Setup), calibrated on its real robot.
PAPER_ALPHA: dict[str, float] = {"alpha_d": 27.39, "alpha_theta": 2.72, "alpha_g": 1.23}  # s/m, s/rad, s


@dataclass(frozen=True)
class PublishedRow:
    """One published row: SR as n_s/N; TP mean ± sd (%); time over successes (s), None = "--".

    time_sd_s is None where the paper prints a single number (one success) or "--".
    """

    scene: str
    method: str
    n_success: int
    n: int
    tp_mean: float
    tp_sd: float
    time_mean_s: float | None = None
    time_sd_s: float | None = None
    table: str = COMPARISON_TABLE

    @property
    def sr_pct(self) -> float:
        return 100.0 * self.n_success / self.n


def _cmp(scene: str, method: str, ns: int, n: int, t: float | None, tsd: float | None,
         tp: float, tpsd: float) -> PublishedRow:
    # Argument order follows the table's columns: SR, Time, TP.
    return PublishedRow(scene, method, ns, n, tp, tpsd, t, tsd, COMPARISON_TABLE)


def _abl(scene: str, variant: str, ns: int, n: int, tp: float, tpsd: float) -> PublishedRow:
    return PublishedRow(scene, variant, ns, n, tp, tpsd, table=ABLATION_TABLE)


#: Table tab:baseline_compare, row for row.
PUBLISHED_COMPARISON: tuple[PublishedRow, ...] = (
    _cmp("clean-board", "ReKep", 0, 10, None, None, 15.22, 19.35),
    _cmp("clean-board", "Dream2Flow", 1, 10, 93.0, None, 52.93, 26.50),
    _cmp("clean-board", "π0.5", 3, 10, 124.0, 9.67, 42.46, 42.27),
    _cmp("clean-board", "ActionReasoning 2.0", 10, 10, 171.3, 28.65, 99.03, 1.67),
    _cmp("pick-place", "ReKep", 1, 10, 279.0, None, 53.33, 28.11),
    _cmp("pick-place", "Dream2Flow", 0, 10, None, None, 53.33, 17.21),
    _cmp("pick-place", "π0.5", 5, 10, 95.4, 40.66, 70.00, 36.68),
    _cmp("pick-place", "ActionReasoning 2.0", 10, 10, 182.1, 17.03, 100.00, 0.00),
    _cmp("pyramid-flat", "ReKep", 0, 5, None, None, 53.33, 32.06),
    _cmp("pyramid-flat", "Dream2Flow", 0, 5, None, None, 0.00, 0.00),
    _cmp("pyramid-flat", "π0.5", 2, 5, 136.5, 14.85, 73.33, 25.28),
    _cmp("pyramid-flat", "ActionReasoning 2.0", 4, 5, 306.0, 18.49, 96.67, 7.45),
    _cmp("pyramid-irregular", "ReKep", 0, 5, None, None, 50.00, 33.33),
    _cmp("pyramid-irregular", "Dream2Flow", 0, 5, None, None, 0.00, 0.00),
    _cmp("pyramid-irregular", "π0.5", 0, 5, None, None, 26.67, 14.91),
    _cmp("pyramid-irregular", "ActionReasoning 2.0", 4, 5, 354.75, 42.52, 96.67, 7.45),
)

#: Table tab:component_ablation, row for row (method = the paper's variant name).
PUBLISHED_ABLATION: tuple[PublishedRow, ...] = (
    _abl("clean-board", "Full ActionReasoning 2.0", 10, 10, 99.03, 1.67),
    _abl("clean-board", "Single agent", 8, 10, 91.55, 16.38),
    _abl("clean-board", "Single LLM", 0, 10, 0.00, 0.00),
    _abl("pick-place", "Full ActionReasoning 2.0", 10, 10, 100.00, 0.00),
    _abl("pick-place", "Single agent", 7, 10, 86.67, 23.31),
    _abl("pick-place", "Single LLM", 8, 10, 93.33, 14.05),
    _abl("pyramid-flat", "Full ActionReasoning 2.0", 4, 5, 96.67, 7.45),
    _abl("pyramid-flat", "Single agent", 1, 5, 50.00, 33.33),
    _abl("pyramid-flat", "Single LLM", 0, 5, 0.00, 0.00),
    _abl("pyramid-flat", "No state inference", 4, 5, 96.67, 7.45),
    _abl("pyramid-flat", "No cost-based selection", 2, 5, 46.67, 49.16),
    _abl("pyramid-irregular", "Full ActionReasoning 2.0", 4, 5, 96.67, 7.45),
    _abl("pyramid-irregular", "Single agent", 1, 5, 50.00, 31.18),
    _abl("pyramid-irregular", "Single LLM", 0, 5, 0.00, 0.00),
    _abl("pyramid-irregular", "No state inference", 0, 5, 36.67, 7.45),
    _abl("pyramid-irregular", "No cost-based selection", 0, 5, 30.00, 18.26),
)


def published(rows: tuple[PublishedRow, ...], scene: str) -> list[PublishedRow]:
    """The published rows of one condition, in the table's order."""
    return [r for r in rows if r.scene == scene]

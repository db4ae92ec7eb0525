"""Report files are produced and parse; published reference data is self-consistent."""
from __future__ import annotations

import csv
import json

import pytest
from eval_fakes import fake_trial
from PIL import Image

from bt_arbrain.eval.campaign import run_campaign
from bt_arbrain.eval.reference import PUBLISHED_ABLATION, PUBLISHED_COMPARISON, SOURCE_LABEL
from bt_arbrain.eval.report import write_reports


@pytest.fixture(scope="module")
def reports(tmp_path_factory):
    out = tmp_path_factory.mktemp("campaign")
    run_campaign(["clean-board", "pick-place", "pyramid-flat", "pyramid-irregular"], ["full", "no-cost-selection"],
                 3, out, workers=0, run_trial=fake_trial, progress=False)
    run_campaign(["pick-place"], ["full"], 3, out, faults=("grasp-slip",), workers=0, run_trial=fake_trial,
                 progress=False)
    return out, write_reports(out)


def table_rows(markdown: str, heading: str) -> list[list[str]]:
    """The body rows of the first table after `heading`."""
    section = markdown.split(heading, 1)[1].split("\n## ", 1)[0]
    lines = [line for line in section.splitlines() if line.startswith("|")]
    return [[c.strip() for c in line.strip("|").split("|")] for line in lines[2:]]


def test_comparison_table_has_ours_beside_the_published_rows(reports):
    _, paths = reports
    rows = table_rows(paths["markdown"].read_text(), "## Comparison")
    assert len(rows) == 4 * (1 + 4)  # per condition: our full system + ReKep, Dream2Flow, π0.5, AR 2.0
    assert [r[0] for r in rows if r[0]] == ["Clean Board", "Pick-and-Place", "Pyramid–Flat", "Pyramid–Irregular"]
    ours = rows[0]
    assert ours[2] == "this campaign (simulation)"
    assert ours[3] == "66.7; 2/3" and ours[5] == "83.33 ± 28.87"  # seeds 0, 2 succeed; TP 100, 50, 100
    published = [r for r in rows if r[2] == SOURCE_LABEL]
    assert len(published) == 16
    assert ["Dream2Flow", "10; 1/10", "93.0", "52.93 ± 26.50"] == [published[1][i] for i in (1, 3, 4, 5)]
    assert published[0][4] == "--"


def test_ablation_and_fault_tables(reports):
    _, paths = reports
    md = paths["markdown"].read_text()
    ablation = table_rows(md, "## Component ablation")
    ours = [r for r in ablation if r[2] != SOURCE_LABEL]
    assert len(ours) == 8 and ours[1][1].startswith("bt_arbrain [No cost-based selection")
    assert ours[0][3] == "2/3 (66.7)"
    assert len(ablation) - len(ours) == len(PUBLISHED_ABLATION)
    faults = table_rows(md, "## Injected faults")
    assert [r[3] for r in faults] == ["none", "grasp slip"]
    assert "## Cost-model calibration" in md and "R² =" in md


def test_csv_and_json_parse(reports):
    _, paths = reports
    with open(paths["csv"], newline="") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 9
    assert {"scene", "variant", "sr_pct", "tp_mean", "tp_sd", "time_mean_s", "sr_ci95_lo_pct"} <= set(rows[0])
    summary = json.loads(paths["json"].read_text())
    assert summary["n_trials"] == 27 and len(summary["conditions"]) == 9
    assert summary["published"]["label"] == SOURCE_LABEL
    assert summary["calibration"]["n"] == 27 * 6


def test_plots_are_valid_pngs(reports):
    out, paths = reports
    names = sorted(p.name for p in paths["plots"])
    assert names == ["sr_by_fault.png", "sr_by_variant.png", "tp_by_fault.png", "tp_by_variant.png"]
    for p in paths["plots"]:
        with Image.open(p) as im:
            im.verify()
            assert im.format == "PNG" and im.size[0] > 300


def test_no_records_is_an_error(tmp_path):
    with pytest.raises(FileNotFoundError):
        write_reports(tmp_path)


def test_published_rows_are_consistent_with_the_protocol():
    for row in PUBLISHED_COMPARISON + PUBLISHED_ABLATION:
        assert row.n == (5 if row.scene.startswith("pyramid") else 10)
        assert 0 <= row.n_success <= row.n and 0 <= row.tp_mean <= 100
        if row in PUBLISHED_COMPARISON:  # the ablation table reports no times
            assert (row.time_mean_s is None) == (row.n_success == 0)  # "--" exactly where none succeeded
            assert (row.time_sd_s is None) == (row.n_success < 2)
        if row.n_success == row.n:
            assert row.tp_mean >= 99.0  # every trial succeeded, so TP is (near) 100 %

"""The README's paper tables are generated from the tables committed under studies/."""

import importlib.util
import shutil
from pathlib import Path

import pandas as pd
import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def tables():
    spec = importlib.util.spec_from_file_location("studies_tables", ROOT / "studies" / "tables.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_readme_tables_are_current(tables):
    """The README's block is what the committed tables render to (``make studies-tables``)."""
    assert tables.main(["--check"]) == 0
    text = (ROOT / "README.md").read_text()
    assert tables.block() in text
    assert "| planar, `config/paper-planar.yaml`" in tables.block()


def test_a_changed_table_changes_its_row(tables, tmp_path):
    """A value changed in a committed comparison shows up in its row (and only there), so
    the README's numbers come from the files, not from typing."""
    folder = "2026-12-25-paper-planar"
    shutil.copytree(ROOT / "studies" / folder, tmp_path / folder)
    path = tmp_path / folder / "comparison.csv"
    lines = path.read_text().splitlines()
    head = [line for line in lines if line.startswith("#")]
    frame = pd.read_csv(path, comment="#")
    hit = (frame["response"] == "span1_deflection") & (frame["quantity"] == "std_max_rel_deviation")
    assert hit.sum() == 1
    before = tables.block(tmp_path)
    frame.loc[hit, "value"] = 0.123456
    path.write_text("\n".join(head) + "\n" + frame.to_csv(index=False))
    after = tables.block(tmp_path)
    changed = [(a, b) for a, b in zip(before.splitlines(), after.splitlines(), strict=True)
               if a != b]
    assert len(changed) == 1
    assert "span1_deflection | 2.27 |" in changed[0][0]
    assert "span1_deflection | 12.3 |" in changed[0][1]


def test_comparison_rows_in_percent_and_hours(tables):
    """The long comparison table to one row per response: fractions to percent, seconds to
    hours, the counts as the file holds them."""
    frame = pd.DataFrame({"response": ["a"] * 8, "quantity": [
        "std_max_rel_deviation", "mcm_std_sampling_error", "mean_max_rel_deviation",
        "mcm_mean_sampling_error", "n_points", "n_samples", "wall_time_pdem", "wall_time_mcm"],
        "value": [0.0184, 0.02, 0.001, 0.002, 400, 9999, 3600 * 31, 3600 * 680]})
    row = tables.comparison_rows(frame, "run").iloc[0]
    assert row["std: PDEM-MCM (%)"] == pytest.approx(1.84)
    assert row["mean: MCM's own error (%)"] == pytest.approx(0.2)
    assert row["points / samples"] == "400 / 9999"
    assert row["PDEM / MCM wall time (h)"] == "31 / 680"


def test_comparison_rows_count_the_failed_mcm_samples(tables):
    """A run whose MCM samples failed in part (``simulation.on_failure: record``) says so."""
    quantities = ["std_max_rel_deviation", "mcm_std_sampling_error", "mean_max_rel_deviation",
                  "mcm_mean_sampling_error", "n_points", "n_samples", "wall_time_pdem",
                  "wall_time_mcm", "mcm_failed_samples"]
    frame = pd.DataFrame({"response": ["a"] * 9, "quantity": quantities,
                          "value": [0.01, 0.02, 0.001, 0.002, 401, 1996, 3600, 7200, 4]})
    assert tables.comparison_rows(frame, "run").iloc[0]["points / samples"] == \
        "401 / 1996 (+4 failed)"
    frame.loc[8, "value"] = 0
    assert tables.comparison_rows(frame, "run").iloc[0]["points / samples"] == "401 / 1996"

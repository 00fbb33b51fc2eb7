"""The paper's numbers beside ours (ttbpdem.summary) on datasets with known answers; the
rule itself on a tiny config in tests/test_pipeline.py."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
import xarray as xr
from scipy import stats

from ttbpdem import summary

TIME = np.linspace(0.0, 3.0, 301)
GRID = np.linspace(-10.0, 10.0, 4001)
SECTION = {"vehicle_displacement": "car", "bridge_deflection": "span",
           "vertical_acceleration": "acc", "lateral_acceleration": "lat",
           "probability": 0.9973, "paper_bridge_entry": 1.0, "against": None}


def _density(mean, std):
    """Gaussian densities of the given mean and std (arrays over TIME)."""
    pdf = stats.norm.pdf(GRID[None, :], np.asarray(mean)[:, None], np.asarray(std)[:, None])
    return xr.Dataset({"pdf": (("time", "u"), pdf), "mean": ("time", mean),
                       "std": ("time", std)}, coords={"time": TIME, "u": GRID})


def _comparison(deviation=0.01):
    data = {"mean_max_rel_deviation": deviation, "std_max_rel_deviation": deviation / 2,
            "mcm_mean_sampling_error": 0.005, "mcm_std_sampling_error": 0.02,
            "wall_time_pdem": 400.0, "wall_time_mcm": 2000.0, "n_points": 100,
            "n_samples": 500}
    return xr.Dataset({k: ("response", [v]) for k, v in data.items()},
                      coords={"response": ["car"]})


def _sweep(coefficient):
    speeds = np.arange(100.0, 100.0 + 25.0 * len(coefficient), 25.0)
    return xr.Dataset({"dynamic_coefficient": (("speed", "span"), np.c_[coefficient])},
                      coords={"speed": speeds, "span": [1]},
                      attrs={"resonance_speeds_kmh": [420.0, 210.0, 140.0]})


MODES = ["pier/beam longitudinal", "track", "pier/beam lateral symmetric",
         "beam vertical symmetric", "beam lateral asymmetric", "beam lateral symmetric",
         "beam longitudinal"]


def _modes():
    share = np.array([[0.9, 0.1], [0.1, 0.9], [0.8, 0.2], [0.7, 0.3], [0.6, 0.4], [0.9, 0.1],
                      [0.95, 0.05]])
    return xr.Dataset({"frequency": ("mode", [2.5, 3.0, 3.6, 4.1, 5.0, 5.2, 7.0]),
                       "kinetic_energy_share": (("mode", "part"), share),
                       "mode_description": ("mode", MODES)})


def _densities(scale=1.0):
    std = 0.1 + 0.05 * np.cos(TIME)     # min over max: (0.1 + 0.05 cos 3) / 0.15
    return {"car": _density(np.zeros_like(TIME), std),
            "span": _density(np.ones_like(TIME), 0.02 * scale * np.ones_like(TIME)),
            "acc": _density(np.sin(8 * TIME), 0.1 * scale * np.ones_like(TIME)),
            "lat": _density(np.zeros_like(TIME), 0.05 * scale * np.ones_like(TIME))}


def _table(densities, comparison=None, sweep=None):
    return summary.summary_table(
        SECTION, spectrum="chinese_high_speed", bridge_entry=0.5,
        comparison=_comparison() if comparison is None else comparison,
        densities=densities, sweep=_sweep([1.0, 1.1, 1.05, 1.2, 1.3, 1.25, 1.0])
        if sweep is None else sweep, modes=_modes(), resonance_speeds=[420.0, 210.0, 140.0],
        girder_frequency=4.9).set_index("quantity")


def test_central_interval_of_a_normal_density_is_three_std():
    ds = _density(np.full_like(TIME, 1.0), np.full_like(TIME, 0.5))
    lower, upper = summary.central_interval(ds, 1.234, 0.9973)
    # mean +- 3.0 std: norm.ppf(0.99865) = 3.0000 (to 4e-5); the grid's 0.005 rounding
    assert lower == pytest.approx(1.0 - 1.5, abs=2e-3)
    assert upper == pytest.approx(1.0 + 1.5, abs=2e-3)


def test_window_range_is_the_envelope_of_the_intervals():
    # mean sin(8 t), std 0.1: over [0, pi/8] the mean runs 0 -> 1, so the range is
    # 1 + 6 std (upper at t = pi/16 ... the top; lower at t = 0)
    ds = _density(np.sin(8 * TIME), 0.1 * np.ones_like(TIME))
    times = TIME[TIME <= np.pi / 16]
    want = np.sin(8 * times).max() - np.sin(8 * times).min() + 0.6
    assert summary.window_range(ds, [0.0, np.pi / 16], 0.9973) == pytest.approx(want, abs=3e-3)


def test_peak_speeds_are_the_highest_local_maxima_ascending():
    sweep = _sweep([1.0, 1.1, 1.05, 1.2, 1.3, 1.25, 1.0])   # peaks at 125 (1.1) and 200 (1.3)
    np.testing.assert_array_equal(summary.peak_speeds(sweep, 2), [125.0, 200.0])
    # a rising end counts; fewer peaks than asked give NaN
    rising = _sweep([1.0, 1.1, 1.2])
    first, second = summary.peak_speeds(rising, 2)
    assert first == 150.0 and np.isnan(second)


def test_bridge_frequencies_match_the_papers_modes_by_kind():
    # Table 1's kinds in order: each the lowest bridge mode of that kind not taken; the
    # track mode (3.0 Hz) and the vertical one (4.1 Hz) match none; "symmetric" is not
    # "asymmetric"
    frequency, names = summary.bridge_frequencies(_modes(), summary.paper_values()["table1_modes"])
    np.testing.assert_array_equal(frequency, [2.5, 3.6, 5.0, 5.2, 7.0])
    assert names == [MODES[k] for k in (0, 2, 4, 5, 6)]
    frequency, names = summary.bridge_frequencies(_modes(), ["beam torsion symmetric"])
    assert np.isnan(frequency[0]) and names == [""]


def test_every_row_with_units_and_the_paper_values():
    table = _table({"chinese": _densities()})
    paper = summary.paper_values()
    assert list(table.reset_index().columns) == list(summary.COLUMNS)
    assert table["units"].notna().all() and (table["units"] != "").all()
    assert len(table) == 22 and table.index.is_unique   # 1 + 3 + 1 + 3 x 3 + 2 + 1 + 5
    row = table.loc["PDEM-MCM max deviation, car"]
    assert (row["paper"], row["ours"], row["units"]) == (1.84, pytest.approx(1.0), "%")
    # wall times scaled to the paper's counts: 400 s / 100 * 400 and 2000 s / 500 * 9999
    assert table.loc["PDEM wall time for 400 samples", "ours"] == pytest.approx(1600 / 3600)
    assert table.loc["MCM wall time for 9999 samples", "ours"] == pytest.approx(39996 / 3600)
    assert table.loc["MCM over PDEM wall time", "paper"] == pytest.approx(680 / 31)
    assert table.loc["std min over max, car", "ours"] == pytest.approx(
        (0.1 + 0.05 * np.cos(3.0)) / 0.15, rel=1e-12)
    # the deflection spread: 6 std of 0.02 m in mm; the German row not run
    spread = table.loc["span spread at the paper's 1.18 s, chinese"]
    assert spread["ours"] == pytest.approx(6 * 0.02 * 1e3, rel=2e-2)
    assert spread["paper"] == paper["deflection_spread_mm"]["chinese"] and spread["units"] == "mm"
    assert np.isnan(table.loc["span spread at the paper's 1.18 s, german_low", "ours"])
    assert "not run" in table.loc["span spread at the paper's 1.18 s, german_low", "note"]
    # resonance peaks and the bridge's frequencies
    assert table.loc["resonance speed 2 (dynamic coefficient peak, span 1)", "ours"] == 200.0
    assert table.loc["Table 1 frequency 2 (beam lateral symmetric)", "ours"] == 3.6
    assert "pier/beam lateral symmetric" in table.loc["Table 1 frequency 2 (beam lateral "
                                                      "symmetric)", "note"]
    assert table.loc["Table 1 frequency 2 (beam lateral symmetric)", "ratio"] == pytest.approx(
        3.6 / 3.711)


def test_the_other_spectrum_fills_its_rows_and_the_ratios():
    table = _table({"chinese": _densities(), "german_low": _densities(scale=2.5)})
    ratio = table.loc["span spread at the paper's 1.18 s, German over Chinese"]
    assert (ratio["paper"], ratio["ours"]) == (2.60, pytest.approx(2.5, rel=1e-2))
    lateral = [q for q in table.index if q.startswith("lat range") and "over Chinese" in q][0]
    assert table.loc[lateral, "ours"] == pytest.approx(2.5, rel=1e-2)


@pytest.mark.parametrize("change", ["deviation", "spread", "sweep"])
def test_a_value_changed_in_the_results_changes_its_row(change):
    base = _table({"chinese": _densities()})
    if change == "deviation":
        changed, row = _table({"chinese": _densities()}, comparison=_comparison(0.02)), \
            "PDEM-MCM max deviation, car"
    elif change == "spread":
        dens = _densities()
        dens["span"] = _density(np.ones_like(TIME), 0.03 * np.ones_like(TIME))
        changed, row = _table({"chinese": dens}), "span spread at the paper's 1.18 s, chinese"
    else:
        changed = _table({"chinese": _densities()},
                         sweep=_sweep([1.0, 1.4, 1.05, 1.2, 1.3, 1.25, 1.5]))
        row = "resonance speed 2 (dynamic coefficient peak, span 1)"
    assert changed.loc[row, "ours"] != base.loc[row, "ours"]
    others = base.index.drop(row)
    if change == "deviation":   # the deviation's row alone; the wall times read the same file
        others = others.drop([q for q in others if "wall time" in q])
    pd_equal = (changed.loc[others, "ours"].fillna(-1) == base.loc[others, "ours"].fillna(-1))
    assert pd_equal.all(), list(others[~pd_equal])


def test_paper_time_maps_the_bridge_entry():
    # the paper's 1.0 s (its train on the bridge) is the run's bridge entry
    np.testing.assert_allclose(summary.paper_time([1.0, 1.18], SECTION, 0.432), [0.432, 0.612])


@pytest.mark.slow
@pytest.mark.parametrize(("study", "against"), [("paper.yaml", "paper-german"),
                                                 ("paper-planar.yaml", "paper-planar-chinese")])
def test_the_paper_studys_summary_reads_the_other_spectrums_run(study, against):
    # config/paper.yaml's summary takes config/paper-german.yaml's densities as inputs,
    # config/paper-planar.yaml's those of config/paper-planar-chinese.yaml: a dry run
    # without them names the first one missing
    import subprocess
    import sys
    from pathlib import Path

    root = Path(__file__).resolve().parents[1]
    res = subprocess.run([sys.executable, "-m", "snakemake", "-n", "--cores", "1",
                          "--directory", str(root), "--configfile",
                          str(root / "config" / study), "--", "summary"],
                         cwd=root, capture_output=True, text=True)
    assert res.returncode != 0
    assert f"results/{against}/pdem/carbody3_displacement.nc" in res.stdout + res.stderr


def test_markdown_table_numbers_blanks_and_pipes():
    """The summary as a Markdown table: numbers to the stated significant digits, a missing
    value blank, a ``|`` in a note escaped so the row keeps its columns."""
    from ttbpdem.summary import markdown_table

    frame = pd.DataFrame({"quantity": ["a | b", "c"], "paper": [1.84, 31.0],
                          "ours": [np.nan, 0.0343638]})
    text = markdown_table(frame)
    assert text.splitlines() == ["| quantity | paper | ours |", "| --- | --- | --- |",
                                 "| a \\| b | 1.84 |  |", "| c | 31 | 0.0344 |"]
    assert markdown_table(frame, digits=5).splitlines()[3] == "| c | 31 | 0.034364 |"

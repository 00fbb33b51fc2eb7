"""Pipeline level: the two defaults end to end, PDEM against MCM.

``default_run`` runs the embedded default (``config/config.yaml``: the spatial model on the
3D bridge) through every stage in the repository's ``results/`` on 2 cores, as ``make run``
does; ``planar_run`` the planar default (``config/planar.yaml``) up to ``compare`` in
``results/planar/``. A few minutes each, or nothing if up-to-date results exist. The paper
reports a largest deviation of 1.84 % of PDEM (400 points) from MCM (9999 samples) for
the vehicle response.
"""

import subprocess
import sys
from pathlib import Path

import pytest
import xarray as xr

#: the whole default pipeline runs here: minutes, not seconds
pytestmark = pytest.mark.slow

ROOT = Path(__file__).resolve().parents[1]
SNAKEMAKE = [sys.executable, "-m", "snakemake", "--cores", "2", "--directory", str(ROOT)]
#: the default's responses whose PDEM is held to MCM's own bound (the contact position,
#: which sits within a tenth of a millimetre of the crown for most samples, is not)
BOUNDED = ["carbody2_displacement", "span1_deflection", "span1_acceleration",
           "carbody2_acceleration", "carbody2_lateral_acceleration",
           "wheel1_left_lateral_force", "wheel1_left_derailment", "wheel1_left_unloading",
           "wheelset1_lateral"]


def _comparison(results: Path) -> xr.Dataset:
    with xr.open_dataset(results / "comparison.nc", engine="netcdf4") as ds:
        return ds.load()


@pytest.fixture(scope="module")
def default_run() -> Path:
    subprocess.run([*SNAKEMAKE, "--configfile", str(ROOT / "config/config.yaml")],
                   check=True, capture_output=True, text=True)
    return ROOT / "results"


@pytest.fixture(scope="module")
def planar_run() -> Path:
    subprocess.run([*SNAKEMAKE, "compare", "--configfile", str(ROOT / "config/planar.yaml")],
                   check=True, capture_output=True, text=True)
    return ROOT / "results" / "planar"


def test_default_pdem_agrees_with_mcm_within_mcms_own_bound(default_run):
    comparison = _comparison(default_run)
    assert set(comparison["response"].values) == {*BOUNDED, "wheel1_left_contact_position"}
    assert int(comparison["n_points"][0]) == 401 and int(comparison["n_samples"][0]) == 400
    # issue 20: PDEM's deviation within 1.5 x MCM's 95 % bootstrap bound, every response
    # but the contact position (measured at most 1.21 x, the unloading ratio's std:
    # docs/verification.md, "The default run")
    row = comparison.sel(response=BOUNDED)
    for moment in ("mean", "std"):
        deviation = row[f"{moment}_max_rel_deviation"].values
        bound = row[f"mcm_{moment}_sampling_error"].values
        assert (bound > 0).all()
        assert (deviation <= 1.5 * bound).all(), dict(zip(BOUNDED, deviation / bound, strict=True))


def test_default_run_makes_every_stage(default_run, png_pixels):
    for name in ("reliability.nc", "deterministic.nc", "speed_sweep.nc", "contact_table.nc"):
        assert (default_run / name).stat().st_size > 0, name
    with xr.open_dataset(default_run / "reliability.nc", engine="netcdf4") as ds:
        limits = set(ds["limit"].values)
    assert {"span1_acceleration/en1990_ballastless", "carbody2_acceleration/comfort_good",
            "wheel1_left_derailment/derailment_0.8",
            "wheel1_left_unloading/unloading_0.6"} <= limits
    png_pixels(default_run / "figures" / "wheel1_left_contact_position_rail_head_pdf.png")


def test_default_summary_sets_the_papers_numbers_beside_the_runs(default_run):
    # issue 21: every row with units, made from the run's own files (summary.against is
    # not set in the default: the German spectrum's rows say so)
    import numpy as np
    import pandas as pd

    table = pd.read_csv(default_run / "summary.csv", comment="#").set_index("quantity")
    assert len(table) == 22 and table["units"].notna().all()
    comparison = _comparison(default_run).sel(response="carbody2_displacement")
    deviation = 100 * max(float(comparison["mean_max_rel_deviation"]),
                          float(comparison["std_max_rel_deviation"]))
    assert table.loc["PDEM-MCM max deviation, carbody2_displacement", "ours"] == \
        pytest.approx(deviation, rel=1e-9)
    german = [q for q in table.index if q.endswith("german_low")]
    assert len(german) == 3 and table.loc[german, "ours"].isna().all()
    assert table.loc[german, "note"].str.startswith("not run").all()
    chinese = [q for q in table.index if q.endswith(", chinese")]
    assert len(chinese) == 3 and (table.loc[chinese, "ours"] > 0).all()
    # the paper's 1.18 s is the run's 0.18 s after the leading wheelset reached the bridge
    # (30 m at 250 km/h: 0.432 s)
    assert "at our 0.612 s" in table.loc[
        "span1_deflection spread at the paper's 1.18 s, chinese", "note"]
    # the girder's closed-form frequency is the paper's Fig. 19 f0 = 4.95 Hz (its data)
    assert table.loc["first bending frequency of a span", "ratio"] == pytest.approx(1.0, abs=1e-3)
    # Table 1: the 3D bridge's modes of the paper's kinds, from deterministic.nc
    with xr.open_dataset(default_run / "deterministic.nc", engine="netcdf4") as det:
        frequencies = det["frequency"].values
    table1 = table.loc[[q for q in table.index if q.startswith("Table 1")], "ours"].values
    assert np.isfinite(table1).all() and np.isin(table1, frequencies).all()


def test_planar_carbody_displacement_pdem_agrees_with_mcm(planar_run):
    row = _comparison(planar_run).sel(response="carbody3_displacement")
    # Largest deviation over the run, relative to the peak mean / peak std of MCM.
    # Measured: mean 0.04 %, std 2.5 % (401 points against 2000 samples; against a
    # 10,000-sample MCM, config/planar-mcm-reference.yaml, the std is within 1.4 %).
    assert float(row["mean_max_rel_deviation"]) < 0.03
    assert float(row["std_max_rel_deviation"]) < 0.03
    # MCM's own 95 % bootstrap bound in the same measure (3.6 % at 2000 samples)
    assert 0 < float(row["mcm_std_sampling_error"]) < 0.06


def test_planar_every_response_is_compared_and_pdem_is_cheaper(planar_run):
    comparison = _comparison(planar_run)
    assert set(comparison["response"].values) == {
        "carbody3_displacement", "span1_deflection", "span1_acceleration",
        "carbody4_acceleration", "wheel1_left_force"}
    assert bool((comparison["speedup"] > 1).all())
    assert bool((comparison["pdf_l1_mean"] < 0.6).all())  # measured 0.10-0.44

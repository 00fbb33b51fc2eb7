"""The efficiency study (ttbpdem.efficiency) on samples with known statistics; the rules
on a tiny planar config (slow)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import xarray as xr

from ttbpdem import efficiency

ROOT = Path(__file__).resolve().parents[1]
COUNTS = [25, 50, 100, 200, 400, 800]


@pytest.fixture(scope="module")
def white():
    """3200 histories of 20 independent N(1, 0.5^2) values: MCM's error is known."""
    return np.random.default_rng(7).normal(1.0, 0.5, (3200, 20))


def test_relative_deviation_is_relative_to_the_references_peak():
    mean, std = efficiency.relative_deviation([1.0, 2.5], [0.2, 0.4], [1.0, -2.0], [0.1, 0.5])
    assert mean == pytest.approx(4.5 / 2.0) and std == pytest.approx(0.1 / 0.5)


def test_mcm_error_follows_one_over_sqrt_n_within_its_bootstrap_band(white):
    errors = efficiency.subset_errors(white, COUNTS, n_boot=200, seed=1)
    for k in range(2):
        median = np.median(errors[:, :, k], axis=1)
        c = efficiency.mcm_law(COUNTS, median, white.shape[0])
        law = c * np.sqrt(1 / np.array(COUNTS) - 1 / white.shape[0])
        low, high = np.percentile(errors[:, :, k], [5, 95], axis=1)
        assert ((low <= law) & (law <= high)).all(), (k, low, law, high)
        # and the law's median: within 10 % of the measured median at every count
        np.testing.assert_allclose(median, law, rtol=0.10)
    # c in closed form: the error is the largest of 20 independent |N(0, s^2)| with
    # s = sigma sqrt(1/m - 1/N) for the mean (sigma / sqrt 2 for the std of a normal
    # sample), whose median is s * norm.ppf(1/2 + 0.5^(1/20) / 2) = 2.1193 s, over the
    # reference's peak
    from scipy.stats import norm

    q = norm.ppf(0.5 + 0.5 ** (1 / 20) / 2)
    for k, sigma, peak in ((0, 0.5, np.abs(white.mean(axis=0)).max()),
                           (1, 0.5 / np.sqrt(2), white.std(axis=0).max())):
        c = efficiency.mcm_law(COUNTS, np.median(errors[:, :, k], axis=1), white.shape[0])
        assert c == pytest.approx(sigma * q / peak, rel=0.03), k   # measured 1.1 %, 1.5 %


def test_equivalent_samples_invert_the_law():
    # error^2 = c^2 (1/m + 1/N): m = 100 and 1e4 against N = 1e6; at or below the
    # reference's own error c / sqrt(N), beyond it
    c, n = 1.0, 10**6
    errors = c * np.sqrt(1 / np.array([100, 1e4]) + 1 / n)
    np.testing.assert_allclose(efficiency.equivalent_samples(errors, c, n), [100, 1e4], rtol=1e-9)
    assert np.isinf(efficiency.equivalent_samples([1e-3, 5e-4], c, n)).all()
    with pytest.raises(ValueError, match="counts must lie in"):
        efficiency.subset_errors(np.zeros((10, 3)), [10])


@pytest.mark.slow
def test_the_rules_on_a_tiny_config(tmp_path):
    # PDEM at two point counts and MCM subsets against 40 MCM samples of the planar smoke
    # config: the table has a row per response and count, the figure is drawn, and the
    # MCM sample count with PDEM's error is (c / error)^2 of the file's own numbers
    config = tmp_path / "tiny.yaml"
    config.write_text(f"extends: {ROOT / 'config/ci.yaml'}\n"
                      f"study: {{results: {tmp_path / 'results'}}}\n"
                      "efficiency: {enabled: true, n_points: [13, 31], mcm_counts: [5, 10, 20],"
                      " n_boot: 20}\n")
    res = subprocess.run([sys.executable, "-m", "snakemake", "--cores", "2", "--directory",
                          str(ROOT), "--configfile", str(config), "--", "efficiency"],
                         cwd=ROOT, capture_output=True, text=True)
    assert res.returncode == 0, res.stderr[-3000:]
    results = tmp_path / "results"
    table = pd.read_csv(results / "efficiency.csv", comment="#")
    with xr.open_dataset(results / "efficiency.nc", engine="netcdf4") as ds:
        ds = ds.load()
    assert len(table) == 5 * 2 and set(table["n_points"]) == {13, 31}
    assert ds.sizes == {"response": 5, "n_points": 2, "mcm_count": 3, "draw": 20, "moment": 2}
    excess = (ds["pdem_error"] / ds["mcm_law"]) ** 2 - 1 / 40
    want = xr.where(excess > 0, 1 / excess, np.inf).transpose(*ds["equivalent_samples"].dims)
    np.testing.assert_allclose(ds["equivalent_samples"], want, rtol=1e-12)
    assert ((ds["density_share"] > 0) & (ds["density_share"] < 1)).all()
    assert (results / "figures/efficiency.png").stat().st_size > 10_000

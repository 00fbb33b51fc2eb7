"""Failure probabilities from the extreme-value distribution (ttbpdem.reliability):
the equivalent extreme-value event's GDEE against weighted samples with known answers,
the Clopper-Pearson interval's coverage, and the stage on the CI workflow."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import xarray as xr
import yaml
from scipy import stats

from ttbpdem import pdem, reliability
from ttbpdem.reliability import Limit

ROOT = Path(__file__).resolve().parents[1]
N = 400
MID = (np.arange(N) + 0.5) / N                       # probability midpoints


def _weights(n: int, seed: int = 3) -> np.ndarray:
    """Unequal weights summing to 1 (the scheme must not rely on equal ones)."""
    w = np.random.default_rng(seed).uniform(0.5, 1.5, n)
    return w / w.sum()


@pytest.mark.parametrize("limiter", ["superbee", "van_leer", "minmod"])
def test_extreme_density_of_gaussian_peaks_keeps_mass_and_moments(limiter):
    # Z_q at the Gaussian's probability midpoints (mean 2, std 0.3) with unequal weights,
    # on the stage's grid (200 cells over the peaks' range and 10 % on each side, du =
    # 0.036 std). The conservative scheme with absorbing ghost cells far from the peaks
    # keeps the mass to 1e-10 (measured 3e-12: the flushed tails). Each point's delta
    # arrives 0.16-0.19 du ahead of its Z_q (the limiters clip the delta's peak; the
    # lead saturates after ~50 cells of travel, measured on single points), so the mean
    # is within 0.25 du of the weighted one; the std grows by the scheme's diffusion
    # (~1.5-2 du per point), measured +0.14 % (superbee), +0.23 % (van Leer), +0.33 %
    # (minmod); tolerances 0.5 %, 0.5 %, 1 %.
    z = stats.norm.ppf(MID, 2.0, 0.3)
    w = _weights(N)
    grid, pdf = reliability.extreme_distribution(z, w, limiter=limiter)
    du = grid[1] - grid[0]
    mass, mean, std = pdem.density_moments(pdf, grid)
    wmean, wstd = pdem.weighted_moments(z, w)
    assert pdf.min() >= -1e-14
    assert abs(mass - 1.0) < 1e-10
    assert abs(mean - wmean) < 0.25 * du
    assert abs(std / wstd - 1.0) < {"superbee": 0.005, "van_leer": 0.005, "minmod": 0.01}[limiter]


def test_failure_probability_of_gaussian_peaks():
    # P(Z > b) by the PDEM density against the weighted fraction of the points and the
    # Gaussian's own tail, at b = mean + 0, 1, 2 std. The density smooths the points'
    # step function: they differ by up to half a point's weight (1.25e-3) plus the
    # density at the limit times the scheme's 0.18-cell lead (1.6e-3 at 1 std), measured
    # <= 3.1e-3; tolerance 5e-3. Against the exact tail measured <= 2.5e-3 (the points'
    # midpoint quadrature adds <= 1/N to the bound).
    z = stats.norm.ppf(MID, 2.0, 0.3)
    w = np.full(N, 1.0 / N)
    grid, pdf = reliability.extreme_distribution(z, w)
    for b in (2.0, 2.3, 2.6):
        p_pdem = reliability.density_exceedance(pdf, grid, b, "abs")
        p_points = reliability.sample_exceedance(z, w, b, "abs")
        exact = stats.norm.sf(b, 2.0, 0.3)
        assert abs(p_pdem - p_points) < 5e-3
        assert abs(p_pdem - exact) < 5e-3 + 1.0 / N


def test_density_exceedance_is_exact_for_cell_averages():
    # A uniform density on [0, 1] in 10 cells: the probability beyond b is 1 - b for any
    # b, inside a cell or on an edge, 0 beyond the grid (kind min: b itself).
    grid = np.linspace(0.05, 0.95, 10)
    pdf = np.ones(10)
    for b in (-0.5, 0.0, 0.37, 0.5, 1.0, 2.0):
        above = min(max(1.0 - b, 0.0), 1.0)
        assert reliability.density_exceedance(pdf, grid, b, "max") == pytest.approx(above,
                                                                                    abs=1e-14)
        assert reliability.density_exceedance(pdf, grid, b, "min") == pytest.approx(
            1.0 - above, abs=1e-14)


@pytest.mark.slow  # 10 s: the coverage of many intervals
def test_binomial_interval_known_values_and_coverage():
    # k = 0 of n: the upper end solves (1 - p)^n = alpha / 2.
    lo, hi = reliability.binomial_interval(0, 40)
    assert lo == 0.0 and hi == pytest.approx(1.0 - 0.025 ** (1 / 40), rel=1e-9)
    lo, hi = reliability.binomial_interval(40, 40)
    assert hi == 1.0 and lo == pytest.approx(0.025 ** (1 / 40), rel=1e-9)
    # Exact coverage, summed over the binomial law: Clopper-Pearson is conservative.
    for n, p in ((40, 0.02), (100, 0.05), (2000, 0.01), (2000, 0.3)):
        k = np.arange(n + 1)
        ends = np.array([reliability.binomial_interval(int(i), n) for i in k])
        covered = (ends[:, 0] <= p) & (p <= ends[:, 1])
        assert stats.binom.pmf(k, n, p)[covered].sum() >= 0.95
    with pytest.raises(ValueError, match="0 <= k <= n"):
        reliability.binomial_interval(5, 4)


def _rayleigh_histories(amplitude: np.ndarray) -> np.ndarray:
    """X(t) = A sin(2 pi t) on a grid that holds t = 1/4, so max_t |X| = A."""
    t = np.linspace(0.0, 1.0, 81)
    return amplitude[:, None] * np.sin(2 * np.pi * t)[None, :]


def test_reliability_response_against_the_rayleigh_law():
    # X = A sin(2 pi t) with A Rayleigh (scale 1): Z = max_t |X| = A, P(Z > b) =
    # exp(-b^2 / 2), and min_t (-X) = -A, so the one-sided kind "min" of -X has the same
    # law. PDEM on 400 points at the probability midpoints: within 5e-3 of the exact law
    # (measured <= 2.2e-3, above it for abs and below it for the mirrored min, whose
    # virtual processes travel the other way, as does the scheme's 0.18-cell lead). MCM
    # on 2000 seeded samples: the 95 % Clopper-Pearson interval covers the exact value.
    xp = _rayleigh_histories(stats.rayleigh.ppf(MID))
    xm = _rayleigh_histories(stats.rayleigh.rvs(size=2000,
                                                random_state=np.random.default_rng(7)))
    b = [1.0, 2.0, 3.0]
    limits = [Limit(f"b{v:g}", v, "abs", "test") for v in b]
    ds = reliability.reliability_response(xp, np.full(N, 1.0 / N), xm, limits,
                                          name="x", units="m", long_name="x")
    exact = np.exp(-np.square(b) / 2)
    np.testing.assert_allclose(ds["failure_probability_pdem"], exact, atol=5e-3)
    np.testing.assert_allclose(ds["failure_probability_points"], exact, atol=1.0 / N)
    assert bool(((ds["mcm_lower"] <= exact) & (exact <= ds["mcm_upper"])).all())
    np.testing.assert_allclose(ds["failure_probability_mcm"], ds["mcm_failures"] / 2000)
    np.testing.assert_allclose(ds["extreme_mass"], 1.0, atol=1e-12)
    mirrored = reliability.reliability_response(
        -xp, np.full(N, 1.0 / N), -xm, [Limit(lim.name, -lim.value, "min") for lim in limits],
        name="x", units="m", long_name="x")
    np.testing.assert_allclose(mirrored["failure_probability_pdem"], exact, atol=5e-3)
    np.testing.assert_allclose(mirrored["failure_probability_points"],
                               ds["failure_probability_points"], atol=1e-12)
    np.testing.assert_array_equal(mirrored["mcm_failures"], ds["mcm_failures"])
    table = reliability.to_frame({"x": ds})
    assert list(table["limit"]) == ["b1", "b2", "b3"] and set(table["units"]) == {"m"}


def test_limits_of_reads_both_forms():
    spec = {"peak": "min", "limits": {"a": 3.0, "b": {"value": 0.8, "kind": "max",
                                                       "description": "Q/P"}}}
    assert reliability.limits_of(spec) == [Limit("a", 3.0, "min", ""),
                                           Limit("b", 0.8, "max", "Q/P")]
    assert reliability.limits_of({"variable": "x"}) == []


@pytest.fixture(scope="module")
def ci_run(tmp_path_factory):
    """The reliability stage of the CI workflow (config/ci.yaml) in a temporary folder."""
    tmp = tmp_path_factory.mktemp("reliability")
    study = tmp / "study.yaml"
    study.write_text(yaml.safe_dump({"study": {"results": str(tmp / "results")}}))
    subprocess.run([sys.executable, "-m", "snakemake", "reliability", "--cores", "2",
                    "--directory", str(ROOT), "--configfile", str(ROOT / "config/config.yaml"),
                    str(ROOT / "config/planar.yaml"), str(ROOT / "config/ci.yaml"), str(study)],
                   check=True, capture_output=True, text=True)
    return tmp / "results"


@pytest.mark.slow
def test_the_ci_workflow_writes_the_failure_probabilities(ci_run):
    with xr.open_dataset(ci_run / "reliability.nc", engine="netcdf4") as root:
        assert root.attrs["Conventions"] == "CF-1.11"
        assert {"code_hash", "config_hash", "git_commit"} <= set(root.attrs)
        assert root.sizes["limit"] >= 1
        for name in ("failure_probability_pdem", "mcm_lower", "mcm_upper"):
            assert root[name].attrs["units"] == "1" and root[name].attrs["long_name"]
        assert bool(((root["mcm_lower"] <= root["failure_probability_mcm"])
                     & (root["failure_probability_mcm"] <= root["mcm_upper"])).all())
        responses = sorted(set(root["response"].values))
        # config/ci.yaml's check value inside the distribution: 31 points against 40
        # samples, PDEM within MCM's interval
        check = root.sel(limit="carbody4_acceleration/ci_check")
        assert 0.0 < float(check["failure_probability_mcm"]) < 1.0
        assert float(check["mcm_lower"]) <= float(check["failure_probability_pdem"]) <= float(
            check["mcm_upper"])
    with xr.open_dataset(ci_run / "reliability.nc", group="span1_acceleration",
                         engine="netcdf4") as group:
        assert group["limit_value"].attrs["units"] == "m s-2"
        assert group["extreme_pdf"].attrs["units"] == "1/(m s-2)"
        np.testing.assert_allclose(group["extreme_mass"], 1.0, atol=1e-6)
    table = pd.read_csv(ci_run / "reliability.csv", comment="#")
    assert sorted(set(table["response"])) == responses
    assert (table["failure_probability_pdem"].between(0.0, 1.0)).all()

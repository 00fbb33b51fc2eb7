"""Speed sweeps: the dynamic coefficient tends to 1 at crawling speed (a static solve
against a time integration), the random sweep's density of the coefficient against known
points, and at a vanishing irregularity the random sweep equals the smooth one (two
separate paths through the model)."""

import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from ttbpdem.batch import SampleFailure
from ttbpdem.stages.sampling import irregularities, point_set
from ttbpdem.stages.sweep import random_sweep, random_sweep_speed
from ttbpdem.sweep import (
    coefficient_distribution,
    resonance_speeds,
    speed_sweep,
    static_peak_deflection,
)

from configs import planar_config

ROOT = Path(__file__).resolve().parents[1]


#: One car on one span of the planar default.
SMALL = {
    "train": {"composition": ["tractor"]},
    "bridge": {"n_spans": 1},
    "simulation": {"start_before_bridge": 10.0},
    "responses": {"carbody3_displacement": None, "carbody4_acceleration": None},
}


@pytest.fixture(scope="module")
def config():
    return planar_config(overrides=SMALL)


def test_crawling_speed_gives_the_static_deflection(config):
    ds = speed_sweep(config, np.array([20.0, 300.0]))
    # At 20 km/h (speed parameter alpha = v / (2 f1 L) = 0.018) a moving load's dynamic
    # amplification is negligible (Fryba 1999, ch. 1: it grows from 1 with alpha); the
    # static reference is an independent static solve. Measured 1.0004; tolerance 0.2 %.
    daf = float(ds["dynamic_coefficient"].sel(speed=20.0, span=1))
    assert daf == pytest.approx(1.0, abs=2e-3)
    assert float(ds["dynamic_coefficient"].sel(speed=300.0, span=1)) > 1.0
    for name in ("max_deflection", "static_deflection", "dynamic_coefficient"):
        assert {"units", "long_name"} <= set(ds[name].attrs)
    # the static reference does not depend on the config's own speed (the sweep is not
    # given it): a static solve, the same crawl at any speed
    other = {**config, "train": {**config["train"], "speed_kmh": 120.0}}
    np.testing.assert_allclose(static_peak_deflection(other), ds["static_deflection"],
                               rtol=1e-12)


def test_a_failed_speed_is_named(config, monkeypatch):
    """A speed whose run fails (e.g. a spatial train above its hunting speed climbing a
    flange) stops the sweep with every failed speed named, never a NaN in the curve."""
    import ttbpdem.sweep as sweep

    real = sweep.attempt_samples

    def attempt(model, x, rails):
        if model.speed > 250.0 / 3.6:
            return ["SimulationDiverged: vehicle 1 wheelset 3 (right wheel) on its flange"]
        return real(model, x, rails)

    monkeypatch.setattr(sweep, "attempt_samples", attempt)
    with pytest.raises(SampleFailure, match=r"2 of 3 speeds of the sweep "
                                            r"\(speed_sweep\.speeds_kmh\) failed:\n"
                                            r"  speed 300 km/h: SimulationDiverged: vehicle 1 "
                                            r"wheelset 3 .*\n  speed 350 km/h: "):
        speed_sweep(config, np.array([200.0, 300.0, 350.0]))


def test_resonance_speeds_follow_f1_d_over_i(config):
    v = resonance_speeds(config)
    f1 = 4.95  # Hz, the paper's girder (Fig. 19); d = 24.775 m
    np.testing.assert_allclose(v, 3.6 * f1 * 24.775 / np.arange(1, 5), rtol=2e-3)


def test_bad_speeds_rejected(config):
    with pytest.raises(ValueError, match="speeds_kmh"):
        speed_sweep(config, np.array([-5.0]))


def test_coefficient_distribution_of_known_points():
    # 400 equally likely coefficients spread uniformly over [1, 2] (cell centres): the
    # density's mean is the points' 1.5 up to the scheme's diffusion, its 99 % quantile the
    # uniform law's 1.99 to within a cell of the extreme-value grid (1.2 / 200 = 0.006)
    z = 1.0 + (np.arange(400) + 0.5) / 400
    out = coefficient_distribution(2.0 * z[:, None], np.full(400, 1 / 400), np.array([2.0]),
                                   0.99)
    assert out["point_mean"][0] == pytest.approx(1.5, abs=1e-12)
    assert out["mean"][0] == pytest.approx(1.5, abs=2e-3)
    assert out["quantile"][0] == pytest.approx(1.99, abs=6e-3)
    assert out["std"][0] == pytest.approx(1 / np.sqrt(12), rel=0.03)
    with pytest.raises(ValueError, match="quantile"):
        coefficient_distribution(z[:, None], np.full(400, 1 / 400), np.array([1.0]), 1.0)


@pytest.fixture(scope="module")
def faint(config):
    """17 PDEM points' irregularities of the small case scaled by 1e-4: the random sweep at
    a vanishing spread."""
    cfg = planar_config(overrides={**SMALL, "points": {"n_points": 17}})
    ds = irregularities(cfg, point_set(cfg))
    for name in ds.data_vars:
        if name != "probability":
            ds[name] = 1e-4 * ds[name]
    return ds


def test_random_sweep_at_zero_spread_is_the_smooth_sweep(config, faint):
    # Irregularities scaled to 1e-4 of the default's (tenths of a micrometre): every point's
    # peak moves from the smooth track's by at most 3.2e-6 of it (measured), so the PDEM
    # mean, the quantile and the points' range equal the smooth-track coefficient of
    # ttbpdem.sweep.speed_sweep (a separate run with no irregularity) to 1e-5; the
    # coefficient is above 1.02 at 250 km/h, so this is not the static value either
    speeds = np.array([150.0, 250.0])
    smooth = speed_sweep(config, speeds)
    runs = [random_sweep_speed(config, v, faint, 1) for v in speeds]
    ds = random_sweep({**config, "random_sweep": {"quantile": 0.99}}, runs[::-1], smooth)
    np.testing.assert_array_equal(ds["speed"], speeds)       # sorted by speed
    for name in ("mean", "quantile", "point_min", "point_max", "point_mean"):
        np.testing.assert_allclose(ds[name], ds["smooth"], rtol=1e-5, err_msg=name)
    assert float(ds["smooth"].sel(speed=250.0, span=1)) > 1.02
    assert (ds["std"] < 1e-5).all()
    for name in ds.data_vars:
        assert {"units", "long_name"} <= set(ds[name].attrs), name


def test_a_failed_sample_is_named(config, faint):
    bad = faint.copy(deep=True)
    bad["vertical_left"][2, 100] = np.nan
    with pytest.raises(SampleFailure, match="point 2"):
        random_sweep_speed(config, 200.0, bad, 1)


@pytest.mark.slow
def test_the_random_sweep_rules_on_a_tiny_config(tmp_path):
    # The planar smoke config at three speeds: one job a speed, the smooth curve read from
    # the speed_sweep rule's file, the figure drawn; a new quantile re-runs only the last
    # rule, a new speed only its own job (and the smooth sweep, whose speeds they are)
    config = tmp_path / "tiny.yaml"
    config.write_text(f"extends: {ROOT / 'config/ci.yaml'}\n"
                      f"study: {{results: {tmp_path / 'results'}}}\n"
                      "random_sweep: {enabled: true}\n"
                      "speed_sweep: {speeds_kmh: [150, 250, 350]}\n")
    base = [sys.executable, "-m", "snakemake", "--cores", "2", "--directory", str(ROOT),
            "--configfile", str(config)]
    res = subprocess.run([*base, "--", "random_sweep"], cwd=ROOT, capture_output=True,
                         text=True)
    assert res.returncode == 0, res.stderr[-3000:]
    results = tmp_path / "results"
    with xr.open_dataset(results / "random_sweep.nc", engine="netcdf4") as ds:
        ds = ds.load()
    with xr.open_dataset(results / "speed_sweep.nc", engine="netcdf4") as smooth:
        smooth = smooth.load()
    assert ds.sizes == {"speed": 3, "span": 1, "cell": 200} and ds.attrs["n_points"] == 31
    np.testing.assert_array_equal(ds["smooth"], smooth["dynamic_coefficient"])
    assert ((ds["point_min"] <= ds["mean"]) & (ds["mean"] <= ds["quantile"])
            & (ds["quantile"] <= ds["point_max"] + 1e-3)).all()
    assert (results / "figures/random_sweep.png").stat().st_size > 10_000

    def rerun(extra: str) -> list[str]:
        change = tmp_path / "change.yaml"
        change.write_text(extra)
        res = subprocess.run([*base, str(change), "--dry-run", "--", "random_sweep"],
                             cwd=ROOT, capture_output=True, text=True)
        assert res.returncode == 0, res.stderr[-3000:]
        return sorted(re.findall(r"^rule (\w+):", res.stdout, re.M))

    assert rerun("random_sweep: {quantile: 0.95}") == ["random_sweep"]
    assert rerun("speed_sweep: {speeds_kmh: [150, 250, 300]}") == [
        "random_sweep", "random_sweep_speed", "speed_sweep"]
    # the train's own speed is what the sweeps replace: it re-runs neither (the main
    # run's simulations, which read it, are not the sweep's inputs)
    assert rerun("train: {speed_kmh: 300}") == []

"""A failed sample recorded (``simulation.on_failure: record``), never lost and never a NaN
in the statistics: the batch keeps the samples that ran, bit for bit, and names the failed
one; MCM and the reliability use the samples that ran and carry the failed one's name and
count (the reliability a bound counting it beyond every limit); PDEM refuses."""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr
from scipy import stats

from ttbpdem.batch import simulate_batch
from ttbpdem.config import ConfigError, load_config
from ttbpdem.reliability import Limit, reliability_response
from ttbpdem.stages.jobs import sample_batches
from ttbpdem.stages.statistics import compare_stage, mcm_stage, pdem_stage
from ttbpdem.storage import SampleFailure, annotate, write_dataset

from configs import planar_config

X = np.arange(-200.0, 200.0, 0.25)
FAILED = 3                    # the sample with the bump, of points 0-4
WHY = r"SimulationDiverged: contact iteration did not converge in 2 iterations at step"


def small_config(on_failure: str, n: int = 5) -> dict:
    """Two cars on one span, contact iterations capped at 2 (a 10 mm dip fails them)."""
    return planar_config(overrides={
        "train": {"composition": ["tractor", "tractor"]}, "bridge": {"n_spans": 1},
        "simulation": {"start_before_bridge": 30.0, "max_iterations": 2,
                       "on_failure": on_failure},
        "points": {"n_points": 5, "mcm": {"n_samples": n}},       # n: the MCM batch's
        "irregularity": {"n_harmonics": 1, "components": ["vertical_profile", "cross_level"]},
        "responses": {"carbody3_displacement": None, "carbody4_acceleration": None}})


def irregularities(points: list[int]) -> xr.Dataset:
    """Random 1 mm profiles on both rails; sample :data:`FAILED` with a 10 mm dip."""
    rng = np.random.default_rng(7)
    wavelengths = np.geomspace(5.0, 60.0, 12)
    values = np.zeros((5, X.size))
    for i in range(5):
        phase = rng.uniform(0.0, 2 * np.pi, wavelengths.size)
        values[i] = np.sum(2e-4 * np.sin(2 * np.pi * X / wavelengths[:, None]
                                         + phase[:, None]), axis=0)
    values[FAILED] += np.where((X > 5.0) & (X < 5.5), -0.01, 0.0)
    ds = xr.Dataset({name: (("point", "x"), values) for name in ("vertical_left",
                                                                 "vertical_right")},
                    coords={"point": np.arange(5), "x": X})
    return ds.isel(point=points)


@pytest.fixture(scope="module")
def recorded(tmp_path_factory):
    """The batch of points 0-4 recorded, and the one of the four that ran alone."""
    with pytest.warns(UserWarning, match=rf"point {FAILED} failed, recorded in the batch"):
        ds = simulate_batch(small_config("record"), irregularities(list(range(5))))
    good = [p for p in range(5) if p != FAILED]
    alone = simulate_batch(small_config("stop", 4), irregularities(good))
    path = tmp_path_factory.mktemp("samples") / "batch-0000.nc"
    write_dataset(annotate(ds, title="samples"), path)
    return ds, alone, path


def test_the_batch_names_the_failed_sample_and_keeps_the_others_bit_for_bit(recorded):
    ds, alone, _ = recorded
    failure = ds["failure"].values.astype(str)
    assert [bool(f) for f in failure] == [p == FAILED for p in range(5)]
    assert failure[FAILED].startswith(WHY.replace("\\", ""))
    assert np.isnan(ds["bridge_midspan_deflection"].sel(point=FAILED)).all()
    assert (ds["wheel_lift"].sel(point=FAILED) == -1).all()
    good = [p for p in range(5) if p != FAILED]
    for name in ("bridge_midspan_deflection", "wheel_rail_normal_force",
                 "carbody_vertical_acceleration", "wheel_lift"):
        np.testing.assert_array_equal(ds[name].sel(point=good).values, alone[name].values,
                                      err_msg=name)


def test_stop_is_the_default_and_a_wrong_choice_is_refused():
    assert load_config()["simulation"]["on_failure"] == "stop"
    with pytest.raises(ConfigError, match=r"'simulation.on_failure': 'skip' is not allowed; "
                                          r"allowed values: \['stop', 'record'\]"):
        load_config(overrides={"simulation": {"on_failure": "skip"}})


def test_mcm_takes_the_samples_that_ran_and_names_the_failed_one(recorded):
    ds, alone, path = recorded
    config = small_config("record")
    samples = sample_batches(config, "mcm", [str(path)])
    assert "failure" not in samples
    assert list(samples["point"].values) == [0, 1, 2, 4]
    assert samples.attrs["n_failed"] == 1
    assert list(samples.attrs["failed_points"]) == [FAILED]
    assert samples.attrs["failures"].startswith(f"point {FAILED}: {WHY.replace(chr(92), '')}")
    np.testing.assert_allclose(samples["bridge_midspan_deflection"].values,
                               alone["bridge_midspan_deflection"].values, rtol=0, atol=0)
    mcm = mcm_stage(config, "span1_deflection", samples, 1.0)
    assert mcm.attrs["n_failed"] == 1 and list(mcm.attrs["failed_points"]) == [FAILED]
    assert mcm.attrs["n_samples"] == 4
    assert np.isfinite(mcm["mean"]).all() and np.isfinite(mcm["std"]).all()


def test_pdem_refuses_a_failed_point(recorded):
    _, _, path = recorded
    with pytest.raises(SampleFailure, match=rf"1 of 5 representative points failed in their "
                                            rf"simulation(.|\n)*point {FAILED}: {WHY}"):
        sample_batches(small_config("record"), "pdem", [str(path)])


def test_a_file_without_the_failure_variable_reads_as_all_ran(recorded, tmp_path):
    """Batches written before the variable existed."""
    _, alone, _ = recorded
    old = alone.isel(point=[0, 1, 2]).drop_vars("failure")            # points 0-2
    path = tmp_path / "batch-0000.nc"
    write_dataset(annotate(old, title="samples"), path)
    samples = sample_batches(small_config("stop", 3), "mcm", [str(path)])
    assert samples.attrs["n_failed"] == 0 and "failed_points" not in samples.attrs
    force = samples["wheel_rail_normal_force"]      # the configured wheel's
    np.testing.assert_array_equal(force.values, old["wheel_rail_normal_force"].sel(
        {dim: force[dim] for dim in force.dims if dim not in ("point", "time")}).values)


def test_the_comparison_counts_the_failed_mcm_samples(recorded):
    _, alone, path = recorded
    config = small_config("record")
    name = "span1_deflection"
    config = {**config, "responses": {name: config["responses"][name]}}
    samples = sample_batches(config, "mcm", [str(path)])
    points = xr.Dataset({"probability": ("point", np.full(4, 0.25))},
                        coords={"point": samples["point"].values})
    pdem = pdem_stage(config, name, samples, points, 1.0)
    summary, details = compare_stage(config, {name: pdem},
                                     {name: mcm_stage(config, name, samples, 1.0)})
    assert int(summary["mcm_failed_samples"].sel(response=name)) == 1
    assert int(details[name]["mcm_failed_samples"]) == 1


def test_the_reliability_bound_counts_each_failed_sample_beyond_the_limit():
    """Clopper-Pearson's upper end of (k + f) in (n + f), against scipy's beta law."""
    rng = np.random.default_rng(3)
    pdem_x = rng.normal(size=(50, 20))
    mcm_x = rng.normal(size=(400, 20))
    limits = [Limit("max", 2.5, "max", "test")]
    kw = {"name": "x", "units": "m", "long_name": "x", "n_cells": 50}
    plain = reliability_response(pdem_x, np.full(50, 0.02), mcm_x, limits, **kw)
    bound = reliability_response(pdem_x, np.full(50, 0.02), mcm_x, limits, mcm_failed=4, **kw)
    k, n, f = int(plain["mcm_failures"][0]), 400, 4
    assert 0 < k < n
    assert float(bound["mcm_upper_with_failed"][0]) == pytest.approx(
        stats.beta.ppf(0.975, k + f + 1, n - k), rel=1e-12)
    assert float(plain["mcm_upper_with_failed"][0]) == float(plain["mcm_upper"][0])
    assert float(bound["mcm_upper"][0]) == float(plain["mcm_upper"][0])   # the ran ones'
    assert bound.attrs["n_failed"] == 4 and bound.attrs["n_samples"] == n
    with pytest.raises(ValueError, match="mcm_failed must be >= 0"):
        reliability_response(pdem_x, np.full(50, 0.02), mcm_x, limits, mcm_failed=-1, **kw)


def test_batches_with_and_without_the_failure_variable_read_together(recorded, tmp_path):
    """A run resumed across the change: its older batches have no ``failure``."""
    ds, alone, _ = recorded
    new = tmp_path / "batch-0000.nc"
    write_dataset(annotate(ds, title="samples"), new)
    old = alone.isel(point=[0, 1, 2]).drop_vars("failure").assign_coords(
        point=("point", [5, 6, 7], alone["point"].attrs))
    write_dataset(annotate(old, title="samples"), tmp_path / "batch-0001.nc")
    samples = sample_batches(small_config("record", 8), "mcm",
                             [str(new), str(tmp_path / "batch-0001.nc")])
    assert list(samples["point"].values) == [0, 1, 2, 4, 5, 6, 7]
    assert list(samples.attrs["failed_points"]) == [FAILED]

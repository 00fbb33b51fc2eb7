"""Samples in lockstep: the planar model's time loop runs up to ``LANES`` samples at once
(``ttbpdem.models.planar.simulate_samples``), sharing the structure's solves.

A lane's operations are those of a sample run alone, in the same order, so the
results must be the same to the bit whatever lane a sample runs in and whatever runs
beside it, a failed neighbour included; and the batch must hand the model its groups.
"""

from __future__ import annotations

import numpy as np
import pytest

from ttbpdem.batch import SampleFailure, sample_groups
from ttbpdem.linalg import LANES
from ttbpdem.models import SimulationDiverged, planar

from configs import planar_config


def small_case(solver: str, **simulation) -> planar.Model:
    """Two cars on one span, 30 m of approach: seconds a run."""
    return planar.build_model(planar_config(overrides={
        "train": {"composition": ["tractor", "tractor"]}, "bridge": {"n_spans": 1},
        "simulation": {"start_before_bridge": 30.0, "solver": solver, **simulation},
        "responses": {"carbody3_displacement": None, "carbody4_acceleration": None}}))


def rough(seed: int, x: np.ndarray, scale: float = 1.0) -> dict[str, np.ndarray]:
    """Independent random profiles of 3-60 m wavelength on the two rails, ~1 mm."""
    rng = np.random.default_rng(seed)
    wavelengths = np.geomspace(3.0, 60.0, 20)

    def profile() -> np.ndarray:
        phase = rng.uniform(0.0, 2 * np.pi, wavelengths.size)
        return scale * np.sum(2e-4 * np.sin(2 * np.pi * x / wavelengths[:, None]
                                            + phase[:, None]), axis=0)

    return {"vertical_left": profile(), "vertical_right": profile()}


X = np.arange(-200.0, 200.0, 0.25)


def assert_same_run(a: dict, b: dict) -> None:
    assert a.keys() == b.keys()
    for name in a:
        np.testing.assert_array_equal(a[name], b[name], err_msg=name)


@pytest.mark.parametrize("solver", ["exact", "fast"])
def test_a_sample_runs_the_same_alone_and_in_any_lane(solver):
    model = small_case(solver)
    tracks = [rough(seed, X) for seed in range(3)]
    # six samples: a full loop of four (the first sample in lanes 0 and 3) and one of two
    together = planar.simulate_samples(model, X, [tracks[0], tracks[1], tracks[2], tracks[0],
                                                  tracks[1], None])
    alone = [planar.simulate(model, X, t) for t in tracks]
    assert LANES == 4
    for got, want in zip(together, [*alone, alone[0], alone[1]], strict=False):
        assert_same_run(got, want)
    assert_same_run(together[5], planar.simulate(model, None, None))   # smooth: its own loop
    # three different samples, not one thrice
    forces = [r["wheel_rail_normal_force"] for r in alone]
    assert np.abs(forces[0] - forces[1]).max() > 1e3 and np.abs(forces[1] - forces[2]).max() > 1e3


def test_a_failed_sample_fails_alone_and_its_neighbours_run_on():
    # two contact corrections a step are too few for a 10 mm bump, enough for the smooth
    # track (measured: the bump fails at step 505 of its run)
    model = small_case("exact", max_iterations=2)
    smooth = {"vertical_left": np.zeros_like(X), "vertical_right": np.zeros_like(X)}
    bump = np.where((X > 5.0) & (X < 5.5), -0.01, 0.0)
    out = planar.simulate_samples(model, X, [smooth, {"vertical_left": bump,
                                                      "vertical_right": bump}, smooth])
    assert isinstance(out[1], SimulationDiverged)
    assert "did not converge in 2 iterations at step" in str(out[1])
    alone = planar.simulate(model, X, smooth)
    assert_same_run(out[0], alone)
    assert_same_run(out[2], alone)
    # a bad sample (non-finite) is refused before the loop, the others run
    nan = {"vertical_left": np.full_like(X, np.nan), "vertical_right": np.zeros_like(X)}
    out = planar.simulate_samples(model, X, [nan, smooth])
    assert isinstance(out[0], ValueError) and "finite" in str(out[0])
    assert_same_run(out[1], alone)


def test_the_batch_runs_the_models_groups_and_names_a_failed_sample():
    args = [(X, {"vertical_left": np.zeros_like(X)}) for _ in range(9)]
    groups = sample_groups(args, LANES)
    assert [len(rails) for _, rails in groups] == [4, 4, 1]
    assert all(x is X for x, _ in groups)
    with pytest.raises(ValueError, match="share one grid"):
        sample_groups([(X, {}), (X + 1.0, {})], LANES)
    assert planar.MODEL.group_size == LANES


def test_simulate_batch_names_the_failed_point(tmp_path):
    """Through the batch stage: the failed sample is named by its point, never a NaN."""
    import xarray as xr

    from ttbpdem.batch import simulate_batch

    config = planar_config(overrides={
        "train": {"composition": ["tractor", "tractor"]}, "bridge": {"n_spans": 1},
        "simulation": {"start_before_bridge": 30.0, "max_iterations": 2},
        "responses": {"carbody3_displacement": None, "carbody4_acceleration": None}})
    bump = np.where((X > 5.0) & (X < 5.5), -0.01, 0.0)
    values = np.zeros((5, X.size))
    values[3] = bump
    irr = xr.Dataset({name: (("point", "x"), values) for name in ("vertical_left",
                                                                  "vertical_right")},
                     coords={"point": np.arange(10, 15), "x": X})
    with pytest.raises(SampleFailure, match=r"1 of 5 samples failed:\n  point 13: "
                                            r"SimulationDiverged: contact iteration"):
        simulate_batch(config, irr)

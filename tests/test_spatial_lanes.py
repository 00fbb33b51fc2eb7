"""Samples in lockstep on the spatial model: its time loop runs up to ``LANES`` samples at
once (``ttbpdem.models.spatial.simulate_samples``), their track-bridge vectors the columns
of one block that the structure's solves take together.

A lane's operations are those of its run alone, in the same order (its contact
iteration's exact updates solved with the others' at the same point of its own
sequence), so its results must be the same to the bit whatever lane it runs in and
whatever runs beside it, a failed neighbour included.
"""

from __future__ import annotations

import numpy as np
import pytest

from ttbpdem.linalg import LANES
from ttbpdem.models import SimulationDiverged, spatial

from configs import planar_config

X = np.arange(-60.0, 100.0, 0.25)


def small_model(table, solver: str) -> spatial.Model:
    """One tractor on one span, 10 m of approach: under a second a run."""
    return spatial.build_model(planar_config(overrides={
        "train": {"composition": ["tractor"]}, "bridge": {"n_spans": 1},
        "track": {"margin": 10.0},
        "simulation": {"model": "spatial", "solver": solver, "start_before_bridge": 10.0,
                       "lateral_ramp": 10.0},
        "responses": {"carbody3_displacement": None, "carbody4_acceleration": None}}), table)


def rough(seed: int, derail: bool = False) -> dict[str, np.ndarray]:
    """Independent random rails of 3-60 m wavelength, about 1 mm vertically and 0.5 mm
    laterally; ``derail``: both rails stepped 30 mm sideways at 20 m, beyond the
    contact table."""
    rng = np.random.default_rng(seed)
    wavelengths = np.geomspace(3.0, 60.0, 16)

    def profile(amplitude: float) -> np.ndarray:
        phase = rng.uniform(0.0, 2 * np.pi, wavelengths.size)
        return np.sum(amplitude * np.sin(2 * np.pi * X / wavelengths[:, None]
                                         + phase[:, None]), axis=0)

    rails = {"vertical_left": profile(3e-4), "vertical_right": profile(3e-4),
             "lateral_left": profile(1.5e-4), "lateral_right": profile(1.5e-4)}
    if derail:
        step = np.where(X > 20.0, 0.03, 0.0)
        rails["lateral_left"] = rails["lateral_left"] + step
        rails["lateral_right"] = rails["lateral_right"] + step
    return rails


def assert_same_run(a: dict, b: dict) -> None:
    assert a.keys() == b.keys()
    for name in a:
        np.testing.assert_array_equal(a[name], b[name], err_msg=name)


@pytest.mark.parametrize("solver", ["exact", "fast"])
def test_a_spatial_sample_runs_the_same_alone_and_in_any_lane(solver, default_contact_table):
    model = small_model(default_contact_table, solver)
    tracks = [rough(seed) for seed in range(3)]
    # five samples: a full loop of four (the first sample in lanes 0 and 3) and one of one
    together = spatial.simulate_samples(model, X, [tracks[0], tracks[1], tracks[2],
                                                   tracks[0], tracks[1]])
    alone = [spatial.simulate(model, X, t) for t in tracks]
    assert spatial.MODEL.group_size == LANES == 4
    for got, want in zip(together, [*alone, alone[0], alone[1]], strict=True):
        assert_same_run(got, want)
    # the samples differ, and their contact iterated (the test would pass on copies)
    assert not np.array_equal(alone[0]["wheel_rail_lateral_force"],
                              alone[1]["wheel_rail_lateral_force"])
    assert alone[0]["contact_iterations"].max() >= 1


def test_a_failed_spatial_neighbour_leaves_the_others_unchanged(default_contact_table):
    model = small_model(default_contact_table, "fast")
    tracks = [rough(5), rough(6, derail=True), rough(7)]
    together = spatial.simulate_samples(model, X, tracks)
    assert isinstance(together[1], SimulationDiverged)
    assert "left the contact table" in str(together[1])
    with pytest.raises(SimulationDiverged, match="left the contact table"):
        spatial.simulate(model, X, tracks[1])
    for lane in (0, 2):
        assert_same_run(together[lane], spatial.simulate(model, X, tracks[lane]))


def test_a_wrong_sample_is_refused_alone(default_contact_table):
    """A sample whose rails do not cover the run is its own error; the others run."""
    model = small_model(default_contact_table, "fast")
    short = {name: values[:40] for name, values in rough(1).items()}
    with pytest.raises(ValueError):
        spatial.simulate(model, X[:40], short)
    out = spatial.run_lanes(model, [(X, rough(2), 0.0), (X[:40], short, 0.0)])
    assert isinstance(out[1], ValueError) and isinstance(out[0], dict)
    with pytest.raises(ValueError, match="a time loop runs 1 to 4 samples, got 5"):
        spatial.run_lanes(model, [(X, rough(2), 0.0)] * 5)

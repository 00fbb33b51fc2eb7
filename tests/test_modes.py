"""Modes of the track-bridge model (``ttbpdem modes``, ``ttbpdem.modes``) and the
deterministic stage's static reference, dynamic coefficient and frequencies."""

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import scipy.linalg
import scipy.sparse as sp
import xarray as xr

from ttbpdem import stages
from ttbpdem.models import build
from ttbpdem.modes import model_modes
from ttbpdem.totals import deck_masses

from configs import planar_config

ROOT = Path(__file__).resolve().parents[1]
CI = planar_config("config/ci.yaml")  # one 32 m span


@pytest.fixture(scope="module")
def model():
    return build(CI)


def _closed_form(config, mass, n):
    """Simply supported beam, Clough & Penzien (1993), Eq. (18-14)."""
    b = config["bridge"]
    return n**2 * np.pi / (2 * b["span_length"]**2) * np.sqrt(b["E"] * b["I"] / mass)


def test_single_span_frequencies_are_the_closed_form_with_the_track_mass(model):
    # the girder beams carry the deck mass less the modelled track; the track moves with
    # the girder (its own modes are near 188 Hz), so the span has the deck's frequencies
    modes = model_modes(model, 3)
    deck = CI["bridge"]["mass_per_length"]
    assert deck_masses(CI)["girder_mass_per_length"].value < deck
    for n in (1, 2, 3):
        assert modes.frequency[n - 1] == pytest.approx(_closed_form(CI, deck, n), rel=5e-3)
        assert modes.description[n - 1] == f"span 1 vertical bending {n}"
    assert modes.energy[0, 0] > 0.9 and np.allclose(modes.energy.sum(axis=1), 1.0)


def test_shift_invert_resolves_the_track_cluster_as_a_dense_solve_does(model):
    # 40 modes reach 35 into the cluster of slab-track modes near 188 Hz
    n = model.n_dofs
    indptr, indices, mass, _ = model.newmark
    mass = mass.copy()
    m = sp.csr_matrix((mass, indices, indptr), shape=(n, n)).toarray()
    k = sp.csr_matrix(model.stiffness[::-1], shape=(n, n)).toarray()
    dense = np.sqrt(scipy.linalg.eigh(k, m, eigvals_only=True, subset_by_index=(0, 39)))
    modes = model_modes(model, 40)
    np.testing.assert_allclose(modes.frequency, dense / (2 * np.pi), rtol=1e-8)
    assert modes.description[-1] == "track" and modes.frequency[-1] < 190
    assert np.allclose(np.einsum("ki,ij,kj->k", modes.shape, m, modes.shape), 1.0)
    assert np.array_equal(model.newmark[2], mass)  # the model's arrays are left alone


def test_modes_command_runs_on_the_ci_config(tmp_path):
    res = subprocess.run([sys.executable, "-m", "ttbpdem.cli", "modes", "config/planar.yaml",
                          "config/ci.yaml", "-n", "8", "-o", str(tmp_path / "modes.nc")], cwd=ROOT,
                         capture_output=True, text=True)
    assert res.returncode == 0, res.stderr
    lines = res.stdout.splitlines()
    assert len(lines) == 9 and lines[1].endswith("span 1 vertical bending 1")
    with xr.open_dataset(tmp_path / "modes.nc", engine="netcdf4") as ds:
        assert ds["shape"].shape == (8, build(CI).n_dofs)
        assert ds["frequency"].attrs["units"] == "Hz"
        assert str(ds["mode_description"].values[0]) == "span 1 vertical bending 1"


def test_modes_knows_neither_the_3d_bridge_nor_the_damping_fit():
    # bridge3d (its named modes) and damping (the Rayleigh fits) build on modes: importing
    # modes imports neither, so there is no cycle
    code = "import sys, ttbpdem.modes; print(' '.join(sys.modules))"
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True)
    assert not {"ttbpdem.bridge3d", "ttbpdem.damping"} & set(res.stdout.split())


def test_deterministic_stage_gives_static_reference_dynamic_coefficient_and_modes():
    ds = stages.deterministic(stages.stage_config("deterministic", CI))
    static = ds["static_deflection"].values
    peak = ds["bridge_midspan_deflection"].max("time").values
    np.testing.assert_allclose(ds["dynamic_coefficient"].values, peak / static)
    assert 1.0 < ds["dynamic_coefficient"].item() < 1.5 and static.item() > 0
    vehicles = CI["train"]["vehicle_types"]
    weight = [(vehicles[v]["Mc"] + 2 * vehicles[v]["Mt"] + 4 * vehicles[v]["mw"]) * 9.81
              for v in CI["train"]["composition"]]
    np.testing.assert_allclose(2 * ds["static_wheel_load"].sum("wheelset").values, weight)
    assert ds.sizes["mode"] == CI["deterministic"]["n_modes"]
    assert ds["frequency"].values[0] == pytest.approx(
        ds["frequencies_with_track"].values[0], rel=5e-3)
    assert ds["girder_mass_per_length"].item() == pytest.approx(
        ds["deck_mass_per_length"].item() - ds["track_mass_per_length"].item())
    for var in ds.data_vars.values():
        assert "units" in var.attrs and "long_name" in var.attrs


def test_vehicle_bounce_modes_are_the_two_mass_closed_form():
    # the planar vehicle on its suspensions with the wheelsets held: its in-phase bounce
    # modes are those of two masses, the car body Mc on the secondary springs (both
    # bogies, both sides: 4 k2z) and the two bogies 2 Mt on the primary springs (8 k1z):
    # omega^2 the eigenvalues of [[4 k2z / Mc, -4 k2z / Mc], [-4 k2z / 2Mt,
    # (4 k2z + 8 k1z) / 2Mt]]; to 1e-9
    from ttbpdem.modes import vehicle_modes
    from ttbpdem.vehicle import planar_vehicle

    v = planar_config()["train"]["vehicle_types"]["tractor"]
    modes = vehicle_modes(planar_vehicle(v))
    k2, k1 = 4 * v["k2z"], 8 * v["k1z"]
    a = np.array([[k2 / v["Mc"], -k2 / v["Mc"]],
                  [-k2 / (2 * v["Mt"]), (k2 + k1) / (2 * v["Mt"])]])
    expected = np.sqrt(np.sort(np.linalg.eigvals(a).real)) / (2 * np.pi)
    bounce = [f for f, text in zip(modes.frequency, modes.description, strict=True)
              if "bounce" in text.split(" + ")[0] and "pitch" not in text]
    assert modes.description[0].startswith("car_body_bounce")
    np.testing.assert_allclose(modes.frequency[0], expected[0], rtol=1e-9)
    assert np.min(np.abs(np.array(bounce) - expected[1])) < 1e-9 * expected[1]

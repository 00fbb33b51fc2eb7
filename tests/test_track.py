"""Track: beam elements, shape functions and the rail on discrete supports."""

import copy
from pathlib import Path

import numpy as np
import pytest
import yaml

from ttbpdem.track import beam_element_matrices, hermite_shape, support_positions, track_model

CONFIG = yaml.safe_load((Path(__file__).parents[1] / "config" / "config.yaml").read_text())


def test_shape_functions_interpolate_cubics_exactly():
    # Hermite interpolation reproduces any cubic from end values and slopes (1e-12)
    le = 0.625
    poly = np.poly1d([0.3, -1.1, 0.7, 0.2])
    xi = np.linspace(0, 1, 11)
    nodal = np.array([poly(0), poly.deriv()(0), poly(le), poly.deriv()(le)])
    np.testing.assert_allclose(hermite_shape(xi, le) @ nodal, poly(xi * le), atol=1e-12)
    with pytest.raises(ValueError, match="xi"):
        hermite_shape(1.5, le)


def test_beam_elements_central_load_and_mass():
    # simply supported beam of 8 elements, central load: PL^3/(48 EI) exactly (nodal)
    ei, m, length, n_el, p = 2.0e7, 120.0, 5.0, 8, 1000.0
    le = length / n_el
    ke, me = beam_element_matrices(ei, m, le)
    n = 2 * (n_el + 1)
    k, mm = np.zeros((n, n)), np.zeros((n, n))
    for e in range(n_el):
        k[2 * e:2 * e + 4, 2 * e:2 * e + 4] += ke
        mm[2 * e:2 * e + 4, 2 * e:2 * e + 4] += me
    keep = np.setdiff1d(np.arange(n), [0, n - 2])
    f = np.zeros(n)
    f[n_el] = p
    w = np.linalg.solve(k[np.ix_(keep, keep)], f[keep])
    mid = list(keep).index(n_el)
    assert w[mid] == pytest.approx(p * length**3 / (48 * ei), rel=1e-10)
    rigid = np.zeros(n)
    rigid[::2] = 1.0
    assert rigid @ mm @ rigid == pytest.approx(m * length, rel=1e-12)


def test_track_model_lumps_two_rails_and_validates():
    t = track_model(CONFIG["track"], n_rails=2)
    rail = CONFIG["track"]["rail"]
    assert t.rail_bending_stiffness == pytest.approx(2 * rail["E"] * rail["I"])
    assert t.fastener_stiffness == pytest.approx(2 * CONFIG["track"]["fastener"]["stiffness"])
    expected = 2 * rail["mass_per_length"] + 2 * 398.0 / 0.625
    assert t.mass_per_length == pytest.approx(expected)
    bad = copy.deepcopy(CONFIG["track"])
    bad["layers"][0]["stiffness"] = -1.0
    with pytest.raises(ValueError, match=r"layers\[0\].stiffness"):
        track_model(bad)


def test_support_grid_is_anchored_at_bridge_start():
    xs = support_positions(-3.1, 2.0, 0.625)
    assert xs[0] <= -3.1 and xs[-1] >= 2.0
    np.testing.assert_allclose(np.diff(xs), 0.625)
    assert np.min(np.abs(xs)) == 0.0


@pytest.mark.parametrize("extra", [None, "config/ballasted-track.yaml"])
def test_static_rail_deflection_matches_winkler_beam(extra):
    # Rail on discrete supports against the continuous Winkler beam (Hetenyi 1946):
    # w(x) = P beta / (2 k) exp(-beta x) (cos beta x + sin beta x), beta = (k / 4EI)^(1/4),
    # summed over the four axles of a vehicle standing on the subgrade; k is the series
    # stiffness of the support stack per unit length. Supports at 0.6-0.625 m
    # (beta s = 0.7-0.85) make the discrete track differ slightly: measured 0.2-0.7 %,
    # tolerance 1.5 %.
    from ttbpdem.config import load_config
    from ttbpdem.models.planar import build_model, rail_operator, static_track

    files = ["config/config.yaml", "config/planar.yaml"] + ([extra] if extra else [])
    cfg = load_config(*files, overrides={
        "train": {"composition": ["tractor"]}, "bridge": {"n_spans": 1},
        "simulation": {"start_before_bridge": 60.0},
        "responses": {"carbody3_displacement": None, "carbody4_acceleration": None}})
    model = build_model(cfg)
    x = model.wheelset_positions(0.0)
    dofs, shape = rail_operator(model, x)
    u = static_track(model, x, model.static_loads)
    w = np.einsum("ka,ka->k", shape, u[dofs])
    tr = cfg["track"]
    springs = [tr["fastener"]["stiffness"]] + [lay["stiffness"] for lay in tr["layers"]]
    k = 1.0 / sum(1.0 / s for s in springs) / tr["support_spacing"]  # per rail, N/m^2
    ei = tr["rail"]["E"] * tr["rail"]["I"]
    beta = (k / (4 * ei)) ** 0.25
    d = np.abs(x[:, None] - x[None, :]) * beta
    influence = beta / (2 * k) * np.exp(-d) * (np.cos(d) + np.sin(d))
    winkler = influence @ (model.static_loads / 2)  # per rail: half the axle load
    np.testing.assert_allclose(w, winkler, rtol=0.015)

"""SHF track irregularities: second-order statistics against the target spectrum."""

import numpy as np
import pytest
from scipy.integrate import quad
from scipy.signal import welch

from ttbpdem import irregularity, points
from ttbpdem.spectra import get_spectrum

from configs import planar_config

SPEC = get_spectrum("german_low_interference")


def _samples(theta, x, n_harm, band=(0.04, 3.14), component="vertical_profile",
             partition="uniform"):
    edges = irregularity.band_edges(band, n_harm, partition)
    freq, phase = irregularity.map_harmonics(theta, edges)
    amp = irregularity.shf_amplitudes(SPEC, component, freq, edges)
    return irregularity.synthesize(x, freq, phase, amp)


@pytest.mark.parametrize("partition", ["uniform", "logarithmic"])
def test_ensemble_variance_equals_band_integral(partition):
    # Var c(x) = int_band S dOmega for any N (Chen et al. 2013), here with 10,000 samples
    # of a prime-count good lattice (n = 10007), within 2 %.
    n_harm, n = 8, 10007
    theta = points.korobov_lattice(n, 2 * n_harm, points.admissible_generators(n, 2 * n_harm)[7])
    c = _samples(theta, np.array([0.0, 37.3]), n_harm, partition=partition)
    target, _ = quad(lambda o: SPEC.density(o, "vertical_profile"), 0.04, 3.14, limit=200)
    var = (c**2).mean(axis=0)
    np.testing.assert_allclose(var, target, rtol=0.02)
    assert np.all(np.abs(c.mean(axis=0)) < 3 * np.sqrt(target / n))  # zero mean


def test_ensemble_periodogram_matches_spectrum():
    n_harm, n_samples = 64, 600
    dx, length = 0.25, 1024.0
    x = np.arange(0, length, dx)
    theta = np.random.default_rng(11).random((n_samples, 2 * n_harm))
    c = _samples(theta, x, n_harm)
    f, p = welch(c, fs=1 / dx, window="hann", nperseg=2048, axis=-1)
    omega, est = 2 * np.pi * f, p.mean(axis=0) / (2 * np.pi)
    inside = (omega > 0.1) & (omega < 3.0)
    ratio = est[inside] / SPEC.density(omega[inside], "vertical_profile")
    assert np.all(np.abs(ratio - 1) < 0.15), (ratio.min(), ratio.max())


def test_modulation_reduces_std_on_bridge_by_rate():
    x = np.linspace(-200, 300, 2001)
    env = irregularity.envelope(x, rate=0.7, start=0.0, end=96.0, transition=10.0)
    assert env[x < -5].min() == 1.0 and env[(x > 5) & (x < 91)].max() == pytest.approx(0.7)
    assert np.all(np.abs(np.diff(env)) < 0.3 * (x[1] - x[0]) / 10 * np.pi / 2 + 1e-12)
    cfg = planar_config()
    sec = cfg["irregularity"]
    theta = np.random.default_rng(5).random((4000, irregularity.dimension(sec)))
    h = irregularity.harmonics_dataset(theta, sec)
    f = irregularity.fields(h, x, sec, (0.0, 96.0))
    std = f["vertical_profile"].std(axis=0)
    on, off = std[(x > 10) & (x < 86)].mean(), std[x < -10].mean()
    assert on / off == pytest.approx(0.7, rel=0.01)


def test_rail_irregularities_eq33():
    comps = {"vertical_profile": np.array([1.0, 2.0]), "cross_level": np.array([0.01, -0.02]),
             "alignment": np.array([3.0, 0.0]), "gauge": np.array([0.5, 0.2])}
    r = irregularity.rail_irregularities(comps, half_gauge=0.75)
    np.testing.assert_allclose(r["vertical_left"], [1.0075, 1.985])
    np.testing.assert_allclose(r["vertical_right"], [0.9925, 2.015])
    np.testing.assert_allclose(r["lateral_left"], [3.25, 0.1])
    np.testing.assert_allclose(r["lateral_right"], [2.75, -0.1])
    only_vertical = irregularity.rail_irregularities({"vertical_profile": np.ones(2)}, 0.75)
    assert set(only_vertical) == {"vertical_left", "vertical_right"}


def test_bad_inputs_name_the_argument():
    with pytest.raises(ValueError, match="band"):
        irregularity.band_edges((3.0, 1.0), 4)
    with pytest.raises(ValueError, match="partition"):
        irregularity.band_edges((0.1, 1.0), 4, "random")
    with pytest.raises(ValueError, match="rate"):
        irregularity.envelope(np.zeros(3), 1.5, 0, 1, 0.1)
    sec = dict(planar_config()["irregularity"], spectrum="fra_class_5",
               components=["vertical_profile", "gauge"])
    with pytest.raises(ValueError, match="gauge"):
        irregularity.harmonics_dataset(np.zeros((2, irregularity.dimension(sec))), sec)


@pytest.mark.parametrize("window, derivative", [(20.0, 0), (0.0, 2), (8.0, 1)])
def test_filtered_variance_against_an_ensemble_filtered_numerically(window, derivative):
    # The sinc / Omega^d gains of filtered_variance against a moving average by the
    # trapezoidal rule and derivatives by central differences of the raw ensemble
    # (10,007-point lattice, 8 harmonics): within 2 %.
    n_harm, n = 8, 10007
    theta = points.korobov_lattice(n, 2 * n_harm, points.admissible_generators(n, 2 * n_harm)[7])
    step = 0.01
    x = np.arange(-window / 2 - 0.05, window / 2 + 0.05 + step / 2, step) + 23.0
    c = _samples(theta, x, n_harm, partition="logarithmic")
    for _ in range(derivative):
        c = np.gradient(c, step, axis=1)
    inside = np.abs(x - 23.0) <= window / 2 + 1e-9
    value = (np.trapezoid(c[:, inside], x[inside], axis=1) / window if window > 0
             else c[:, np.argmin(np.abs(x - 23.0))])
    target = irregularity.filtered_variance(SPEC, "vertical_profile", (0.04, 3.14), window,
                                            derivative)
    assert (value**2).mean() == pytest.approx(target, rel=0.02)


def test_quadrature_error_finds_what_the_discrepancy_misses():
    # Default case with 199 points (16 dims, the run's 376 m of track): the CD-best Korobov
    # set integrates the curvature variance badly where its 2-D projections alias with
    # the phases Omega_i x (error 0.57, measured); random sets give 0.25-0.41; the
    # adapted lattice, scored on the profile, its 20 m average and its curvature, 0.16.
    from ttbpdem.stages import _lattice_score

    cfg = planar_config(overrides={"points": {"n_points": 199}})
    n, s = cfg["points"]["n_points"], irregularity.dimension(cfg["irregularity"])
    score = _lattice_score(cfg, n)
    h, _ = points.select_generator(n, s)
    korobov_cd = score(points.korobov_lattice(n, s, h))
    vec, adapted = points.select_lattice(n, s, "adapted", score=score, n_candidates=0,
                                         rng=np.random.default_rng(0))
    random = [score(np.random.default_rng(k).random((n, s))) for k in range(6)]
    assert adapted == pytest.approx(score(points.rank1_lattice(n, vec)), rel=1e-12)
    assert adapted < 0.2 < min(random)
    assert korobov_cd > 0.5


@pytest.mark.parametrize("spectrum, rails_scale", [("german_low_interference", True),
                                                   ("chinese_high_speed", False)])
def test_half_gauge_scales_the_rails_only_where_the_spectrum_gives_an_angle(spectrum,
                                                                            rails_scale):
    # Eq. (33): r_ZL - r_ZR = 2 c_h b0. The German spectra give the cross-level angle c_h,
    # so the rails' height difference scales with b0; the Chinese one gives the height
    # difference dh, stored as the angle dh / (2 b0), so the rails do not depend on b0.
    section = {**planar_config()["irregularity"], "spectrum": spectrum, "n_harmonics": 2,
               "components": ["vertical_profile", "cross_level"]}
    theta = np.random.default_rng(3).uniform(size=(31, irregularity.dimension(section)))
    x = np.linspace(-50.0, 150.0, 401)
    a, b = (irregularity.irregularity_dataset(theta, x, {**section, "half_gauge": b0},
                                              (0.0, 96.0)) for b0 in (0.7475, 0.8))
    ratio = 0.8 / 0.7475
    diff_a = a["vertical_left"].values - a["vertical_right"].values
    diff_b = b["vertical_left"].values - b["vertical_right"].values
    scale, angle = np.abs(diff_a).max(), 1e-12 * np.abs(a["cross_level"].values).max()
    if rails_scale:
        np.testing.assert_allclose(b["cross_level"].values, a["cross_level"].values, rtol=0,
                                   atol=angle)
        np.testing.assert_allclose(diff_b, ratio * diff_a, rtol=0, atol=1e-12 * scale)
    else:
        np.testing.assert_allclose(b["cross_level"].values, a["cross_level"].values / ratio,
                                   rtol=0, atol=angle)
        np.testing.assert_allclose(diff_b, diff_a, rtol=0, atol=1e-12 * scale)

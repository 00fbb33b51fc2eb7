"""NTM good lattice points and their assigned probabilities."""

import numpy as np
import pytest

from ttbpdem import points


def test_carmichael_limit_on_distinct_columns():
    # Every unit mod 400 has multiplicative order <= lambda(400) = 20; a prime n has n - 1.
    assert points.max_distinct_dimension(400) == 20
    assert points.max_distinct_dimension(401) == 400
    with pytest.raises(ValueError, match="at most 20"):
        points.admissible_generators(400, 21)
    assert points.admissible_generators(400, 20)


def test_lattice_columns_are_distinct_permutations():
    n, s = 101, 12
    h = points.admissible_generators(n, s)[0]
    lat = points.korobov_lattice(n, s, h)
    # Each column of a Korobov lattice is a permutation of the cell centres (2k - 1)/(2n).
    centres = (2 * np.arange(1, n + 1) - 1) / (2 * n)
    for j in range(s):
        np.testing.assert_allclose(np.sort(lat[:, j]), centres, rtol=0, atol=1e-15)
    assert len({tuple(np.round(c, 12)) for c in lat.T}) == s


def test_chosen_lattice_beats_random_sets():
    n, s = 199, 16
    h, disc = points.select_generator(n, s)
    lat = points.korobov_lattice(n, s, h)
    assert points.discrepancy(lat) == pytest.approx(disc, rel=1e-12)
    random_disc = [points.discrepancy(np.random.default_rng(k).random((n, s))) for k in range(5)]
    assert disc < min(random_disc)


def test_selection_is_a_real_minimum():
    n, s = 89, 6
    h, disc = points.select_generator(n, s)
    all_d = [points.discrepancy(points.korobov_lattice(n, s, g))
             for g in points.admissible_generators(n, s)]
    assert disc == pytest.approx(min(all_d), rel=1e-12)
    assert max(all_d) > 1.2 * disc  # the generator matters: a fixed guess would not do


def test_probabilities_positive_sum_to_one_and_reproducible():
    lat = points.korobov_lattice(101, 8, points.select_generator(101, 8)[0])
    p1 = points.voronoi_probabilities(lat, 100_000, np.random.default_rng(3))
    p2 = points.voronoi_probabilities(lat, 100_000, np.random.default_rng(3))
    assert np.all(p1 > 0)
    assert p1.sum() == pytest.approx(1.0, abs=1e-12)
    np.testing.assert_array_equal(p1, p2)


def test_one_dimensional_cells_equal_analytic_widths():
    x = np.array([0.05, 0.2, 0.27, 0.6, 0.9])
    mid = (x[1:] + x[:-1]) / 2
    widths = np.diff(np.concatenate([[0.0], mid, [1.0]]))  # exact Voronoi cells in [0, 1]
    m = 1_000_000
    p = points.voronoi_probabilities(x[:, None], m, np.random.default_rng(0), "cube")
    se = np.sqrt(widths * (1 - widths) / m)
    assert np.all(np.abs(p - widths) < 5 * se)
    # On the circle the first and last cells meet across 0 = 1: (0.05 + 1 - 0.9) / 2 each.
    wrap = (x[0] + 1 - x[-1]) / 2
    torus = widths.copy()
    torus[0], torus[-1] = mid[0] - (x[0] - wrap), (x[-1] + wrap) - mid[-1]
    p = points.voronoi_probabilities(x[:, None], m, np.random.default_rng(0), "torus")
    assert torus.sum() == pytest.approx(1.0)
    assert np.all(np.abs(p - torus) < 5 * np.sqrt(torus * (1 - torus) / m))


def test_lattice_cells_on_the_torus_are_equal():
    # A rank-1 lattice is a group on the torus: all Voronoi cells are translates, P = 1/n.
    n, s, m = 53, 6, 400_000
    lat = points.korobov_lattice(n, s, points.select_generator(n, s)[0])
    p = points.voronoi_probabilities(lat, m, np.random.default_rng(2), "torus")
    assert np.all(np.abs(p - 1 / n) < 5 * np.sqrt(1 / n / m))
    cube = points.voronoi_probabilities(lat, m, np.random.default_rng(2), "cube")
    assert cube.max() / cube.min() > 3  # in the open cube the boundary cells differ


def test_gf_discrepancy_of_exact_uniform_marginals():
    # Equal weights on the cell centres (2k-1)/(2n): the marginal CDF gap is 1/(2n).
    n = 50
    lat = points.korobov_lattice(n, 3, 3)
    assert points.gf_discrepancy(lat, np.full(n, 1 / n)) == pytest.approx(1 / (2 * n), rel=1e-12)


def test_random_points_stable_in_sample_count():
    a = points.random_points(10, 4, seed=7)
    b = points.random_points(20, 4, seed=7)
    np.testing.assert_array_equal(a, b[:10])
    sob = points.random_points(16, 4, seed=7, method="sobol")
    assert sob.shape == (16, 4) and np.all((sob > 0) & (sob < 1))
    with pytest.raises(ValueError, match="method"):
        points.random_points(4, 2, 0, method="halton")


def test_rank1_lattice_generalises_korobov_and_keeps_permutation_columns():
    n, s = 101, 5
    h = points.admissible_generators(n, s)[3]
    np.testing.assert_array_equal(points.rank1_lattice(n, points.korobov_vector(n, s, h)),
                                  points.korobov_lattice(n, s, h))
    vec = points.random_vectors(n, 7, 1, np.random.default_rng(0))[0]
    assert vec[0] == 1 and len(set(vec.tolist())) == 7
    centres = (2 * np.arange(1, n + 1) - 1) / (2 * n)
    for col in points.rank1_lattice(n, vec).T:
        np.testing.assert_allclose(np.sort(col), centres, rtol=0, atol=1e-15)
    with pytest.raises(ValueError, match="not coprime"):
        points.rank1_lattice(400, [1, 5])


@pytest.mark.slow  # 13 s: CBC and Korobov searches in 40 dimensions
def test_cbc_beats_korobov_where_the_carmichael_limit_bites():
    # n = 400 admits Korobov sets in 20 dims only with generators of order 20; the
    # best has CD 0.160 (measured), a CBC vector 0.125, a random set about 0.19.
    n, s = 400, 20
    _, korobov = points.select_generator(n, s)
    vec, cbc = points.cbc_vector(n, s)
    assert cbc == pytest.approx(points.discrepancy(points.rank1_lattice(n, vec)), rel=1e-12)
    assert cbc < 0.85 * korobov
    assert cbc < min(points.discrepancy(np.random.default_rng(k).random((n, s)))
                     for k in range(3))
    # and it goes beyond the limit where Korobov cannot
    assert points.cbc_vector(400, 24)[0].size == 24


def test_cbc_steps_are_exact_minima():
    # The greedy step: no other unit gives the first j + 1 coordinates a lower CD.
    n, s = 61, 4
    vec, disc = points.cbc_vector(n, s)
    last = [points.discrepancy(points.rank1_lattice(n, [*vec[:-1], h]))
            for h in range(1, n) if h not in vec[:-1]]
    assert disc == pytest.approx(min(last), rel=1e-12)


def test_adapted_lattice_minimises_the_score_over_korobov_and_random_candidates():
    n, s = 89, 6
    rng = np.random.default_rng(4)
    vec, merit = points.select_lattice(n, s, "adapted", score=points.discrepancy,
                                       n_candidates=20, rng=rng)
    assert merit == pytest.approx(points.discrepancy(points.rank1_lattice(n, vec)), rel=1e-12)
    # every Korobov vector is a candidate, so the CD-best one cannot win against it ...
    assert merit <= points.select_generator(n, s)[1] + 1e-15
    # ... and the random candidates are scored too
    randoms = points.random_vectors(n, s, 20, np.random.default_rng(4))
    assert merit <= min(points.discrepancy(points.rank1_lattice(n, v)) for v in randoms) + 1e-15
    with pytest.raises(ValueError, match="adapted"):
        points.select_lattice(n, s, "adapted")
    with pytest.raises(ValueError, match="points.lattice"):
        points.select_lattice(n, s, "sobol")


def test_point_stage_exact_torus_weights_and_reported_merits():
    from ttbpdem.config import load_config
    from ttbpdem.stages import point_set

    m = 20_000
    cfg = load_config(overrides={"points": {"n_points": 31, "n_candidates": 8,
                                            "voronoi_samples": m},
                                 "irregularity": {"n_harmonics": 2}})
    ds = point_set(cfg)
    n = 31
    np.testing.assert_array_equal(ds["probability"].values, np.full(n, 1 / n))
    # the Monte Carlo cell estimate agrees with 1/n within 5 standard errors
    assert ds.attrs["voronoi_estimate_max_rel_deviation"] < 5 * np.sqrt(n / m)
    np.testing.assert_array_equal(ds["theta"].values,
                                  points.rank1_lattice(n, ds["generating_vector"].values))
    assert ds.attrs["shf_quadrature_error"] == ds.attrs["selection_merit"]

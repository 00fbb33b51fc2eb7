"""Representative point sets: NTM good lattice points with assigned probabilities.

The PDEM point set of Yu & Mao (2017) section 3.1 is a good lattice point (GLP)
set, Eq. (35): a rank-1 lattice with generating vector ``h``,

    theta_{q,j} = frac((2 q h_j - 1) / (2 n)),   q = 1..n,  j = 1..s,

(the cell-centred variant; ``cell_centred=False`` gives ``frac(q h_j / n)``).
Two constructions of ``h`` are offered:

* Korobov form ``h_j = H^(j-1) mod n`` [1]_, with ``H`` the admissible generator of
  lowest discrepancy. For ``n = 400`` it admits at most 20 dimensions and only weak
  sets there (:func:`max_distinct_dimension`).
* Component-by-component (CBC) [5]_: ``h_1 = 1`` and each further ``h_j`` the unit
  mod ``n`` that minimises the discrepancy of the first ``j`` coordinates. It works
  for any ``n`` and ``s < phi(n)``.
* Problem-adapted: the candidate (every admissible Korobov vector and a seeded set
  of random generating vectors) that minimises a caller's score, e.g. the SHF
  quadrature error along the track
  (:func:`ttbpdem.irregularity.quadrature_error`). Discrepancies measure the
  uniformity of all projections alike and hardly predict that error: over the 48
  admissible Korobov vectors for ``n = 400, s = 20`` their correlation was -0.24.

Each point carries the probability of its Voronoi cell (Eqs. 40-41). Plain
pseudo-random (or scrambled Sobol') points with equal weights serve MCM.

References
----------
.. [1] Hua L.K., Wang Y. (1981) Applications of Number Theory to Numerical Analysis.
       Springer (good lattice points, Korobov form).
.. [2] Hickernell F.J. (1998) A generalized discrepancy and quadrature error bound.
       Math. Comp. 67, 299-322 (centred L2 discrepancy).
.. [3] Chen J., Yang J., Li J. (2016) A GF-discrepancy for point selection in
       stochastic seismic response analysis of structures with uncertain
       parameters. Structural Safety 59, 20-31.
.. [4] Li J., Chen J. (2009) Stochastic Dynamics of Structures. Wiley, ch. 6
       (assigned probabilities of representative points).
.. [5] Sloan I.H., Reztsov A.V. (2002) Component-by-component construction of good
       lattice rules. Math. Comp. 71, 263-273.
"""

from __future__ import annotations

from collections.abc import Callable
from math import gcd

import numpy as np
from numpy.typing import NDArray
from scipy.spatial import cKDTree
from scipy.stats import qmc
from tqdm.auto import tqdm

TOPOLOGIES: tuple[str, ...] = ("torus", "cube")
CONSTRUCTIONS: tuple[str, ...] = ("adapted", "korobov", "cbc")
CRITERIA: tuple[str, ...] = ("centered_l2", "wrap_around_l2", "mixture_l2", "l2_star")
_SCIPY_METHOD = {"centered_l2": "CD", "wrap_around_l2": "WD", "mixture_l2": "MD",
                 "l2_star": "L2-star"}


def _check_count(name: str, value: int, minimum: int) -> None:
    if not isinstance(value, (int, np.integer)) or value < minimum:
        raise ValueError(f"{name} must be an integer >= {minimum}, got {value!r}")


def units(n: int) -> list[int]:
    """The units mod ``n``: ``1 <= h < n`` coprime to ``n`` (the admissible ``h_j``)."""
    return [h for h in range(1, n) if gcd(h, n) == 1]


def multiplicative_orders(n: int) -> dict[int, int]:
    """Multiplicative order of every unit ``h`` modulo ``n`` (``1 < h < n``)."""
    _check_count("n", n, 3)
    orders = {}
    for h in units(n)[1:]:
        k, p = 1, h
        while p != 1:
            p = p * h % n
            k += 1
        orders[h] = k
    return orders


def max_distinct_dimension(n: int) -> int:
    """Largest dimension in which an ``n``-point Korobov set has distinct columns.

    It is the largest multiplicative order of a unit mod ``n`` (Carmichael's
    ``lambda(n)``): 20 for ``n = 400``, ``n - 1`` for a prime ``n``.
    """
    return max(multiplicative_orders(n).values(), default=1)


def admissible_generators(n: int, s: int) -> list[int]:
    """Generators ``H`` whose powers ``H^0..H^(s-1)`` are distinct mod ``n``.

    ``H`` and ``n - H`` give mirror-image sets (``theta -> 1 - theta`` on odd
    columns), equal in every reflection-invariant discrepancy, so only
    ``H <= n / 2`` is returned.

    Raises
    ------
    ValueError
        If no generator gives ``s`` distinct columns, with the largest possible
        dimension for ``n`` and the nearest primes that would do.
    """
    _check_count("n_points", n, 3)
    _check_count("dimension", s, 1)
    gens = [h for h, order in multiplicative_orders(n).items() if order >= s and h <= n // 2]
    if s == 1:
        gens = [1]
    if not gens:
        primes = [p for p in range(max(s + 1, 3), n + 2 * s + 200) if _is_prime(p)]
        near = [p for p in primes if p >= s + 1]
        below = [p for p in near if p <= n][-1:] or []
        above = [p for p in near if p > n][:1]
        raise ValueError(
            f"points.n_points = {n} admits no Korobov lattice with {s} distinct columns "
            f"(at most {max_distinct_dimension(n)} for this n, Carmichael lambda({n})); "
            f"use points.lattice 'adapted' or 'cbc' (any n), a prime point count such as "
            f"{below + above}, or fewer dimensions "
            f"(dimension = 2 * irregularity.n_harmonics * number of components)"
        )
    return gens


def _is_prime(p: int) -> bool:
    return p > 1 and all(p % d for d in range(2, int(p**0.5) + 1))


def rank1_lattice(n: int, vector: NDArray[np.int64] | list[int], cell_centred: bool = True
                  ) -> NDArray[np.float64]:
    """Good lattice point set of Eq. (35) with generating vector ``vector``.

    Parameters
    ----------
    n : int
        Number of points.
    vector : sequence of int, length s
        Generating vector ``h``, each entry coprime to ``n``.
    cell_centred : bool
        Use ``frac((2 q h_j - 1) / (2 n))`` (no point on the cube's boundary)
        instead of ``frac(q h_j / n)``.

    Returns
    -------
    ndarray, shape (n, s)
        Points in the unit hypercube; each column is a permutation of the ``n``
        cell centres (or of ``k / n``).
    """
    _check_count("n", n, 2)
    h = np.asarray(vector, dtype=np.int64).ravel()
    if h.size == 0:
        raise ValueError("the generating vector is empty")
    bad = [int(v) for v in h if gcd(int(v), n) != 1]
    if bad:
        raise ValueError(f"generating vector entries {bad} are not coprime to n = {n}")
    q = np.arange(1, n + 1, dtype=np.int64)[:, None]
    residue = (q * (h[None, :] % n)) % n  # exact integer arithmetic
    if cell_centred:
        return ((2 * residue - 1) % (2 * n)) / (2.0 * n)
    return residue / float(n)


def korobov_vector(n: int, s: int, generator: int) -> NDArray[np.int64]:
    """Korobov generating vector ``(1, H, H^2, ..., H^(s-1)) mod n``."""
    _check_count("s", s, 1)
    return np.array([pow(generator, j, n) for j in range(s)], dtype=np.int64)


def korobov_lattice(n: int, s: int, generator: int, cell_centred: bool = True
                    ) -> NDArray[np.float64]:
    """Korobov good lattice point set: :func:`rank1_lattice` of :func:`korobov_vector`."""
    if gcd(generator, n) != 1:
        raise ValueError(f"generator {generator} is not coprime to n = {n}")
    return rank1_lattice(n, korobov_vector(n, s, generator), cell_centred)


def _check_criterion(criterion: str) -> str:
    if criterion not in CRITERIA:
        raise ValueError(f"criterion must be one of {CRITERIA}, got {criterion!r}")
    return _SCIPY_METHOD[criterion]


def select_generator(n: int, s: int, criterion: str = "centered_l2",
                     cell_centred: bool = True) -> tuple[int, float]:
    """The admissible Korobov generator with the lowest discrepancy, and that discrepancy.

    The discrepancies are scipy's (:func:`scipy.stats.qmc.discrepancy`) [2]_; the
    scan is over every admissible ``H`` (:func:`admissible_generators`).
    """
    method = _check_criterion(criterion)
    best = (0, np.inf)
    for h in admissible_generators(n, s):
        d = qmc.discrepancy(korobov_lattice(n, s, h, cell_centred), method=method)
        if d < best[1]:
            best = (h, float(d))
    return best


def cbc_vector(n: int, s: int, criterion: str = "centered_l2", cell_centred: bool = True
               ) -> tuple[NDArray[np.int64], float]:
    """Generating vector by component-by-component construction [5]_, and its discrepancy.

    ``h_1 = 1`` (any unit multiple of ``h`` gives the same point set); for
    ``j = 2..s`` the unit mod ``n`` not yet used that gives the first ``j``
    coordinates the lowest discrepancy (scipy's, [2]_) is appended. Greedy, so
    not a global optimum, but each step is exact; the cost is about
    ``phi(n) s`` discrepancy evaluations of ``O(n^2 s)`` (seconds for
    ``n = 400, s = 20``).

    Raises
    ------
    ValueError
        If ``s`` exceeds the number of units mod ``n`` (columns would repeat).
    """
    _check_count("n_points", n, 3)
    _check_count("dimension", s, 1)
    method = _check_criterion(criterion)
    candidates = units(n)
    if s > len(candidates):
        raise ValueError(f"points.n_points = {n} has {len(candidates)} units, fewer than the "
                         f"{s} distinct columns needed")
    columns = rank1_lattice(n, candidates, cell_centred)  # one column per candidate
    index = {h: k for k, h in enumerate(candidates)}
    chosen = [1]
    disc = float(qmc.discrepancy(columns[:, :1], method=method))
    for _ in range(1, s):
        current = columns[:, [index[h] for h in chosen]]
        best = (0, np.inf)
        for h in candidates:
            if h in chosen:
                continue
            d = qmc.discrepancy(np.column_stack([current, columns[:, index[h]]]),
                                method=method)
            if d < best[1]:
                best = (h, float(d))
        chosen.append(best[0])
        disc = best[1]
    return np.array(chosen, dtype=np.int64), disc


def random_vectors(n: int, s: int, count: int, rng: np.random.Generator
                   ) -> NDArray[np.int64]:
    """``count`` random generating vectors: ``h_1 = 1``, then distinct units mod ``n``."""
    _check_count("count", count, 0)
    others = np.array(units(n)[1:], dtype=np.int64)
    if s - 1 > others.size:
        raise ValueError(f"points.n_points = {n} has {others.size + 1} units, fewer than the "
                         f"{s} distinct columns needed")
    rows = [np.concatenate([[1], rng.choice(others, s - 1, replace=False)]) for _ in range(count)]
    return np.array(rows, dtype=np.int64).reshape(count, s)


def select_lattice(n: int, s: int, construction: str = "korobov",
                   criterion: str = "centered_l2", cell_centred: bool = True,
                   score: Callable[[NDArray[np.float64]], float] | None = None,
                   n_candidates: int = 0, rng: np.random.Generator | None = None
                   ) -> tuple[NDArray[np.int64], float]:
    """Generating vector of the PDEM point set and its figure of merit.

    Parameters
    ----------
    n, s : int
        Number of points and dimension.
    construction : {"korobov", "cbc", "adapted"}
        ``"korobov"``: best admissible generator (:func:`select_generator`);
        ``"cbc"``: :func:`cbc_vector`; both return the discrepancy (``criterion``).
        ``"adapted"``: the candidate with the lowest ``score``, among every
        admissible Korobov vector and ``n_candidates`` random vectors
        (:func:`random_vectors` drawn from ``rng``); returns that score.
    criterion : str
        One of :data:`CRITERIA`.
    cell_centred : bool
        See :func:`rank1_lattice`.
    score : callable, optional
        ``score(points) -> float`` for an equal-weight point set; needed by
        ``"adapted"``.
    n_candidates : int
        Random candidates for ``"adapted"``.
    rng : numpy.random.Generator, optional
        Source of the random candidates.
    """
    if construction not in CONSTRUCTIONS:
        raise ValueError(f"points.lattice must be one of {CONSTRUCTIONS}, got {construction!r}")
    if construction == "korobov":
        h, d = select_generator(n, s, criterion, cell_centred)
        return korobov_vector(n, s, h), d
    if construction == "cbc":
        return cbc_vector(n, s, criterion, cell_centred)
    if score is None or rng is None:
        raise ValueError("the 'adapted' construction needs a score and a random generator")
    try:
        korobov = [korobov_vector(n, s, h) for h in admissible_generators(n, s)]
    except ValueError:  # no Korobov set has s distinct columns: random candidates only
        korobov = []
    candidates = [*korobov, *random_vectors(n, s, n_candidates, rng)]
    if not candidates:
        raise ValueError("the 'adapted' construction needs points.n_candidates > 0 here")
    scores = [score(rank1_lattice(n, v, cell_centred))
              for v in tqdm(candidates, desc="lattice candidates", mininterval=2.0)]
    best = int(np.argmin(scores))
    return np.asarray(candidates[best], dtype=np.int64), float(scores[best])


def discrepancy(points: NDArray[np.float64], criterion: str = "centered_l2") -> float:
    """Discrepancy of an equal-weight point set in the unit cube (scipy's)."""
    method = _check_criterion(criterion)
    return float(qmc.discrepancy(np.asarray(points, dtype=float), method=method))


def voronoi_probabilities(points: NDArray[np.float64], n_samples: int,
                          rng: np.random.Generator, topology: str = "torus",
                          batch: int = 50_000) -> NDArray[np.float64]:
    """Assigned probabilities: the uniform measure of each point's Voronoi cell [4]_.

    Estimated by assigning ``n_samples`` uniform auxiliary points of the unit cube
    to their nearest representative point (:class:`scipy.spatial.cKDTree`). The
    standard error of each probability is about ``sqrt(P / n_samples)``.

    On the unit torus (``topology="torus"``, distances wrap around) the cells of a
    rank-1 lattice are translates of one another, so every probability is ``1/n``
    up to the estimator's noise, and the weighted set keeps the lattice's quadrature
    accuracy; the cells still partition the cube, as PDEM requires (a cell may wrap
    across a face). In the open cube (``"cube"``) the cells of points near the faces
    differ by orders of magnitude in 10-20 dimensions and distort the quadrature: for
    the variance of an SHF irregularity with 199 points in 16 dimensions we measured a
    20-30 % error with cube cells against 2-4 % with torus cells.

    Parameters
    ----------
    points : ndarray, shape (n, s)
        Representative points in the unit cube (the space where the random
        variables are independent and uniform, so Euclidean cells are meaningful).
    n_samples : int
        Size of the auxiliary sample.
    rng : numpy.random.Generator
    topology : {"torus", "cube"}
        Metric space of the cells.
    batch : int
        Auxiliary points per nearest-neighbour query (bounds memory).

    Returns
    -------
    ndarray, shape (n,)
        Positive probabilities summing to 1.
    """
    pts = np.asarray(points, dtype=float)
    if pts.ndim != 2:
        raise ValueError("points must have shape (n_points, dimension)")
    _check_count("n_samples", n_samples, pts.shape[0])
    if topology not in TOPOLOGIES:
        raise ValueError(f"topology must be one of {TOPOLOGIES}, got {topology!r}")
    tree = cKDTree(pts, boxsize=1.0 if topology == "torus" else None)
    counts = np.zeros(pts.shape[0], dtype=np.int64)
    remaining = n_samples
    while remaining > 0:
        m = min(batch, remaining)
        _, nearest = tree.query(rng.random((m, pts.shape[1])), k=1, workers=1)
        counts += np.bincount(nearest, minlength=pts.shape[0])
        remaining -= m
    # A cell that caught no auxiliary point still has positive measure: give it half
    # a count (the estimator's resolution) rather than zero probability.
    counts = np.where(counts == 0, 0.5, counts)
    return counts / counts.sum()


def gf_discrepancy(points: NDArray[np.float64], probabilities: NDArray[np.float64]) -> float:
    """GF-discrepancy [3]_: the largest gap between weighted and uniform marginal CDFs.

    ``max_j sup_x |sum_q P_q 1{theta_qj <= x} - x|`` over the dimensions ``j``.
    """
    pts = np.asarray(points, dtype=float)
    p = np.asarray(probabilities, dtype=float)
    order = np.argsort(pts, axis=0)
    x = np.take_along_axis(pts, order, axis=0)
    cdf_after = np.cumsum(p[order], axis=0)
    cdf_before = cdf_after - p[order]
    return float(max(np.abs(cdf_after - x).max(), np.abs(cdf_before - x).max()))


def random_points(n: int, s: int, seed: int, method: str = "random") -> NDArray[np.float64]:
    """Equal-weight points for Monte Carlo.

    ``method="random"`` draws row ``k`` from ``default_rng([seed, 1, k])``, so a
    sample does not change when the sample count does; ``"sobol"`` is scipy's
    scrambled Sobol' sequence seeded with ``seed``.
    """
    _check_count("n_samples", n, 1)
    _check_count("dimension", s, 1)
    if method == "random":
        return np.stack([np.random.default_rng([seed, 1, k]).random(s) for k in range(n)])
    if method == "sobol":
        return qmc.Sobol(d=s, scramble=True, seed=seed).random(n)
    raise ValueError(f"method must be 'random' or 'sobol', got {method!r}")

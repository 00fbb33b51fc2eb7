"""How many samples PDEM and MCM need for the same accuracy (beyond Yu & Mao 2017).

The paper's efficiency claim is that 400 PDEM points do what 9999 MCM samples do
(Sec. 4.2.2: 31 h against 680 h). Here both are measured on one measure against a large
MCM reference: the largest deviation over the run of the mean (std) from the reference's,
relative to the reference's peak ``max_t |mean|`` (``max_t std``), as
:func:`ttbpdem.compare.compare` measures PDEM against MCM. MCM's own error at ``m``
samples is that of random subsets of ``m`` of the reference's samples (drawn without
replacement, so it is the error against the reference, which shares them), with its
bootstrap band; it falls as ``c sqrt(1/m - 1/N)`` for ``N`` reference samples
(:func:`mcm_law`). PDEM's points are independent of the reference, so its measured error
holds the reference's own, about ``c / sqrt(N)``, as an independent MCM estimate of ``m``
samples would, ``c sqrt(1/m + 1/N)``: the MCM sample count with PDEM's error is where that
meets it (:func:`equivalent_samples`), and a PDEM error at or below ``c / sqrt(N)`` is
beyond what the reference resolves (infinitely many samples: at least ``N``).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .compare import relative_deviation

__all__ = ["relative_deviation", "subset_errors", "mcm_law", "equivalent_samples"]


def subset_errors(samples: ArrayLike, counts: Sequence[int], n_boot: int = 200,
                  seed: int = 0) -> NDArray[np.float64]:
    """The relative deviation (:func:`relative_deviation`) of the mean and std of random
    subsets of ``m`` of ``samples`` from those of all of them, for each ``m`` in
    ``counts``.

    Parameters
    ----------
    samples : array_like, shape (N, n_time)
        The reference's histories.
    counts : sequence of int
        Subset sizes, each in [2, N).
    n_boot : int
        Subsets drawn for each size (without replacement within a subset).
    seed : int

    Returns
    -------
    ndarray, shape (len(counts), n_boot, 2)
        The mean's and the std's relative deviations.
    """
    x = np.asarray(samples, dtype=float)
    n = x.shape[0]
    if any(not 2 <= m < n for m in counts):
        raise ValueError(f"counts must lie in [2, {n}), got {list(counts)}")
    mean, std = x.mean(axis=0), x.std(axis=0)
    rng = np.random.default_rng(seed)
    out = np.empty((len(counts), n_boot, 2))
    for i, m in enumerate(counts):
        for b in range(n_boot):
            subset = x[rng.choice(n, size=m, replace=False)]
            out[i, b] = relative_deviation(subset.mean(axis=0), subset.std(axis=0), mean, std)
    return out


def mcm_law(counts: Sequence[int], errors: ArrayLike, n_reference: int) -> float:
    """The ``c`` of ``error = c sqrt(1/m - 1/N)`` fitted to the median subset errors
    (least squares in ``log``: the geometric mean of ``error / sqrt(1/m - 1/N)``).

    Parameters
    ----------
    counts : sequence of int
        Subset sizes ``m``.
    errors : array_like, shape (len(counts),)
        The median error at each size.
    n_reference : int
        ``N``.
    """
    m = np.asarray(counts, dtype=float)
    scale = np.sqrt(1.0 / m - 1.0 / n_reference)
    return float(np.exp(np.mean(np.log(np.asarray(errors, dtype=float) / scale))))


def equivalent_samples(error: float | ArrayLike, c: float | ArrayLike, n_reference: int
                       ) -> NDArray[np.float64]:
    """The sample count ``m`` of an MCM estimate independent of the reference whose
    expected error against it, ``c sqrt(1/m + 1/N)`` (the law of :func:`mcm_law`), is
    ``error``: ``1 / ((error / c)^2 - 1/N)``; ``inf`` where ``error <= c / sqrt(N)``, the
    reference's own error (PDEM better than the reference can tell)."""
    excess = (np.asarray(error, dtype=float) / np.asarray(c, dtype=float)) ** 2 - 1.0 / n_reference
    with np.errstate(divide="ignore"):
        return np.where(excess > 0, 1.0 / np.where(excess > 0, excess, 1.0), np.inf)

"""The lane kernels against the single ones, column by column (ttbpdem.linalg)."""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from ttbpdem import linalg


def banded_spd(n: int, width: int, rng: np.random.Generator) -> sp.csr_matrix:
    """A random symmetric positive definite matrix of half-bandwidth ``width``."""
    a = sp.random(n, n, density=1.0, random_state=rng, format="csr")
    a = sp.triu(sp.tril(a, width), -width)
    a = a + a.T
    return (a + sp.identity(n) * (2.0 * width + 2.0)).tocsr()


def test_the_lane_kernels_solve_each_column_as_the_single_kernels_do():
    """Four right-hand sides at once: each column's forward and back substitution and
    Newmark right-hand side are the single kernels' to the bit (the same operations in
    the same order), and a column's result does not depend on the others (a zero column
    stays zero); the substitutions solve the leading system."""
    rng = np.random.default_rng(1)
    n, start, end = 70, 9, 61
    matrix = banded_spd(n, 5, rng)
    first, lo_ptr, lo_val, up_ptr, up_val, inv_diag = linalg.envelope_factor(matrix)
    newmark = linalg.union_csr(banded_spd(n, 3, rng), banded_spd(n, 2, rng))
    assert linalg.LANES == 4
    b = rng.normal(size=(n, linalg.LANES))
    b[:start] = 0.0
    b[end:] = 0.0
    b[:, 2] = 0.0                                   # a lane without a sample
    vm, vc = rng.normal(size=(2, n, linalg.LANES))

    lanes = b.copy()
    linalg.forward_solve_lanes(first, lo_ptr, lo_val, inv_diag, lanes, start, end)
    linalg.backward_solve_lanes(up_ptr, up_val, inv_diag, lanes, start, end)
    rhs = np.zeros((n, linalg.LANES))
    linalg.newmark_rhs_lanes(*newmark, vm, vc, rhs, start, end)
    for c in range(linalg.LANES):
        single = b[:, c].copy()
        linalg.forward_solve(first, lo_ptr, lo_val, inv_diag, single, start, end)
        linalg.backward_solve(up_ptr, up_val, inv_diag, single, start, end)
        np.testing.assert_array_equal(lanes[:, c], single)
        one = np.zeros(n)
        linalg.newmark_rhs(*newmark, vm[:, c].copy(), vc[:, c].copy(), one, start, end)
        np.testing.assert_array_equal(rhs[:, c], one)
    assert np.all(lanes[:, 2] == 0.0) and np.abs(lanes[start:end, 0]).min() > 0.0
    # the rows from start of the leading end x end system's solution (loads from start on)
    direct = np.linalg.solve(matrix.toarray()[:end, :end], b[:end, 0])
    np.testing.assert_allclose(lanes[start:end, 0], direct[start:], rtol=1e-10, atol=1e-14)

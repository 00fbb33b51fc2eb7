"""The fast solver's fused kernel against the two kernels it fuses (ttbpdem.linalg)."""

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


def test_newmark_forward_solve_is_the_right_hand_side_then_the_forward_substitution():
    rng = np.random.default_rng(0)
    n, start, end = 60, 12, 50
    first, lo_ptr, lo_val, _, _, inv_diag = linalg.envelope_factor(banded_spd(n, 4, rng))
    indptr, indices, m_val, c_val = linalg.union_csr(banded_spd(n, 3, rng),
                                                     banded_spd(n, 2, rng))
    vm, vc, loads = rng.normal(size=(3, n))
    loads[:start] = 0.0
    loads[end:] = 0.0
    expected = loads.copy()
    rhs = np.zeros(n)
    linalg.newmark_rhs(indptr, indices, m_val, c_val, vm, vc, rhs, start, end)
    expected[start:end] += rhs[start:end]
    linalg.forward_solve(first, lo_ptr, lo_val, inv_diag, expected, start, end)
    fused = loads.copy()
    linalg.newmark_forward_solve(indptr, indices, m_val, c_val, vm, vc, first, lo_ptr, lo_val,
                                 inv_diag, fused, start, end)
    np.testing.assert_allclose(fused, expected, rtol=1e-12, atol=1e-12 * np.abs(expected).max())
    assert np.all(fused[:start] == 0.0) and np.array_equal(fused[end:], loads[end:])

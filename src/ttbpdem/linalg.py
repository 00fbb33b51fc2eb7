"""Linear algebra shared by the models: envelope Cholesky, Newmark products, assembly.

The track-bridge matrices of every model are constant over a run. Their DOFs are
numbered by track position, so the Newmark effective stiffness
``K + 4/dt^2 M + 2/dt C`` has a narrow envelope: it is factorised once
(:func:`envelope_factor`) and solved in every step by the numba kernels below, which
also solve from a given row on (the rows ahead of the loads are zero). Matrices are
assembled from element blocks by :class:`Assembler`.

References
----------
George A., Liu J.W.H. (1981), Computer Solution of Large Sparse Positive Definite
Systems, Prentice-Hall, ch. 4 (envelope Cholesky).
Newmark N.M. (1959), J. Eng. Mech. Div. ASCE 85(EM3), 67-94 (average acceleration,
beta = 1/4, gamma = 1/2).
"""

from __future__ import annotations

import numba
import numpy as np
import scipy.sparse as sp

from .jit import kernel

__all__ = ["Assembler", "LANES", "backward_solve", "backward_solve_lanes",
           "csr", "element_compliance", "envelope_factor",
           "envelope_solve", "forward_solve", "forward_solve_lanes", "hold_at_rest", "kernel",
           "newmark_advance", "newmark_operands", "newmark_rhs", "newmark_rhs_lanes",
           "union_csr"]

#: Samples solved together by the ``*_lanes`` kernels (written out for four): their
#: vectors are the columns of an ``(n, LANES)`` C-ordered array, so each entry of the
#: factor, loaded once, is applied to every lane, and the lanes' independent chains of
#: unknowns fill the time the single substitution waits on its own.
LANES = 4


@numba.njit(cache=True)
def envelope_cholesky(ptr: np.ndarray, first: np.ndarray, values: np.ndarray) -> bool:
    """In-place Cholesky of a symmetric matrix stored as its lower envelope by rows."""
    n = first.size
    for i in range(n):
        fi, pi = first[i], ptr[i]
        for j in range(fi, i):
            fj, pj = first[j], ptr[j]
            s = values[pi + j - fi]
            for k in range(max(fi, fj), j):
                s -= values[pi + k - fi] * values[pj + k - fj]
            values[pi + j - fi] = s / values[pj + j - fj]
        s = values[pi + i - fi]
        for k in range(fi, i):
            s -= values[pi + k - fi] ** 2
        if not s > 0.0:
            return False
        values[pi + i - fi] = np.sqrt(s)
    return True


# The kernels below run in the time loop (:data:`ttbpdem.jit.kernel`). Their inner loops
# run over slices of a row with the index of a ``range``, which numba knows to be
# non-negative: an index computed from pointers gets a negative-index check per access,
# which halves the substitutions' speed (same operations in the same order, so the same
# bits).


@kernel
def forward_solve(first: np.ndarray, lo_ptr: np.ndarray, lo_val: np.ndarray,
                   inv_diag: np.ndarray, b: np.ndarray, start: int, end: int) -> None:
    """Solve ``L y = b`` in place for rows ``start`` to ``end - 1``; ``b[:start]`` must be
    zero (so is ``y[:start]``, and skipping those rows changes no bit of the result).

    With ``end < n`` this is the forward substitution of the leading ``end x end`` block,
    whose Cholesky factor is the leading block of ``L``: the system with the DOFs from
    ``end`` on held at zero.
    """
    for i in range(start, end):
        row, known = lo_val[lo_ptr[i]:lo_ptr[i + 1]], b[first[i]:i]
        s = b[i]
        for k in range(row.size):
            s -= row[k] * known[k]
        b[i] = s * inv_diag[i]


@kernel
def backward_solve(up_ptr: np.ndarray, up_val: np.ndarray, inv_diag: np.ndarray,
                    b: np.ndarray, stop: int, end: int) -> None:
    """Solve ``L^T x = y`` in place for rows ``end - 1`` down to ``stop``, ``x[end:]``
    being solved already.

    Row ``i`` of ``L^T`` is stored contiguously (columns ``i + 1`` on), so each unknown
    is one dot product; the terms are subtracted in decreasing column order, the order
    in which a column-oriented back-substitution would apply them, and the newest
    unknown ``x[i + 1]`` enters last, off the critical path of the earlier terms.
    """
    for i in range(end - 1, stop - 1, -1):
        row = up_val[up_ptr[i]:up_ptr[i + 1]]
        known = b[i + 1:i + 1 + row.size]
        s = b[i]
        for k in range(row.size - 1, -1, -1):
            s -= row[k] * known[k]
        b[i] = s * inv_diag[i]


@kernel
def envelope_solve(first: np.ndarray, lo_ptr: np.ndarray, lo_val: np.ndarray,
                    up_ptr: np.ndarray, up_val: np.ndarray, inv_diag: np.ndarray,
                    b: np.ndarray) -> None:
    """Solve ``L L^T x = b`` in place for a factor from :func:`envelope_factor`."""
    forward_solve(first, lo_ptr, lo_val, inv_diag, b, 0, b.size)
    backward_solve(up_ptr, up_val, inv_diag, b, 0, b.size)


@kernel
def hold_at_rest(vectors: tuple, start: int, end: int) -> None:
    """Rows ``start`` to ``end - 1`` of each array of ``vectors`` zeroed: DOFs that leave
    the solved rows are held at rest (:func:`ttbpdem.models.rest_behind`)."""
    for v in vectors:
        v[start:end] = 0.0


@kernel
def newmark_advance(new: np.ndarray, x: np.ndarray, xd: np.ndarray, xa: np.ndarray,
                    dt: float) -> float:
    """Average-acceleration Newmark update to the step's solution ``new``, in place.

    ``a = 4/dt^2 (new - x) - 4/dt x' - x''``, ``x' += dt/2 (x'' + a)``, ``x'' = a``,
    ``x = new`` (1-D arrays, or views of them). Returns the sum of the new ``x`` (a
    cheap finiteness check of the state).
    """
    a0, a2 = 4.0 / dt**2, 4.0 / dt
    total = 0.0
    for i in range(x.size):
        acc = a0 * (new[i] - x[i]) - a2 * xd[i] - xa[i]
        xd[i] += 0.5 * dt * (xa[i] + acc)
        xa[i] = acc
        x[i] = new[i]
        total += x[i]
    return total


@kernel
def newmark_operands(x: np.ndarray, xd: np.ndarray, xa: np.ndarray, dt: float,
                     tmp1: np.ndarray, tmp2: np.ndarray) -> None:
    """The vectors of the next right-hand side ``M tmp1 + C tmp2`` (:func:`newmark_rhs`):
    ``tmp1 = 4/dt^2 x + 4/dt x' + x''``, ``tmp2 = 2/dt x + x'``."""
    a0, a1, a2 = 4.0 / dt**2, 2.0 / dt, 4.0 / dt
    for i in range(x.size):
        tmp1[i] = a0 * x[i] + a2 * xd[i] + xa[i]
        tmp2[i] = a1 * x[i] + xd[i]


@kernel
def newmark_rhs(indptr: np.ndarray, indices: np.ndarray, m_val: np.ndarray,
                 c_val: np.ndarray, vm: np.ndarray, vc: np.ndarray, out: np.ndarray,
                 start: int, end: int) -> None:
    """``out[start:end] = (M vm + C vc)[start:end]`` in one pass over the union sparsity
    pattern of M and C (the rest of ``out`` untouched).

    ``m_val`` and ``c_val`` hold zeros where only the other matrix has an entry; the two
    sums are kept apart, so the result is bitwise that of two separate products.
    """
    for i in range(start, end):
        lo, hi = indptr[i], indptr[i + 1]
        cols, m_row, c_row = indices[lo:hi], m_val[lo:hi], c_val[lo:hi]
        sm = 0.0
        sc = 0.0
        for p in range(cols.size):
            sm += m_row[p] * vm[cols[p]]
            sc += c_row[p] * vc[cols[p]]
        out[i] = sm + sc


# Lane kernels: the same rows as the kernels above, for the four columns of ``b``
# (n, LANES) at once, written out lane by lane (a loop over the lanes kept its sums in
# memory: the right-hand side took twice as long). Each lane's operations are those of
# the single kernel in the same order (forward, back and right-hand side: the same bits,
# lane by lane), so a sample's result does not depend on the samples beside it. They
# index the flat array: a view of a row made per entry is a reference numba counts (an
# atomic increment and decrement), which costs more than the arithmetic.


@kernel
def forward_solve_lanes(first: np.ndarray, lo_ptr: np.ndarray, lo_val: np.ndarray,
                        inv_diag: np.ndarray, b: np.ndarray, start: int, end: int) -> None:
    """:func:`forward_solve` of each column of ``b`` (n, :data:`LANES`, C order) in
    place."""
    x = b.reshape(-1)
    for i in range(start, end):
        row, known = lo_val[lo_ptr[i]:lo_ptr[i + 1]], x[4 * first[i]:4 * i]
        s0, s1, s2, s3 = x[4 * i], x[4 * i + 1], x[4 * i + 2], x[4 * i + 3]
        for k in range(row.size):
            v = row[k]
            s0 -= v * known[4 * k]
            s1 -= v * known[4 * k + 1]
            s2 -= v * known[4 * k + 2]
            s3 -= v * known[4 * k + 3]
        d = inv_diag[i]
        x[4 * i], x[4 * i + 1], x[4 * i + 2], x[4 * i + 3] = s0 * d, s1 * d, s2 * d, s3 * d


@kernel
def backward_solve_lanes(up_ptr: np.ndarray, up_val: np.ndarray, inv_diag: np.ndarray,
                         b: np.ndarray, stop: int, end: int) -> None:
    """:func:`backward_solve` of each column of ``b`` (n, :data:`LANES`, C order) in
    place."""
    x = b.reshape(-1)
    for i in range(end - 1, stop - 1, -1):
        row = up_val[up_ptr[i]:up_ptr[i + 1]]
        known = x[4 * (i + 1):4 * (i + 1 + row.size)]
        s0, s1, s2, s3 = x[4 * i], x[4 * i + 1], x[4 * i + 2], x[4 * i + 3]
        for k in range(row.size - 1, -1, -1):
            v = row[k]
            s0 -= v * known[4 * k]
            s1 -= v * known[4 * k + 1]
            s2 -= v * known[4 * k + 2]
            s3 -= v * known[4 * k + 3]
        d = inv_diag[i]
        x[4 * i], x[4 * i + 1], x[4 * i + 2], x[4 * i + 3] = s0 * d, s1 * d, s2 * d, s3 * d


@kernel
def newmark_rhs_lanes(indptr: np.ndarray, indices: np.ndarray, m_val: np.ndarray,
                      c_val: np.ndarray, vm: np.ndarray, vc: np.ndarray, out: np.ndarray,
                      start: int, end: int) -> None:
    """:func:`newmark_rhs` of each column of ``vm``, ``vc`` into ``out`` (n,
    :data:`LANES` each, C order)."""
    xm, xc, y = vm.reshape(-1), vc.reshape(-1), out.reshape(-1)
    for i in range(start, end):
        lo, hi = indptr[i], indptr[i + 1]
        cols, m_row, c_row = indices[lo:hi], m_val[lo:hi], c_val[lo:hi]
        m0 = m1 = m2 = m3 = 0.0
        c0 = c1 = c2 = c3 = 0.0
        for p in range(cols.size):
            m, cv, j = m_row[p], c_row[p], 4 * cols[p]
            m0 += m * xm[j]
            m1 += m * xm[j + 1]
            m2 += m * xm[j + 2]
            m3 += m * xm[j + 3]
            c0 += cv * xc[j]
            c1 += cv * xc[j + 1]
            c2 += cv * xc[j + 2]
            c3 += cv * xc[j + 3]
        y[4 * i], y[4 * i + 1], y[4 * i + 2], y[4 * i + 3] = m0 + c0, m1 + c1, m2 + c2, m3 + c3


@numba.njit(cache=True)
def element_compliance(factor: tuple, element_dofs: np.ndarray, n: int,
                        reach: int) -> np.ndarray:
    """Blocks of the inverse matrix between rail elements ``e`` and ``e + d``.

    ``element_dofs`` (n_elements, 2 m) lists each element's DOFs, the ``m`` of its first
    node then the ``m`` of its second (a beam's chain of nodes). Returns ``blocks`` of
    shape (n_elements, reach + 1, 2 m, 2 m) with
    ``blocks[e, d, a, b] = inv(A)[dofs(e)[a], dofs(e + d)[b]]`` (zero beyond the beam).
    """
    n_el, m = element_dofs.shape
    half = m // 2
    blocks = np.zeros((n_el, reach + 1, m, m))
    col = np.zeros(n)
    for node in range(n_el + 1):
        for t in range(half):
            dof = element_dofs[node, t] if node < n_el else element_dofs[node - 1, half + t]
            col[:] = 0.0
            col[dof] = 1.0
            envelope_solve(*factor, col)
            for d in range(reach + 1):
                if node < n_el and node - d >= 0:
                    for a in range(m):
                        blocks[node - d, d, a, t] = col[element_dofs[node - d, a]]
                if node > 0 and node - 1 - d >= 0:
                    for a in range(m):
                        blocks[node - 1 - d, d, a, half + t] = col[element_dofs[node - 1 - d, a]]
    return blocks


def envelope_factor(matrix: sp.csr_matrix) -> tuple[np.ndarray, ...]:
    """Envelope (variable-band) Cholesky factor ``L`` of a symmetric positive definite
    matrix, in the layout of the solve kernels.

    Returns
    -------
    first, lo_ptr, lo_val
        Row ``i`` of ``L`` left of the diagonal: columns ``first[i] .. i - 1`` at
        ``lo_val[lo_ptr[i]:lo_ptr[i + 1]]``.
    up_ptr, up_val
        Row ``i`` of ``L^T`` right of the diagonal: columns ``i + 1 .. i + len`` at
        ``up_val[up_ptr[i]:up_ptr[i + 1]]``, zero where the column is outside the
        envelope of that row of ``L``.
    inv_diag
        Reciprocal of the diagonal of ``L`` (a product is much faster than a division on
        the dependency chain of the substitutions).
    """
    lower = sp.tril(matrix, format="csr")
    lower.sort_indices()
    n = lower.shape[0]
    first = lower.indices[lower.indptr[:-1]].astype(np.int64)
    ptr = np.zeros(n + 1, dtype=np.int64)
    ptr[1:] = np.cumsum(np.arange(n) - first + 1)
    values = np.zeros(ptr[-1])
    rows = np.repeat(np.arange(n), np.diff(lower.indptr))
    values[ptr[rows] + lower.indices - first[rows]] = lower.data
    if not envelope_cholesky(ptr, first, values):
        raise ValueError("track-bridge matrix is not positive definite: check the supports")
    diag = values[ptr[1:] - 1].copy()
    width = np.arange(n) - first
    rows = np.repeat(np.arange(n), width)                 # (row, column) of each off-diagonal
    cols = np.arange(rows.size) - np.repeat(np.cumsum(width) - width, width) + first[rows]
    off_diagonal = np.ones(values.size, dtype=bool)
    off_diagonal[ptr[1:] - 1] = False
    lo_val = values[off_diagonal]
    lo_ptr = np.concatenate([[0], np.cumsum(width)])
    lowest = np.full(n, -1)                               # last row reaching each column
    np.maximum.at(lowest, first, np.arange(n))
    up_len = np.maximum(np.maximum.accumulate(lowest) - np.arange(n), 0)
    up_ptr = np.concatenate([[0], np.cumsum(up_len)])
    up_val = np.zeros(up_ptr[-1])
    up_val[up_ptr[cols] + rows - cols - 1] = lo_val
    return first, lo_ptr, lo_val, up_ptr, up_val, 1.0 / diag


def union_csr(a: sp.csr_matrix, b: sp.csr_matrix) -> tuple[np.ndarray, ...]:
    """``(indptr, indices, a values, b values)`` of ``a`` and ``b`` on the union of their
    sparsity patterns (sorted), each zero where only the other has an entry."""
    pattern = csr(abs(a) + abs(b))
    rows = np.repeat(np.arange(a.shape[0]), np.diff(pattern[0]))
    values = [np.asarray(m.tocsr()[rows, pattern[1]], dtype=float).ravel() for m in (a, b)]
    return pattern[0], pattern[1], values[0], values[1]


def csr(matrix: sp.csr_matrix) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    m = matrix.tocsr()
    m.sort_indices()
    return m.indptr.astype(np.int64), m.indices.astype(np.int64), m.data.astype(float)


# --------------------------------------------------------------------------------------
# Assembly
# --------------------------------------------------------------------------------------

class Assembler:
    """COO accumulation of symmetric matrices."""

    def __init__(self) -> None:
        self.rows: list[np.ndarray] = []
        self.cols: list[np.ndarray] = []
        self.vals: list[np.ndarray] = []

    def add(self, dofs: np.ndarray, block: np.ndarray) -> None:
        r, c = np.meshgrid(dofs, dofs, indexing="ij")
        self.rows.append(r.ravel())
        self.cols.append(c.ravel())
        self.vals.append(np.asarray(block, dtype=float).ravel())

    def matrix(self, n: int) -> sp.csr_matrix:
        return sp.coo_matrix((np.concatenate(self.vals),
                              (np.concatenate(self.rows), np.concatenate(self.cols))),
                             shape=(n, n)).tocsr()

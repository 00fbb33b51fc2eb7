"""Wheel/rail contact of the planar model: the two Hertz springs of a wheelset, or a
wheelset that follows the rail, and the chatter check of the time step.

Each wheel of a wheelset has its own Hertz spring ``F = H(dz) = (dz / G)^1.5`` (Yu & Mao
2017, Eq. 2; :func:`ttbpdem.contact.hertz.normal_force`) on the common wheelset DOF and
the common rail beam; both ride on the mean of the two rails' irregularities (Eq. 33's
``c_z``, the planar model having no roll DOF). Within a time step the wheelset forces
``S`` are found with the exact effective point compliance of each wheelset and of the
rail at its contact point, a tridiagonal matrix ``c`` (diagonal ``diag``, ``off[k]``
between wheelsets ``k`` and ``k + 1``; the neglected couplings of wheelsets further
apart are small): :func:`contact_newton` for Hertz contact, :func:`rigid_increment`
when the wheels follow the rail (Yang & Yau 1997). They take the arrays of
:class:`~ttbpdem.models.planar.structures.Wheels`.
"""

from __future__ import annotations

import warnings

import numba
import numpy as np

from ttbpdem.contact.hertz import (
    hertz_compression,
    hertz_linear_stiffness,
    normal_force,
    normal_stiffness,
)
from ttbpdem.linalg import kernel

#: Largest ``omega dt`` of the linearised Hertz contact (:func:`contact_step`) that runs
#: without a warning. The average-acceleration rule maps ``omega`` to ``2 atan(omega dt /
#: 2) / dt`` without damping it, so at ``omega dt = 2`` the contact oscillation has 4 steps
#: per period (its period 27 % long) and beyond it the contact force swings undamped
#: near the step frequency. Measured on a tractor and a trailer over one span on a rough
#: profile (40 waves of 1-30 m), dt = 1e-3 s against 1e-4 s, contact stiffness scaled:
#: 4 times stiffer (omega dt 2.04) the smallest wheel force is 3.3 kN against 16.8 kN, 8
#: times (2.89) it gives 766 output steps of spurious lift-off against none, 1000 times
#: (32) 0-263 kN and 3196; at the default (1.02) the peaks are within 3 kN.
CONTACT_STEP_MAX = 2.0


class ContactChatterWarning(UserWarning):
    """The time step cannot follow the wheel/rail contact oscillation."""


def contact_step(hertz_g: np.ndarray, loads: np.ndarray, unsprung_mass: np.ndarray,
                 dt: float) -> np.ndarray:
    """``omega dt`` of each wheelset's contact oscillation, the wheelset on its two Hertz
    springs linearised at the static load.

    Parameters
    ----------
    hertz_g : ndarray, shape (n_wheelsets,)
        Hertz constant ``G`` of each wheel, m N^-2/3.
    loads : ndarray, shape (n_wheelsets,)
        Static wheelset loads, N (each wheel carries half).
    unsprung_mass : ndarray, shape (n_wheelsets,)
        Wheelset masses, kg. The rail's participating mass is left out, so ``omega`` is
        an upper bound of the contact frequency.
    dt : float
        Time step, s.

    Returns
    -------
    ndarray, shape (n_wheelsets,)
        ``sqrt(k / m) dt`` with ``k`` twice :func:`~ttbpdem.contact.hertz.hertz_linear_stiffness`
        at the wheel's static compression.
    """
    stiffness = 2.0 * hertz_linear_stiffness(hertz_compression(0.5 * np.asarray(loads), hertz_g),
                                             hertz_g)
    return np.sqrt(stiffness / np.asarray(unsprung_mass)) * dt


def warn_contact_chatter(step: np.ndarray, dt: float) -> None:
    """Warn (:class:`ContactChatterWarning`) when the largest ``omega dt`` of
    :func:`contact_step` exceeds :data:`CONTACT_STEP_MAX`, naming the remedies."""
    worst = float(np.max(step))
    if worst > CONTACT_STEP_MAX:
        omega = worst / dt
        warnings.warn(
            f"the wheel/rail contact frequency {omega / (2 * np.pi):.0f} Hz (linearised Hertz "
            f"stiffness at the static load on the wheelset mass) gives omega dt = {worst:.2f} "
            f"> {CONTACT_STEP_MAX} at simulation.dt = {dt:g} s: the time step cannot follow "
            f"the contact and the wheel/rail forces chatter (spurious lift-offs, counted in "
            f"wheel_lift); use simulation.dt <= {CONTACT_STEP_MAX / omega:.2g} s or "
            f"simulation.contact: rigid", ContactChatterWarning, stacklevel=3)


@numba.njit(cache=True, inline="always")
def tridiagonal_row(diag: np.ndarray, off: np.ndarray, new: np.ndarray, cur: np.ndarray,
                    k: int) -> float:
    """Row ``k`` of ``c (new - cur)`` for the tridiagonal wheelset compliance ``c``
    (``diag``, ``off[k]`` between wheelsets ``k`` and ``k + 1``; m/N): the rail
    approach (m) of force increments ``new - cur`` (N).

    Without a branch (the neighbours' terms at the ends are read at ``k`` itself and
    weighted by zero, which adds an exact zero): numba counts the references of the
    arrays a function with branches reads, an atomic increment and decrement each,
    which cost a third of a planar sample before."""
    last = new.size - 1
    below, above, link = max(k - 1, 0), min(k + 1, last), min(k, off.size - 1)
    has_below = 1.0 if k > 0 else 0.0
    has_above = 1.0 if k < last else 0.0
    value = diag[k] * (new[k] - cur[k])
    value += has_below * (off[below] * (new[below] - cur[below]))
    value += has_above * (off[link] * (new[above] - cur[above]))
    return value


@kernel
def thomas(sub: np.ndarray, dia: np.ndarray, sup: np.ndarray, rhs: np.ndarray) -> None:
    """Solve the tridiagonal system (``sub[k]`` left of, ``dia[k]`` on and ``sup[k]``
    right of the diagonal in row ``k``) in place by the Thomas algorithm: ``rhs``
    receives the solution, ``dia`` is overwritten."""
    n = rhs.size
    for k in range(1, n):
        w = sub[k] / dia[k - 1]
        dia[k] -= w * sup[k - 1]
        rhs[k] -= w * rhs[k - 1]
    rhs[n - 1] /= dia[n - 1]
    for k in range(n - 2, -1, -1):
        rhs[k] = (rhs[k] - sup[k] * rhs[k + 1]) / dia[k]


@kernel
def contact_newton(d_left: np.ndarray, d_right: np.ndarray, s_cur: np.ndarray,
                   diag: np.ndarray, off: np.ndarray, g: np.ndarray, tol: float,
                   max_iter: int, s: np.ndarray, work: np.ndarray) -> bool:
    """Wheelset forces ``S`` (N) of the linearised contact problem; whether they
    converged to ``tol`` (N) within ``max_iter`` iterations.

    Solves ``S_k = H(d_Lk - sum_j c_kj (S_j - S_cur_j)) + H(d_Rk - ...)`` (Eq. 2 per wheel,
    ``g`` the Hertz constants, m N^-2/3; ``d`` the approaches, m, at the forces
    ``S_cur``) where ``c`` is the tridiagonal compliance (``diag``, ``off[k]`` between
    wheelsets ``k`` and ``k + 1``, m/N), by Newton with a tridiagonal (Thomas) solve of
    the Jacobian ``I + diag(H'_L + H'_R) c``. ``s`` holds the start and receives the
    solution; ``work`` (4, n_wheelsets) is scratch.
    """
    n = s.size
    res, sub, dia, sup = work[0], work[1], work[2], work[3]
    for _ in range(max_iter):
        for k in range(n):
            shift = tridiagonal_row(diag, off, s, s_cur, k)
            dl, dr = d_left[k] - shift, d_right[k] - shift
            res[k] = s[k] - normal_force(dl, g[k]) - normal_force(dr, g[k])
            h = normal_stiffness(dl, g[k]) + normal_stiffness(dr, g[k])
            dia[k] = 1.0 + h * diag[k]
            sub[k] = h * off[k - 1] if k > 0 else 0.0
            sup[k] = h * off[k] if k < n - 1 else 0.0
        thomas(sub, dia, sup, res)
        worst = 0.0
        for k in range(n):
            s[k] -= res[k]
            worst = max(worst, abs(res[k]))
        if worst <= tol:
            return True
    return False


@kernel
def rigid_increment(d_left: np.ndarray, d_right: np.ndarray, diag: np.ndarray,
                    off: np.ndarray, ds: np.ndarray, work: np.ndarray) -> float:
    """Wheelset force increments ``ds`` (N) that close the rigid contacts; returns
    ``max |ds|``.

    A rigid wheel follows the rail: its approach ``d`` (the mean of the two wheels', m;
    the planar model drives both with the same profile) must vanish. A force increment
    ``ds`` changes the approaches by ``-c ds`` (``c``: the tridiagonal wheelset compliance,
    ``diag``, ``off[k]`` between wheelsets ``k`` and ``k + 1``), so ``c ds = d``, solved by
    the Thomas algorithm. The force may become a pull: the wheel does not lift.
    """
    n = ds.size
    sub, dia, sup = work[0], work[1], work[2]
    for k in range(n):
        ds[k] = 0.5 * (d_left[k] + d_right[k])
        dia[k] = diag[k]
        sub[k] = off[k - 1] if k > 0 else 0.0
        sup[k] = off[k] if k < n - 1 else 0.0
    thomas(sub, dia, sup, ds)
    worst = 0.0
    for k in range(n):
        worst = max(worst, abs(ds[k]))
    return worst


@numba.njit(cache=True)
def wheelset_approach(load: float, r_left: float, r_right: float, g: float) -> float:
    """Wheel-rail approach ``d`` (m) with ``H(d - r_L) + H(d - r_R) = load`` (N; ``r``
    the irregularities under the wheels, m; ``g`` the Hertz constant, m N^-2/3). Convex:
    Newton from the right decreases monotonically to the root."""
    d = max(r_left, r_right) + g * load ** (2.0 / 3.0)
    for _ in range(100):
        res = normal_force(d - r_left, g) + normal_force(d - r_right, g) - load
        slope = normal_stiffness(d - r_left, g) + normal_stiffness(d - r_right, g)
        step = -res / slope
        d += step
        if abs(step) <= 1e-15 * (abs(d) + 1e-3):
            break
    return d

"""Probability density evolution of a response by the generalized density evolution equation.

For each representative point ``theta_q`` (assigned probability ``P_q``) the joint density
``p_q(u, t)`` of the response ``U`` and the point obeys the generalized density evolution
equation (GDEE) of the seed paper, Yu & Mao (2017), section 3.2:

    dp_q/dt + Udot(theta_q, t) dp_q/du = 0,                    (Eq. 47)
    p_q(u, 0) = delta(u - u_q(0)) P_q,                          (Eqs. 41, 48)
    p_U(u, t) = sum_q p_q(u, t),                                (Eq. 49, partitioned by Eq. 40)

with ``Udot`` the velocity of the sample's response (Eq. 43). Each equation is a linear
advection with a velocity that depends on time only, solved here on a uniform cell-centred
grid by a TVD finite-volume scheme: the second-order Lax-Wendroff flux written as first-order
upwind plus a limited anti-diffusive correction (van Leer, minmod or superbee limiter), with
CFL-limited sub-steps and zero-inflow (absorbing) ghost cells.

The velocity of point ``q`` on the output interval ``[t_n, t_n+1]`` is the sample's own
difference quotient ``(u_q(t_n+1) - u_q(t_n)) / dt``. With it the characteristic of the
discrete problem passes exactly through every stored sample value ``u_q(t_n)``, so the
location of each point's probability never drifts away from its sample over thousands of
steps (a velocity history integrated by another quadrature would drift), and the method
needs no velocity output from the simulation, which most stored responses (forces,
accelerations) do not have.

The extreme-value distribution follows the equivalent extreme-value event (Li, Chen &
Fan 2007): with ``W_q`` the peak of sample ``q`` over the run, the virtual process
``Y_q(tau)`` moving at constant speed from a common start ``y_0`` to ``W_q`` during
``0 <= tau <= tau_c`` obeys the same GDEE, and ``p_W(w) = p_Y(w, tau_c)``.

References
----------
Yu Z., Mao J. (2017) Probability analysis of train-track-bridge interactions using a random
wheel/rail contact model. Engineering Structures 144, 120-138, section 3.2, Eqs. (39)-(49).

Li J., Chen J. B. (2009) Stochastic Dynamics of Structures. Wiley, ch. 6 (TVD schemes for
the GDEE).

Li J., Chen J. B., Fan W. L. (2007) The equivalent extreme-value event and evaluation of the
structural system reliability. Structural Safety 29(2), 112-131.

LeVeque R. J. (2002) Finite Volume Methods for Hyperbolic Problems. Cambridge University
Press, section 6.12 (flux-limiter form, the limiters used here).
"""

from __future__ import annotations

import time as _time
from collections.abc import Mapping
from typing import Any, Literal

import numba
import numpy as np
import xarray as xr
from numpy.typing import ArrayLike, NDArray

from .storage import annotate

Limiter = Literal["van_leer", "minmod", "superbee"]
Frame = Literal["comoving", "fixed"]
FRAMES: tuple[str, ...] = ("comoving", "fixed")
PeakKind = Literal["abs", "max", "min"]
LIMITERS: tuple[str, ...] = ("van_leer", "minmod", "superbee")
PEAK_KINDS: tuple[str, ...] = ("abs", "max", "min")

# Relative level below which the far tails of one point's density are flushed to zero
# between output steps (limits the work to the cells the point occupies).
_FLUSH = 1.0e-15


# --------------------------------------------------------------------------- numba kernels
@numba.njit(cache=True, inline="always")
def _limited(a: float, b: float, limiter: int) -> float:
    """Limited slope ``phi(a / b) * b`` without division by zero.

    ``a`` is the upwind difference and ``b`` the local one; ``limiter`` 0 = van Leer
    ``phi(r) = (r + |r|)/(1 + |r|)``, 1 = minmod ``max(0, min(1, r))``, 2 = superbee
    ``max(0, min(2r, 1), min(r, 2))`` (LeVeque 2002, Eq. 6.39).
    """
    if a * b <= 0.0:
        return 0.0
    if limiter == 0:
        return 2.0 * a * b / (a + b)
    aa = abs(a)
    ab = abs(b)
    s = 1.0 if b > 0.0 else -1.0
    if limiter == 1:
        return s * min(aa, ab)
    return s * max(min(2.0 * aa, ab), min(aa, 2.0 * ab))


@numba.njit(cache=True)
def _advect(p: NDArray[np.float64], flux: NDArray[np.float64], nu: float, lo: int, hi: int,
            limiter: int) -> None:
    """One TVD Lax-Wendroff step of ``dp/dt + v dp/du = 0`` with Courant number ``nu``.

    ``p`` carries two zero ghost cells on each side; cells ``lo..hi`` (padded indices) are
    updated, ``flux[j]`` is the flux through the interface between cells ``j`` and ``j+1``
    divided by ``du/dt``.
    """
    if nu > 0.0:
        c = 0.5 * (1.0 - nu)
        for j in range(lo - 1, hi + 1):
            flux[j] = nu * (p[j] + c * _limited(p[j] - p[j - 1], p[j + 1] - p[j], limiter))
    else:
        c = 0.5 * (1.0 + nu)
        for j in range(lo - 1, hi + 1):
            flux[j] = nu * (p[j + 1] - c * _limited(p[j + 2] - p[j + 1], p[j + 1] - p[j],
                                                    limiter))
    for i in range(lo, hi + 1):
        p[i] -= flux[i] - flux[i - 1]


@numba.njit(cache=True)
def _evolve(u: NDArray[np.float64], dt: float, probability: NDArray[np.float64],
            edge0: float, du: float, n_u: int, limiter: int, cfl: float
            ) -> tuple[NDArray[np.float64], NDArray[np.int64]]:
    """Sum over points of the GDEE solutions on a grid with ``n_u`` cells of width ``du``.

    Returns the density ``(n_time, n_u)`` and the number of sub-steps taken per point.
    """
    n_points, n_time = u.shape
    out = np.zeros((n_time, n_u))
    n_steps = np.zeros(n_points, dtype=np.int64)
    p = np.zeros(n_u + 4)
    flux = np.zeros(n_u + 4)
    first, last = 2, n_u + 1
    for q in range(n_points):
        p[:] = 0.0
        i0 = int(np.floor((u[q, 0] - edge0) / du))
        i0 = min(max(i0, 0), n_u - 1) + 2
        p[i0] = probability[q] / du                       # Eq. (48): delta(u - u0) P_q
        lo, hi = i0, i0
        out[0, i0 - 2] += p[i0]
        for n in range(n_time - 1):
            shift = (u[q, n + 1] - u[q, n]) / du          # cells travelled on the interval
            if shift != 0.0 and hi >= lo:
                m = int(np.ceil(abs(shift) / cfl))
                nu = shift / m
                for _ in range(m):
                    lo = max(lo - 2, first)
                    hi = min(hi + 2, last)
                    _advect(p, flux, nu, lo, hi, limiter)
                n_steps[q] += m
                peak = 0.0
                for i in range(lo, hi + 1):
                    peak = max(peak, p[i])
                floor = _FLUSH * peak
                while lo <= hi and p[lo] <= floor:
                    p[lo] = 0.0
                    lo += 1
                while hi >= lo and p[hi] <= floor:
                    p[hi] = 0.0
                    hi -= 1
            for i in range(lo, hi + 1):
                out[n + 1, i - 2] += p[i]
    return out, n_steps


# --------------------------------------------------------------------------- validation
def _as_samples(u: ArrayLike, name: str = "u") -> NDArray[np.float64]:
    arr = np.asarray(u, dtype=np.float64)
    if arr.ndim != 2 or arr.shape[0] < 1 or arr.shape[1] < 2:
        raise ValueError(f"{name} must have shape (n_points >= 1, n_time >= 2), got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be finite")
    return np.ascontiguousarray(arr)


def _as_probability(probability: ArrayLike, n_points: int) -> NDArray[np.float64]:
    prob = np.asarray(probability, dtype=np.float64)
    if prob.shape != (n_points,):
        raise ValueError(f"probability must have shape ({n_points},), got {prob.shape}")
    if np.any(~np.isfinite(prob)) or np.any(prob < 0.0):
        raise ValueError("probability must be finite and >= 0")
    if abs(prob.sum() - 1.0) > 1.0e-6:
        raise ValueError(f"probability must sum to 1 within 1e-6, got {prob.sum():.9g}")
    return np.ascontiguousarray(prob)


def _time_step(time: ArrayLike, n_time: int) -> float:
    t = np.asarray(time, dtype=np.float64)
    if t.shape != (n_time,):
        raise ValueError(f"time must have shape ({n_time},), got {t.shape}")
    steps = np.diff(t)
    dt = float(steps.mean())
    if not dt > 0.0 or np.max(np.abs(steps - dt)) > 1.0e-6 * dt:
        raise ValueError("time must be increasing and uniformly spaced (relative jitter < 1e-6)")
    return dt


def _grid_spacing(grid: ArrayLike) -> tuple[NDArray[np.float64], float]:
    g = np.asarray(grid, dtype=np.float64)
    if g.ndim != 1 or g.size < 3:
        raise ValueError(f"grid must be 1-D with at least 3 cell centres, got shape {g.shape}")
    steps = np.diff(g)
    du = float(steps.mean())
    if not du > 0.0 or np.max(np.abs(steps - du)) > 1.0e-6 * du:
        raise ValueError("grid must be increasing and uniformly spaced (relative jitter < 1e-6)")
    return g, du


def _check_scheme(limiter: str, cfl: float) -> int:
    if limiter not in LIMITERS:
        raise ValueError(f"limiter must be one of {LIMITERS}, got {limiter!r}")
    if not 0.0 < cfl <= 1.0:
        raise ValueError(f"cfl must be in (0, 1], got {cfl}")
    return LIMITERS.index(limiter)


# --------------------------------------------------------------------------- public API
def pdf_units(units: str) -> str:
    """UDUNITS string of a density over a quantity in ``units`` (``"1"`` stays ``"1"``)."""
    return "1" if units.strip() in ("", "1") else f"1/({units})"


def response_grid(values: ArrayLike, n_cells: int, margin: float = 0.1) -> NDArray[np.float64]:
    """Cell centres of a uniform grid covering the sample range with a margin.

    Parameters
    ----------
    values : array_like
        Sample values (any shape), in the response's unit.
    n_cells : int
        Number of cells, >= 3.
    margin : float
        Fraction of the sample range ``max - min`` added on each side, >= 0.

    Returns
    -------
    ndarray, shape (n_cells,)
        Cell centres; the cells span ``[min - margin R, max + margin R]``.
    """
    v = np.asarray(values, dtype=np.float64)
    if v.size == 0 or not np.all(np.isfinite(v)):
        raise ValueError("values must be non-empty and finite")
    if int(n_cells) != n_cells or n_cells < 3:
        raise ValueError(f"n_cells must be an integer >= 3, got {n_cells}")
    if not margin >= 0.0:
        raise ValueError(f"margin must be >= 0, got {margin}")
    lo, hi = float(v.min()), float(v.max())
    span = hi - lo
    if not span > 0.0:
        raise ValueError(f"values have no spread (all equal to {lo}); no grid can be chosen")
    lo -= margin * span
    hi += margin * span
    du = (hi - lo) / n_cells
    return lo + du * (np.arange(int(n_cells)) + 0.5)


def gdee_density(u: ArrayLike, time: ArrayLike, probability: ArrayLike, grid: ArrayLike, *,
                 limiter: Limiter = "van_leer", cfl: float = 0.9
                 ) -> tuple[NDArray[np.float64], NDArray[np.int64]]:
    """Solve the GDEE (Eq. 47) for every representative point and sum (Eq. 49).

    Parameters
    ----------
    u : array_like, shape (n_points, n_time)
        Response histories of the representative points, at the output times.
    time : array_like, shape (n_time,)
        Uniformly spaced output times, s.
    probability : array_like, shape (n_points,)
        Assigned probabilities ``P_q`` (Eq. 40), >= 0, summing to 1 within 1e-6.
    grid : array_like, shape (n_u,)
        Uniform cell centres of the response grid (see :func:`response_grid`).
    limiter : {"van_leer", "minmod", "superbee"}
        Flux limiter of the TVD Lax-Wendroff scheme.
    cfl : float
        Largest Courant number ``|v| dt_sub / du`` of a sub-step, in (0, 1].

    Returns
    -------
    pdf : ndarray, shape (n_time, n_u)
        ``p_U(u, t)`` in 1/unit of ``u``; the initial condition puts ``P_q / du`` in the
        cell that holds ``u_q(0)`` (Eq. 48).
    n_substeps : ndarray of int, shape (n_points,)
        Number of sub-steps taken for each point (CFL-limited on each output interval).
    """
    samples = _as_samples(u)
    prob = _as_probability(probability, samples.shape[0])
    dt = _time_step(time, samples.shape[1])
    g, du = _grid_spacing(grid)
    lim = _check_scheme(limiter, cfl)
    return _evolve(samples, dt, prob, float(g[0] - 0.5 * du), du, g.size, lim, float(cfl))


def shift_density(pdf: ArrayLike, grid: ArrayLike, shift: ArrayLike, target: ArrayLike
                  ) -> NDArray[np.float64]:
    """Densities of ``Y + shift(t)`` on ``target`` from those of ``Y`` on ``grid``.

    Conservative remap: the cumulative distribution of ``Y`` at its cell edges is
    interpolated linearly at the target's cell edges minus the shift, and differenced,
    so the probability in every target cell is the probability the shifted cells put
    there and the total is kept wherever the target covers the shifted support.

    Parameters
    ----------
    pdf : array_like, shape (n_time, n_y)
        Densities of ``Y`` over ``grid``.
    grid, target : array_like
        Uniform cell centres (the source and the target grids).
    shift : array_like, shape (n_time,)
        Shift at each time, in the unit of the grids.

    Returns
    -------
    ndarray, shape (n_time, n_target)
    """
    g, dg = _grid_spacing(grid)
    tg, dt_ = _grid_spacing(target)
    p = np.asarray(pdf, dtype=np.float64)
    c = np.asarray(shift, dtype=np.float64)
    if p.ndim != 2 or p.shape[1] != g.size or c.shape != (p.shape[0],):
        raise ValueError("pdf must have shape (n_time, grid.size) and shift (n_time,)")
    edges = np.concatenate([g - 0.5 * dg, [g[-1] + 0.5 * dg]])
    target_edges = np.concatenate([tg - 0.5 * dt_, [tg[-1] + 0.5 * dt_]])
    cdf = np.concatenate([np.zeros((p.shape[0], 1)), np.cumsum(p, axis=1) * dg], axis=1)
    out = np.empty((p.shape[0], tg.size))
    for n in range(p.shape[0]):
        out[n] = np.diff(np.interp(target_edges - c[n], edges, cdf[n])) / dt_
    return out


def density_moments(pdf: ArrayLike, grid: ArrayLike
                    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """Mass, mean and standard deviation of densities on a uniform grid (midpoint rule).

    Parameters
    ----------
    pdf : array_like, shape (..., n_u)
        Densities over the last axis.
    grid : array_like, shape (n_u,)
        Uniform cell centres.

    Returns
    -------
    mass, mean, std : ndarray, shape (...)
        ``sum p du`` and the mean and standard deviation of the density normalised by it.
    """
    g, du = _grid_spacing(grid)
    p = np.asarray(pdf, dtype=np.float64)
    if p.shape[-1] != g.size:
        raise ValueError(f"pdf must have {g.size} values on its last axis, got {p.shape}")
    mass = p.sum(axis=-1) * du
    mean = (p * g).sum(axis=-1) * du / mass
    var = (p * (g - mean[..., None]) ** 2).sum(axis=-1) * du / mass
    return mass, mean, np.sqrt(np.maximum(var, 0.0))


def weighted_moments(u: ArrayLike, probability: ArrayLike
                     ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Probability-weighted mean and standard deviation of samples over ``point``.

    Parameters
    ----------
    u : array_like, shape (n_points, ...)
        Sample values.
    probability : array_like, shape (n_points,)
        Weights summing to 1.

    Returns
    -------
    mean, std : ndarray, shape (...)
        ``sum_q P_q u_q`` and ``sqrt(sum_q P_q (u_q - mean)^2)``.
    """
    x = np.asarray(u, dtype=np.float64)
    prob = _as_probability(probability, x.shape[0])
    w = prob.reshape((-1,) + (1,) * (x.ndim - 1))
    mean = (w * x).sum(axis=0)
    var = (w * (x - mean) ** 2).sum(axis=0)
    return mean, np.sqrt(var)


def peak_values(u: ArrayLike, kind: PeakKind = "abs") -> NDArray[np.float64]:
    """Extreme value of each sample over the run.

    Parameters
    ----------
    u : array_like, shape (n_points, n_time)
        Sample histories.
    kind : {"abs", "max", "min"}
        ``max_t |u|``, ``max_t u`` or ``min_t u``.

    Returns
    -------
    ndarray, shape (n_points,)
    """
    x = _as_samples(u)
    if kind == "abs":
        return np.abs(x).max(axis=1)
    if kind == "max":
        return x.max(axis=1)
    if kind == "min":
        return x.min(axis=1)
    raise ValueError(f"kind must be one of {PEAK_KINDS}, got {kind!r}")


def extreme_density(peaks: ArrayLike, probability: ArrayLike, grid: ArrayLike, *,
                    limiter: Limiter = "van_leer", cfl: float = 0.9) -> NDArray[np.float64]:
    """Density of the extreme value by the equivalent extreme-value event.

    The virtual process ``Y_q(tau) = y_0 + (W_q - y_0) tau / tau_c`` starts for every point
    at ``y_0``, the first cell centre of ``grid``, and ends at ``W_q`` at ``tau = tau_c``
    (Li, Chen & Fan 2007). Its GDEE has the constant velocity ``(W_q - y_0) / tau_c`` and is
    solved with the same TVD scheme as Eq. (47); ``p_W(w) = p_Y(w, tau_c)``. The result does
    not depend on ``tau_c`` because the sub-steps are chosen from the cells travelled.

    Parameters
    ----------
    peaks : array_like, shape (n_points,)
        ``W_q``, all inside the grid.
    probability : array_like, shape (n_points,)
        Assigned probabilities summing to 1.
    grid : array_like, shape (n_w,)
        Uniform cell centres of the extreme-value grid.
    limiter, cfl
        As in :func:`gdee_density`.

    Returns
    -------
    ndarray, shape (n_w,)
        ``p_W`` in 1/unit of the peak.
    """
    w = np.asarray(peaks, dtype=np.float64)
    if w.ndim != 1:
        raise ValueError(f"peaks must be 1-D, got shape {w.shape}")
    g, du = _grid_spacing(grid)
    if np.any(w < g[0]) or np.any(w > g[-1] + 0.5 * du):
        raise ValueError(f"peaks must lie in [{g[0]}, {g[-1] + 0.5 * du}] (the grid)")
    virtual = np.stack([np.full_like(w, g[0]), w], axis=1)
    pdf, _ = gdee_density(virtual, [0.0, 1.0], probability, g, limiter=limiter, cfl=cfl)
    return pdf[1]


def peak_label(name: str, kind: PeakKind) -> str:
    """How the peak of kind ``kind`` of response ``name`` is written in attributes."""
    return {"abs": f"max |{name}|", "max": f"max {name}", "min": f"min {name}"}[kind]


def extreme_grid(peaks: ArrayLike, n_cells: int, margin: float = 0.1) -> NDArray[np.float64]:
    """Grid for the extreme value: the peaks' range plus ``margin`` of it on each side.

    Parameters and returns as :func:`response_grid`.
    """
    return response_grid(peaks, n_cells, margin)


def cdf_from_density(pdf: ArrayLike, grid: ArrayLike) -> NDArray[np.float64]:
    """CDF at the cell centres of a cell-averaged density: ``sum_{j<i} p_j du + p_i du/2``."""
    g, du = _grid_spacing(grid)
    p = np.asarray(pdf, dtype=np.float64)
    if p.shape[-1] != g.size:
        raise ValueError(f"pdf must have {g.size} values on its last axis, got {p.shape}")
    return (np.cumsum(p, axis=-1) - 0.5 * p) * du


def density_quantiles(pdf: ArrayLike, grid: ArrayLike, q: ArrayLike) -> NDArray[np.float64]:
    """Quantiles of a density on a uniform grid: its CDF at the cell centres
    (:func:`cdf_from_density`), normalised to end at 1 (the scheme's mass is 1 to its
    rounding), linearly interpolated.

    Parameters
    ----------
    pdf : array_like, shape (n,)
        Density at the cell centres ``grid`` (1/unit).
    grid : array_like, shape (n,)
        Uniform cell centres (unit).
    q : array_like
        Probabilities in [0, 1].

    Returns
    -------
    ndarray, the shape of ``q``
        In the unit of ``grid``.
    """
    if np.ndim(pdf) != 1:
        raise ValueError(f"pdf must be 1-D, got shape {np.shape(pdf)}")
    prob = np.asarray(q, dtype=np.float64)
    if np.any((prob < 0.0) | (prob > 1.0)):
        raise ValueError(f"probabilities must lie in [0, 1], got {q}")
    cdf = cdf_from_density(pdf, grid)
    return np.interp(prob, cdf / cdf[-1], np.asarray(grid, dtype=np.float64))


def pdem_response(u: ArrayLike, time: ArrayLike, probability: ArrayLike, *,
                  name: str, units: str, long_name: str, n_cells: int = 300,
                  grid_margin: float = 0.1, limiter: Limiter = "van_leer", cfl: float = 0.9,
                  extreme_cells: int = 200, peak: PeakKind = "abs",
                  frame: Frame = "comoving",
                  config: Mapping[str, Any] | None = None) -> xr.Dataset:
    """PDEM statistics of one response: ``p(u, t)``, moments and extreme-value distribution.

    Parameters
    ----------
    u : array_like, shape (n_points, n_time)
        Histories of the response at the representative points.
    time : array_like, shape (n_time,)
        Uniform output times, s.
    probability : array_like, shape (n_points,)
        Assigned probabilities, summing to 1.
    name, units, long_name : str
        The response's variable name, UDUNITS unit and description (for the attributes).
    n_cells : int
        Cells of the response grid (config ``pdem.n_cells``), >= 3.
    grid_margin : float
        Fraction of the sample range added on each side (``pdem.grid_margin``), >= 0.
    limiter : {"van_leer", "minmod", "superbee"}
        TVD limiter (``pdem.limiter``).
    cfl : float
        Largest Courant number of a sub-step (``pdem.cfl``), in (0, 1].
    extreme_cells : int
        Cells of the extreme-value grid (``pdem.extreme_cells``), >= 3.
    peak : {"abs", "max", "min"}
        Which extreme: ``max_t |u|`` (default), ``max_t u`` or ``min_t u``.
    frame : {"comoving", "fixed"}
        ``"comoving"`` solves the GDEE for the deviation ``Y = U - m(t)`` from the
        probability-weighted mean ``m(t)`` of the points, a deterministic function of
        time, so the GDEE of ``Y`` is exact (velocity ``Udot - mdot``); its grid spans
        only the spread of the samples about their mean, not the whole range the mean
        travels, which cuts the numerical diffusion where the response's deterministic
        part dwarfs its random part (a bridge deflection under a train). The density of
        ``U`` is then ``p_Y(u - m(t), t)``, remapped conservatively onto the ``u`` grid.
        ``"fixed"`` solves on the ``u`` grid directly, as the seed paper does.
    config : mapping, optional
        The configuration whose hash goes into the attributes.

    Returns
    -------
    xarray.Dataset
        ``pdf(time, u)``, ``mass(time)``, ``mean(time)``, ``std(time)``,
        ``sample_mean(time)``, ``sample_std(time)``, ``probability(point)``,
        ``peak(point)``, ``extreme_pdf(extreme)``, ``extreme_cdf(extreme)``; attributes
        ``solver_wall_time_s``, the scheme settings and ``n_substeps_max``.
    """
    samples = _as_samples(u)
    prob = _as_probability(probability, samples.shape[0])
    t = np.asarray(time, dtype=np.float64)
    _time_step(t, samples.shape[1])
    _check_scheme(limiter, cfl)
    if peak not in PEAK_KINDS:
        raise ValueError(f"peak must be one of {PEAK_KINDS}, got {peak!r}")
    start = _time.perf_counter()
    smean, sstd = weighted_moments(samples, prob)
    grid = response_grid(samples, n_cells, grid_margin)
    if frame == "comoving":
        deviation = samples - smean[None, :]
        dgrid = response_grid(deviation, n_cells, grid_margin)
        dpdf, n_sub = gdee_density(deviation, t, prob, dgrid, limiter=limiter, cfl=cfl)
        mass, dmean, std = density_moments(dpdf, dgrid)
        mean = smean + dmean
        pdf = shift_density(dpdf, dgrid, smean, grid)
    elif frame == "fixed":
        pdf, n_sub = gdee_density(samples, t, prob, grid, limiter=limiter, cfl=cfl)
        mass, mean, std = density_moments(pdf, grid)
    else:
        raise ValueError(f"frame must be one of {FRAMES}, got {frame!r}")
    peaks = peak_values(samples, peak)
    wgrid = extreme_grid(peaks, extreme_cells, grid_margin)
    wpdf = extreme_density(peaks, prob, wgrid, limiter=limiter, cfl=cfl)
    elapsed = _time.perf_counter() - start
    peak_name = peak_label(name, peak)
    inv = pdf_units(units)
    ds = xr.Dataset(
        {
            "pdf": (("time", "u"), pdf, {"units": inv, "long_name":
                    f"probability density of {long_name} (GDEE, Eq. 49)"}),
            "mass": ("time", mass, {"units": "1", "long_name": "integral of pdf over u"}),
            "mean": ("time", mean, {"units": units, "long_name": f"mean of {long_name} (pdf)"}),
            "std": ("time", std, {"units": units,
                                  "long_name": f"standard deviation of {long_name} (pdf)"}),
            "sample_mean": ("time", smean, {"units": units, "long_name":
                            f"probability-weighted sample mean of {long_name}"}),
            "sample_std": ("time", sstd, {"units": units, "long_name":
                           f"probability-weighted sample standard deviation of {long_name}"}),
            "probability": ("point", prob, {"units": "1",
                                            "long_name": "assigned probability (Eq. 40)"}),
            "peak": ("point", peaks, {"units": units,
                                      "long_name": f"{peak_name} over the run per point"}),
            "extreme_pdf": ("extreme", wpdf, {"units": inv, "long_name":
                            f"probability density of {peak_name} (equivalent extreme-value "
                            "event)"}),
            "extreme_cdf": ("extreme", cdf_from_density(wpdf, wgrid), {"units": "1",
                            "long_name": f"cumulative distribution of {peak_name}"}),
        },
        coords={
            "time": ("time", t, {"units": "s", "long_name": "time"}),
            "u": ("u", grid, {"units": units, "long_name": f"{long_name} (grid cell centre)"}),
            "extreme": ("extreme", wgrid, {"units": units,
                                           "long_name": f"{peak_name} (grid cell centre)"}),
        },
    )
    ds.attrs.update({
        "method": "pdem", "response": name, "limiter": limiter, "cfl": float(cfl),
        "grid_margin": float(grid_margin), "peak_kind": peak, "n_points": samples.shape[0],
        "frame": frame,
        "n_substeps_max": int(n_sub.max()), "solver_wall_time_s": elapsed,
    })
    return annotate(ds, title=f"PDEM probability density evolution of {name}", config=config)

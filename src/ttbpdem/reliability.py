"""Failure probability of a code limit from the run's extreme value: PDEM beside MCM.

A limit of a response (``responses.NAME.limits``: EN 1990 Annex A2's deck acceleration,
the Q/P and wheel unloading limits of EN 14363 and GB 5599, ...) is exceeded in a run when
the run's extreme ``Z = max_t |X(t)|`` (kind ``abs``), ``max_t X(t)`` (``max``) or
``min_t X(t)`` (``min``) passes it. The failure probability is then a property of the
distribution of ``Z`` alone (Chen & Li 2007; Li & Chen 2009, on dynamic reliability):

    P_f = P(Z > b) = integral_b^inf p_Z(z) dz          (kinds abs and max)
    P_f = P(Z < b) = integral_-inf^b p_Z(z) dz         (kind min)

PDEM gets ``p_Z`` by the equivalent extreme-value event: for each representative point
``q`` the virtual process ``Y_q(tau)``, moving at constant speed to ``Z_q`` over
``0 <= tau <= 1``, obeys the same GDEE as the response, solved by the same TVD scheme
(:func:`ttbpdem.pdem.extreme_density`), and ``p_Z(z) = p_Y(z, 1)``. MCM counts the
samples beyond the limit, ``k`` of ``n``, and gives ``k / n`` with its Clopper-Pearson
interval: exact coverage of at least the stated level for any true probability, and an
upper bound where no sample fails (``k = 0``), which a short run with few samples mostly
gives.

References
----------
Chen J. B., Li J. (2007) The extreme value distribution and dynamic reliability analysis
of nonlinear structures with uncertain parameters. Structural Safety 29(2), 77-93.

Li J., Chen J. B., Fan W. L. (2007) The equivalent extreme-value event and evaluation of
the structural system reliability. Structural Safety 29(2), 112-131.

Li J., Chen J. B. (2009) Stochastic Dynamics of Structures. Wiley (the chapter on dynamic
reliability).

Clopper C. J., Pearson E. S. (1934) The use of confidence or fiducial limits illustrated in
the case of the binomial. Biometrika 26(4), 404-413.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd
import xarray as xr
from numpy.typing import ArrayLike, NDArray
from scipy import stats

from .pdem import (
    PEAK_KINDS,
    Limiter,
    PeakKind,
    _as_probability,
    _grid_spacing,
    density_moments,
    extreme_density,
    extreme_grid,
    pdf_units,
    peak_label,
    peak_values,
    weighted_moments,
)
from .storage import annotate

#: Confidence level of the MCM interval.
CONFIDENCE = 0.95


@dataclass(frozen=True)
class Limit:
    """One code limit of a response.

    Attributes
    ----------
    name : str
        Its key in ``responses.NAME.limits``.
    value : float
        The limit ``b``, in the response's unit.
    kind : {"abs", "max", "min"}
        Which extreme it bounds: ``max_t |x| <= b``, ``max_t x <= b`` or ``min_t x >= b``.
    description : str
        Where it comes from (code and clause).
    """

    name: str
    value: float
    kind: PeakKind
    description: str = ""


def limits_of(spec: Mapping[str, Any]) -> list[Limit]:
    """The limits of one configured response (``responses.NAME``).

    A limit given as a number bounds the response's own extreme (``peak``); as a
    mapping it names its ``value``, ``kind`` (default: the response's ``peak``) and
    ``description``.
    """
    out = []
    for name, item in spec.get("limits", {}).items():
        entry = item if isinstance(item, Mapping) else {"value": item}
        kind = entry.get("kind", spec.get("peak", "abs"))
        if kind not in PEAK_KINDS:
            raise ValueError(f"limit {name!r}: kind must be one of {PEAK_KINDS}, got {kind!r}")
        value = float(entry["value"])
        if not np.isfinite(value):
            raise ValueError(f"limit {name!r}: value must be finite, got {value}")
        out.append(Limit(str(name), value, kind, str(entry.get("description", ""))))
    return out


def density_exceedance(pdf: ArrayLike, grid: ArrayLike, limit: float, kind: PeakKind
                       ) -> float:
    """Probability beyond ``limit`` of a cell-averaged density on a uniform grid.

    The density is constant in each cell, so its distribution function is linear between
    the cell edges and the integral is exact for a limit anywhere, inside a cell
    included; outside the grid the density is zero.

    Parameters
    ----------
    pdf : array_like, shape (n,)
        ``p_Z`` in 1/unit of ``z``.
    grid : array_like, shape (n,)
        Uniform cell centres.
    limit : float
        ``b``, in the unit of ``grid``.
    kind : {"abs", "max", "min"}
        ``integral_b^inf p dz`` for ``abs``/``max``, ``integral_-inf^b p dz`` for ``min``.

    Returns
    -------
    float
    """
    g, dz = _grid_spacing(grid)
    p = np.asarray(pdf, dtype=np.float64)
    if p.shape != g.shape:
        raise ValueError(f"pdf must have shape {g.shape}, got {p.shape}")
    edges = np.concatenate([g - 0.5 * dz, [g[-1] + 0.5 * dz]])
    cdf = np.concatenate([[0.0], np.cumsum(p) * dz])
    below = float(np.interp(limit, edges, cdf, left=0.0, right=cdf[-1]))
    return below if kind == "min" else float(cdf[-1]) - below


def sample_exceedance(peaks: ArrayLike, weights: ArrayLike, limit: float, kind: PeakKind
                      ) -> float:
    """Weighted fraction of samples beyond ``limit``: ``sum_q P_q [Z_q > b]``
    (``[Z_q < b]`` for kind ``min``).

    Parameters
    ----------
    peaks : array_like, shape (n,)
        Extremes ``Z_q``, in the limit's unit.
    weights : array_like, shape (n,)
        Probabilities summing to 1.
    limit : float
    kind : {"abs", "max", "min"}
    """
    z = np.asarray(peaks, dtype=np.float64)
    w = _as_probability(weights, z.size)
    hit = z < limit if kind == "min" else z > limit
    return float(w @ hit)


def binomial_interval(k: int, n: int, confidence: float = CONFIDENCE) -> tuple[float, float]:
    """Clopper-Pearson interval of a probability from ``k`` failures in ``n`` samples.

    Parameters
    ----------
    k, n : int
        ``0 <= k <= n``, ``n >= 1``.
    confidence : float
        In (0, 1).

    Returns
    -------
    lower, upper : float
        ``beta.ppf(a/2; k, n-k+1)`` and ``beta.ppf(1-a/2; k+1, n-k)`` (0 and 1 at the
        ends), ``a = 1 - confidence`` (Clopper & Pearson 1934; scipy's
        ``binomtest(...).proportion_ci(method="exact")``).
    """
    if not (int(n) == n >= 1 and int(k) == k and 0 <= k <= n):
        raise ValueError(f"need integers 0 <= k <= n, n >= 1; got k = {k}, n = {n}")
    if not 0.0 < confidence < 1.0:
        raise ValueError(f"confidence must be in (0, 1), got {confidence}")
    ci = stats.binomtest(int(k), int(n)).proportion_ci(confidence_level=confidence,
                                                       method="exact")
    return float(ci.low), float(ci.high)


def extreme_distribution(peaks: ArrayLike, probability: ArrayLike, *, n_cells: int = 200,
                         grid_margin: float = 0.1, limiter: Limiter = "superbee",
                         cfl: float = 0.9) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """``p_Z`` of the points' extremes by the equivalent extreme-value event.

    Parameters
    ----------
    peaks : array_like, shape (n_points,)
        ``Z_q``.
    probability : array_like, shape (n_points,)
        Assigned probabilities summing to 1.
    n_cells : int
        Cells of the grid, which spans the peaks' range and ``grid_margin`` of it on
        each side (:func:`ttbpdem.pdem.extreme_grid`).
    grid_margin : float
    limiter, cfl
        The TVD scheme's, as in :func:`ttbpdem.pdem.gdee_density`.

    Returns
    -------
    grid, pdf : ndarray, shape (n_cells,)
        Cell centres (unit of ``Z``) and ``p_Z`` (1/unit).
    """
    grid = extreme_grid(peaks, n_cells, grid_margin)
    return grid, extreme_density(peaks, probability, grid, limiter=limiter, cfl=cfl)


def reliability_response(pdem_samples: ArrayLike, probability: ArrayLike,
                         mcm_samples: ArrayLike, limits: list[Limit], *, name: str,
                         units: str, long_name: str, mcm_failed: int = 0, n_cells: int = 200,
                         grid_margin: float = 0.1, limiter: Limiter = "superbee",
                         cfl: float = 0.9, confidence: float = CONFIDENCE,
                         config: Mapping[str, Any] | None = None) -> xr.Dataset:
    """Failure probabilities of one response's limits: PDEM, its points and MCM.

    Parameters
    ----------
    pdem_samples : array_like, shape (n_points, n_time)
        Histories of the representative points.
    probability : array_like, shape (n_points,)
        Their assigned probabilities.
    mcm_samples : array_like, shape (n_samples, n_time)
        Histories of the Monte Carlo samples (equal weights).
    limits : list of Limit
        At least one.
    name, units, long_name : str
        The response's name, UDUNITS unit and description.
    mcm_failed : int
        MCM samples whose simulation failed (``simulation.on_failure: record``), not in
        ``mcm_samples``: ``mcm_upper_with_failed`` counts each beyond every limit.
    n_cells, grid_margin, limiter, cfl
        The extreme-value grid and scheme (``pdem.extreme_cells``, ``pdem.grid_margin``,
        ``pdem.limiter``, ``pdem.cfl``), see :func:`extreme_distribution`.
    confidence : float
        Level of the MCM interval.
    config : mapping, optional
        Whose hash goes into the attributes.

    Returns
    -------
    xarray.Dataset
        On ``limit``: ``limit_value`` (unit of the response), ``kind``, ``description``;
        ``failure_probability_pdem`` (``p_Z`` beyond the limit), ``_points`` (weighted
        count of the points' extremes) and ``_mcm`` (``k / n``), ``mcm_failures`` (``k``),
        ``mcm_lower``, ``mcm_upper`` (Clopper-Pearson) and ``mcm_upper_with_failed`` (the
        upper end with the ``mcm_failed`` samples beyond the limit, of ``n + mcm_failed``:
        a bound whatever they would have given); ``extreme_mass``, ``extreme_mean``,
        ``extreme_std`` of ``p_Z`` and ``point_mean``, ``point_std``, the points' weighted
        moments of ``Z`` (the scheme's diffusion shows as their difference). On
        ``(limit, cell)``: ``extreme_pdf`` and its grid ``extreme``.
    """
    if not limits:
        raise ValueError("limits must hold at least one Limit")
    xp = np.asarray(pdem_samples, dtype=np.float64)
    xm = np.asarray(mcm_samples, dtype=np.float64)
    prob = _as_probability(probability, xp.shape[0])
    n_mcm = xm.shape[0]
    rows: dict[str, list[Any]] = {key: [] for key in (
        "grid", "pdf", "pdem", "points", "k", "lower", "upper", "upper_failed", "mass",
        "mean", "std", "pmean", "pstd")}
    if mcm_failed < 0:
        raise ValueError(f"mcm_failed must be >= 0, got {mcm_failed}")
    for lim in limits:
        zp, zm = peak_values(xp, lim.kind), peak_values(xm, lim.kind)
        grid, pdf = extreme_distribution(zp, prob, n_cells=n_cells, grid_margin=grid_margin,
                                         limiter=limiter, cfl=cfl)
        k = int(np.count_nonzero(zm < lim.value if lim.kind == "min" else zm > lim.value))
        mass, mean, std = density_moments(pdf, grid)
        pmean, pstd = weighted_moments(zp, prob)
        lower, upper = binomial_interval(k, n_mcm, confidence)
        upper_failed = binomial_interval(k + mcm_failed, n_mcm + mcm_failed, confidence)[1]
        for key, value in (("grid", grid), ("pdf", pdf), ("k", k), ("lower", lower),
                           ("upper", upper), ("upper_failed", upper_failed), ("mass", mass),
                           ("mean", mean), ("std", std),
                           ("pmean", pmean), ("pstd", pstd),
                           ("pdem", density_exceedance(pdf, grid, lim.value, lim.kind)),
                           ("points", sample_exceedance(zp, prob, lim.value, lim.kind))):
            rows[key].append(value)
    extremes = "extreme value Z of the run (the limit's kind)"
    inv = pdf_units(units)

    def per_limit(key: str, unit: str, text: str) -> tuple[str, NDArray[Any], dict[str, str]]:
        return "limit", np.asarray(rows[key]), {"units": unit, "long_name": text}

    level = f"{100 * confidence:g} %"
    ds = xr.Dataset(
        {
            "limit_value": ("limit", [lim.value for lim in limits],
                            {"units": units, "long_name": f"limit of {long_name}"}),
            "kind": ("limit", [lim.kind for lim in limits],
                     {"long_name": "extreme the limit bounds: abs max|x|, max x or min x"}),
            "description": ("limit", [lim.description for lim in limits],
                            {"long_name": "source of the limit (code and clause)"}),
            "failure_probability_pdem": per_limit(
                "pdem", "1", "P(Z beyond the limit) from the PDEM extreme-value density"),
            "failure_probability_points": per_limit(
                "points", "1", "probability-weighted fraction of the PDEM points beyond it"),
            "failure_probability_mcm": ("limit", np.asarray(rows["k"]) / n_mcm, {
                "units": "1", "long_name": "fraction of the MCM samples beyond the limit"}),
            "mcm_failures": per_limit("k", "1", "MCM samples beyond the limit"),
            "mcm_lower": per_limit("lower", "1", f"lower end of the {level} Clopper-Pearson "
                                   "interval of the MCM failure probability"),
            "mcm_upper": per_limit("upper", "1", f"upper end of the {level} Clopper-Pearson "
                                   "interval of the MCM failure probability"),
            "mcm_upper_with_failed": per_limit(
                "upper_failed", "1", f"upper end of the {level} Clopper-Pearson interval "
                "with the failed MCM samples counted beyond the limit"),
            "extreme_mass": per_limit("mass", "1", f"integral of the PDEM density of the "
                                      f"{extremes}"),
            "extreme_mean": per_limit("mean", units, f"mean of the PDEM density of the "
                                      f"{extremes}"),
            "extreme_std": per_limit("std", units, "standard deviation of the PDEM density "
                                     f"of the {extremes}"),
            "point_mean": per_limit("pmean", units, f"weighted mean of the points' {extremes}"),
            "point_std": per_limit("pstd", units, "weighted standard deviation of the "
                                   f"points' {extremes}"),
            "extreme_pdf": (("limit", "cell"), np.stack(rows["pdf"]), {
                "units": inv, "long_name": f"PDEM probability density of the {extremes} "
                "(equivalent extreme-value event)"}),
        },
        coords={
            "limit": ("limit", np.array([lim.name for lim in limits], dtype=object),
                      {"long_name": "name of the limit"}),
            "extreme": (("limit", "cell"), np.stack(rows["grid"]), {
                "units": units, "long_name": f"{extremes} of {long_name} (cell centre)"}),
        },
    )
    ds.attrs.update({"response": name, "n_points": xp.shape[0], "n_samples": n_mcm,
                     "n_failed": mcm_failed,
                     "confidence": confidence, "interval": "clopper-pearson",
                     "peaks": "; ".join(f"{lim.name}: {peak_label(name, lim.kind)}"
                                        for lim in limits)})
    return annotate(ds, title=f"Failure probabilities of the limits of {name}", config=config)


def to_frame(details: Mapping[str, xr.Dataset]) -> pd.DataFrame:
    """One row per limit of every response: its value, kind and the three estimates.

    Parameters
    ----------
    details : mapping of response name to Dataset
        Outputs of :func:`reliability_response`.

    Returns
    -------
    pandas.DataFrame
        Columns ``response``, ``limit``, ``description``, ``kind``, ``limit_value``,
        ``units``, ``failure_probability_pdem``, ``failure_probability_points``,
        ``failure_probability_mcm``, ``mcm_failures``, ``mcm_lower``, ``mcm_upper``,
        ``mcm_upper_with_failed``, ``n_points``, ``n_samples``, ``n_failed`` (MCM
        samples whose simulation failed, not in ``n_samples``).
    """
    columns = ["response", "limit", "description", "kind", "limit_value", "units",
               "failure_probability_pdem", "failure_probability_points",
               "failure_probability_mcm", "mcm_failures", "mcm_lower", "mcm_upper",
               "mcm_upper_with_failed", "n_points", "n_samples", "n_failed"]
    rows = []
    for response, ds in details.items():
        for i, limit in enumerate(ds["limit"].values):
            rows.append({
                "response": response, "limit": str(limit),
                "units": ds["limit_value"].attrs["units"],
                "n_points": ds.attrs["n_points"], "n_samples": ds.attrs["n_samples"],
                "n_failed": ds.attrs["n_failed"],
                **{key: ds[key].values[i].item() for key in columns
                   if key in ds.data_vars}})
    return pd.DataFrame(rows, columns=columns)


def summary(details: Mapping[str, xr.Dataset]) -> xr.Dataset:
    """The dimensionless estimates of every response's limits on one ``limit`` axis.

    Parameters
    ----------
    details : mapping of response name to Dataset
        Outputs of :func:`reliability_response` (none: an empty axis).

    Returns
    -------
    xarray.Dataset
        ``failure_probability_pdem``, ``_points``, ``_mcm``, ``mcm_lower``, ``mcm_upper``
        and ``kind`` on ``limit`` (``"RESPONSE/NAME"``), with the coordinate ``response``.
    """
    keys = ["failure_probability_pdem", "failure_probability_points",
            "failure_probability_mcm", "mcm_lower", "mcm_upper", "kind"]
    labels = [f"{r}/{lim}" for r, ds in details.items() for lim in ds["limit"].values]
    owners = [r for r, ds in details.items() for _ in ds["limit"].values]
    template = {"kind": np.array([], dtype=object)}
    data = {}
    for key in keys:
        parts = [ds[key].values for ds in details.values()]
        values = np.concatenate(parts) if parts else template.get(key, np.array([]))
        attrs = (next(iter(details.values()))[key].attrs if details
                 else {"long_name": key.replace("_", " ")} | ({} if key == "kind"
                                                              else {"units": "1"}))
        data[key] = ("limit", values, dict(attrs))
    coords = {"limit": ("limit", np.array(labels, dtype=object),
                        {"long_name": "response/limit name"}),
              "response": ("limit", np.array(owners, dtype=object),
                           {"long_name": "response name"})}
    return xr.Dataset(data, coords=coords)

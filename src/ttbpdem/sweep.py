"""Speed sweep: maximum mid-span deflection and dynamic coefficient against train speed.

The train crosses the smooth track at each speed; the dynamic coefficient of a span is
the maximum of its mid-span deflection during the crossing divided by the maximum of
the static deflection under the same train (Yu & Mao 2017, Eq. 49 and Fig. 19). Resonance
is expected where the vehicles pass at a sub-multiple of the bridge frequency,
``v_i = f1 d / i`` with the vehicle length ``d`` (e.g. Yang, Yau & Hsu 1997, Eng.
Struct. 19, 936-944).

On the random track (the paper's Fig. 19 curve "PDEM") the coefficient is a random
variable at each speed: the representative points run on their irregularities
(:func:`random_peak_deflection`), and the density of each span's coefficient follows from
the points' extremes by the equivalent extreme-value event
(:func:`coefficient_distribution`, Li, Chen & Fan 2007), whose mean and upper quantile
are drawn against speed.
"""

from __future__ import annotations

import copy
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
import xarray as xr

from . import layout
from .batch import attempt_samples, check_samples, map_samples, sample_args, sample_groups
from .bridge import simply_supported_frequency
from .models import RunModel, build, get
from .pdem import Limiter, density_moments, density_quantiles, extreme_density, extreme_grid


def _with_speed(config: Mapping[str, Any], speed_kmh: float) -> dict[str, Any]:
    out = copy.deepcopy(dict(config))
    out["train"]["speed_kmh"] = float(speed_kmh)
    return out


def peak_deflection(config: Mapping[str, Any], speed_kmh: float,
                    contact_table: xr.Dataset | None = None) -> np.ndarray | str:
    """Largest mid-span deflection of every span (m) on a smooth track at ``speed_kmh``
    (``contact_table`` for a model that uses one, :func:`ttbpdem.models.build`); a failed
    run comes back as its message (:func:`ttbpdem.batch.failure_message`), e.g. a spatial
    train above its hunting speed climbing a flange."""
    return _group_peaks(build(_with_speed(config, speed_kmh), contact_table), None, [None])[0]


def static_peak_deflection(config: Mapping[str, Any], step: float = 0.25,
                           contact_table: xr.Dataset | None = None,
                           model: RunModel | None = None) -> np.ndarray:
    """Largest static mid-span deflection of every span (m) as the train crawls over.

    Parameters
    ----------
    config : mapping
        Validated configuration.
    step : float
        Spacing of the leading wheelset's positions, m.
    contact_table : xarray.Dataset, optional
        For a model that uses one (:func:`ttbpdem.models.build`).
    model : RunModel, optional
        The model built from ``config``; built here if None.
    """
    kind = get(config["simulation"]["model"])
    if model is None:
        model = build(config, contact_table)
    x0 = -float(config["simulation"]["start_before_bridge"])
    x1 = x0 + layout.speed(config) * layout.duration(config)
    front = np.arange(x0, x1 + step, step)
    return kind.static_response(model, front)["bridge_midspan_deflection"].max(axis=0)


def speed_sweep(config: Mapping[str, Any], speeds_kmh: np.ndarray, threads: int = 1,
                scheduler_address: str | None = None,
                contact_table: xr.Dataset | None = None) -> xr.Dataset:
    """Maximum mid-span deflection and dynamic coefficient for every speed.

    Parameters
    ----------
    config : mapping
        Validated configuration (the train's speed in it, if any, is replaced by each
        speed: the sweep's rules are not given it, so a new speed re-runs nothing).
    speeds_kmh : ndarray, shape (n_speeds,)
        Train speeds, km/h (positive).
    threads : int
        Dask workers (1: serial).
    scheduler_address : str, optional
        An existing Dask scheduler.
    contact_table : xarray.Dataset, optional
        For a model that uses one (:func:`ttbpdem.models.build`).

    Returns
    -------
    xarray.Dataset
        ``max_deflection(speed, span)`` m, ``static_deflection(span)`` m and
        ``dynamic_coefficient(speed, span)``; attribute ``resonance_speeds_kmh`` lists
        ``f1 d / i`` for i = 1..4 with the first girder frequency of the config.

    Raises
    ------
    ttbpdem.batch.SampleFailure
        If the run at any speed failed, naming each speed and why
        (:func:`ttbpdem.batch.check_samples`) (on the spatial model
        above the train's hunting speed a wheel climbs its flange even on a smooth track).
    """
    speeds = np.asarray(speeds_kmh, dtype=float)
    if speeds.ndim != 1 or speeds.size < 1 or np.any(speeds <= 0):
        raise ValueError("speeds_kmh must be a non-empty list of positive speeds (km/h)")
    out = map_samples(peak_deflection, dict(config), [(v, contact_table) for v in speeds],
                      threads, scheduler_address, desc="speeds")
    check_samples(speeds, out, name="speed {:g} km/h",
                  what="speeds of the sweep (speed_sweep.speeds_kmh)")
    peaks = np.stack(out)
    static = static_peak_deflection(_with_speed(config, speeds[0]), contact_table=contact_table)
    span = np.arange(1, peaks.shape[1] + 1)
    ds = xr.Dataset(
        {
            "max_deflection": (("speed", "span"), peaks,
                               {"units": "m", "long_name": "maximum mid-span deflection"}),
            "static_deflection": (("span",), static,
                                  {"units": "m",
                                   "long_name": "maximum static mid-span deflection"}),
            "dynamic_coefficient": (("speed", "span"), peaks / static,
                                    {"units": "1", "long_name": "dynamic coefficient "
                                     "(maximum dynamic over maximum static deflection)"}),
        },
        coords={"speed": ("speed", speeds, {"units": "km h-1", "long_name": "train speed"}),
                "span": ("span", span, {"units": "1", "long_name": "span number"})},
    )
    ds.attrs["resonance_speeds_kmh"] = resonance_speeds(config)
    return ds


def resonance_speeds(config: Mapping[str, Any], orders: int = 4) -> np.ndarray:
    """``v_i = 3.6 f1 d / i`` (km/h), i = 1..orders, for the leading vehicle's length ``d``
    and the first frequency ``f1`` of a simply supported span."""
    b = config["bridge"]
    f1 = simply_supported_frequency(b["E"] * b["I"], b["mass_per_length"], b["span_length"], 1)
    d = config["train"]["vehicle_types"][config["train"]["composition"][0]]["L"]
    return 3.6 * f1 * d / np.arange(1, orders + 1)


def _group_peaks(model: RunModel, x: np.ndarray | None,
                 rails: Sequence[Mapping[str, np.ndarray] | None]) -> list[np.ndarray | str]:
    """Largest mid-span deflection of every span (m) of each sample of a group run
    together (what a Dask worker runs, :func:`ttbpdem.batch.attempt_samples`); a failure
    comes back as its message."""
    return [out if isinstance(out, str) else out["bridge_midspan_deflection"].max(axis=0)
            for out in attempt_samples(model, x, rails)]


def random_peak_deflection(config: Mapping[str, Any], speed_kmh: float,
                           irregularities: xr.Dataset, threads: int = 1,
                           contact_table: xr.Dataset | None = None) -> np.ndarray:
    """Largest mid-span deflection of every span (m) for every sample of ``irregularities``
    (the ``irregularities`` stage's file) with the train at ``speed_kmh``.

    Returns
    -------
    ndarray, shape (n_points, n_spans)

    Raises
    ------
    ttbpdem.batch.SampleFailure
        If any sample failed, naming each by its point index.
    """
    cfg = _with_speed(config, speed_kmh)
    point, args = sample_args(cfg, irregularities)
    groups = sample_groups(args, get(cfg["simulation"]["model"]).group_size)
    out = [peaks for group in map_samples(_group_peaks, build(cfg, contact_table), groups,
                                          threads, cfg["dask"]["scheduler_address"],
                                          desc=f"{speed_kmh:g} km/h",
                                          dashboard=cfg["dask"]["dashboard"])
           for peaks in group]
    check_samples(point, out)
    return np.stack(out)


def coefficient_distribution(peaks: np.ndarray, probability: np.ndarray, static: np.ndarray,
                             quantile: float, *, n_cells: int = 200, grid_margin: float = 0.1,
                             limiter: Limiter = "superbee", cfl: float = 0.9
                             ) -> dict[str, np.ndarray]:
    """PDEM distribution of each span's dynamic coefficient ``max_t w / w_static``.

    Parameters
    ----------
    peaks : ndarray, shape (n_points, n_spans)
        The points' largest mid-span deflections, m (:func:`random_peak_deflection`).
    probability : ndarray, shape (n_points,)
        Their assigned probabilities (summing to 1).
    static : ndarray, shape (n_spans,)
        Largest static mid-span deflections, m (:func:`static_peak_deflection`).
    quantile : float
        In (0, 1): the upper quantile returned.
    n_cells, grid_margin, limiter, cfl
        The extreme-value grid and TVD scheme (:func:`ttbpdem.pdem.extreme_density`).

    Returns
    -------
    dict of ndarray
        ``grid`` and ``pdf`` (n_spans, n_cells): cell centres (1) and the density (1);
        ``mean``, ``quantile``, ``std`` (n_spans,): of the density; ``point_mean``
        (n_spans,): the points' weighted mean (the scheme's diffusion is the difference).
    """
    if not 0.0 < quantile < 1.0:
        raise ValueError(f"quantile must be in (0, 1), got {quantile}")
    coefficient = np.asarray(peaks, dtype=np.float64) / np.asarray(static, dtype=np.float64)
    prob = np.asarray(probability, dtype=np.float64)
    out: dict[str, list[Any]] = {key: [] for key in ("grid", "pdf", "mean", "std", "quantile",
                                                     "point_mean")}
    for z in coefficient.T:
        grid = extreme_grid(z, n_cells, grid_margin)
        pdf = extreme_density(z, prob, grid, limiter=limiter, cfl=cfl)
        _, mean, std = density_moments(pdf, grid)
        for key, value in (("grid", grid), ("pdf", pdf), ("mean", mean), ("std", std),
                           ("quantile", density_quantiles(pdf, grid, quantile)),
                           ("point_mean", float(prob @ z))):
            out[key].append(value)
    return {key: np.asarray(value, dtype=np.float64) for key, value in out.items()}

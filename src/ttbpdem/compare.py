"""PDEM against Monte Carlo: deviations of the moments and densities, and cost.

The seed paper verifies PDEM (400 representative points) against MCM (9999 samples) by the
largest deviation of the responses' statistics, "less than 1.84%", and by the computing
times, 31 h against 680 h (Yu & Mao 2017, section 4.2.2, Figs. 12-13). :func:`compare`
computes those numbers for one response, together with the L1 distance between the two
densities at every time. The probabilities that a response's extreme exceeds a code limit
are :mod:`ttbpdem.reliability`'s.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
import pandas as pd
import xarray as xr
from numpy.typing import ArrayLike

from .storage import annotate

_NEEDED = ("pdf", "mean", "std")


def _check(ds: xr.Dataset, name: str) -> None:
    missing = [v for v in _NEEDED if v not in ds]
    if missing:
        raise ValueError(f"{name} lacks the variables {missing}")


def relative_deviation(mean: ArrayLike, std: ArrayLike, ref_mean: ArrayLike,
                       ref_std: ArrayLike) -> tuple[float, float]:
    """``max_t |mean - ref_mean| / max_t |ref_mean|`` and ``max_t |std - ref_std| /
    max_t ref_std`` (dimensionless), all on one time axis: the measure of PDEM against MCM
    (:func:`compare`) and of the efficiency study (:mod:`ttbpdem.efficiency`)."""
    mean, std, ref_mean, ref_std = (np.asarray(a, dtype=float)
                                    for a in (mean, std, ref_mean, ref_std))
    return (float(np.max(np.abs(mean - ref_mean)) / np.max(np.abs(ref_mean))),
            float(np.max(np.abs(std - ref_std)) / np.max(ref_std)))


def compare(pdem_ds: xr.Dataset, mcm_ds: xr.Dataset, *,
            config: Mapping[str, Any] | None = None) -> xr.Dataset:
    """Compare the PDEM and MCM statistics of one response.

    Parameters
    ----------
    pdem_ds : xarray.Dataset
        Output of :func:`ttbpdem.pdem.pdem_response`; its attribute ``wall_time_s``
        (set by the caller: simulation plus density time, s) is used if present.
    mcm_ds : xarray.Dataset
        Output of :func:`ttbpdem.mcm.mcm_response` on the same ``time``; its ``pdf`` is
        linearly interpolated onto PDEM's ``u`` (zero outside its grid) if the grids differ.
    config : mapping, optional
        The configuration whose hash goes into the attributes.

    Returns
    -------
    xarray.Dataset
        Per time: ``mean_difference``, ``std_difference`` (PDEM - MCM), ``pdf_l1``
        (``integral |p_PDEM - p_MCM| du``). Scalars: ``mean_max_rel_deviation``
        (``max_t |dmean| / max_t |mean_MCM|``), ``std_max_rel_deviation`` (``max_t |dstd| /
        max_t std_MCM``), ``pdf_l1_max``, ``pdf_l1_mean``, ``wall_time_pdem``,
        ``wall_time_mcm``, ``speedup`` (MCM time over PDEM time), ``n_points``,
        ``n_samples``, ``mcm_mean_sampling_error`` and ``mcm_std_sampling_error`` (MCM's
        own error bound in the same measure, :func:`ttbpdem.mcm.sampling_error`). The
        failure probabilities of limits are the ``reliability`` stage's
        (:mod:`ttbpdem.reliability`).
    """
    _check(pdem_ds, "pdem_ds")
    _check(mcm_ds, "mcm_ds")
    t1 = pdem_ds["time"].values
    t2 = mcm_ds["time"].values
    if t1.shape != t2.shape or not np.allclose(t1, t2, rtol=0.0,
                                                atol=1e-9 * max(1.0, float(np.ptp(t1)))):
        raise ValueError("pdem_ds and mcm_ds must have the same time coordinate")
    kind = pdem_ds.attrs.get("peak_kind", "abs")
    if mcm_ds.attrs.get("peak_kind", "abs") != kind:
        raise ValueError(f"peak_kind differs: pdem_ds {kind!r}, mcm_ds "
                         f"{mcm_ds.attrs.get('peak_kind')!r}")
    units = pdem_ds["mean"].attrs.get("units", "1")
    grid = pdem_ds["u"].values
    du = float(np.mean(np.diff(grid)))
    p_mcm = mcm_ds["pdf"].values
    if mcm_ds["u"].shape != pdem_ds["u"].shape or not np.allclose(mcm_ds["u"].values, grid):
        p_mcm = mcm_ds["pdf"].interp(u=grid, kwargs={"fill_value": 0.0}).values
    l1 = np.abs(pdem_ds["pdf"].values - p_mcm).sum(axis=1) * du
    dmean = pdem_ds["mean"].values - mcm_ds["mean"].values
    dstd = pdem_ds["std"].values - mcm_ds["std"].values
    wall_p = float(pdem_ds.attrs.get("wall_time_s", np.nan))
    wall_m = float(mcm_ds.attrs.get("wall_time_s", np.nan))
    n_mcm = mcm_ds.sizes["point"]
    mean_dev, std_dev = relative_deviation(pdem_ds["mean"].values, pdem_ds["std"].values,
                                           mcm_ds["mean"].values, mcm_ds["std"].values)

    def scalar(value: float, unit: str, long_name: str) -> tuple[tuple[()], float, dict]:
        return (), float(value), {"units": unit, "long_name": long_name}

    ds = xr.Dataset(
        {
            "mean_difference": ("time", dmean, {"units": units,
                                "long_name": "PDEM mean minus MCM mean"}),
            "std_difference": ("time", dstd, {"units": units,
                               "long_name": "PDEM std minus MCM std"}),
            "pdf_l1": ("time", l1, {"units": "1", "long_name":
                       "L1 distance between the PDEM and MCM densities"}),
            "mean_max_rel_deviation": scalar(mean_dev, "1",
                "max over time of |PDEM - MCM| mean over max |MCM mean|"),
            "std_max_rel_deviation": scalar(std_dev, "1",
                "max over time of |PDEM - MCM| std over max MCM std"),
            "pdf_l1_max": scalar(l1.max(), "1", "largest L1 distance between the densities"),
            "pdf_l1_mean": scalar(l1.mean(), "1", "time-mean L1 distance between the densities"),
            "wall_time_pdem": scalar(wall_p, "s", "wall time of PDEM"),
            "wall_time_mcm": scalar(wall_m, "s", "wall time of MCM"),
            "speedup": scalar(wall_m / wall_p if wall_p > 0 else np.nan, "1",
                              "MCM wall time over PDEM wall time"),
            "n_points": scalar(pdem_ds.sizes["point"], "1", "PDEM representative points"),
            "n_samples": scalar(n_mcm, "1", "MCM samples"),
            "mcm_mean_sampling_error": scalar(
                float(mcm_ds["mean_sampling_error"]) if "mean_sampling_error" in mcm_ds
                else np.nan, "1", "95 % bootstrap bound of MCM's own max mean error"),
            "mcm_std_sampling_error": scalar(
                float(mcm_ds["std_sampling_error"]) if "std_sampling_error" in mcm_ds
                else np.nan, "1", "95 % bootstrap bound of MCM's own max std error"),
        },
        coords={"time": ("time", t1, {"units": "s", "long_name": "time"})},
    )
    response = str(pdem_ds.attrs.get("response", ""))
    ds.attrs.update({"response": response, "peak_kind": kind})
    return annotate(ds, title=f"PDEM against MCM for {response}", config=config)


def to_frame(comparisons: xr.Dataset | Sequence[xr.Dataset]) -> pd.DataFrame:
    """Tidy table of the scalar metrics of one or more comparisons.

    Parameters
    ----------
    comparisons : xarray.Dataset or sequence of them
        Outputs of :func:`compare`.

    Returns
    -------
    pandas.DataFrame
        Columns ``response``, ``quantity``, ``value``, ``units``: one row per metric.
    """
    items = [comparisons] if isinstance(comparisons, xr.Dataset) else list(comparisons)
    rows: list[dict[str, Any]] = []
    for ds in items:
        response = ds.attrs.get("response", "")
        for name, var in ds.data_vars.items():
            if var.ndim == 0:
                rows.append({"response": response, "quantity": name, "value": float(var),
                             "units": var.attrs["units"]})
    return pd.DataFrame(rows, columns=["response", "quantity", "value", "units"])

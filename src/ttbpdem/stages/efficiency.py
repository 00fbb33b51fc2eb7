"""Stages of the efficiency study (:mod:`ttbpdem.efficiency`): PDEM at each point count of
``efficiency.n_points`` (``efficiency_pdem``, one job a count), then both methods' error
against the run's own MCM samples as the reference (``efficiency``), with their adapters.
"""

from __future__ import annotations

import copy
import time
from collections.abc import Callable, Mapping
from typing import Any

import numpy as np
import xarray as xr

from ..storage import annotate, read_dataset
from .jobs import Job, sample_batches, select_response
from .sampling import irregularities, point_set
from .simulation import simulate_batch
from .statistics import pdem_stage


def efficiency_pdem(config: Mapping[str, Any], n_points: int, threads: int,
                    contact_table: xr.Dataset | None = None
                    ) -> tuple[xr.Dataset, dict[str, xr.Dataset]]:
    """Stage ``efficiency_pdem``: the point set of ``n_points`` (the run's lattice rule),
    its irregularities and simulations, and the PDEM mean and std of every response.

    Returns
    -------
    summary : Dataset
        ``simulation_wall_time`` and ``density_wall_time(response)``, s.
    details : dict of Dataset
        Per response: PDEM's ``mean`` and ``std`` over time, in its units.
    """
    cfg = copy.deepcopy(dict(config))
    cfg["points"]["n_points"] = int(n_points)
    cfg["dask"]["batch_size"] = int(n_points)
    points = point_set(cfg)
    start = time.perf_counter()
    samples = simulate_batch(cfg, irregularities(cfg, points), 0, threads, contact_table)
    simulation = time.perf_counter() - start
    details, solver = {}, []
    for name in cfg["responses"]:
        ds = pdem_stage(cfg, name, samples, points, simulation)
        details[name] = ds[["mean", "std"]]
        solver.append(float(ds.attrs["solver_wall_time_s"]))
    names = list(details)
    summary = xr.Dataset(
        {"simulation_wall_time": ((), simulation, {"units": "s", "long_name":
                                                   "wall time of the simulations"}),
         "density_wall_time": (("response",), solver, {"units": "s", "long_name":
                                                       "wall time of the density solution"})},
        coords={"response": ("response", names, {"long_name": "response name"})},
        attrs={"n_points": int(n_points)})
    return summary, details


def efficiency_stage(config: Mapping[str, Any], runs: Mapping[int, tuple[xr.Dataset,
                     Mapping[str, xr.Dataset]]], mcm_samples: xr.Dataset) -> xr.Dataset:
    """Stage ``efficiency``: PDEM's error at each point count and MCM's at each subset
    size against the run's MCM samples (the reference), the fitted MCM law and the MCM
    sample count with PDEM's error (:mod:`ttbpdem.efficiency`).

    Parameters
    ----------
    runs : mapping
        By point count, :func:`efficiency_pdem`'s output.
    mcm_samples : Dataset
        The run's MCM sample batches.
    """
    from ..efficiency import equivalent_samples, mcm_law, relative_deviation, subset_errors

    sec = config["efficiency"]
    counts = [int(m) for m in sec["mcm_counts"]]
    n_points = sorted(runs)
    names = list(config["responses"])
    moments = ["mean", "std"]
    pdem_error = np.empty((len(names), len(n_points), 2))
    mcm_error = np.empty((len(names), len(counts), int(sec["n_boot"]), 2))
    law = np.empty((len(names), 2))
    for i, name in enumerate(names):
        u = select_response(mcm_samples, config["responses"][name])
        ref_mean, ref_std = u.mean("point"), u.std("point")
        for j, n in enumerate(n_points):
            pdem = runs[n][1][name]
            pdem_error[i, j] = relative_deviation(
                pdem["mean"].values, pdem["std"].values,
                ref_mean.sel(time=pdem["time"], method="nearest").values,
                ref_std.sel(time=pdem["time"], method="nearest").values)
        mcm_error[i] = subset_errors(u.values, counts, int(sec["n_boot"]), int(sec["seed"]))
        for k in range(2):
            law[i, k] = mcm_law(counts, np.median(mcm_error[i, :, :, k], axis=1),
                                u.sizes["point"])
    n_reference = int(mcm_samples.sizes["point"])
    equivalent = equivalent_samples(pdem_error, law[:, None, :], n_reference)
    simulation = np.array([float(runs[n][0]["simulation_wall_time"]) for n in n_points])
    density = np.array([[float(runs[n][0]["density_wall_time"].sel(response=name))
                         for n in n_points] for name in names])
    coords = {"response": ("response", names, {"long_name": "response name"}),
              "n_points": ("n_points", n_points, {"units": "1", "long_name": "PDEM points"}),
              "mcm_count": ("mcm_count", counts, {"units": "1",
                                                  "long_name": "MCM subset size"}),
              "moment": ("moment", moments, {"units": "1", "long_name": "statistic"}),
              "draw": ("draw", np.arange(int(sec["n_boot"])), {"units": "1",
                                                               "long_name": "subset drawn"})}
    ds = xr.Dataset(
        {"pdem_error": (("response", "n_points", "moment"), pdem_error,
                        {"units": "1", "long_name": "PDEM's largest deviation over the run "
                         "from the reference, relative to its peak"}),
         "mcm_error": (("response", "mcm_count", "draw", "moment"), mcm_error,
                       {"units": "1", "long_name": "MCM's largest deviation over the run of "
                        "a random subset from the reference, relative to its peak"}),
         "mcm_law": (("response", "moment"), law,
                     {"units": "1", "long_name": "c of MCM's error c sqrt(1/m - 1/N)"}),
         "equivalent_samples": (("response", "n_points", "moment"), equivalent,
                                {"units": "1", "long_name": "MCM samples with PDEM's error "
                                 "(1 / ((error / c)^2 - 1/N); inf: beyond the reference)"}),
         "reference_error": (("response", "moment"), law / np.sqrt(n_reference),
                             {"units": "1", "long_name": "the reference's own expected "
                              "error, c / sqrt(N)"}),
         "simulation_wall_time": (("n_points",), simulation,
                                  {"units": "s", "long_name": "wall time of the simulations"}),
         "density_share": (("response", "n_points"), density / (density + simulation),
                           {"units": "1", "long_name": "share of the PDEM stage's wall time "
                            "in the density solution"})},
        coords=coords, attrs={"n_reference": n_reference})
    return annotate(ds, title="Efficiency: PDEM and MCM against a large MCM reference")


def to_frame(ds: xr.Dataset) -> Any:
    """The efficiency table: per response and point count, PDEM's errors, the MCM
    samples with the same error and their ratio to the points, the density's share."""
    import pandas as pd

    rows = []
    for name in ds["response"].values:
        for n in ds["n_points"].values:
            at = ds.sel(response=name, n_points=n)
            row = {"response": name, "n_points": int(n)}
            for moment in ("mean", "std"):
                row[f"pdem_{moment}_error_pct"] = 100 * float(at["pdem_error"].sel(moment=moment))
                row[f"reference_{moment}_error_pct"] = 100 * float(
                    at["reference_error"].sel(moment=moment))
                m = float(at["equivalent_samples"].sel(moment=moment))
                row[f"mcm_samples_same_{moment}_error"] = m
                row[f"{moment}_ratio"] = m / int(n)
            row["density_share"] = float(at["density_share"])
            rows.append(row)
    return pd.DataFrame(rows)


def _run_efficiency_pdem(job: Job) -> None:
    summary, details = efficiency_pdem(job.config, int(job.wildcards["n"]), job.threads,
                                       job.contact_table())
    job.write(annotate(summary, title="PDEM at one point count (efficiency study)"),
              "density", groups=details)


def _run_efficiency(job: Job) -> None:
    from ..figures.efficiency import plot_efficiency

    runs = {}
    for path in job.paths("pdem"):
        summary = read_dataset(path)
        details = {name: read_dataset(path, group=name) for name in job.config["responses"]}
        runs[int(summary.attrs["n_points"])] = (summary, details)
    ds = efficiency_stage(job.config, runs, sample_batches(job.config, "mcm",
                                                           job.paths("mcm")))
    job.write(ds, "netcdf")
    job.write_table(to_frame(ds), "csv")
    plot_efficiency(ds, job.outputs["figure"])


#: The adapters of this family's stages, by stage name.
STAGES: dict[str, Callable[[Job], None]] = {
    "efficiency_pdem": _run_efficiency_pdem,
    "efficiency": _run_efficiency,
}

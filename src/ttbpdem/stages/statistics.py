"""Stages that turn the sample batches into statistics: the PDEM density of a response
(``pdem``), its MCM statistics (``mcm``), the one against the other (``compare``) and
the failure probabilities of the configured limits (``reliability``), with their
adapters.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping
from typing import Any

import numpy as np
import xarray as xr

from ..storage import annotate, read_dataset
from .jobs import (
    SELECTED_DIMS,
    Job,
    batch_wall_time,
    failed_attrs,
    sample_batches,
    select_response,
)


def _describe_selection(spec: Mapping[str, Any], long_name: str) -> str:
    where = ", ".join(f"{k} {spec[k]}" for k in SELECTED_DIMS if k in spec)
    return f"{long_name} ({where})"


def pdem_stage(config: Mapping[str, Any], name: str, samples: xr.Dataset,
               point_ds: xr.Dataset, simulation_wall_time: float) -> xr.Dataset:
    """Stage ``pdem``: the GDEE density of response ``name`` from the representative points."""
    from ..pdem import pdem_response

    spec = config["responses"][name]
    da = select_response(samples, spec)
    probability = point_ds["probability"].sel(point=da["point"]).values
    ds = pdem_response(da.values, da["time"].values, probability, name=name,
                       units=da.attrs["units"],
                       long_name=_describe_selection(spec, da.attrs["long_name"]),
                       peak=spec["peak"], config=config["pdem"], **config["pdem"])
    ds.attrs["simulation_wall_time_s"] = simulation_wall_time
    ds.attrs["wall_time_s"] = simulation_wall_time + ds.attrs["solver_wall_time_s"]
    return ds


def mcm_stage(config: Mapping[str, Any], name: str, samples: xr.Dataset,
              simulation_wall_time: float) -> xr.Dataset:
    """Stage ``mcm``: mean, std, KDE density and peak distribution of response ``name``,
    over the samples that ran (the failed ones named in the attributes ``n_failed``,
    ``failed_points``, ``failures``: :func:`~ttbpdem.stages.jobs.ran_samples`)."""
    from ..mcm import mcm_response

    spec = config["responses"][name]
    da = select_response(samples, spec)
    start = time.perf_counter()
    ds = mcm_response(da.values, da["time"].values, name=name, units=da.attrs["units"],
                      long_name=_describe_selection(spec, da.attrs["long_name"]),
                      n_cells=config["pdem"]["n_cells"],
                      grid_margin=config["pdem"]["grid_margin"],
                      extreme_cells=config["pdem"]["extreme_cells"],
                      bandwidth=config["mcm"]["kde_bandwidth"], peak=spec["peak"],
                      config=config["mcm"])
    ds.attrs.update(failed_attrs(samples))
    ds.attrs["simulation_wall_time_s"] = simulation_wall_time
    ds.attrs["wall_time_s"] = simulation_wall_time + time.perf_counter() - start
    return ds


def compare_stage(config: Mapping[str, Any], pdem_ds: Mapping[str, xr.Dataset],
                  mcm_ds: Mapping[str, xr.Dataset]) -> tuple[xr.Dataset, dict[str, xr.Dataset]]:
    """Stage ``compare``: PDEM against MCM for every response.

    Returns
    -------
    summary : Dataset
        The scalar metrics (relative deviations, L1 distances, wall times, speed-up,
        the MCM samples that failed) stacked on ``response``.
    details : dict of Dataset
        The full comparison of each response (per time), in its own units:
        written as one netCDF group per response.
    """
    from ..compare import compare

    details = {n: compare(pdem_ds[n], mcm_ds[n], config=config["responses"])
               for n in config["responses"]}
    for n, ds in details.items():
        ds["mcm_failed_samples"] = ((), int(mcm_ds[n].attrs.get("n_failed", 0)), {
            "units": "1", "long_name": "MCM samples whose simulation failed, left out of "
            "its statistics (simulation.on_failure: record; named in mcm/RESPONSE.nc)"})
    scalars = [str(v) for v, da in next(iter(details.values())).data_vars.items()
               if da.ndim == 0]
    summary = xr.concat([d[scalars] for d in details.values()], dim="response",
                        combine_attrs="drop_conflicts")
    summary = summary.assign_coords(response=("response", list(details),
                                              {"long_name": "response name"}))
    return summary, details


def reliability_stage(config: Mapping[str, Any], pdem_samples: xr.Dataset,
                      point_ds: xr.Dataset, mcm_samples: xr.Dataset
                      ) -> tuple[xr.Dataset, dict[str, xr.Dataset]]:
    """Stage ``reliability``: the failure probability of every configured limit
    (``responses.NAME.limits``) from the extreme-value distribution by PDEM, beside the
    MCM fraction with its interval (:mod:`ttbpdem.reliability`).

    Returns
    -------
    summary : Dataset
        The probabilities of every limit on one ``limit`` axis
        (:func:`ttbpdem.reliability.summary`).
    details : dict of Dataset
        Per response with limits, in its own units: the limits, the estimates and the
        extreme-value densities (:func:`ttbpdem.reliability.reliability_response`).
    """
    from ..reliability import limits_of, reliability_response, summary

    sec = config["pdem"]
    details = {}
    for name, spec in config["responses"].items():
        limits = limits_of(spec)
        if not limits:
            continue
        da = select_response(pdem_samples, spec)
        probability = point_ds["probability"].sel(point=da["point"]).values
        details[name] = reliability_response(
            da.values, probability, select_response(mcm_samples, spec).values, limits,
            mcm_failed=failed_attrs(mcm_samples)["n_failed"],
            name=name, units=da.attrs["units"],
            long_name=_describe_selection(spec, da.attrs["long_name"]),
            n_cells=sec["extreme_cells"], grid_margin=sec["grid_margin"],
            limiter=sec["limiter"], cfl=sec["cfl"], config=spec)
    return summary(details), details


def _run_pdem(job: Job) -> None:
    paths = job.paths("samples")
    ds = pdem_stage(job.config, job.wildcards["response"],
                    sample_batches(job.config, "pdem", paths, [job.wildcards["response"]]),
                    read_dataset(job.inputs["points"]), batch_wall_time(paths))
    job.write(ds, "density")


def _run_mcm(job: Job) -> None:
    paths = job.paths("samples")
    name = job.wildcards["response"]
    ds = mcm_stage(job.config, name, sample_batches(job.config, "mcm", paths, [name]),
                   batch_wall_time(paths))
    job.write(ds, "statistics")


def _run_compare(job: Job) -> None:
    from ..compare import to_frame

    names = list(job.config["responses"])
    pdem_ds = {n: read_dataset(p) for n, p in zip(names, job.inputs["pdem"], strict=True)}
    mcm_ds = {n: read_dataset(p) for n, p in zip(names, job.inputs["mcm"], strict=True)}
    summary, details = compare_stage(job.config, pdem_ds, mcm_ds)
    job.write(annotate(summary, title="PDEM against MCM"), "netcdf", groups=details)
    job.write_table(to_frame(list(details.values())), "csv")


def _run_reliability(job: Job) -> None:
    from ..reliability import to_frame

    summary, details = reliability_stage(
        job.config, sample_batches(job.config, "pdem", job.paths("pdem")),
        read_dataset(job.inputs["points"]),
        sample_batches(job.config, "mcm", job.paths("mcm")))
    job.write(annotate(summary, title="Failure probabilities of the code limits: PDEM "
                       "and MCM"), "netcdf", groups=details)
    job.write_table(to_frame(details), "csv")


def summary_stage(config: Mapping[str, Any], comparison: xr.Dataset,
                  densities: Mapping[str, Mapping[str, xr.Dataset]], sweep: xr.Dataset,
                  modes: xr.Dataset) -> Any:
    """Stage ``summary``: the paper's Section 4 numbers beside the run's
    (:func:`ttbpdem.summary.summary_table`, a DataFrame)."""
    from ..bridge import simply_supported_frequency
    from ..layout import wheelset_time
    from ..summary import summary_table

    b = config["bridge"]
    return summary_table(
        config["summary"], spectrum=config["irregularity"]["spectrum"],
        bridge_entry=wheelset_time(config, 1, 1, 0.0), comparison=comparison,
        densities=densities, sweep=sweep, modes=modes,
        resonance_speeds=list(np.atleast_1d(sweep.attrs["resonance_speeds_kmh"])),
        girder_frequency=float(simply_supported_frequency(
            b["E"] * b["I"], b["mass_per_length"], b["span_length"], 1)))


def summary_responses(section: Mapping[str, Any]) -> list[str]:
    """The responses the summary reads (``summary`` section), each once, in order."""
    keys = ("vehicle_displacement", "bridge_deflection", "vertical_acceleration",
            "lateral_acceleration")
    return list(dict.fromkeys(section[key] for key in keys if section[key] is not None))


def _run_summary(job: Job) -> None:
    from ..summary import SPECTRA

    section = job.config["summary"]
    names = summary_responses(section)
    own = SPECTRA.get(job.config["irregularity"]["spectrum"],
                      job.config["irregularity"]["spectrum"])
    densities = {own: dict(zip(names, map(read_dataset, job.paths("pdem")), strict=True))}
    if section["against"]:
        spectrum = section["against"]["spectrum"]
        densities[SPECTRA.get(spectrum, spectrum)] = dict(
            zip(names, map(read_dataset, job.paths("against")), strict=True))
    table = summary_stage(job.config, read_dataset(job.inputs["comparison"]), densities,
                          read_dataset(job.inputs["sweep"]),
                          read_dataset(job.inputs["deterministic"]))
    job.write_table(table, "csv")


#: The adapters of this family's stages, by stage name.
STAGES: dict[str, Callable[[Job], None]] = {
    "pdem": _run_pdem,
    "mcm": _run_mcm,
    "compare": _run_compare,
    "reliability": _run_reliability,
    "summary": _run_summary,
}

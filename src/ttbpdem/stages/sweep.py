"""Stages of the speed sweeps (:mod:`ttbpdem.sweep`, Yu & Mao 2017, Fig. 19), with their
adapters: the smooth track at every speed of ``speed_sweep.speeds_kmh`` (``speed_sweep``);
the PDEM points on their irregularities at one of those speeds (``random_sweep_speed``,
one job a speed, wildcard ``speed``), and the density of the dynamic coefficient at every
speed beside the smooth-track curve (``random_sweep``).
"""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping, Sequence
from typing import Any

import numpy as np
import xarray as xr

from ..storage import annotate, read_dataset
from ..sweep import coefficient_distribution, random_peak_deflection, speed_sweep
from .jobs import Job


def random_sweep_speed(config: Mapping[str, Any], speed_kmh: float,
                       irregularity_ds: xr.Dataset, threads: int,
                       contact_table: xr.Dataset | None = None) -> xr.Dataset:
    """Stage ``random_sweep_speed``: every PDEM point's largest mid-span deflection of
    each span with the train at ``speed_kmh`` on the point's irregularities.

    Returns
    -------
    xarray.Dataset
        ``peak_deflection(point, span)`` m and ``probability(point)``; attributes
        ``speed_kmh`` and ``wall_time_s``.
    """
    start = time.perf_counter()
    peaks = random_peak_deflection(config, speed_kmh, irregularity_ds, threads, contact_table)
    ds = xr.Dataset(
        {"peak_deflection": (("point", "span"), peaks, {
            "units": "m", "long_name": "largest mid-span deflection of the sample's crossing"}),
         "probability": ("point", irregularity_ds["probability"].values, {
             "units": "1", "long_name": "assigned probability of the point"})},
        coords={"point": irregularity_ds["point"],
                "span": ("span", np.arange(1, peaks.shape[1] + 1),
                         {"units": "1", "long_name": "span number"})},
        attrs={"speed_kmh": float(speed_kmh), "wall_time_s": time.perf_counter() - start})
    return annotate(ds, title=f"PDEM points' peak mid-span deflections at {speed_kmh:g} km/h")


def random_sweep(config: Mapping[str, Any], runs: Sequence[xr.Dataset], smooth: xr.Dataset
                 ) -> xr.Dataset:
    """Stage ``random_sweep``: the PDEM density of each span's dynamic coefficient at every
    speed (:func:`ttbpdem.sweep.coefficient_distribution`), its mean and
    ``random_sweep.quantile``, beside the smooth-track coefficient of ``speed_sweep``.

    Parameters
    ----------
    config : mapping
        Validated configuration (``random_sweep``, ``pdem``).
    runs : sequence of Dataset
        :func:`random_sweep_speed`'s, one a speed, in any order.
    smooth : Dataset
        The ``speed_sweep`` stage's (its static deflection is the reference).
    """
    runs = sorted(runs, key=lambda ds: ds.attrs["speed_kmh"])
    speeds = np.array([ds.attrs["speed_kmh"] for ds in runs])
    q, sec = float(config["random_sweep"]["quantile"]), config["pdem"]
    static = smooth["static_deflection"].values
    parts = [coefficient_distribution(ds["peak_deflection"].values, ds["probability"].values,
                                      static, q, n_cells=int(sec["extreme_cells"]),
                                      grid_margin=float(sec["grid_margin"]),
                                      limiter=sec["limiter"], cfl=float(sec["cfl"]))
             for ds in runs]

    def stacked(key: str) -> np.ndarray:
        return np.stack([part[key] for part in parts])

    coefficient = "dynamic coefficient (largest dynamic over largest static deflection)"
    level = f"{100 * q:g} %"
    ds = xr.Dataset(
        {
            "mean": (("speed", "span"), stacked("mean"), {
                "units": "1", "long_name": f"PDEM mean of the {coefficient}"}),
            "std": (("speed", "span"), stacked("std"), {
                "units": "1", "long_name": f"PDEM standard deviation of the {coefficient}"}),
            "quantile": (("speed", "span"), stacked("quantile"), {
                "units": "1", "long_name": f"PDEM {level} quantile of the {coefficient}"}),
            "point_mean": (("speed", "span"), stacked("point_mean"), {
                "units": "1", "long_name": f"the points' weighted mean of the {coefficient}"}),
            "point_min": (("speed", "span"), np.stack(
                [ds["peak_deflection"].min("point").values for ds in runs]) / static, {
                "units": "1", "long_name": f"smallest {coefficient} of the points"}),
            "point_max": (("speed", "span"), np.stack(
                [ds["peak_deflection"].max("point").values for ds in runs]) / static, {
                "units": "1", "long_name": f"largest {coefficient} of the points"}),
            "pdf": (("speed", "span", "cell"), stacked("pdf"), {
                "units": "1", "long_name": f"PDEM density of the {coefficient} (equivalent "
                "extreme-value event)"}),
            "smooth": (("speed", "span"),
                       smooth["dynamic_coefficient"].sel(speed=speeds).values, {
                           "units": "1", "long_name": f"{coefficient} on the smooth track"}),
            "static_deflection": smooth["static_deflection"],
        },
        coords={"speed": ("speed", speeds, {"units": "km h-1", "long_name": "train speed"}),
                "span": smooth["span"],
                "coefficient": (("speed", "span", "cell"), stacked("grid"), {
                    "units": "1", "long_name": f"{coefficient} (cell centre)"})},
        attrs={"quantile": q, "n_points": int(runs[0].sizes["point"]),
               "resonance_speeds_kmh": smooth.attrs["resonance_speeds_kmh"],
               "wall_time_s": float(sum(ds.attrs["wall_time_s"] for ds in runs))})
    return annotate(ds, title="Dynamic coefficient of the mid-span deflection on the random "
                    "track against speed (PDEM)")


def _run_speed_sweep(job: Job) -> None:
    from ..figures.sweep import plot_speed_sweep

    config = job.config
    ds = speed_sweep(config, np.asarray(config["speed_sweep"]["speeds_kmh"]), job.threads,
                     config["dask"]["scheduler_address"], job.contact_table())
    job.write(annotate(ds, title="Speed sweep on a smooth track"), "sweep")
    plot_speed_sweep(ds, job.outputs["figure"])


def _run_random_sweep_speed(job: Job) -> None:
    job.write(random_sweep_speed(job.config, float(job.wildcards["speed"]),
                                 read_dataset(job.inputs["irregularities"]), job.threads,
                                 job.contact_table()), "peaks")


def _run_random_sweep(job: Job) -> None:
    from ..figures.sweep import plot_random_sweep

    ds = random_sweep(job.config, [read_dataset(p) for p in job.paths("peaks")],
                      read_dataset(job.inputs["sweep"]))
    job.write(ds, "sweep")
    plot_random_sweep(ds, job.outputs["figure"])


#: The adapters of this family's stages, by stage name.
STAGES: dict[str, Callable[[Job], None]] = {
    "speed_sweep": _run_speed_sweep,
    "random_sweep_speed": _run_random_sweep_speed,
    "random_sweep": _run_random_sweep,
}

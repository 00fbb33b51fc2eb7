"""Stages that run the model: the contact table (``contact_table``, its figures
``contact_figures``), the sample batches (``simulate``) and the smooth-track run with its
static reference and modes (``deterministic``), with their adapters. The speed sweeps are
:mod:`.sweep`'s.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

from ..storage import annotate, read_dataset
from .jobs import Job


def simulate_batch(config: Mapping[str, Any], irregularity_ds: xr.Dataset, batch: int,
                   threads: int, contact_table: xr.Dataset | None = None) -> xr.Dataset:
    """Stage ``simulate``: batch number ``batch`` of a sample set's irregularities
    (``contact_table``: the ``contact_table`` stage's output, for the spatial model)."""
    from ..batch import batch_slices
    from ..batch import simulate_batch as run_batch

    slices = batch_slices(irregularity_ds.sizes["point"], int(config["dask"]["batch_size"]))
    if not 0 <= batch < len(slices):
        raise ValueError(f"batch must be in [0, {len(slices) - 1}], got {batch}")
    start = time.perf_counter()
    ds = run_batch(config, irregularity_ds.isel(point=slices[batch]), threads, contact_table)
    ds.attrs.update({"batch": batch, "wall_time_s": time.perf_counter() - start,
                     "threads": threads})
    return annotate(ds, title="Train-track-bridge response samples")


def _deck_dataset(config: Mapping[str, Any]) -> xr.Dataset:
    """The deck's mass split and closed-form span frequencies
    (:func:`ttbpdem.totals.deck_masses`) as CF variables."""
    from ..totals import deck_masses

    masses = deck_masses(config)
    long_names = {
        "deck_mass_per_length": "mass per metre of the whole deck (bridge.mass_per_length)",
        "track_mass_per_length": "modelled track mass per metre on the bridge (rails, layers)",
        "girder_mass_per_length": "girder's own mass per metre: deck less modelled track",
        "girder_alone_frequencies": "closed-form span frequency with the girder's own mass",
        "frequencies_with_track": "closed-form span frequency with the deck mass",
    }
    data = {}
    for name, q in masses.items():
        dims = ("bending",) if np.ndim(q.value) else ()
        data[name] = (dims, np.asarray(q.value), {"units": q.units, "long_name": long_names[name],
                                                   "comment": q.source})
    n = len(masses["frequencies_with_track"].value)
    bending = ("bending", np.arange(1, n + 1), {"units": "1",
                                                "long_name": "bending mode of a span"})
    return xr.Dataset(data, coords={"bending": bending})


def deterministic(config: Mapping[str, Any], contact_table: xr.Dataset | None = None
                  ) -> xr.Dataset:
    """Stage ``deterministic``: the smooth-track run, its static reference and the
    model's first modes.

    Returns
    -------
    xarray.Dataset
        The run's responses (one sample of ``samples/*.nc``); ``static_deflection(span)``
        (m, the largest static mid-span deflection as the train crawls over,
        :func:`ttbpdem.sweep.static_peak_deflection`), ``dynamic_coefficient(span)``
        (largest dynamic over largest static deflection), ``static_wheel_load(vehicle,
        wheelset)`` (N, half the wheelset's static load); the first
        ``deterministic.n_modes`` modes of the track and bridge
        (the model's :meth:`~ttbpdem.models.TrainTrackModel.modes`, as
        :func:`ttbpdem.modes.modes_dataset` without the shapes); the deck mass split
        and closed-form span frequencies (:func:`ttbpdem.totals.deck_masses`);
        attribute ``wall_time_s``.
    """
    from ..batch import samples_dataset
    from ..models import get
    from ..modes import modes_dataset
    from ..sweep import static_peak_deflection

    start = time.perf_counter()
    name = config["simulation"]["model"]
    kind = get(name)
    model = kind.build(config, contact_table)
    ds = samples_dataset([kind.simulate(model, None, None)], np.array([0]), name)
    ds = ds.isel(point=0).drop_vars("failure")
    static = static_peak_deflection(config, model=model)
    ds["static_deflection"] = ("span", static, {
        "units": "m", "long_name": "largest static mid-span deflection under the train"})
    ds["dynamic_coefficient"] = ("span", ds["bridge_midspan_deflection"].max("time").values
                                 / static, {"units": "1", "long_name": "dynamic coefficient "
                                            "(largest dynamic over largest static deflection)"})
    ds["static_wheel_load"] = (("vehicle", "wheelset"),
                               0.5 * model.static_loads.reshape(model.n_vehicles, -1),
                               {"units": "N", "long_name": "static load of each wheel (half "
                                "its wheelset's, the wheelsets held level)"})
    modes = kind.modes(model, int(config["deterministic"]["n_modes"]))
    ds = xr.merge([ds, modes_dataset(modes, shapes=False), _deck_dataset(config)],
                  combine_attrs="override")
    ds.attrs["wall_time_s"] = time.perf_counter() - start
    return annotate(ds, title="Smooth-track (deterministic) response, static reference "
                    "and modes")


def _run_contact_table(job: Job) -> None:
    from ..contact.table import contact_table

    job.write(contact_table(job.config["contact"]), "table")


def _run_contact_figures(job: Job) -> None:
    from ..figures.contact import plot_contact_table

    plot_contact_table(read_dataset(job.inputs["table"]), Path(job.outputs["profiles"]).parent)


def _run_simulate(job: Job) -> None:
    ds = simulate_batch(job.config, read_dataset(job.inputs["irregularities"]),
                        int(job.wildcards["batch"]), job.threads, job.contact_table())
    job.write(ds, "samples")


def _run_deterministic(job: Job) -> None:
    job.write(deterministic(job.config, job.contact_table()), "response")


#: The adapters of this family's stages, by stage name.
STAGES: dict[str, Callable[[Job], None]] = {
    "contact_table": _run_contact_table,
    "contact_figures": _run_contact_figures,
    "simulate": _run_simulate,
    "deterministic": _run_deterministic,
}

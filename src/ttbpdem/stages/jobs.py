"""What a stage's adapter is given: one run of a stage (:class:`Job`), its files, and
the configured responses of its sample batches.

Each stage family's adapter (``_run_<stage>``) reads its inputs and writes its outputs
through the job, its outputs carrying the job's provenance
(:func:`ttbpdem.stages.runner.provenance`). Nothing here knows the stages, so a stage's
code hash covers this module and no other family's code
(:func:`ttbpdem.stages.params.stage_code`).
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd
import xarray as xr

from ..storage import (
    FAILURE,
    SampleFailure,
    open_batches,
    read_attributes,
    read_dataset,
    write_csv,
    write_dataset,
)


def input_paths(value: str | Iterable[str]) -> list[str]:
    """The paths of an input: one path, or a list of them."""
    return [value] if isinstance(value, str) else list(value)


@dataclass(frozen=True)
class Job:
    """One run of a stage.

    Attributes
    ----------
    config : mapping
        What the stage is given of the config (:func:`ttbpdem.stages.params.stage_config`).
    inputs, outputs : mapping
        Named file paths (an input may be a list of paths).
    threads : int
    wildcards : mapping
    provenance : mapping
        Attributes of every output file (:func:`ttbpdem.stages.runner.provenance`).
    """

    config: Mapping[str, Any]
    inputs: Mapping[str, Any]
    outputs: Mapping[str, str]
    threads: int
    wildcards: Mapping[str, str]
    provenance: Mapping[str, str]

    def paths(self, key: str) -> list[str]:
        """The paths of input ``key`` (:func:`input_paths`)."""
        return input_paths(self.inputs[key])

    def write(self, ds: xr.Dataset, key: str,
              groups: Mapping[str, xr.Dataset] | None = None) -> None:
        """Write ``ds`` (and netCDF ``groups``) with the provenance to output ``key``."""
        write_dataset(ds.assign_attrs(self.provenance), self.outputs[key], groups)

    def write_table(self, frame: pd.DataFrame, key: str) -> None:
        """Write ``frame`` to CSV output ``key``, the provenance in ``# key: value``
        lines above the header (``pandas.read_csv(path, comment="#")``)."""
        write_csv(frame, self.outputs[key], self.provenance)

    def contact_table(self) -> xr.Dataset | None:
        """The contact table of input ``contact`` (a model that uses one), or None."""
        paths = self.paths("contact") if "contact" in self.inputs else []
        return read_dataset(paths[0]) if paths else None


def batch_wall_time(paths: Sequence[str]) -> float:
    """Total simulation wall time of a set of batch files (their ``wall_time_s``), s."""
    return sum((float(read_attributes(path)["wall_time_s"]) for path in paths), 0.0)


#: The dimensions a response selects one index of (``responses.NAME.span`` ...).
SELECTED_DIMS = ("span", "vehicle", "wheelset", "side")


def response_subset(samples: xr.Dataset, specs: Iterable[Mapping[str, Any]]) -> xr.Dataset:
    """The part of a sample set that the responses ``specs`` read: their variables, cut
    to the indices the responses select along ``span``, ``vehicle``, ``wheelset`` and
    ``side`` (the dimensions kept, so :func:`select_response` works on the part as on
    the whole set; one set of indices a dimension, so the variables stay aligned).
    Lazy where ``samples`` is."""
    specs = list(specs)
    index: dict[str, list[Any]] = {}
    for spec in specs:
        for dim in SELECTED_DIMS:
            if dim in spec and spec[dim] not in index.setdefault(dim, []):
                index[dim].append(spec[dim])
    part = samples[list(dict.fromkeys(spec["variable"] for spec in specs))]
    return part.sel({dim: values for dim, values in index.items() if dim in part.dims})


def sample_batches(config: Mapping[str, Any], sampleset: str, paths: Sequence[str],
                   responses: Iterable[str] | None = None) -> xr.Dataset:
    """The batch files ``paths`` of sample set ``sampleset``, checked to tile its
    configured size (:func:`ttbpdem.storage.open_batches`): ``points.n_points`` for
    ``pdem``, ``points.mcm.n_samples`` for ``mcm``; of those, the samples that ran
    (:func:`ran_samples`: failed MCM samples dropped and named in the attributes, a
    failed PDEM point an error).

    Only what the configured ``responses`` (default: all of ``config["responses"]``)
    read is loaded (:func:`response_subset`): the batches of the paper's 9999 MCM
    samples hold about 12 GB of series, the few a stage reads a small part of it.
    """
    sec = config["points"]
    n = sec["n_points"] if sampleset == "pdem" else sec["mcm"]["n_samples"]
    names = config["responses"] if responses is None else responses
    specs = [config["responses"][name] for name in names]
    samples = open_batches(paths, n_points=int(n), select=lambda samples: response_subset(
        samples, specs).assign({FAILURE: samples[FAILURE]}))
    return ran_samples(samples, sampleset)


#: The attributes in which :func:`ran_samples` names the failed samples it dropped.
FAILED_ATTRS = ("n_failed", "failed_points", "failures")


def ran_samples(samples: xr.Dataset, sampleset: str) -> xr.Dataset:
    """The samples of a sample set that ran, without its ``failure`` variable.

    A batch written with ``simulation.on_failure: record`` names its failed samples in
    its ``failure`` variable (:func:`ttbpdem.batch.samples_dataset`). Failed MCM samples
    are dropped, and the result's attributes name them (:data:`FAILED_ATTRS`):
    ``n_failed``, ``failed_points`` (their indices) and ``failures`` (a line ``point N:
    why`` each); the stages carry them into their outputs (:func:`failed_attrs`). PDEM
    needs every representative point: their probabilities partition the random space,
    and a point left out would take its share with it.

    Raises
    ------
    SampleFailure
        If a ``pdem`` point failed, naming each and why.
    """
    failure = samples[FAILURE].values.astype(str)
    kept = samples.drop_vars(FAILURE)
    failed = failure != ""
    kept.attrs["n_failed"] = int(failed.sum())
    if not failed.any():
        return kept
    points = kept["point"].values[failed]
    lines = [f"point {p}: {why}" for p, why in zip(points, failure[failed], strict=True)]
    if sampleset == "pdem":
        raise SampleFailure(
            f"{len(lines)} of {failure.size} representative points failed in their "
            f"simulation, recorded in their batches (simulation.on_failure: record); PDEM "
            f"needs every point (their probabilities partition the random space): rerun "
            f"them (a shorter simulation.dt) or take another point set:\n  "
            + "\n  ".join(lines))
    kept = kept.isel(point=~failed)
    kept.attrs.update(failed_points=points.astype(np.int64), failures="\n".join(lines))
    return kept


def failed_attrs(samples: xr.Dataset) -> dict[str, Any]:
    """The attributes of :func:`ran_samples` that name the failed samples, to carry
    into a stage's output (``n_failed`` 0 where none failed)."""
    return {"n_failed": 0, **{k: samples.attrs[k] for k in FAILED_ATTRS if k in samples.attrs}}


def select_response(samples: xr.Dataset, spec: Mapping[str, Any]) -> xr.DataArray:
    """The (point, time) series of one configured response (``responses.NAME``)."""
    index = {k: spec[k] for k in SELECTED_DIMS if k in spec}
    return samples[spec["variable"]].sel(index).transpose("point", "time")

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

import pandas as pd
import xarray as xr

from ..storage import open_batches, read_attributes, read_dataset, write_csv, write_dataset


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


def sample_batches(config: Mapping[str, Any], sampleset: str,
                   paths: Sequence[str]) -> xr.Dataset:
    """The batch files ``paths`` of sample set ``sampleset``, checked to tile its
    configured size (:func:`ttbpdem.storage.open_batches`): ``points.n_points`` for
    ``pdem``, ``points.mcm.n_samples`` for ``mcm``."""
    sec = config["points"]
    n = sec["n_points"] if sampleset == "pdem" else sec["mcm"]["n_samples"]
    return open_batches(paths, n_points=int(n))


def select_response(samples: xr.Dataset, spec: Mapping[str, Any]) -> xr.DataArray:
    """The (point, time) series of one configured response (``responses.NAME``)."""
    index = {k: spec[k] for k in ("span", "vehicle", "wheelset", "side") if k in spec}
    return samples[spec["variable"]].sel(index).transpose("point", "time")

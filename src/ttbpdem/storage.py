"""netCDF input/output with CF attributes, provenance and atomic writes.

Every intermediate of the pipeline is an :class:`xarray.Dataset` written here. A
file is first written to ``NAME.tmp`` in the same folder and then moved into place
with :func:`os.replace`, so an interrupted run never leaves a truncated file that a
rerun would mistake for a finished one.
"""

from __future__ import annotations

import datetime as _dt
import hashlib
import json
import os
import re
import shlex
from collections.abc import Callable, Iterator, Mapping, Sequence
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import xarray as xr

from . import __version__

ENGINE = "netcdf4"
_COMPRESSION = {"zlib": True, "complevel": 4, "shuffle": True}


def config_hash(config: Mapping[str, Any]) -> str:
    """Return a short SHA-256 hash of a configuration mapping.

    Parameters
    ----------
    config : mapping
        Any JSON-serialisable configuration (a section or the whole config).

    Returns
    -------
    str
        The first 16 hexadecimal digits of the hash of the canonical JSON form.
    """
    text = json.dumps(config, sort_keys=True, default=str)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def annotate(
    ds: xr.Dataset, *, title: str, config: Mapping[str, Any] | None = None
) -> xr.Dataset:
    """Add CF-1.11 global attributes and provenance to a dataset (returns a copy).

    Raises
    ------
    ValueError
        If a data variable or coordinate with numeric values lacks ``units`` or
        ``long_name`` (the data contract of DESIGN.md).
    """
    out = ds.copy()
    missing = [
        str(name)
        for name, var in {**out.data_vars, **out.coords}.items()
        if var.dtype.kind in "fiu"
        and not ({"units", "long_name"} <= set(var.attrs) or "flag_values" in var.attrs)
    ]
    if missing:
        raise ValueError(f"variables without 'units' and 'long_name' attributes: {missing}")
    out.attrs.update(
        {
            "Conventions": "CF-1.11",
            "title": title,
            "source": f"ttbpdem {__version__}",
            "history": f"{_dt.datetime.now(_dt.timezone.utc).isoformat(timespec='seconds')}"
            f" created by ttbpdem {__version__}",
            "references": "Yu Z., Mao J. (2017) Probability analysis of train-track-bridge "
            "interactions using a random wheel/rail contact model. Eng. Struct. 144, 120-138.",
        }
    )
    if config is not None:
        out.attrs["config_hash"] = config_hash(config)
    return out


def _encoding(ds: xr.Dataset) -> dict[str, dict[str, Any]]:
    return {str(name): dict(_COMPRESSION) for name, var in ds.variables.items()
            if var.dtype.kind in "fiu" and var.ndim > 0}


@contextmanager
def _atomic(path: Path) -> Iterator[Path]:
    """A temporary ``path.tmp`` to write, renamed onto ``path`` when the block ends
    without error and removed otherwise: an interrupted write leaves no file that
    looks finished."""
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp")
    try:
        yield tmp
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()


def write_dataset(ds: xr.Dataset, path: str | os.PathLike[str],
                  groups: Mapping[str, xr.Dataset] | None = None) -> Path:
    """Write ``ds`` to ``path`` atomically (``path.tmp`` then :func:`os.replace`).

    Floating-point and integer variables are compressed (zlib level 4 with shuffle).

    Parameters
    ----------
    ds : Dataset
        The root group.
    path : path
    groups : mapping of str to Dataset, optional
        netCDF4 groups written under the root (e.g. one per response, when their
        variables have different units).

    Returns
    -------
    pathlib.Path
        The path written.
    """
    path = Path(path)
    with _atomic(path) as tmp:
        ds.to_netcdf(tmp, engine=ENGINE, encoding=_encoding(ds))
        for name, group in (groups or {}).items():
            group.to_netcdf(tmp, mode="a", group=name, engine=ENGINE,
                            encoding=_encoding(group))
    return path


#: The rule that writes each results file (by name, or by folder for per-batch and
#: per-response files): named in the message about a file that cannot be read.
_RULE_OF_FILE = {"points.nc": "points", "mcm_points.nc": "mcm_points",
                 "irregularities.nc": "irregularities",
                 "mcm_irregularities.nc": "mcm_irregularities",
                 "contact_table.nc": "contact_table", "deterministic.nc": "deterministic",
                 "speed_sweep.nc": "speed_sweep", "comparison.nc": "compare",
                 "reliability.nc": "reliability"}
_RULE_OF_FOLDER = {"pdem": "pdem", "mcm": "mcm"}
_BATCH_NAME = re.compile(r"batch-(\d+)\.nc$")


class UnreadableFileError(OSError):
    """A netCDF file that cannot be read (truncated or corrupt); the message names it
    and the command that re-creates it (:func:`repair_command`)."""


class BatchMismatchError(ValueError):
    """Batch files whose points do not tile their sample set; the message names them."""


class SampleFailure(RuntimeError):
    """One or more samples failed in their simulation; the message names each one and why."""


#: The batch files' variable that says why a sample failed (``""``: it ran), with
#: ``simulation.on_failure: record`` (:func:`ttbpdem.batch.samples_dataset`).
FAILURE = "failure"


def _with_failure(ds: xr.Dataset) -> xr.Dataset:
    """A batch file's dataset with its :data:`FAILURE` variable (all ran where it has
    none: a file written before the variable was)."""
    if FAILURE in ds:    # loaded: dask cannot chunk strings, and it is one per sample
        return ds.assign({FAILURE: ds[FAILURE].load()})
    return ds.assign({FAILURE: ("point", np.full(ds.sizes["point"], "", dtype=object),
                                {"long_name": "why the sample failed (empty: it ran)"})})


def write_csv(frame: pd.DataFrame, path: str | os.PathLike[str],
              comments: Mapping[str, Any] | None = None) -> Path:
    """Write ``frame`` to CSV at ``path`` atomically, ``comments`` (the provenance) as
    ``# key: value`` lines above the header: read it back with
    ``pandas.read_csv(path, comment="#")``.

    Returns
    -------
    pathlib.Path
        The path written.
    """
    path = Path(path)
    with _atomic(path) as tmp, open(tmp, "w", newline="") as fh:
        fh.writelines(f"# {key}: {value}\n" for key, value in (comments or {}).items())
        frame.to_csv(fh, index=False)
    return path


def producing_rule(path: str | os.PathLike[str]) -> str | None:
    """The Snakemake rule that writes a results file, from its name (None: unknown)."""
    path = Path(path)
    if _BATCH_NAME.search(path.name) and path.parent.parent.name == "samples":
        return "simulate"
    return _RULE_OF_FILE.get(path.name, _RULE_OF_FOLDER.get(path.parent.name))


def repair_command(paths: Sequence[str | os.PathLike[str]]) -> str:
    """How to re-create results files and everything made from them, as a message says it.

    Deleting a file does not do it: while the files made from it exist, Snakemake has
    nothing to do. ``--forcerun PATH ...`` added to the command of the run re-creates
    each ``PATH`` and re-runs what reads it.

    Parameters
    ----------
    paths : sequence of path
        The files, as the rules name them (the stage's input paths).

    Returns
    -------
    str
        ``run the snakemake command that stopped with `--forcerun PATH ...` added``.
    """
    files = " ".join(shlex.quote(str(p)) for p in paths)
    return f"run the snakemake command that stopped with `--forcerun {files}` added"


def _unreadable(path: str | os.PathLike[str], err: BaseException) -> UnreadableFileError:
    rule = producing_rule(path)
    repair = (f"re-create it (rule {rule}) and what was made from it: "
              f"{repair_command([path])}" if rule else "re-create it")
    return UnreadableFileError(
        f"{path}: unreadable netCDF file ({err}); it is truncated or corrupt (a copy "
        f"or a write from outside the workflow?): {repair}")


def _is_damage(err: BaseException) -> bool:
    """Whether ``err`` is the netCDF library's answer to a damaged file.

    netCDF4 raises ``OSError`` (opening), ``RuntimeError`` (reading data) or
    ``AttributeError`` (reading an attribute), each with the library's message, which
    starts with ``NetCDF:`` (``NetCDF: HDF error``, ``NetCDF: Unknown file format``);
    bit flips and truncations of the pipeline's files gave no other. Any other error,
    a missing file included, is not damage.
    """
    text = err.strerror if isinstance(err, OSError) and err.strerror else str(err)
    return text.startswith("NetCDF:")


@contextmanager
def _reading(path: str | os.PathLike[str]) -> Iterator[None]:
    """Turn the engine's error on a damaged file into one that names the file and its
    repair (:class:`UnreadableFileError`)."""
    try:
        yield
    except (OSError, RuntimeError, AttributeError) as err:
        if not _is_damage(err):
            raise
        raise _unreadable(path, err) from err


def read_attributes(path: str | os.PathLike[str]) -> dict[str, Any]:
    """The global attributes of a netCDF file (its header only).

    Raises
    ------
    UnreadableFileError
        If the file is truncated or corrupt (naming it and its repair).
    """
    with _reading(path), xr.open_dataset(path, engine=ENGINE) as ds:
        return dict(ds.attrs)


def read_dataset(path: str | os.PathLike[str], group: str | None = None) -> xr.Dataset:
    """Read a whole netCDF file (or its ``group``) into memory and close it.

    Raises
    ------
    UnreadableFileError
        If the file is truncated or corrupt (naming it and its repair).
    """
    with _reading(path), xr.open_dataset(path, engine=ENGINE, group=group) as ds:
        return ds.load()


def check_batch_points(names: Sequence[str], points: Sequence[np.ndarray],
                       batches: Sequence[int | None], n_points: int | None = None) -> None:
    """Check that batch files tile their sample set, ``0 .. n_points - 1``, in order.

    Parameters
    ----------
    names : sequence of str
        The files, in batch order (``batch-0000.nc``, ``batch-0001.nc``, ...).
    points : sequence of arrays of int
        The ``point`` indices each file holds.
    batches : sequence of int or None
        The batch number each file says it holds (its ``batch`` attribute; None: none).
    n_points : int, optional
        The size of the sample set (points.n_points or points.mcm.n_samples).

    Raises
    ------
    BatchMismatchError
        If a file repeats or skips a point, holds another batch than its name says
        (a copy of another batch file), overlaps or leaves a gap to its predecessor, or
        the files hold another number of points than the sample set; it names the files
        and the command that re-creates the wrong ones (:func:`repair_command`).
    """
    start = 0
    for k, (name, pts, batch) in enumerate(zip(names, points, batches, strict=True)):
        pts = np.asarray(pts)
        match = _BATCH_NAME.search(name)
        number = int(match[1]) if match else k
        if batch is not None and batch != number:
            raise _mismatch(f"{name} holds batch {batch}, not batch {number} (a copy of "
                            f"batch {batch}'s file?)", [name])
        if pts.size == 0 or np.any(np.diff(pts) != 1):
            raise _mismatch(f"{name}: its points are not unique and contiguous "
                            f"({_ranges(pts)})", [name])
        if pts[0] != start:
            other = [n for n, p in zip(names, points, strict=True)
                     if n != name and np.isin(pts, p).any()]
            what = f"overlaps {', '.join(other)}" if other else f"leaves points from {start} out"
            raise _mismatch(f"{name} holds points {_ranges(pts)}, expected to start at "
                            f"{start}: it {what}", [*names[max(k - 1, 0):k], name, *other])
        start = int(pts[-1]) + 1
    if n_points is not None and start != n_points:
        raise _mismatch(f"the batch files {names[0]} .. {names[-1]} hold points "
                        f"0-{start - 1}, but the sample set has {n_points} points (files of "
                        f"another sample set or config?)", names)


def _mismatch(what: str, wrong: Sequence[str]) -> BatchMismatchError:
    """The error naming what is wrong and the command that re-creates the files ``wrong``."""
    wrong = list(dict.fromkeys(wrong))
    them = "it" if len(wrong) == 1 else "them"
    return BatchMismatchError(f"{what}: re-create {them} and what was made from {them}: "
                              f"{repair_command(wrong)}")


def _ranges(points: np.ndarray) -> str:
    """``"0-9"`` for a contiguous run, else the first few indices."""
    if points.size and np.array_equal(points, np.arange(points[0], points[0] + points.size)):
        return f"{points[0]}-{points[-1]}"
    return f"{', '.join(str(p) for p in points[:6])}{', ...' if points.size > 6 else ''}"


def _batch_index(path: str) -> tuple[np.ndarray, int | None]:
    """The point indices of a batch file and the batch number it says it holds."""
    with _reading(path), xr.open_dataset(path, engine=ENGINE) as ds:
        batch = ds.attrs.get("batch")
        return ds["point"].values, None if batch is None else int(batch)


def open_batches(paths: Sequence[str | os.PathLike[str]], n_points: int | None = None,
                 select: Callable[[xr.Dataset], xr.Dataset] | None = None) -> xr.Dataset:
    """Concatenate per-batch sample files along ``point`` (loaded into memory).

    Parameters
    ----------
    paths : sequence of path
        The batch files of one sample set (``samples/SET/batch-NNNN.nc``).
    n_points : int, optional
        The size of the sample set, checked against the points the files hold.
    select : callable, optional
        Applied to the files' lazily opened concatenation (with its :data:`FAILURE`
        variable, all empty where a file has none) before it is loaded, so that only
        what it keeps is held in memory (e.g. :func:`ttbpdem.stages.jobs.response_subset`):
        a run's batches hold every output variable of every vehicle and wheel, which for
        the paper's 9999 samples is many times the memory of the series a stage reads.

    Raises
    ------
    BatchMismatchError
        If the files do not tile the sample set (:func:`check_batch_points`).
    UnreadableFileError
        If a file is truncated or corrupt.
    """
    names = sorted(str(p) for p in paths)
    index = [_batch_index(name) for name in names]
    check_batch_points(names, [pts for pts, _ in index], [b for _, b in index], n_points)
    try:
        with xr.open_mfdataset(
            names,
            combine="nested",
            concat_dim="point",
            data_vars="minimal",
            coords="minimal",
            compat="override",
            join="override",
            engine=ENGINE,
            preprocess=_with_failure,
        ) as ds:
            return (ds if select is None else select(ds)).load()
    except (OSError, RuntimeError, AttributeError) as err:
        if _is_damage(err):  # a file whose header reads but whose data do not: which one?
            for name in names:
                read_dataset(name)  # raises UnreadableFileError naming the file
        raise

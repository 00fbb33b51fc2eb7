"""Run a batch of deterministic simulations, one per sample, spread over Dask workers.

A batch is one Snakemake job. Inside it, the samples go, in groups of the model's
``group_size`` (both models run four in one time loop), to a Dask ``LocalCluster``
of single-threaded worker processes (or to an existing scheduler whose address
the config gives); ``threads == 1`` runs them serially in-process. Results are
gathered and written by the main process only, and do not depend on the batch
size or the worker count: each sample is a pure function of its irregularity.
"""

from __future__ import annotations

import logging
import os
import sys
import warnings
from collections.abc import Callable, Mapping, Sequence
from concurrent.futures import CancelledError
from contextlib import ExitStack
from typing import Any

import numpy as np
import xarray as xr
from tqdm.auto import tqdm

from .models import build, get, responses
from .storage import FAILURE, SampleFailure

#: Environment variables that pin BLAS / OpenMP / numba to one thread per worker.
SINGLE_THREAD_ENV = {name: "1" for name in (
    "OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "NUMBA_NUM_THREADS",
    "NUMEXPR_NUM_THREADS", "VECLIB_MAXIMUM_THREADS")}

#: Seconds to wait for an existing scheduler and its first worker.
CLUSTER_TIMEOUT_S = 60.0


class ClusterError(RuntimeError):
    """The Dask cluster cannot run the batch: no scheduler, no worker, workers lost."""


def failure_message(err: BaseException) -> str:
    """How a failed sample is reported: ``"SimulationDiverged: ..."``."""
    return f"{type(err).__name__}: {err}"


def attempt_samples(model: Any, x: np.ndarray | None,
                    rails: Sequence[Mapping[str, np.ndarray] | None]) -> list[Any]:
    """Run samples on one grid ``x`` together (the function Dask workers run): the
    model's ``simulate_samples``, which runs :attr:`~ttbpdem.models.TrainTrackModel.
    group_size` at once. Each sample's result dict, or its failure's
    :func:`failure_message` instead of an exception. ``model`` comes from
    :func:`ttbpdem.models.build`; the model it was built by (``model.model_name``) runs
    it."""
    try:
        out = get(model.model_name).simulate_samples(model, x, rails)
    except Exception as err:  # noqa: BLE001 - every failure is reported by sample name
        return [failure_message(err)] * len(rails)
    return [failure_message(r) if isinstance(r, Exception) else r for r in out]


def map_samples(func: Callable[..., Any], model: Any, args: Sequence[tuple[Any, ...]],
                threads: int, scheduler_address: str | None = None,
                desc: str = "samples", dashboard: bool = False,
                timeout: float = CLUSTER_TIMEOUT_S) -> list[Any]:
    """Evaluate ``func(model, *a)`` for every ``a`` in ``args``, in order.

    Parameters
    ----------
    func : callable
        Importable from :mod:`ttbpdem` (Dask workers re-import it).
    model : object
        Sent once to every worker (a model, or any picklable first argument).
    args : sequence of tuples
        Per-sample arguments.
    threads : int
        Worker processes of the local cluster (1: serial, no Dask).
    scheduler_address : str, optional
        Use this running Dask scheduler (``dask.scheduler_address``) instead of a
        local cluster.
    desc : str
        Label of the progress bar.
    dashboard : bool
        Open the local cluster's dashboard on 127.0.0.1 (``dask.dashboard``); without
        it the cluster serves no HTTP pages.
    timeout : float
        Seconds to wait for the scheduler at ``scheduler_address`` and its first
        worker.

    Raises
    ------
    ClusterError
        If no scheduler answers at ``scheduler_address``, it has no worker, or the
        workers are lost during the batch.
    """
    if threads < 1:
        raise ValueError(f"threads must be >= 1, got {threads}")
    if threads == 1 and scheduler_address is None:
        return [func(model, *a) for a in tqdm(args, desc=desc, mininterval=2.0)]
    from distributed import KilledWorker, as_completed

    os.environ.update(SINGLE_THREAD_ENV)  # inherited by the spawned worker processes
    with ExitStack() as stack:
        if scheduler_address is None:
            client = _local_client(stack, threads, dashboard)
            where = "the local Dask cluster"
        else:
            client = _remote_client(stack, scheduler_address, timeout)
            where = f"the Dask scheduler at {scheduler_address}"
        remote_model = client.scatter(model, broadcast=True)
        futures = [client.submit(func, remote_model, *a, pure=False) for a in args]
        index = {f.key: i for i, f in enumerate(futures)}
        results: list[Any] = [None] * len(futures)
        done = 0
        try:
            for fut in tqdm(as_completed(futures), total=len(futures), desc=desc,
                            mininterval=2.0):
                results[index[fut.key]] = fut.result()
                done += 1
        except (CancelledError, KilledWorker) as err:
            raise ClusterError(
                f"{where} lost its workers after {done} of {len(futures)} samples "
                f"({type(err).__name__}: {err}): the workers died (killed, or out of "
                f"memory?) and the model sent to them with them; start workers and run the "
                f"job again") from err
        return results


def _local_client(stack: ExitStack, threads: int, dashboard: bool) -> Any:
    """A client of a new ``LocalCluster`` on 127.0.0.1, closed with ``stack``.

    Without ``dashboard`` the scheduler's HTTP server (which Dask always starts, on
    port 8787 by default) binds to a free loopback port and serves no route.
    """
    import dask
    from distributed import Client, LocalCluster

    if dashboard:
        options: dict[str, Any] = {"dashboard_address": "127.0.0.1:8787"}
    else:
        stack.enter_context(dask.config.set({"distributed.scheduler.http.routes": [],
                                             "distributed.worker.http.routes": []}))
        options = {"dashboard_address": None,
                   "scheduler_kwargs": {"dashboard_address": "127.0.0.1:0"}}
    cluster = stack.enter_context(LocalCluster(
        n_workers=threads, threads_per_worker=1, processes=True, host="127.0.0.1",
        silence_logs=logging.ERROR, **options))
    client = stack.enter_context(Client(cluster))
    if dashboard:
        print(f"Dask dashboard: {client.dashboard_link}", file=sys.stderr)
    return client


def _remote_client(stack: ExitStack, address: str, timeout: float) -> Any:
    """A client of the running scheduler at ``address`` with at least one worker."""
    from distributed import Client

    try:
        client = stack.enter_context(Client(address, timeout=timeout))
    except OSError as err:
        raise ClusterError(
            f"no Dask scheduler answers at dask.scheduler_address = {address!r} within "
            f"{timeout:g} s ({err}): start one (`dask scheduler`), or set the key to null "
            f"for a local cluster") from err
    try:
        client.wait_for_workers(1, timeout=timeout)
    except TimeoutError as err:
        raise ClusterError(
            f"the Dask scheduler at {address} has no worker after {timeout:g} s: start "
            f"some with `dask worker {address}`") from err
    return client


def samples_dataset(results: Sequence[Mapping[str, np.ndarray] | str], point: np.ndarray,
                    model_name: str) -> xr.Dataset:
    """Stack per-sample result dicts into the ``samples/*.nc`` data contract.

    The variables are the model's :data:`RESPONSES <ttbpdem.models>`, each with dims
    ``(point, time, *dims)``, plus ``wheel_lift`` and ``failure`` (why a sample failed,
    :func:`failure_message`; empty where it ran). A failed sample's result is its
    failure message: its series are NaN and its ``wheel_lift`` -1, and the stages that
    read the batches drop it by its ``failure``, naming it
    (:func:`ttbpdem.stages.jobs.ran_samples`).

    Raises
    ------
    SampleFailure
        If every sample failed (naming each).
    """
    ran = [r for r in results if not isinstance(r, str)]
    if not ran:
        check_samples(point, results)
    first = ran[0]
    spec = responses(model_name)
    sizes = {}
    for name, response in spec.items():
        sizes.update(zip(response.dims, first[name].shape[1:], strict=True))
    labels = {"span": "span number", "vehicle": "vehicle number from the front",
              "wheelset": "wheelset number within the vehicle"}
    coords: dict[str, Any] = {
        "point": ("point", np.asarray(point), {"units": "1", "long_name": "sample index"}),
        "time": ("time", first["time"], {"units": "s", "long_name": "time",
                                         "comment": "0: leading wheelset start_before_bridge "
                                                    "metres before the bridge"}),
        "side": ("side", ["left", "right"], {"long_name": "wheel/rail side"}),
    }
    for dim, label in labels.items():
        if dim in sizes:
            coords[dim] = (dim, np.arange(1, sizes[dim] + 1), {"units": "1", "long_name": label})

    def stacked(name: str, fill: float) -> np.ndarray:
        blank = np.full_like(first[name], fill)
        return np.stack([blank if isinstance(r, str) else r[name] for r in results])

    data = {}
    for name, response in spec.items():
        data[name] = (("point", "time", *response.dims), stacked(name, np.nan),
                      {"units": response.units, "long_name": response.long_name})
    data["wheel_lift"] = (("point", "vehicle", "wheelset", "side"),
                          stacked("wheel_lift", -1).astype(np.int32),
                          {"units": "1", "long_name": "output steps with the wheel lifted "
                                                       "(zero contact force; -1: the sample "
                                                       "failed)"})
    data[FAILURE] = ("point", np.array([r if isinstance(r, str) else "" for r in results],
                                       dtype=object),
                     {"long_name": "why the sample failed (empty: it ran)"})
    return xr.Dataset(data, coords=coords, attrs={"model": model_name})


def sample_args(config: Mapping[str, Any], irregularities: xr.Dataset
                ) -> tuple[np.ndarray, list[tuple[np.ndarray, dict[str, np.ndarray]]]]:
    """The point indices of ``irregularities`` and each sample's ``(x, rails)``, in the
    rails the config's model reads (:func:`sample_groups` makes them the arguments of
    :func:`attempt_samples`); a rail the file lacks (its component is not in
    ``irregularity.components``) is zero."""
    names = get(config["simulation"]["model"]).irregularities
    x = irregularities["x"].values
    point = irregularities["point"].values
    zero = np.zeros((point.size, x.size))
    rails = {name: irregularities[name].values if name in irregularities else zero
             for name in names}
    return point, [(x, {name: values[i] for name, values in rails.items()})
                   for i in range(point.size)]


def sample_groups(args: Sequence[tuple[np.ndarray, Any]], size: int
                  ) -> list[tuple[np.ndarray, list[Any]]]:
    """:func:`sample_args`' per-sample ``(x, rails)`` in groups of ``size`` (the last one
    shorter), each ``(x, [rails, ...])``: the arguments of :func:`attempt_samples`. The
    samples of a batch share one grid ``x``."""
    if any(a[0] is not args[0][0] and not np.array_equal(a[0], args[0][0]) for a in args):
        raise ValueError("the samples of a group must share one grid x")
    return [(args[g][0], [rails for _, rails in args[g:g + size]])
            for g in range(0, len(args), size)]


def failed_samples(keys: Sequence[Any], out: Sequence[Any], name: str = "point {}"
                   ) -> dict[str, str]:
    """Each failed run's name (``name`` formatted with its key) and failure message,
    in order, from the runs' results ``out`` (a failure is its :func:`failure_message`)."""
    return {name.format(k): r for k, r in zip(keys, out, strict=True) if isinstance(r, str)}


def check_samples(keys: Sequence[Any], out: Sequence[Any], name: str = "point {}",
                  what: str = "samples") -> None:
    """Raise :class:`SampleFailure` naming every run whose result is a failure message
    (:func:`failure_message`).

    Parameters
    ----------
    keys : sequence
        What each run is (a point index, a speed), in the order of ``out``.
    out : sequence
        The runs' results.
    name : str
        Format of a run's name from its key (``"point {}"``, ``"speed {:g} km/h"``).
    what : str
        What the runs are, in the message's count (``"2 of 400 samples failed"``).
    """
    failed = failed_samples(keys, out, name)
    if failed:
        lines = "\n".join(f"  {k}: {msg}" for k, msg in failed.items())
        raise SampleFailure(f"{len(failed)} of {len(out)} {what} failed:\n{lines}")


def simulate_batch(config: Mapping[str, Any], irregularities: xr.Dataset, threads: int = 1,
                   contact_table: xr.Dataset | None = None) -> xr.Dataset:
    """Simulate every sample of ``irregularities`` (a batch) and stack the responses.

    ``contact_table`` is the contact stage's table for a model that uses one (computed
    from the config when None). A rail irregularity the model reads but the file lacks
    (its component is not in ``irregularity.components``) is zero.

    With ``simulation.on_failure: record`` a failed sample is kept, by its failure
    message (:func:`samples_dataset`: the stages that read the batch drop it and name
    it) and logged; with ``stop`` (the default) the batch stops.

    Raises
    ------
    SampleFailure
        If a sample diverged or failed (with ``record``: if every sample did), naming
        each by its point index; no partial result is returned, so no failed sample can
        turn into NaNs downstream.
    """
    model = build(config, contact_table)
    point, args = sample_args(config, irregularities)
    groups = sample_groups(args, get(config["simulation"]["model"]).group_size)
    out = [result for group in map_samples(attempt_samples, model, groups, threads,
                                           config["dask"]["scheduler_address"],
                                           desc=f"points {point[0]}-{point[-1]}",
                                           dashboard=config["dask"]["dashboard"])
           for result in group]
    if config["simulation"]["on_failure"] == "stop":
        check_samples(point, out)
    for sample, message in failed_samples(point, out).items():
        warnings.warn(f"{sample} failed, recorded in the batch (simulation.on_failure: "
                      f"record): {message}", stacklevel=2)
    return samples_dataset(out, point, config["simulation"]["model"])


def batch_slices(n_points: int, batch_size: int) -> list[slice]:
    """Point ranges of the batches: ``batch_size`` points each, the last one shorter."""
    if batch_size < 1:
        raise ValueError(f"dask.batch_size must be >= 1, got {batch_size}")
    return [slice(s, min(s + batch_size, n_points)) for s in range(0, n_points, batch_size)]

"""Time the simulation stage on the pipeline's own path.

The default config (:func:`ttbpdem.config.load_config`, schema defaults filled), the
representative points and irregularity samples of the ``points`` and ``irregularities``
stages, then:

* the model's ``simulate`` (:mod:`ttbpdem.models`) on ``--samples`` of them on one core (after one
  warm-up call that loads or compiles the numba kernels): seconds per sample, one at a
  time; and where the model runs samples together (its ``group_size``, the planar
  model's lanes), its ``simulate_samples`` on groups of them, as a batch runs them:
  seconds per sample of a group;
* :func:`ttbpdem.batch.map_samples` with :func:`ttbpdem.batch.attempt_samples` on the
  groups (:func:`ttbpdem.batch.sample_groups`), on ``--workers`` single-threaded
  processes, ``--samples`` per worker: once with
  ``threads=W`` (a fresh Dask ``LocalCluster``, as :func:`ttbpdem.batch.simulate_batch`
  runs a batch: start-up included), and once on an already running cluster of the same
  kind, after a warm-up round on it (start-up excluded).

Usage: ``python benchmarks/bench_simulate.py [--samples N] [--workers W] [--solver S]
[CONFIG ...]``; config files as for :func:`ttbpdem.config.load_config` (none: the
embedded default; later files override earlier ones, e.g. ``config/config.yaml
config/planar.yaml config/paper-planar.yaml``); ``--solver`` overrides their ``simulation.solver``
(``exact`` or ``fast``).
"""

from __future__ import annotations

import argparse
import logging
import os
import time

from ttbpdem.batch import SINGLE_THREAD_ENV

os.environ.update(SINGLE_THREAD_ENV)  # before numpy / numba start their thread pools

from ttbpdem import batch, stages  # noqa: E402
from ttbpdem.config import load_config  # noqa: E402
from ttbpdem.models import build, get  # noqa: E402


def sample_args(config: dict, n: int) -> list[tuple]:
    """``(x, rails)`` of the first ``n`` representative points, ``rails`` the model's
    rail irregularities."""
    irr = stages.irregularities(config, stages.point_set(config))
    if irr.sizes["point"] < n:
        raise SystemExit(f"the config has {irr.sizes['point']} points, fewer than {n}")
    x = irr["x"].values
    names = get(config["simulation"]["model"]).irregularities
    return [(x, {name: irr[name].values[i] for name in names}) for i in range(n)]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("configs", nargs="*", help="config files (default: the embedded one)")
    parser.add_argument("--samples", type=int, default=10, help="samples on one core")
    parser.add_argument("--workers", type=int, default=2, help="Dask worker processes")
    parser.add_argument("--solver", help="simulation.solver (default: the configs')")
    args = parser.parse_args()
    config = load_config(*args.configs, overrides={"simulation": {"solver": args.solver}}
                         if args.solver else None)
    print(f"os.cpu_count() = {os.cpu_count()}")

    module = get(config["simulation"]["model"])
    simulate = module.simulate
    table = None
    if module.uses_contact_table:
        from ttbpdem.contact.table import contact_table

        start = time.perf_counter()
        table = contact_table(config["contact"])
        print(f"contact table stage: {time.perf_counter() - start:.2f} s")
    start = time.perf_counter()
    model = build(config, table)
    print(f"{config['simulation']['model']} ({config['simulation']['solver']} solver) "
          f"build_model: {time.perf_counter() - start:.2f} s, "
          f"{model.n_dofs} DOFs, "
          f"{model.n_steps} steps of {model.dt} s, {model.n_vehicles} vehicles")
    n_dask = args.samples * args.workers
    start = time.perf_counter()
    samples = sample_args(config, max(args.samples + 1, n_dask))
    print(f"points + irregularities stages: {time.perf_counter() - start:.2f} s")

    simulate(model, *samples[0])                         # numba cache load / compile
    size = module.group_size
    if size > 1:    # a group's arrays are typed apart from a run on its own's: compiled apart
        module.simulate_samples(model, samples[0][0], [rails for _, rails in samples[:2]])
    times = []
    for a in samples[1:args.samples + 1]:
        start = time.perf_counter()
        simulate(model, *a)
        times.append(time.perf_counter() - start)
    print(f"1 core, one sample at a time: {sum(times) / len(times):.3f} s per sample (mean "
          f"of {len(times)}, min {min(times):.3f} s)")
    if size > 1:
        times = []
        for x, rails in batch.sample_groups(samples[1:args.samples + 1], size):
            start = time.perf_counter()
            module.simulate_samples(model, x, rails)
            times.append((time.perf_counter() - start) / len(rails))
        print(f"1 core, {size} samples together (a batch's groups): "
              f"{sum(times) / len(times):.3f} s per sample (mean of {len(times)} groups, "
              f"min {min(times):.3f} s)")

    def run(n: int, **kwargs) -> None:
        batch.map_samples(batch.attempt_samples, model,
                          batch.sample_groups(samples[:n], size), args.workers, **kwargs)

    start = time.perf_counter()
    run(n_dask)
    cold = time.perf_counter() - start
    print(f"{args.workers} workers, map_samples(threads={args.workers}): "
          f"{n_dask / cold:.2f} samples per second incl. cluster start-up "
          f"(wall {cold:.1f} s for {n_dask} samples)")

    from distributed import LocalCluster

    with LocalCluster(n_workers=args.workers, threads_per_worker=1, processes=True,
                      dashboard_address=None, silence_logs=logging.ERROR) as cluster:
        address = cluster.scheduler_address
        run(args.workers * size, scheduler_address=address)   # workers load the kernels
        start = time.perf_counter()
        run(n_dask, scheduler_address=address)
        warm = time.perf_counter() - start
    print(f"{args.workers} workers, running cluster: {n_dask / warm:.2f} samples per second "
          f"without start-up (wall {warm:.1f} s for {n_dask} samples)")


if __name__ == "__main__":
    main()

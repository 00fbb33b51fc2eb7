"""The fast solver against the exact one on a config's own samples (``simulation.solver``).

Builds the config's model with ``simulation.solver: exact`` and with ``fast`` (and
``simulation.window_behind`` of ``--behind``), runs both on the first ``--samples``
representative points of the ``points`` and ``irregularities`` stages, and prints:

* seconds per sample on one core of each, the minimum over ``--repeats`` runs of the
  first sample (after a warm-up run);
* per response variable, the largest difference of any series over the samples, in
  units of that series' peak under the exact solver (the issue's tolerance: 0.3 % for
  displacements and forces, 1 % for accelerations);
* per response variable, the largest difference of the samples' mean and of their
  standard deviation over time (equal weights), in units of the exact solver's peak
  of that mean and of that standard deviation.

Usage: ``python benchmarks/fast_vs_exact.py [--samples N] [--repeats R] [--behind M]
[CONFIG ...]``, configs as for :func:`ttbpdem.config.load_config`.
"""

from __future__ import annotations

import argparse
import os
import time

from ttbpdem.batch import SINGLE_THREAD_ENV

os.environ.update(SINGLE_THREAD_ENV)  # before numpy / numba start their thread pools

import numpy as np  # noqa: E402
from bench_simulate import sample_args  # noqa: E402

from ttbpdem.config import load_config  # noqa: E402
from ttbpdem.models import build, get  # noqa: E402


def seconds(simulate, model, args: tuple, repeats: int) -> float:
    """Minimum wall-clock seconds of ``simulate(model, *args)`` after a warm-up run."""
    simulate(model, *args)
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        simulate(model, *args)
        times.append(time.perf_counter() - start)
    return min(times)


def deviations(exact: list[dict], fast: list[dict], names) -> dict[str, tuple[float, ...]]:
    """Per variable: the largest series difference in units of its exact peak, and the
    differences of the samples' mean and standard deviation in units of their peaks."""
    out = {}
    for name in names:
        e = np.stack([r[name] for r in exact])            # (sample, time, ...)
        f = np.stack([r[name] for r in fast])
        peak = np.maximum(np.max(np.abs(e), axis=1, keepdims=True), 1e-300)
        series = float(np.max(np.abs(f - e) / peak))
        moments = []
        for stat in (np.mean, np.std):
            se, sf = stat(e, axis=0), stat(f, axis=0)
            scale = np.maximum(np.max(np.abs(se), axis=0), 1e-300)
            moments.append(float(np.max(np.abs(sf - se) / scale)))
        out[name] = (series, *moments)
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("configs", nargs="*", help="config files (default: the embedded one)")
    parser.add_argument("--samples", type=int, default=10)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--behind", type=float, default=None,
                        help="simulation.window_behind of the fast solver, m")
    args = parser.parse_args()
    config = load_config(*args.configs)
    module = get(config["simulation"]["model"])
    table = None
    if module.uses_contact_table:
        from ttbpdem.contact.table import contact_table

        table = contact_table(config["contact"])
    fast_sim = {"solver": "fast"}
    if args.behind is not None:
        fast_sim["window_behind"] = args.behind
    models = {solver: build(load_config(*args.configs, overrides={"simulation": sim}), table)
              for solver, sim in (("exact", {"solver": "exact"}), ("fast", fast_sim))}
    samples = sample_args(config, args.samples)
    for solver, model in models.items():
        print(f"{solver}: {seconds(module.simulate, model, samples[0], args.repeats):.3f} s "
              f"per sample on one core (min of {args.repeats})")
    results = {solver: [module.simulate(model, *a) for a in samples]
               for solver, model in models.items()}
    print(f"over {args.samples} samples: variable, largest series difference / its peak, "
          "of the mean / its peak, of the std / its peak")
    for name, dev in deviations(results["exact"], results["fast"], module.responses).items():
        print(f"  {name}: {dev[0]:.2e} {dev[1]:.2e} {dev[2]:.2e}")


if __name__ == "__main__":
    main()

"""Re-run the MCM batches of the spatial paper case that stopped, recording their failures.

The run of README.md stopped 4 of its 10 MCM batches, each on one sample that climbed its
flange (``simulation.on_failure: stop``, the default, writes nothing for such a batch).
This script runs each batch file missing under ``RESULTS/samples/mcm`` again through the
``simulate`` stage function with ``simulation.on_failure: record``: the batch is written
with its failed samples named in its ``failure`` variable, and the statistics stages then
use the samples that ran and name the failed ones (:func:`ttbpdem.stages.jobs.ran_samples`).

Usage (from the repository root, the run's results under ``RESULTS``)::

    python studies/2026-12-25-paper-spatial/rerun_failed.py RESULTS [--threads 2]
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

from ttbpdem.batch import SINGLE_THREAD_ENV

os.environ.update(SINGLE_THREAD_ENV)  # before numpy / numba start their thread pools

from compare import run_config  # noqa: E402  (this folder's, beside this script)

from ttbpdem.batch import batch_slices  # noqa: E402
from ttbpdem.stages.simulation import simulate_batch  # noqa: E402
from ttbpdem.storage import read_dataset, write_dataset  # noqa: E402


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("results", type=Path, help="the run's results/paper folder")
    parser.add_argument("--threads", type=int, default=2, help="Dask worker processes")
    args = parser.parse_args()
    config = run_config(on_failure="record")
    irregularities = read_dataset(args.results / "mcm_irregularities.nc")
    table = read_dataset(args.results / "contact_table.nc")
    folder = args.results / "samples" / "mcm"
    n_batches = len(batch_slices(irregularities.sizes["point"], config["dask"]["batch_size"]))
    for batch in range(n_batches):
        path = folder / f"batch-{batch:04d}.nc"
        if path.exists():
            continue
        print(f"batch {batch}", file=sys.stderr, flush=True)
        ds = simulate_batch(config, irregularities, batch, args.threads, table)
        failed = ds["failure"].values.astype(str)
        for point, why in zip(ds["point"].values[failed != ""], failed[failed != ""],
                              strict=True):
            print(f"  point {point}: {why}", file=sys.stderr, flush=True)
        write_dataset(ds, path)


if __name__ == "__main__":
    main()

"""PDEM against MCM on the spatial paper case, from the MCM batches that ran through.

The run (``config/paper.yaml`` with ``points.mcm.n_samples: 2000``, see README.md) left
4 of its 10 MCM batches without a file: each had one sample that climbed its flange
(the batch stage names it and writes nothing, so no failed sample reaches the
statistics). This script runs the ``pdem``, ``mcm`` and ``compare`` stage functions on
the 401 PDEM points and the 1200 MCM samples of the other 6 batches, and writes
``comparison.csv`` here with its provenance. The 4 failed samples are left out of MCM,
which trims MCM's extreme tail of the lateral responses: a stated bias, not a hidden one.

Usage (from the repository root, the run's results under ``RESULTS``)::

    python studies/2026-12-25-paper-spatial/compare_subset.py RESULTS
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import xarray as xr

from ttbpdem.compare import to_frame
from ttbpdem.config import load_config
from ttbpdem.provenance import git_commit
from ttbpdem.stages.jobs import response_subset
from ttbpdem.stages.statistics import compare_stage, mcm_stage, pdem_stage
from ttbpdem.storage import read_dataset, write_csv

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]


def batches(paths: list[Path], specs: list[dict]) -> xr.Dataset:
    """The responses' part of each batch file, concatenated along ``point`` (not through
    :func:`ttbpdem.storage.open_batches`, which refuses a set with batches missing)."""
    parts = []
    for path in sorted(paths):
        with xr.open_dataset(path) as ds:
            parts.append(response_subset(ds, specs).load())
    return xr.concat(parts, dim="point")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("results", type=Path, help="the run's results/paper folder")
    args = parser.parse_args()
    config = load_config(ROOT / "config" / "config.yaml", ROOT / "config" / "paper.yaml",
                         overrides={"points": {"mcm": {"n_samples": 2000}},
                                    "summary": {"enabled": False}})
    names = list(config["responses"])
    specs = [config["responses"][n] for n in names]
    pdem_paths = list((args.results / "samples" / "pdem").glob("batch-*.nc"))
    mcm_paths = list((args.results / "samples" / "mcm").glob("batch-*.nc"))
    pdem_samples, mcm_samples = batches(pdem_paths, specs), batches(mcm_paths, specs)
    print(f"{pdem_samples.sizes['point']} PDEM points, {mcm_samples.sizes['point']} MCM "
          f"samples", file=sys.stderr)
    points = read_dataset(args.results / "points.nc")
    pdem_wall = sum(float(read_dataset(p).attrs["wall_time_s"]) for p in pdem_paths)
    mcm_wall = sum(float(read_dataset(p).attrs["wall_time_s"]) for p in mcm_paths)
    pdem_ds = {n: pdem_stage(config, n, pdem_samples, points, pdem_wall) for n in names}
    mcm_ds = {n: mcm_stage(config, n, mcm_samples, mcm_wall) for n in names}
    _, details = compare_stage(config, pdem_ds, mcm_ds)
    write_csv(to_frame(list(details.values())), HERE / "comparison.csv", comments={
        "made_by": "studies/2026-12-25-paper-spatial/compare_subset.py",
        "git_commit": git_commit(),
        "pdem_points": pdem_samples.sizes["point"],
        "mcm_samples": f"{mcm_samples.sizes['point']} (batches "
                       f"{', '.join(p.stem[-4:] for p in sorted(mcm_paths))})"})


if __name__ == "__main__":
    main()

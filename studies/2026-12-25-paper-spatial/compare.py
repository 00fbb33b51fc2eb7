"""PDEM against MCM on the spatial paper case, and the code limits' probabilities.

The run (``config/paper.yaml`` with ``points.mcm.n_samples: 2000``, README.md) stopped 4
of its 10 MCM batches, each on one sample that climbed its flange; ``rerun_failed.py``
wrote them again with ``simulation.on_failure: record``. This script runs the ``pdem``,
``mcm``, ``compare`` and ``reliability`` stage functions on the 401 PDEM points and the
2000 MCM samples through the stages' own reader
(:func:`ttbpdem.stages.jobs.sample_batches`: the 4 failed samples left out of MCM and
named), and writes ``comparison.csv`` and ``reliability.csv`` here with their
provenance.

Usage (from the repository root, the run's results under ``RESULTS``)::

    python studies/2026-12-25-paper-spatial/compare.py RESULTS
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from ttbpdem import compare, reliability
from ttbpdem.config import load_config
from ttbpdem.provenance import git_commit
from ttbpdem.stages.jobs import batch_wall_time, sample_batches
from ttbpdem.stages.statistics import compare_stage, mcm_stage, pdem_stage, reliability_stage
from ttbpdem.storage import read_dataset, write_csv

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]

def run_config(**simulation: object) -> dict:
    """The run's config (README.md): the paper's case with 2000 MCM samples, and
    ``simulation`` keys over it (``rerun_failed.py``'s ``on_failure``)."""
    return load_config(ROOT / "config" / "config.yaml", ROOT / "config" / "paper.yaml",
                       overrides={"points": {"mcm": {"n_samples": 2000}},
                                  "summary": {"enabled": False}, "simulation": simulation})


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("results", type=Path, help="the run's results/paper folder")
    args = parser.parse_args()
    config = run_config()
    names = list(config["responses"])
    pdem_paths = sorted(str(p) for p in (args.results / "samples" / "pdem").glob("batch-*.nc"))
    mcm_paths = sorted(str(p) for p in (args.results / "samples" / "mcm").glob("batch-*.nc"))
    pdem_samples = sample_batches(config, "pdem", pdem_paths)
    mcm_samples = sample_batches(config, "mcm", mcm_paths)
    failed = mcm_samples.attrs["n_failed"]
    failed_points = ", ".join(map(str, mcm_samples.attrs.get("failed_points", [])))
    print(f"{pdem_samples.sizes['point']} PDEM points, {mcm_samples.sizes['point']} MCM "
          f"samples that ran, {failed} failed:\n{mcm_samples.attrs.get('failures', '')}",
          file=sys.stderr)
    points = read_dataset(args.results / "points.nc")
    pdem_wall, mcm_wall = batch_wall_time(pdem_paths), batch_wall_time(mcm_paths)
    pdem_ds = {n: pdem_stage(config, n, pdem_samples, points, pdem_wall) for n in names}
    mcm_ds = {n: mcm_stage(config, n, mcm_samples, mcm_wall) for n in names}
    _, details = compare_stage(config, pdem_ds, mcm_ds)
    provenance = {
        "made_by": "studies/2026-12-25-paper-spatial/compare.py",
        "git_commit": git_commit(),
        "pdem_points": pdem_samples.sizes["point"],
        "mcm_samples": f"{mcm_samples.sizes['point']} ran, {failed} failed (points "
                       f"{failed_points})"}
    write_csv(compare.to_frame(list(details.values())), HERE / "comparison.csv",
              comments=provenance)
    _, limits = reliability_stage(config, pdem_samples, points, mcm_samples)
    write_csv(reliability.to_frame(limits), HERE / "reliability.csv", comments=provenance)


if __name__ == "__main__":
    main()

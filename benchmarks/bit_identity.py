"""Check a refactor's bit-identity: an earlier commit's package and this tree's, one run.

For each config, both packages run the same samples on this machine, one after the
other in their own process (``PYTHONPATH`` set to each package's ``src``): the
``points`` and ``irregularities`` stages, the first ``--samples`` points through
:func:`ttbpdem.batch.simulate_batch` (serially), and the smooth track. Every array of
the results (each response, ``wheel_lift``, the time axis) is compared with
``numpy.array_equal``: bit for bit, since the same machine ran both (a stored file from
another CPU differs by BLAS rounding; ``tests/`` compare those at a tolerance).

Usage: ``python benchmarks/bit_identity.py REF [--samples N] [CONFIG ...]`` with ``REF``
a git commit (checked out into a temporary worktree); configs as for
:func:`ttbpdem.config.load_config`, each over ``config/config.yaml``, files joined by ``+``
(none: ``config/planar.yaml+config/ci.yaml`` and ``config/spatial-ci.yaml``). Exit
status 1 if any array differs.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]

#: Run in each package's own process: writes every result array into an npz file.
RUNNER = """
import sys
import numpy as np
from ttbpdem import stages
from ttbpdem.batch import simulate_batch
from ttbpdem.config import load_config

config = load_config(*sys.argv[1].split(","))
n = int(sys.argv[2])
irr = stages.irregularities(config, stages.point_set(config)).isel(point=slice(0, n))
table = None
if config["simulation"]["model"] == "spatial":
    from ttbpdem.contact.table import contact_table
    table = contact_table(config["contact"])
rough = simulate_batch(config, irr, 1, table)
out = {f"rough/{k}": rough[k].values for k in rough.data_vars}
out.update({f"coord/{k}": rough[k].values for k in rough.coords})
import ttbpdem.models as models
name = config["simulation"]["model"]
model = models.build(config, table)
simulate = (models.get(name).simulate if hasattr(models, "get")       # this tree
            else models.model_module(name).simulate)                  # before the interface
out.update({f"smooth/{k}": np.asarray(v) for k, v in simulate(model, None, None).items()})
np.savez(sys.argv[3], **out)
"""


def run(src: Path, config: str, samples: int, out: Path) -> dict[str, np.ndarray]:
    env = {**os.environ, "PYTHONPATH": str(src), "OMP_NUM_THREADS": "1",
           "OPENBLAS_NUM_THREADS": "1", "NUMBA_NUM_THREADS": "1"}
    subprocess.run([sys.executable, "-c", RUNNER, config, str(samples), str(out)],
                   check=True, env=env, cwd=ROOT)
    with np.load(out, allow_pickle=True) as data:     # the failure variable: strings
        return dict(data)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("ref", help="the earlier commit")
    parser.add_argument("configs", nargs="*",
                        default=["config/planar.yaml+config/ci.yaml",
                                 "config/spatial-ci.yaml"])
    parser.add_argument("--samples", type=int, default=4)
    args = parser.parse_intermixed_args()
    failed = False
    with tempfile.TemporaryDirectory() as tmp:
        tree = Path(tmp) / "old"
        subprocess.run(["git", "worktree", "add", "--detach", str(tree), args.ref],
                       check=True, cwd=ROOT, capture_output=True)
        try:
            for config in args.configs:
                cfg = ",".join(str((ROOT / c).resolve())
                               for c in ("config/config.yaml", *config.split("+")))
                old = run(tree / "src", cfg, args.samples, Path(tmp) / "old.npz")
                new = run(ROOT / "src", cfg, args.samples, Path(tmp) / "new.npz")
                if old.keys() != new.keys():
                    print(f"{config}: different arrays: {sorted(old.keys() ^ new.keys())}")
                    failed = True
                for key in sorted(old.keys() & new.keys()):
                    same = np.array_equal(old[key], new[key])
                    failed |= not same
                    scale = np.max(np.abs(old[key])) if old[key].size and \
                        old[key].dtype.kind in "fi" else 0
                    diff = (np.max(np.abs(old[key] - new[key])) / scale
                            if not same and scale and old[key].shape == new[key].shape
                            else 0.0)
                    print(f"{config} {key}: {'identical' if same else f'DIFFERS ({diff:.1e})'}")
        finally:
            subprocess.run(["git", "worktree", "remove", "--force", str(tree)], cwd=ROOT,
                           check=False, capture_output=True)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())

"""Where a sample's time goes: the structure's solves and Newmark products against the rest.

Runs the model's ``simulate`` on the config's first representative sample (seconds on
one core, minimum over ``--repeats`` after a warm-up), then the kernels of the
structure's linear algebra alone, on the run's own row ranges in every step (the
solved rows ``active_start`` to ``active_end`` and the lowest rail row under the train),
in the pattern of the model's time loop:

* planar: the Newmark right-hand side, the forward and back substitution of the
  solved rows, per structure correction (two a step with the exact solver, one with the
  fast, at the paper case's two contact corrections a step) a forward and back
  substitution from the lowest row under the train, the back substitution behind the
  train and the Newmark update;
* spatial: the right-hand side, the forward substitution of the solved rows, the back
  substitution of the rows under the train, the exact solve of the contact
  increments there (forward and back), the back substitution behind and the Newmark
  update.

The rest of the sample's time is the contact states, the wheelset Newtons, the
vehicles and the output. Usage: ``python benchmarks/step_breakdown.py [--solver S]
[--repeats R] [CONFIG ...]``.
"""

from __future__ import annotations

import argparse
import os
import time

from ttbpdem.batch import SINGLE_THREAD_ENV

os.environ.update(SINGLE_THREAD_ENV)  # before numpy / numba start their thread pools

import numba  # noqa: E402
import numpy as np  # noqa: E402
from bench_simulate import sample_args  # noqa: E402

from ttbpdem.config import load_config  # noqa: E402
from ttbpdem.linalg import (  # noqa: E402
    backward_solve,
    forward_solve,
    newmark_advance,
    newmark_operands,
    newmark_rhs,
)
from ttbpdem.models import build, get  # noqa: E402


@numba.njit(cache=True)
def structure_passes(factor: tuple, newmark: tuple, rows: np.ndarray, corrections: int,
                     spatial: bool, dt: float) -> float:
    """The structure's kernels of every step on the rows ``rows`` (n_steps, 3: start,
    lowest under the train, end), in the time loop's pattern; returns a checksum."""
    first, lo_ptr, lo_val, up_ptr, up_val, inv_diag = factor
    indptr, indices, m_val, c_val = newmark
    n = first.size
    u, ud, ua, new, tmp1, tmp2 = np.zeros((6, n))
    rhs, corr = np.zeros(n), np.zeros(n)
    total = 0.0
    for s in range(rows.shape[0]):
        start, lo, end = rows[s, 0], rows[s, 1], rows[s, 2]
        newmark_rhs(indptr, indices, m_val, c_val, tmp1, tmp2, rhs, start, end)
        forward_solve(first, lo_ptr, lo_val, inv_diag, rhs, start, end)
        backward_solve(up_ptr, up_val, inv_diag, rhs, lo if spatial else start, end)
        for _ in range(corrections):
            corr[:] = 0.0
            corr[lo] = 1.0
            forward_solve(first, lo_ptr, lo_val, inv_diag, corr, lo, end)
            backward_solve(up_ptr, up_val, inv_diag, corr, lo, end)
            for i in range(lo, end):
                new[i] = rhs[i] + corr[i]
        backward_solve(up_ptr, up_val, inv_diag, corr, start, lo)
        total += newmark_advance(new[start:end], u[start:end], ud[start:end], ua[start:end],
                                 dt)
        newmark_operands(u[start:end], ud[start:end], ua[start:end], dt, tmp1[start:end],
                         tmp2[start:end])
    return total


def step_rows(model) -> np.ndarray:
    """(n_steps, 3): each step's solved rows' start, the lowest rail row under the train
    (the rear wheelset's element) and the solved rows' end."""
    steps = np.arange(1, model.n_steps + 1)
    rear = model.wheelset_positions(steps * model.dt)[:, -1]
    element = np.clip(((rear - model.rail_x0) / model.rail_element_length).astype(int), 0,
                      None)
    if model.model_name == "spatial":
        lo = model.rail_dofs[:, element].min(axis=(0, 2))
    else:
        lo = model.element_dofs[element].min(axis=1)
    return np.stack([model.active_start[steps], lo, model.active_end[steps]], axis=1)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("configs", nargs="*", help="config files (default: the embedded one)")
    parser.add_argument("--solver", default="exact", help="simulation.solver")
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    config = load_config(*args.configs, overrides={"simulation": {"solver": args.solver}})
    module = get(config["simulation"]["model"])
    table = None
    if module.uses_contact_table:
        from ttbpdem.contact.table import contact_table

        table = contact_table(config["contact"])
    model = build(config, table)
    sample = sample_args(config, 1)[0]
    spatial = model.model_name == "spatial"
    corrections = 1 if spatial or args.solver == "fast" else 2
    rows = step_rows(model)

    def best(func) -> float:
        func()
        times = []
        for _ in range(args.repeats):
            start = time.perf_counter()
            func()
            times.append(time.perf_counter() - start)
        return min(times)

    whole = best(lambda: module.simulate(model, *sample))
    solves = best(lambda: structure_passes(tuple(model.effective), tuple(model.newmark), rows,
                                           corrections, spatial, model.dt))
    print(f"{model.model_name} {args.solver}: {whole:.3f} s per sample; the structure's "
          f"solves and Newmark products {solves:.3f} s ({solves / whole:.0%}), the rest "
          f"(contact states and Newtons, vehicles, output) {whole - solves:.3f} s; "
          f"{rows.shape[0]} steps, on average {np.mean(rows[:, 2] - rows[:, 0]):.0f} of "
          f"{model.n_dofs} rows solved, {np.mean(rows[:, 2] - rows[:, 1]):.0f} from the "
          f"train's lowest on")


if __name__ == "__main__":
    main()

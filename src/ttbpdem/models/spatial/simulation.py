"""One run of the spatial model: the sample's rail irregularities, the start from the
static equilibrium and the time loop, its results and its failures.

A run starts from the static equilibrium under the train's weight at the vertical
profile of the initial wheel positions; the lateral irregularities and the cross level
fade in over ``simulation.lateral_ramp`` metres ahead of the leading wheelset's start
(:func:`fade_in`), since a train placed on a laterally irregular track is not in
equilibrium and its start-up transient would swamp the response.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from ttbpdem.contact.kernels import interp_slope_uniform, interp_uniform
from ttbpdem.linalg import LANES
from ttbpdem.models import SimulationDiverged, uniform_grid

from .assembly import Model
from .loop import DONE, NOT_CONVERGED, NOT_FINITE, time_loop
from .responses import allocate
from .static import static_equilibrium
from .structures import Diagnostics, Excitation, block, lanes, state, system

__all__ = ["IRREGULARITIES", "excitation", "fade_in", "run", "run_lanes", "simulate",
           "simulate_samples"]

#: A run's rail irregularities (``x`` and the mapping of :data:`IRREGULARITIES`, or
#: None for a smooth track) and the lateral shift of its wheelsets at ``t = 0`` (m).
Sample = tuple[np.ndarray | None, Mapping[str, np.ndarray] | None, float]

#: Rail irregularities a run reads (all four, Eq. 33).
IRREGULARITIES: tuple[str, ...] = ("vertical_left", "vertical_right", "lateral_left",
                                   "lateral_right")


def excitation(model: Model, x: np.ndarray | None, rails: Mapping[str, np.ndarray] | None
               ) -> Excitation:
    """The rail irregularities of :data:`IRREGULARITIES` on the uniform grid ``x`` (m),
    checked to cover the run's wheelset positions; zero for ``rails`` None."""
    positions = model.wheelset_positions(np.array([0.0, model.n_steps * model.dt]))
    lo, hi = float(positions.min()), float(positions.max())
    if rails is None:
        return Excitation(lo, hi - lo, np.zeros((4, 2)))
    missing = [name for name in IRREGULARITIES if name not in rails]
    if x is None or missing:
        raise ValueError(f"x and the rail irregularities {list(IRREGULARITIES)} must all be "
                         f"given (rails None for a smooth track); missing {missing}")
    x = np.asarray(x, dtype=float)
    values = np.stack([np.asarray(rails[name], dtype=float) for name in IRREGULARITIES])
    if x.ndim != 1 or x.size < 2 or values.shape != (4, x.size):
        raise ValueError("x and the rail irregularities must be 1-D arrays of one length >= 2")
    x0, dx = uniform_grid(x, lo, hi)
    if not np.all(np.isfinite(values)):
        raise ValueError("the rail irregularities must be finite")
    return Excitation(x0, dx, values)


def fade_in(irr: np.ndarray, x: np.ndarray, start: float, length: float) -> np.ndarray:
    """Rail irregularities with their lateral and cross-level parts faded in.

    The lateral irregularities and the difference of the vertical ones (the cross level)
    of ``irr`` (4, nx: :data:`IRREGULARITIES` on the track positions ``x``, m) are
    multiplied by ``(1 - cos(pi s)) / 2``, ``s = (x - start) / length`` clipped to
    [0, 1]: the train starts in static equilibrium on a track that is laterally smooth
    under all its wheels (the static solution has no lateral equilibrium to find), and
    meets the full irregularity ``length`` metres on. The mean vertical profile is kept.
    """
    if length <= 0.0:
        return irr
    w = 0.5 * (1.0 - np.cos(np.pi * np.clip((x - start) / length, 0.0, 1.0)))
    out = irr.copy()
    mean, half = 0.5 * (irr[0] + irr[1]), 0.5 * (irr[0] - irr[1]) * w
    out[0], out[1] = mean + half, mean - half
    out[2], out[3] = irr[2] * w, irr[3] * w
    return out


def _starting_forces(model: Model, ex: Excitation, initial_lateral_shift: float
                     ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Track and vehicle displacements and every contact point's forces at ``t = 0``:
    the static equilibrium on the irregularities under the wheelsets, the wheelsets
    then shifted by ``initial_lateral_shift`` (m) and the track ahead at rest."""
    start = np.array([[interp_uniform(p, ex.x0, ex.dx, ex.values[c]) for c in range(4)]
                      + [interp_slope_uniform(p, ex.x0, ex.dx, ex.values[c]) for c in range(2)]
                      for p in model.wheelset_positions(0.0)])
    u, z, tread_forces = static_equilibrium(model, start)
    forces = np.zeros((tread_forces.shape[0], 2 * model.table.shape[0], 4))
    forces[:, :2] = tread_forces
    z[:, model.wheelset_dofs[0, :, 1]] += float(initial_lateral_shift)
    u[model.active_end[0]:] = 0.0      # at rest ahead of the train (see active_rows)
    u[:model.active_start[0]] = 0.0    # and far behind it (rest_behind)
    return u, z, forces


def _diverged(model: Model, status: int, step: int, wheel: int,
              failure: np.ndarray) -> SimulationDiverged:
    """The error of a failed time loop (:func:`ttbpdem.models.spatial.loop.time_loop`'s
    status 1 to 3), naming the wheel and the time."""
    t = step * model.dt
    where = ""
    if wheel >= 0:
        k, side = divmod(int(wheel), 2)
        where = f"vehicle {k // 4 + 1} wheelset {k % 4 + 1} ({('left', 'right')[side]} wheel)"
    if status == NOT_CONVERGED:
        angle = np.degrees(failure[0])
        cause = ("on its flange: a flange impact within one time step, which a shorter "
                 "simulation.dt (2.5e-4 s) resolves, or the onset of a flange climb"
                 if angle > 10.0 else "raise simulation.max_iterations")
        return SimulationDiverged(
            f"contact iteration did not converge in {model.max_iterations} iterations at "
            f"step {step} (t = {t:.4f} s), worst at {where}, in contact at {angle:.0f} "
            f"degrees with {failure[1] / 1e3:.0f} kN, {cause}")
    if status == NOT_FINITE:
        return SimulationDiverged(f"non-finite state at step {step} (t = {t:.4f} s)")
    lim = model.table_y0, model.table_y0 + model.table_dy * (model.table.shape[2] - 1)
    return SimulationDiverged(
        f"{where} left the contact table's lateral shift range [{lim[0]:.4f}, "
        f"{lim[1]:.4f}] m at t = {t:.4f} s (derailment, or widen contact.lateral_shift)")


def run_lanes(model: Model, samples: Sequence[Sample]
              ) -> list[dict[str, np.ndarray] | Exception]:
    """Up to :data:`~ttbpdem.linalg.LANES` runs in one time loop, each a lane: each run's
    :func:`simulate` result, or the error it failed with (the others run on).

    The lanes share the structure's solves (:func:`~ttbpdem.models.spatial.loop.
    time_loop`); a lane's operations are those of its run alone, in the same order, so
    its results do not depend on the runs beside it.
    """
    if not 1 <= len(samples) <= LANES:
        raise ValueError(f"a time loop runs 1 to {LANES} samples, got {len(samples)}")
    n_out = model.n_steps // model.output_every + 1
    sizes = {"span": model.n_spans, "vehicle": model.n_vehicles, "wheelset": 4, "side": 2}
    vectors = block(model.n_dofs, len(samples))
    results: list[dict[str, np.ndarray] | Exception | None] = [None] * len(samples)
    excitations, states, outs, diagnostics, lanes_of = [], [], [], [], []
    for i, (x, rails, shift) in enumerate(samples):
        try:
            ex = excitation(model, x, rails)
        except ValueError as err:
            results[i] = err
            continue
        ex = ex._replace(values=fade_in(ex.values, ex.x0 + ex.dx * np.arange(ex.values.shape[1]),
                                        model.x_start, model.lateral_ramp))
        u, z, forces = _starting_forces(model, ex, shift)
        lanes_of.append(i)
        excitations.append(ex)
        states.append(state(vectors, len(states), u, z, forces))
        outs.append(allocate(n_out, sizes))
        diagnostics.append(Diagnostics(np.zeros(model.n_steps + 1, dtype=np.int64),
                                       np.zeros((model.n_vehicles, 4, 2), dtype=np.int64),
                                       np.zeros(2)))
    n = len(states)
    if n == 0:
        return results  # type: ignore[return-value]
    loop = lanes(n)

    def padded(items: list) -> tuple:    # the lanes past n are never read
        return tuple(items + [items[0]] * (LANES - n))

    time_loop(system(model), padded(excitations), padded(states), vectors, padded(outs),
              padded(diagnostics), loop)
    for c, i in enumerate(lanes_of):
        if loop.status[c] != DONE:
            results[i] = _diverged(model, int(loop.status[c]), int(loop.step[c]),
                                   int(loop.wheel[c]), diagnostics[c].failure)
            continue
        result = outs[c]._asdict()
        result["time"] = np.arange(n_out) * model.output_every * model.dt
        result["wheel_lift"] = diagnostics[c].lifted
        result["contact_iterations"] = diagnostics[c].iterations
        results[i] = result
    return results  # type: ignore[return-value]


def run(model: Model, x: np.ndarray | None, rails: Mapping[str, np.ndarray] | None,
        initial_lateral_shift: float = 0.0) -> dict[str, np.ndarray]:
    """:func:`simulate` with every wheelset shifted laterally by ``initial_lateral_shift``
    (m, positive left) at ``t = 0`` out of its static position: the release of the
    stability and kinematic-oscillation checks."""
    out = run_lanes(model, [(x, rails, initial_lateral_shift)])[0]
    if isinstance(out, Exception):
        raise out
    return out


def simulate_samples(model: Model, x: np.ndarray | None,
                     rails: Sequence[Mapping[str, np.ndarray] | None]
                     ) -> list[dict[str, np.ndarray] | Exception]:
    """Run several samples, :data:`~ttbpdem.linalg.LANES` at a time in one time loop
    (:func:`run_lanes`); each sample's :func:`simulate` result, or the error it failed
    with (the others run on: a failure is the sample's own)."""
    out: list[dict[str, np.ndarray] | Exception] = []
    for g in range(0, len(rails), LANES):
        out += run_lanes(model, [(x, r, 0.0) for r in rails[g:g + LANES]])
    return out


def simulate(model: Model, x: np.ndarray | None,
             rails: Mapping[str, np.ndarray] | None) -> dict[str, np.ndarray]:
    """Run one sample: the train runs over the given rail irregularities.

    Parameters
    ----------
    model : Model
        From :func:`ttbpdem.models.spatial.build_model`.
    x : ndarray, shape (nx,) or None
        Uniform grid of track positions, m, covering every wheelset position of the run.
    rails : mapping or None
        ``vertical_left``, ``vertical_right`` (positive down) and ``lateral_left``,
        ``lateral_right`` (positive left) rail irregularities on ``x``, m (Eq. 33); None
        for a smooth track.

    Returns
    -------
    dict of ndarray
        ``time`` (nt,) s; every variable of
        :data:`~ttbpdem.models.spatial.responses.RESPONSES` with dims (nt, ...);
        ``wheel_lift`` (n_vehicles, 4, 2) output steps with a wheel off the rail;
        ``contact_iterations`` (n_steps + 1,).

    Raises
    ------
    SimulationDiverged
        If the contact iteration fails, the state becomes non-finite or a wheel leaves
        the contact table (derailment), naming the wheel and the time.
    """
    return run(model, x, rails)

"""Runs of the planar model: the train over samples of rail irregularities, up to
:data:`~ttbpdem.linalg.LANES` of them in one time loop (:func:`simulate_samples`; one:
:func:`simulate`), and constant forces moving with the wheelsets
(:func:`simulate_moving_loads`)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from ttbpdem.contact.kernels import interp_uniform
from ttbpdem.linalg import LANES
from ttbpdem.models import SimulationDiverged, uniform_grid

from .loop import NOT_CONVERGED, NOT_FINITE, time_loop
from .model import Model
from .static import static_equilibrium, static_track
from .structures import (
    Contact,
    Lanes,
    Newmark,
    Profile,
    State,
    Track,
    Vehicles,
    Wheels,
    Work,
    allocate_outputs,
)

#: The initial state of a run: wheel forces (n_wheelsets, 2), track-bridge displacements
#: (n_dofs,), vehicle displacements (n_vehicles, n_v), and its irregularities (a
#: :class:`Profile` of 1-D arrays, the run's row of the loop's).
Start = tuple[np.ndarray, np.ndarray, np.ndarray, Profile]


def _profile(model: Model, x: np.ndarray | None, left: np.ndarray | None,
             right: np.ndarray | None) -> Profile:
    """The run's irregularities on the uniform grid ``x`` (m), checked to cover every
    wheelset position of the run; both wheels ride on the mean of ``left`` and
    ``right`` (m). All None: a smooth track (zero over the run's positions)."""
    positions = model.wheelset_positions(np.array([0.0, model.n_steps * model.dt]))
    lo, hi = float(positions.min()), float(positions.max())
    if left is None and right is None:
        return Profile(lo, hi - lo, np.zeros(2), np.zeros(2))
    if x is None or left is None or right is None:
        raise ValueError("x, vertical_left and vertical_right must all be given "
                         "(or vertical_left and vertical_right both None for a smooth track)")
    x = np.asarray(x, dtype=float)
    left = np.asarray(left, dtype=float)
    right = np.asarray(right, dtype=float)
    if x.ndim != 1 or x.size < 2 or left.shape != x.shape or right.shape != x.shape:
        raise ValueError("x, vertical_left and vertical_right must be 1-D arrays of one "
                         f"length >= 2, got {x.shape}, {left.shape}, {right.shape}")
    x0, dx = uniform_grid(x, lo, hi)
    if not (np.all(np.isfinite(left)) and np.all(np.isfinite(right))):
        raise ValueError("vertical_left and vertical_right must be finite")
    mean = 0.5 * (left + right)  # no roll DOF: both wheels ride on the mean profile
    return Profile(x0, dx, mean, mean)


def _run(model: Model, starts: Sequence[Start], prescribed: bool
         ) -> list[dict[str, np.ndarray] | SimulationDiverged]:
    """The time loop of up to :data:`~ttbpdem.linalg.LANES` runs together, each from its
    static state; each run's result dict of :func:`simulate`, or the error it failed
    with. The runs' irregularities must share one grid."""
    for _, u, _, _ in starts:
        u[model.active_end[0]:] = 0.0        # at rest ahead of the train and far behind it
        u[:model.active_start[0]] = 0.0      # (ttbpdem.models.solve_rows)
    profiles = [p for *_, p in starts]
    if any((p.x0, p.dx, p.left.size) != (profiles[0].x0, profiles[0].dx,
                                         profiles[0].left.size) for p in profiles):
        raise ValueError("the runs of one time loop must share one irregularity grid")
    left = np.zeros((LANES, profiles[0].left.size))
    right = np.zeros_like(left)
    for c, p in enumerate(profiles):
        left[c], right[c] = p.left, p.right
    lanes = Lanes.of(len(starts))
    state = State.at_rest([u for _, u, _, _ in starts], [z for _, _, z, _ in starts],
                          [force for force, *_ in starts])
    out = allocate_outputs(model)
    iterations = np.zeros((LANES, model.n_steps + 1), dtype=np.int64)
    time_loop(Newmark.of(model),
              Track.of(model, Profile(profiles[0].x0, profiles[0].dx, left, right)),
              Vehicles.of(model), Contact.of(model, prescribed), state, Work.of(model),
              Wheels.of(model), lanes, out, iterations)
    n_out = model.n_steps // model.output_every + 1
    results: list[dict[str, np.ndarray] | SimulationDiverged] = []
    for c in range(len(starts)):
        step = int(lanes.step[c])
        if lanes.status[c] == NOT_CONVERGED:
            results.append(SimulationDiverged(
                f"contact iteration did not converge in {model.max_iterations} iterations at "
                f"step {step} (t = {step * model.dt:.4f} s)"))
            continue
        if lanes.status[c] == NOT_FINITE:
            results.append(SimulationDiverged(
                f"non-finite state at step {step} (t = {step * model.dt:.4f} s)"))
            continue
        result = {"time": np.arange(n_out) * model.output_every * model.dt,
                  **{name: values[c] for name, values in out._asdict().items()}}
        result["wheel_lift"] = np.sum(result["wheel_rail_normal_force"] <= 0.0, axis=0)
        result["contact_iterations"] = iterations[c]
        results.append(result)
    return results


def _start(model: Model, x: np.ndarray | None, rails: Mapping[str, np.ndarray] | None
           ) -> Start:
    """A run's irregularities (checked) and its static equilibrium at the initial wheel
    positions (:func:`~ttbpdem.models.planar.static_equilibrium`)."""
    if rails is None:
        profile = _profile(model, None, None, None)
    else:
        profile = _profile(model, x, rails["vertical_left"], rails["vertical_right"])
    positions = model.wheelset_positions(0.0)
    r_left = np.array([interp_uniform(p, profile.x0, profile.dx, profile.left)
                       for p in positions])
    r_right = np.array([interp_uniform(p, profile.x0, profile.dx, profile.right)
                        for p in positions])
    u, z, force = static_equilibrium(model, r_left, r_right)
    return force, u, z, profile


def simulate_samples(model: Model, x: np.ndarray | None,
                     rails: Sequence[Mapping[str, np.ndarray] | None]
                     ) -> list[dict[str, np.ndarray] | Exception]:
    """Run several samples on one grid ``x``, :data:`~ttbpdem.linalg.LANES` at a time in
    one time loop; each sample's :func:`simulate` result, or the error it failed with
    (the others run on: a failure is the sample's own).

    The lanes of a loop share the structure's solves, so a group of ``LANES`` costs
    little more than one sample (the planar paper case: ``make bench``); the results of
    a sample do not depend on the samples beside it.
    """
    results: list[dict[str, np.ndarray] | Exception | None] = [None] * len(rails)
    starts: list[tuple[int, Start]] = []
    for i, r in enumerate(rails):
        try:
            starts.append((i, _start(model, x, r)))
        except (ValueError, SimulationDiverged) as err:
            results[i] = err
    by_grid: dict[tuple[float, float, int], list[tuple[int, Start]]] = {}
    for i, start in starts:         # a smooth run's grid is its own
        profile = start[3]
        by_grid.setdefault((profile.x0, profile.dx, profile.left.size), []).append((i, start))
    for runs in by_grid.values():
        for g in range(0, len(runs), LANES):
            group = runs[g:g + LANES]
            outs = _run(model, [start for _, start in group], prescribed=False)
            for (i, _), out in zip(group, outs, strict=True):
                results[i] = out
    return results  # type: ignore[return-value]


def simulate(model: Model, x: np.ndarray | None,
             rails: Mapping[str, np.ndarray] | None) -> dict[str, np.ndarray]:
    """Run one sample: the train crosses the bridge over the given rail irregularities.

    The run starts from the static equilibrium under the train's weight with the
    irregularity at the initial wheel positions (:func:`~ttbpdem.models.planar.
    static_equilibrium`).

    Parameters
    ----------
    model : Model
        From :func:`~ttbpdem.models.planar.build_model`.
    x : ndarray, shape (nx,) or None
        Uniform grid of track positions, m, covering every wheelset position of the run.
    rails : mapping or None
        ``vertical_left`` and ``vertical_right`` (nx,): vertical irregularity of each
        rail, m, positive downward (rail surface lower); None for a smooth track. The
        planar model drives both wheels of a wheelset with their mean (it has no roll
        DOF, see :mod:`ttbpdem.models.planar`).

    Returns
    -------
    dict of ndarray
        ``time`` (nt,) s; ``bridge_midspan_deflection`` (nt, n_spans) m and
        ``bridge_midspan_acceleration`` (nt, n_spans) m s-2, positive down, from the
        bridge under self-weight; ``carbody_vertical_displacement`` (nt, n_vehicles) m,
        positive down from the unloaded vehicle on the undeformed rail (so at ``t = 0``
        it is the static settlement); ``carbody_vertical_acceleration`` (nt, n_vehicles);
        ``wheel_rail_normal_force`` (nt, n_vehicles, 4, 2) N, last axis (left, right);
        ``wheel_lift`` (n_vehicles, 4, 2): number of output steps with zero force;
        ``contact_iterations`` (n_steps + 1,): corrections per time step.

    Raises
    ------
    SimulationDiverged
        If the contact iteration fails or the state becomes non-finite.
    """
    out = _run(model, [_start(model, x, rails)], prescribed=False)[0]
    if isinstance(out, Exception):
        raise out
    return out


def simulate_moving_loads(model: Model, loads: np.ndarray) -> dict[str, np.ndarray]:
    """Response of the track and bridge to constant forces moving with the wheelsets.

    The vehicles are ignored; each wheelset is replaced by a constant downward force.
    Starts from the static deflection under the forces at ``t = 0``.

    Parameters
    ----------
    model : Model
    loads : ndarray, shape (n_vehicles, 4)
        Force of each wheelset, N.

    Returns
    -------
    dict of ndarray
        ``time``, ``bridge_midspan_deflection`` and ``bridge_midspan_acceleration`` as in
        :func:`simulate`.
    """
    loads = np.asarray(loads, dtype=float)
    if loads.shape != (model.n_vehicles, 4) or not np.all(np.isfinite(loads)):
        raise ValueError(f"loads must be a finite array of shape ({model.n_vehicles}, 4)")
    flat = loads.ravel()
    u = static_track(model, model.wheelset_positions(0.0), flat)
    force = np.stack([flat, np.zeros_like(flat)], axis=1)
    z = np.zeros((model.n_vehicles, model.vehicle_mass.shape[1]))
    out = _run(model, [(force, u, z, Profile(0.0, 1.0, np.zeros(2), np.zeros(2)))],
               prescribed=True)[0]
    if isinstance(out, Exception):
        raise out
    return {key: out[key] for key in ("time", "bridge_midspan_deflection",
                                      "bridge_midspan_acceleration")}

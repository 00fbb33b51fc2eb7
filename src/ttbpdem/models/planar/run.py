"""Runs of the planar model: the train over a sample's rail irregularities
(:func:`simulate`), and constant forces moving with the wheelsets
(:func:`simulate_moving_loads`)."""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from ttbpdem.contact.kernels import interp_uniform
from ttbpdem.models import SimulationDiverged, uniform_grid

from .loop import NOT_CONVERGED, NOT_FINITE, time_loop
from .model import Model
from .static import static_equilibrium, static_track
from .structures import (
    Contact,
    Newmark,
    Profile,
    State,
    Track,
    Vehicles,
    Wheels,
    Work,
    allocate_outputs,
)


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


def _run(model: Model, force: np.ndarray, u: np.ndarray, z: np.ndarray, profile: Profile,
         prescribed: bool) -> dict[str, np.ndarray]:
    """The time loop from the static state ``u``, ``z``, ``force``; the result dict of
    :func:`simulate`."""
    u[model.active_end[0]:] = 0.0        # at rest ahead of the train and far behind it
    u[:model.active_start[0]] = 0.0      # (ttbpdem.models.solve_rows)
    out = allocate_outputs(model)
    iterations = np.zeros(model.n_steps + 1, dtype=np.int64)
    status, step = time_loop(Newmark.of(model), Track.of(model, profile), Vehicles.of(model),
                             Contact.of(model, prescribed), State.at_rest(u, z, force),
                             Work.of(model), Wheels.of(model), out, iterations)
    if status == NOT_CONVERGED:
        raise SimulationDiverged(f"contact iteration did not converge in {model.max_iterations} "
                                 f"iterations at step {step} (t = {step * model.dt:.4f} s)")
    if status == NOT_FINITE:
        raise SimulationDiverged(f"non-finite state at step {step} (t = {step * model.dt:.4f} s)")
    n_out = model.n_steps // model.output_every + 1
    result = {"time": np.arange(n_out) * model.output_every * model.dt, **out._asdict()}
    result["wheel_lift"] = np.sum(out.wheel_rail_normal_force <= 0.0, axis=0)
    result["contact_iterations"] = iterations
    return result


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
    return _run(model, force, u, z, profile, prescribed=False)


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
    out = _run(model, force, u, z, Profile(0.0, 1.0, np.zeros(2), np.zeros(2)),
               prescribed=True)
    return {key: out[key] for key in ("time", "bridge_midspan_deflection",
                                      "bridge_midspan_acceleration")}

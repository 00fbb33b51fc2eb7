"""What the planar and the spatial model share: run settings, vehicle arrays, predictor.

Both models integrate the vehicles with the average-acceleration Newmark rule (Yu & Mao
2017, section 3; Newmark 1959, beta = 1/4, gamma = 1/2) on the effective stiffness
``K_v + 4/dt^2 M_v + 2/dt C_v`` of each vehicle, inverted once (:func:`vehicle_arrays`),
and in a time step first solve each vehicle with the previous step's contact forces
(:func:`vehicle_rhs`, the model's contact loads, :func:`vehicle_solve`); the track and
bridge on the envelope Cholesky factor of their own effective stiffness
(:func:`newmark_factors`, :class:`EnvelopeFactor`). The functions here keep the
floating-point operation order of both models' time loops as it was before they were
shared, so a model that adopts one changes no bit of its results.

References
----------
Yu Z., Mao J. (2017), Eng. Struct. 144, 120-138, Eq. (39) and the Newmark-beta
integration of section 3.
Newmark N.M. (1959), J. Eng. Mech. Div. ASCE 85(EM3), 67-94 (average acceleration,
beta = 1/4, gamma = 1/2).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from typing import Any, NamedTuple

import numpy as np
import scipy.sparse as sp

from ttbpdem import layout
from ttbpdem.linalg import envelope_factor, kernel
from ttbpdem.models import RunModel
from ttbpdem.models import front_positions as check_front
from ttbpdem.vehicle import VehicleMatrices, static_wheelset_loads

__all__ = ["EnvelopeFactor", "alone", "run_settings", "vehicle_arrays", "newmark_factors",
           "vehicle_rhs", "vehicle_solve", "static_response"]


class EnvelopeFactor(NamedTuple):
    """An envelope Cholesky factor ``L`` (:func:`ttbpdem.linalg.envelope_factor`, whose
    tuple it takes: ``EnvelopeFactor(*factor)``) as a typed numba structure: row ``i``
    of ``L`` left of the diagonal from column ``first[i]`` at ``lo_val[lo_ptr[i]:]``,
    row ``i`` of ``L^T`` right of it at ``up_val[up_ptr[i]:]``, ``inv_diag`` the
    reciprocal diagonal; the arguments of :func:`ttbpdem.linalg.forward_solve`,
    :func:`~ttbpdem.linalg.backward_solve` and :func:`~ttbpdem.linalg.envelope_solve`."""

    first: np.ndarray
    lo_ptr: np.ndarray
    lo_val: np.ndarray
    up_ptr: np.ndarray
    up_val: np.ndarray
    inv_diag: np.ndarray


def run_settings(config: Mapping[str, Any], sim: Mapping[str, Any],
                 n_vehicles: int) -> dict[str, Any]:
    """The :class:`~ttbpdem.models.RunModel` fields of a model's ``Model``.

    Parameters
    ----------
    config : mapping
        The whole configuration (``train``, ``bridge``, ``simulation``).
    sim : mapping
        ``simulation_settings(config)`` (:func:`ttbpdem.models.simulation_settings`).
    n_vehicles : int

    Returns
    -------
    dict
        ``dt`` (s), ``n_steps``, ``output_every``, ``speed`` (m/s), ``x_start`` (m, the
        leading wheelset ``simulation.start_before_bridge`` before the bridge),
        ``offsets`` (m, each wheelset behind the leading one), ``n_vehicles``,
        ``gravity`` (m s-2), ``contact_tolerance`` and ``max_iterations``.
    """
    return {"dt": sim["dt"], "n_steps": sim["n_steps"], "output_every": sim["every"],
            "speed": layout.speed(config),
            "x_start": -float(config["simulation"]["start_before_bridge"]),
            "offsets": layout.axle_offsets(config).ravel(), "n_vehicles": n_vehicles,
            "gravity": sim["gravity"], "contact_tolerance": sim["tol"],
            "max_iterations": sim["iters"]}


def vehicle_arrays(vehicles: Sequence[VehicleMatrices], dt: float,
                   gravity: float) -> dict[str, np.ndarray]:
    """The train's vehicle matrices stacked, with their Newmark effective inverses.

    Parameters
    ----------
    vehicles : sequence of VehicleMatrices
        :func:`ttbpdem.vehicle.train_vehicles`, all of one kind.
    dt : float
        Time step, s.
    gravity : float
        m s-2.

    Returns
    -------
    dict of ndarray
        ``vehicle_mass``, ``vehicle_damping``, ``vehicle_stiffness`` (n_vehicles, n_v,
        n_v); ``vehicle_effective_inverse``, the inverse of ``K + 4/dt^2 M + 2/dt C``;
        ``vehicle_gravity`` (n_vehicles, n_v) N; ``wheelset_dofs`` (n_vehicles, 4, ...)
        int64; ``static_loads`` (n_wheelsets,) N per wheelset
        (:func:`ttbpdem.vehicle.static_wheelset_loads`). The keys are the ``Model``
        fields of both models.
    """
    mass = np.array([v.mass for v in vehicles])
    damping = np.array([v.damping for v in vehicles])
    stiffness = np.array([v.stiffness for v in vehicles])
    return {
        "vehicle_mass": mass, "vehicle_damping": damping, "vehicle_stiffness": stiffness,
        "vehicle_effective_inverse": np.linalg.inv(stiffness + (4.0 / dt**2) * mass
                                                   + (2.0 / dt) * damping),
        "vehicle_gravity": np.array([v.gravity_load(gravity) for v in vehicles]),
        "wheelset_dofs": np.array([v.wheelset_dofs for v in vehicles], dtype=np.int64),
        "static_loads": np.concatenate([static_wheelset_loads(v, gravity) for v in vehicles]),
    }


def newmark_factors(stiffness: sp.csr_matrix, mass: sp.csr_matrix, damping: sp.csr_matrix,
                    dt: float) -> tuple[tuple[np.ndarray, ...], tuple[np.ndarray, ...]]:
    """Envelope Cholesky factors (:func:`ttbpdem.linalg.envelope_factor`) of the
    track-bridge Newmark effective stiffness ``K + 4/dt^2 M + 2/dt C`` and of ``K`` (the
    static solve), in that order; ``dt`` in s."""
    effective = envelope_factor(stiffness + (4.0 / dt**2) * mass + (2.0 / dt) * damping)
    return effective, envelope_factor(stiffness)


@kernel
def vehicle_rhs(mass: np.ndarray, damping: np.ndarray, gravity: np.ndarray, z: np.ndarray,
                zd: np.ndarray, za: np.ndarray, dt: float, out: np.ndarray) -> None:
    """Newmark right-hand side of one vehicle without its contact forces, into ``out``.

    ``out = g + M (a0 z + a2 z' + z'') + C (a1 z + z')`` with ``a0 = 4/dt^2``,
    ``a1 = 2/dt``, ``a2 = 4/dt`` (average acceleration): ``mass``, ``damping`` (n_v,
    n_v), ``gravity`` (n_v,) N, the state ``z`` (m or rad), ``zd``, ``za`` of the
    previous step. Each row is summed over the columns in order, mass then damping
    term per column.
    """
    a0, a1, a2 = 4.0 / dt**2, 2.0 / dt, 4.0 / dt
    n = out.size
    for i in range(n):
        s = gravity[i]
        for j in range(n):
            s += mass[i, j] * (a0 * z[j] + a2 * zd[j] + za[j])
            s += damping[i, j] * (a1 * z[j] + zd[j])
        out[i] = s


@kernel
def alone(live: np.ndarray) -> bool:
    """Whether lane 0 is the only one of a time loop's lanes ``live`` (bool) that runs (a
    run on its own): the solves then take the single kernels of :mod:`ttbpdem.linalg` on
    its column, which cost less than the lane kernels on all (the same operations on it
    in the same order: the same bits)."""
    if not live[0]:
        return False
    for c in range(1, live.size):
        if live[c]:
            return False
    return True


@kernel
def vehicle_solve(inverse: np.ndarray, rhs: np.ndarray, out: np.ndarray) -> None:
    """``out = inverse rhs`` for one vehicle's effective inverse (n_v, n_v), each row
    summed over the columns in order: the vehicle's displacements of the step."""
    n = out.size
    for i in range(n):
        s = 0.0
        for j in range(n):
            s += inverse[i, j] * rhs[j]
        out[i] = s


def static_response(model: RunModel, front_positions: Any, rail_start: float,
                    rail_end: float, midspan_deflection: Callable[[np.ndarray], np.ndarray]
                    ) -> dict[str, np.ndarray]:
    """Static mid-span deflections with the leading wheelset at each of
    ``front_positions``, by a model's static solve.

    Parameters
    ----------
    model : RunModel
    front_positions : array_like, shape (n_positions,)
        Track position of the leading wheelset, m; checked to be finite and to keep every
        wheelset on the rail ``[rail_start, rail_end]`` (m).
    rail_start, rail_end : float
        m.
    midspan_deflection : callable
        The model's static solve: the wheelset positions (n_wheelsets,) m to the
        mid-span deflection of each span (n_spans,) m, positive down, under the static
        wheelset loads.

    Returns
    -------
    dict of ndarray
        ``front_position`` (n_positions,) m and ``bridge_midspan_deflection``
        (n_positions, n_spans) m.
    """
    front = check_front(front_positions, model.offsets, rail_start, rail_end)
    deflection = np.array([midspan_deflection(x - model.offsets) for x in front])
    return {"front_position": front, "bridge_midspan_deflection": deflection}

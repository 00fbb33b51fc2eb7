"""The time loop's inputs, state and outputs as typed numba structures.

Each structure is a :class:`typing.NamedTuple`, which numba takes as an argument (a
typed tuple: each field keeps its own type, array layouts included). They are built
from a :class:`~ttbpdem.models.planar.model.Model` for each run (cheap: the
arrays are the model's own, or new zeros), so a model changed with
:func:`dataclasses.replace` runs as it is. Units: m, s, N; arrays in the
position-sorted DOF order of the track-bridge model.

:class:`Outputs` has the fields of :data:`~ttbpdem.models.planar.model.RESPONSES`, in
their order, each allocated from its ``dims``: a new response is its entry there and
its line in :func:`~ttbpdem.models.planar.loop.record`.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ..common import EnvelopeFactor
from .model import RESPONSES, Model

#: Wheelsets per vehicle and wheels per wheelset.
WHEELSETS, SIDES = 4, 2


class Newmark(NamedTuple):
    """Time stepping and the track-bridge Newmark operators (average acceleration).

    ``indptr``, ``indices``, ``mass``, ``damping``: M and C on the union of their
    sparsity patterns (:func:`ttbpdem.linalg.newmark_rhs`); ``effective``: the factor of
    ``K + 4/dt^2 M + 2/dt C``; ``start``, ``end`` (n_steps + 1,): each step solves the
    rows from ``start`` on and below ``end``, the rest held at rest
    (:func:`ttbpdem.models.solve_rows`).
    """

    dt: float
    n_steps: int
    output_every: int
    indptr: np.ndarray
    indices: np.ndarray
    mass: np.ndarray
    damping: np.ndarray
    effective: EnvelopeFactor
    start: np.ndarray
    end: np.ndarray

    @classmethod
    def of(cls, model: Model) -> Newmark:
        """The time stepping and operators of ``model``."""
        return cls(model.dt, model.n_steps, model.output_every, *model.newmark,
                   EnvelopeFactor(*model.effective), model.active_start, model.active_end)


class Profile(NamedTuple):
    """The rail irregularities of a run on a uniform grid (``x0``, ``dx``, m), m,
    positive down: what the left and the right wheels ride on."""

    x0: float
    dx: float
    left: np.ndarray
    right: np.ndarray


class Track(NamedTuple):
    """The rail beam the wheels run on and the DOFs the outputs read.

    ``element_dofs`` (n_elements, 4) the DOFs of each rail element from ``x0`` (m) on,
    ``element_length`` m long; ``element_compliance`` (n_elements, reach + 1, 4, 4) the
    blocks of the inverse effective stiffness between elements ``e`` and ``e + d``;
    ``midspan_dofs`` (n_spans,) the girders' mid-span deflections; ``profile`` the
    sample's irregularities.
    """

    x0: float
    element_length: float
    element_dofs: np.ndarray
    element_compliance: np.ndarray
    midspan_dofs: np.ndarray
    profile: Profile

    @classmethod
    def of(cls, model: Model, profile: Profile) -> Track:
        """The rail of ``model`` with the run's irregularities ``profile``."""
        return cls(model.rail_x0, model.rail_element_length, model.element_dofs,
                   model.element_compliance, model.midspan_dofs, profile)


class Vehicles(NamedTuple):
    """The train: its motion (leading wheelset at ``x_start`` m at ``t = 0``, ``speed``
    m/s, each wheelset ``offsets`` m behind it) and each vehicle's matrices
    (n_vehicles, n_v, n_v), gravity loads (n_vehicles, n_v) and wheelset DOFs
    (n_vehicles, 4)."""

    speed: float
    x_start: float
    offsets: np.ndarray
    mass: np.ndarray
    damping: np.ndarray
    effective_inverse: np.ndarray
    gravity: np.ndarray
    wheelset_dofs: np.ndarray

    @classmethod
    def of(cls, model: Model) -> Vehicles:
        """The train of ``model``."""
        return cls(model.speed, model.x_start, model.offsets, model.vehicle_mass,
                   model.vehicle_damping, model.vehicle_effective_inverse,
                   model.vehicle_gravity, model.wheelset_dofs)


class Contact(NamedTuple):
    """The contact law and its iteration: Hertz constants ``hertz_g`` (n_wheelsets,)
    m N^-2/3 or ``rigid`` contact; ``prescribed``: the forces stay as given (moving
    loads, no vehicles); ``tolerance`` N of the Hertz residual (or the rigid force
    increment), at most ``max_iterations`` corrections a step; ``local``: the
    corrections after a step's first move the rail under the wheels by its compliance
    alone (``simulation.solver: fast``, :func:`~ttbpdem.models.planar.loop.
    iterate_contact`)."""

    hertz_g: np.ndarray
    rigid: bool
    prescribed: bool
    tolerance: float
    max_iterations: int
    local: bool

    @classmethod
    def of(cls, model: Model, prescribed: bool) -> Contact:
        """The contact of ``model``, the tolerance ``contact_tolerance`` times the
        largest static wheelset load; ``prescribed`` for moving loads."""
        return cls(model.hertz_G, model.rigid_contact, prescribed,
                   model.contact_tolerance * float(np.max(model.static_loads)),
                   model.max_iterations, model.solver == "fast")


class State(NamedTuple):
    """The state of a step: track-bridge displacements ``u`` (n_dofs,), velocities,
    accelerations; vehicle ones ``z`` (n_vehicles, n_v); wheel forces ``force``
    (n_wheelsets, 2) N, (left, right)."""

    u: np.ndarray
    ud: np.ndarray
    ua: np.ndarray
    z: np.ndarray
    zd: np.ndarray
    za: np.ndarray
    force: np.ndarray

    @classmethod
    def at_rest(cls, u: np.ndarray, z: np.ndarray, force: np.ndarray) -> State:
        """The state of displacements ``u``, ``z`` and forces ``force`` at rest."""
        return cls(u, np.zeros(u.size), np.zeros(u.size), z, np.zeros_like(z),
                   np.zeros_like(z), force)


class Work(NamedTuple):
    """Track-bridge and vehicle vectors of a step: the right-hand side ``rhs`` and the
    Newmark operands ``tmp1``, ``tmp2`` of the next one; the contact corrections
    ``corr`` and their sum ``corr_sum``; the step's solution ``u_new``, ``z_new``; one
    vehicle's right-hand side ``vrhs``."""

    rhs: np.ndarray
    tmp1: np.ndarray
    tmp2: np.ndarray
    corr: np.ndarray
    corr_sum: np.ndarray
    u_new: np.ndarray
    z_new: np.ndarray
    vrhs: np.ndarray

    @classmethod
    def of(cls, model: Model) -> Work:
        """Zero vectors for ``model``."""
        n, n_v = model.n_dofs, model.vehicle_mass.shape[1]
        return cls(*(np.zeros(n) for _ in range(6)), np.zeros((model.n_vehicles, n_v)),
                   np.zeros(n_v))


class Wheels(NamedTuple):
    """The contact points of a step and the contact iteration's arrays, per wheelset.

    ``elem`` the rail element under the wheelset and ``shape`` (n_wheelsets, 4) its
    Hermite weights; ``r_left``, ``r_right`` the irregularities under its wheels (m);
    ``comp``, ``comp_off`` the tridiagonal point compliance of rail and wheelsets
    (m/N) and its rail part ``rail_comp``, ``rail_comp_off``; the approaches
    ``d_left``, ``d_right`` (m); the wheelset forces ``s_cur`` before and ``s_new`` after
    a Newton solve and their increment ``d_s`` (N); ``scratch`` (4, n_wheelsets); the
    rail's motion under each wheelset by the local corrections ``local`` (m).
    """

    elem: np.ndarray
    shape: np.ndarray
    r_left: np.ndarray
    r_right: np.ndarray
    comp: np.ndarray
    comp_off: np.ndarray
    d_left: np.ndarray
    d_right: np.ndarray
    s_cur: np.ndarray
    s_new: np.ndarray
    d_s: np.ndarray
    scratch: np.ndarray
    rail_comp: np.ndarray
    rail_comp_off: np.ndarray
    local: np.ndarray

    @classmethod
    def of(cls, model: Model) -> Wheels:
        """Zero arrays for the wheelsets of ``model``."""
        n_ws = model.offsets.size
        return cls(np.zeros(n_ws, dtype=np.int64), np.zeros((n_ws, 4)), np.zeros(n_ws),
                   np.zeros(n_ws), np.zeros(n_ws), np.zeros(max(n_ws - 1, 1)),
                   *(np.zeros(n_ws) for _ in range(5)), np.zeros((4, n_ws)), np.zeros(n_ws),
                   np.zeros(max(n_ws - 1, 1)), np.zeros(n_ws))


#: The recorded responses: a field per entry of RESPONSES, in its order, each of shape
#: (n_out, *dims) (:func:`allocate_outputs`).
Outputs = NamedTuple("Outputs", [(name, np.ndarray) for name in RESPONSES])


def allocate_outputs(model: Model) -> Outputs:
    """Zero arrays of :class:`Outputs`, shape ``(n_out, *sizes of the dims)``, with
    ``n_out = n_steps // output_every + 1`` output steps."""
    n_out = model.n_steps // model.output_every + 1
    sizes = {"span": model.n_spans, "vehicle": model.n_vehicles, "wheelset": WHEELSETS,
             "side": SIDES}
    return Outputs(*(np.zeros((n_out, *(sizes[dim] for dim in response.dims)))
                     for response in RESPONSES.values()))

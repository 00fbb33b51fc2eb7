"""The time loop's inputs, state and outputs as typed numba structures.

Each structure is a :class:`typing.NamedTuple`, which numba takes as an argument (a
typed tuple: each field keeps its own type, array layouts included). They are built
from a :class:`~ttbpdem.models.planar.model.Model` for each run (cheap: the
arrays are the model's own, or new zeros), so a model changed with
:func:`dataclasses.replace` runs as it is. Units: m, s, N; arrays in the
position-sorted DOF order of the track-bridge model. The runs that go together are
lanes (:data:`~ttbpdem.linalg.LANES`): each per-run array has a lane axis, the second
of the track-bridge vectors (a run a column, which the lane kernels solve at once) and
the first of the rest. A kernel that reads a structure's field counts a reference to
the array (an atomic increment and decrement), so the structures hold every lane
rather than a structure per lane, and the kernels loop over the lanes.

:class:`Outputs` has the fields of :data:`~ttbpdem.models.planar.model.RESPONSES`, in
their order, each allocated from its ``dims``: a new response is its entry there and
its line in :func:`~ttbpdem.models.planar.loop.record`.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ttbpdem.linalg import LANES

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
    """The rail irregularities of the lanes' runs on one uniform grid (``x0``, ``dx``,
    m), m, positive down: what the left and the right wheels ride on, (LANES, nx)."""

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
    """The state of a step, each sample a lane (:data:`~ttbpdem.linalg.LANES`): the
    track-bridge displacements ``u``, velocities ``ud``, accelerations ``ua`` (n_dofs,
    LANES: a lane a column, which the lane kernels of :mod:`ttbpdem.linalg` solve at
    once); the vehicle ones ``z``, ``zd``, ``za`` (LANES, n_vehicles, n_v); the wheel
    forces ``force`` (LANES, n_wheelsets, 2) N, (left, right)."""

    u: np.ndarray
    ud: np.ndarray
    ua: np.ndarray
    z: np.ndarray
    zd: np.ndarray
    za: np.ndarray
    force: np.ndarray

    @classmethod
    def at_rest(cls, u: list[np.ndarray], z: list[np.ndarray], force: list[np.ndarray]
                ) -> State:
        """At rest at the displacements ``u``, ``z`` and forces ``force`` of each run (at
        most ``LANES``; the lanes beyond are zero)."""
        if not 1 <= len(u) <= LANES:
            raise ValueError(f"1 to {LANES} runs go together, got {len(u)}")
        lanes_u = np.zeros((u[0].size, LANES))
        lanes_z = np.zeros((LANES, *z[0].shape))
        lanes_f = np.zeros((LANES, *force[0].shape))
        for c in range(len(u)):
            lanes_u[:, c], lanes_z[c], lanes_f[c] = u[c], z[c], force[c]
        return cls(lanes_u, np.zeros_like(lanes_u), np.zeros_like(lanes_u), lanes_z,
                   np.zeros_like(lanes_z), np.zeros_like(lanes_z), lanes_f)


class Work(NamedTuple):
    """The vectors of a step, a column or a row per lane like :class:`State`'s: the
    track-bridge right-hand side ``rhs`` and the Newmark operands ``tmp1``, ``tmp2`` of
    the next one; the contact corrections ``corr`` and their sum ``corr_sum``; the
    step's solution ``u_new`` (n_dofs, LANES), ``z_new`` (LANES, n_vehicles, n_v); one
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
        return cls(*(np.zeros((n, LANES)) for _ in range(6)),
                   np.zeros((LANES, model.n_vehicles, n_v)), np.zeros(n_v))


class Wheels(NamedTuple):
    """The contact points of a step and the contact iteration's arrays.

    The same in every lane (the train is at one place): ``elem`` the rail element under
    each wheelset and ``shape`` (n_wheelsets, 4) its Hermite weights; ``comp``,
    ``comp_off`` the tridiagonal point compliance of rail and wheelsets (m/N) and its
    rail part ``rail_comp``, ``rail_comp_off``; ``scratch`` (4, n_wheelsets). Per lane
    (LANES, n_wheelsets): the irregularities under the wheels ``r_left``, ``r_right``
    (m); the approaches ``d_left``, ``d_right`` (m); the wheelset forces ``s_cur`` before
    and ``s_new`` after a Newton solve and their increment ``d_s`` (N); the rail's motion
    under each wheelset by the local corrections ``local`` (m).
    """

    elem: np.ndarray
    shape: np.ndarray
    comp: np.ndarray
    comp_off: np.ndarray
    rail_comp: np.ndarray
    rail_comp_off: np.ndarray
    scratch: np.ndarray
    r_left: np.ndarray
    r_right: np.ndarray
    d_left: np.ndarray
    d_right: np.ndarray
    s_cur: np.ndarray
    s_new: np.ndarray
    d_s: np.ndarray
    local: np.ndarray

    @classmethod
    def of(cls, model: Model) -> Wheels:
        """Zero arrays for the wheelsets of ``model``."""
        n_ws = model.offsets.size
        n_off = max(n_ws - 1, 1)
        return cls(np.zeros(n_ws, dtype=np.int64), np.zeros((n_ws, 4)), np.zeros(n_ws),
                   np.zeros(n_off), np.zeros(n_ws), np.zeros(n_off), np.zeros((4, n_ws)),
                   *(np.zeros((LANES, n_ws)) for _ in range(8)))


class Lanes(NamedTuple):
    """Which lanes run and how they end (each (LANES,)): ``live`` the lane runs a sample
    that has not failed (a lane without one, or failed, stays at zero); ``status``,
    ``step`` how and when it ended (:data:`~ttbpdem.models.planar.loop.OK` ...); ``it``
    its contact corrections in the step; ``pending`` whether its contact iteration is
    still running; ``structure`` whether its correction goes through the structure's
    solve."""

    live: np.ndarray
    status: np.ndarray
    step: np.ndarray
    it: np.ndarray
    pending: np.ndarray
    structure: np.ndarray

    @classmethod
    def of(cls, n_runs: int) -> Lanes:
        """The first ``n_runs`` lanes live."""
        live = np.zeros(LANES, dtype=np.bool_)
        live[:n_runs] = True
        return cls(live, *(np.zeros(LANES, dtype=np.int64) for _ in range(3)),
                   np.zeros(LANES, dtype=np.bool_), np.zeros(LANES, dtype=np.bool_))


#: The recorded responses: a field per entry of RESPONSES, in its order, each of shape
#: (LANES, n_out, *dims) (:func:`allocate_outputs`).
Outputs = NamedTuple("Outputs", [(name, np.ndarray) for name in RESPONSES])


def allocate_outputs(model: Model) -> Outputs:
    """Zero arrays of :class:`Outputs`, shape ``(LANES, n_out, *sizes of the dims)``, with
    ``n_out = n_steps // output_every + 1`` output steps."""
    n_out = model.n_steps // model.output_every + 1
    sizes = {"span": model.n_spans, "vehicle": model.n_vehicles, "wheelset": WHEELSETS,
             "side": SIDES}
    return Outputs(*(np.zeros((LANES, n_out, *(sizes[dim] for dim in response.dims)))
                     for response in RESPONSES.values()))

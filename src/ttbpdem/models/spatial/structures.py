"""The typed structures the spatial model's numba kernels take (``typing.NamedTuple``).

The constant ones, from the built :class:`~ttbpdem.models.spatial.assembly.Model`
(:func:`system`): the run's time stepping (:class:`Run`), the track-bridge structure's
Newmark operators (:class:`Track`), the two rails (:class:`Rails`), the vehicles
(:class:`Vehicles`) and the wheel/rail contact (:class:`Contact`), together a
:class:`System`. The samples of one time loop (up to :data:`~ttbpdem.linalg.LANES`,
each a lane) share the :class:`Block` of their track-bridge vectors, a column each, and
the loop's :class:`Lanes`. Per sample: the rail irregularities (:class:`Excitation`) and
the mutable :class:`State` (:func:`state`): the Newmark state (:class:`Motion`, its
track-bridge vectors the sample's columns of the block), where the wheelsets stand in
the step (:class:`Wheels`), the contact points (:class:`Points`) and the loop's work
arrays (:class:`Work`); the run's :class:`Diagnostics`. The responses are
:class:`ttbpdem.models.spatial.responses.Responses`.

Contact points of a wheelset: left and right tread, then left and right flange where
the table has a flange region (point ``p``: side ``p % 2``, region ``p // 2``).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, NamedTuple

import numba
import numpy as np

from ttbpdem.linalg import LANES

from ..common import EnvelopeFactor
from .table import N_STATE

if TYPE_CHECKING:
    from .assembly import Model

__all__ = ["Block", "Contact", "Diagnostics", "Excitation", "Lanes", "Motion", "Points",
           "Rails", "Run", "State", "System", "Track", "Vehicles", "Wheels", "Work", "block",
           "inlined", "lanes", "state", "system", "wheels"]

#: :data:`ttbpdem.jit.kernel` compiled into its numba callers (``inline="always"``)
#: rather than called: for the kernels a contact iteration runs many times, each call of
#: which would pass these structures' arrays (several hundred words) and count their
#: references.
inlined = numba.njit(cache=True, error_model="numpy", inline="always")


class Run(NamedTuple):
    """Time stepping, and the train's place on the track."""

    n_steps: int
    output_every: int
    dt: float                       # s
    speed: float                    # m/s
    x_start: float                  # m, leading wheelset at t = 0
    offsets: np.ndarray             # (n_wheelsets,) m behind the leading one
    active_start: np.ndarray        # (n_steps + 1,) leading DOFs held at rest in each step
    active_end: np.ndarray          # (n_steps + 1,) leading DOFs solved for in each step


class Track(NamedTuple):
    """Newmark operators of the track and bridge (``Model.newmark``: M and C on the union
    of their sparsity patterns, :func:`ttbpdem.linalg.union_csr`; ``Model.effective``:
    the factor of ``K + 4/dt^2 M + 2/dt C``) and the bridge's mid-span DOFs."""

    indptr: np.ndarray
    indices: np.ndarray
    mass: np.ndarray
    damping: np.ndarray
    effective: EnvelopeFactor
    midspan: np.ndarray             # (n_spans,) girder vertical DOF at mid-span


class Rails(NamedTuple):
    """The two rails' elements and their local compliance blocks."""

    x0: float                       # m, start of the rails
    element_length: float           # m
    dofs: np.ndarray                # (2, n_elements, 10) per side (left, right)
    compliance: np.ndarray          # (n_elements, reach + 1, 20, 20): Model.rail_compliance
    reach: int                      # elements within the local update's reach


class Vehicles(NamedTuple):
    """The vehicles' Newmark matrices and their wheelsets."""

    mass: np.ndarray                # (n_vehicles, 38, 38)
    damping: np.ndarray
    effective_inverse: np.ndarray   # inverse of K + 4/dt^2 M + 2/dt C
    gravity: np.ndarray             # (n_vehicles, 38) N
    wheelset_dofs: np.ndarray       # (n_vehicles, 4, 5): x, y, z, roll, yaw
    nominal_radius: np.ndarray      # (n_wheelsets,) m
    static_wheel: np.ndarray        # (n_wheelsets,) N, static load of a wheel


class Contact(NamedTuple):
    """The wheel/rail contact: table, laws and the contact iteration's settings."""

    table: np.ndarray               # (n_regions, n_fields, n_shift, 2): table_arrays
    y0: float                       # m, the table's first lateral shift
    dy: float                       # m, its step
    head_height: float              # m, rail head above the rail's torsion axis
    shear_modulus: float            # Pa
    friction: float                 # <= 0: linear Kalker, else the saturation's mu
    tolerance: float                # N, on every contact force's change
    max_iterations: int
    fast: bool                      # simulation.solver fast: point_compliance_factored


class System(NamedTuple):
    """Everything constant of a run, as the kernels take it."""

    run: Run
    track: Track
    rails: Rails
    vehicles: Vehicles
    contact: Contact


class Excitation(NamedTuple):
    """Rail irregularities on a uniform grid: vertical left, right (positive down),
    lateral left, right (positive left), m."""

    x0: float                       # m
    dx: float                       # m
    values: np.ndarray              # (4, nx) m


class Block(NamedTuple):
    """The track-bridge vectors of a loop's lanes, one column each (n_dofs,
    :data:`~ttbpdem.linalg.LANES`; one column for a run on its own): what
    :class:`Motion` and :class:`Work` of a lane view as its column, which the
    structure's solves take all at once."""

    u: np.ndarray
    ud: np.ndarray
    ua: np.ndarray
    u_new: np.ndarray
    tmp1: np.ndarray
    tmp2: np.ndarray
    rhs: np.ndarray
    corr: np.ndarray


class Lanes(NamedTuple):
    """Each lane of a loop: whether it runs, how it ended, and its contact iteration."""

    live: np.ndarray                # (LANES,) bool: the lane's sample runs
    status: np.ndarray              # (LANES,) int: 0 ran through, else the failure
    step: np.ndarray                # (LANES,) int: the step it ended at
    wheel: np.ndarray               # (LANES,) int: the failed wheel (2 k + side), or -1
    running: np.ndarray             # (LANES,) bool: its contact iteration goes on
    pending: np.ndarray             # (LANES,) bool: converged on local rail updates, the
                                    # exact update due
    it: np.ndarray                  # (LANES,) int: contact iterations of the step
    omega: np.ndarray               # (LANES,) its Aitken factor


class Motion(NamedTuple):
    """Newmark state of the track and bridge (``u``, m and rad, with its rates) and of
    the vehicles (``z``), the step's trial solutions ``u_new``, ``z_new`` and the
    vectors of the next step's right-hand side (:func:`ttbpdem.linalg.newmark_operands`);
    the track-bridge vectors are the lane's columns of the :class:`Block`."""

    u: np.ndarray                   # (n_dofs,)
    ud: np.ndarray
    ua: np.ndarray
    z: np.ndarray                   # (n_vehicles, 38)
    zd: np.ndarray
    za: np.ndarray
    u_new: np.ndarray
    z_new: np.ndarray
    tmp1: np.ndarray                # (n_dofs,)
    tmp2: np.ndarray


class Wheels(NamedTuple):
    """Where the wheelsets stand in the step: on the rails and on the irregularities."""

    element: np.ndarray             # (n_wheelsets,) int, the rail element under each
    xi: np.ndarray                  # (n_wheelsets,) its local coordinate in [0, 1]
    shape: np.ndarray               # (n_wheelsets, 4) Hermite weights there
    slope: np.ndarray               # (n_wheelsets, 4) their slopes along the track
    irregularity: np.ndarray        # (n_wheelsets, 2, 3) per side: lateral (positive
                                    # left), vertical (positive down), its slope
    rows: np.ndarray                # (3,) int: lowest rail DOF under the train, the
                                    # end and the start of the step's active rows


class Points(NamedTuple):
    """The wheelsets' contact points: states, forces and the loads they apply."""

    state: np.ndarray               # (n_wheelsets, n_points, N_STATE): WheelState
    force: np.ndarray               # (n_wheelsets, n_points, 4) N, N m: N, F_xi, F_eta,
                                    # M_zeta applied
    on_wheelset: np.ndarray         # (n_wheelsets, n_points, 5) generalized forces of
                                    # the applied forces on the wheelsets
    on_rail: np.ndarray             # (n_wheelsets, n_points, 3) their rail point loads
    next_on_wheelset: np.ndarray    # the same of the relaxed new forces
    next_on_rail: np.ndarray
    newton: np.ndarray              # (n_wheelsets, n_points, 4) the Newton's forces
    update: np.ndarray              # (n_wheelsets, n_points, 3) last update (Aitken)
    compliance: np.ndarray          # (n_wheelsets, m, m) point compliances, m = 3 n_points


class Work(NamedTuple):
    """Work arrays of the loop's kernels (``rhs`` and ``corr`` the lane's columns of the
    :class:`Block`)."""

    rhs: np.ndarray                 # (n_dofs,)
    vel: np.ndarray                 # (n_dofs,) track velocities at the wheels' elements
    corr: np.ndarray                # (n_dofs,) rail load increments of the local updates
    loads: np.ndarray               # (n_wheelsets, 2, 10) one update's element loads
    local: np.ndarray               # (n_wheelsets, 2, 10) rail motion of the updates
    vrhs: np.ndarray                # (38,)
    wheelset: np.ndarray            # (2, 5) a wheelset's x, y, z, roll, yaw and rates
    rail: np.ndarray                # (11,) the rail at a wheel (rail_at_wheel)
    force: np.ndarray               # (4,)
    forces: np.ndarray              # (n_points, 4)
    spread: np.ndarray              # (10,)
    spreads: np.ndarray             # (n_points, 3, 10)
    dw: np.ndarray                  # (n_points, 3, 5) force directions on the wheelset
    dr: np.ndarray                  # (n_points, 3, 3) and on the rail
    through_wheelset: np.ndarray    # (n_points, 3, 5) dw through the vehicle's inverse
    through_rail: np.ndarray        # (n_points, 3, 10) spreads through the rail's block
    jacobian: np.ndarray            # (m, m)
    newton: np.ndarray              # (4, m)
    change: np.ndarray              # (n_wheelsets,) N, each one's largest contact force
                                    # change in the last contact states


class State(NamedTuple):
    """Everything a run changes."""

    motion: Motion
    wheels: Wheels
    points: Points
    work: Work


class Diagnostics(NamedTuple):
    """What a run reports beside its responses."""

    iterations: np.ndarray          # (n_steps + 1,) int, contact iterations per step
    lifted: np.ndarray              # (n_vehicles, 4, 2) int, output steps off the rail
    failure: np.ndarray             # (2,) contact angle (rad) and normal force (N) of
                                    # the carrying point where the iteration failed


def system(model: Model) -> System:
    """The constant structures of a built model."""
    return System(
        Run(model.n_steps, model.output_every, model.dt, model.speed, model.x_start,
            model.offsets, model.active_start, model.active_end),
        Track(*model.newmark, EnvelopeFactor(*model.effective), model.midspan_dofs),
        Rails(model.rail_x0, model.rail_element_length, model.rail_dofs,
              model.rail_compliance, model.rail_compliance.shape[1] - 1),
        Vehicles(model.vehicle_mass, model.vehicle_damping, model.vehicle_effective_inverse,
                 model.vehicle_gravity, model.wheelset_dofs, model.nominal_radius,
                 model.static_loads / 2.0),
        Contact(model.table, model.table_y0, model.table_dy, model.head_height,
                model.shear_modulus, model.friction,
                model.contact_tolerance * float(np.max(model.static_loads)),
                model.max_iterations, model.solver == "fast"))


def wheels(n_wheelsets: int) -> Wheels:
    """Zeroed :class:`Wheels` of ``n_wheelsets``."""
    return Wheels(np.zeros(n_wheelsets, dtype=np.int64), np.zeros(n_wheelsets),
                  np.zeros((n_wheelsets, 4)), np.zeros((n_wheelsets, 4)),
                  np.zeros((n_wheelsets, 2, 3)), np.zeros(3, dtype=np.int64))


def block(n_dofs: int, n_lanes: int) -> Block:
    """A zeroed :class:`Block` of ``n_dofs`` rows for ``n_lanes`` samples: one column for
    a run on its own (its vectors then as dense as a single loop's: with four columns
    its solves read a cache line per row, and it ran a fifth slower), else
    :data:`~ttbpdem.linalg.LANES` (what the lane kernels take)."""
    return Block(*(np.zeros((n_dofs, 1 if n_lanes == 1 else LANES)) for _ in Block._fields))


def lanes(n_live: int) -> Lanes:
    """:class:`Lanes` with the first ``n_live`` running."""
    live = np.arange(LANES) < n_live
    return Lanes(live, np.zeros(LANES, dtype=np.int64), np.zeros(LANES, dtype=np.int64),
                 np.full(LANES, -1, dtype=np.int64), live.copy(), np.zeros(LANES, dtype=bool),
                 np.zeros(LANES, dtype=np.int64), np.ones(LANES))


def state(vectors: Block, lane: int, u: np.ndarray, z: np.ndarray, forces: np.ndarray
          ) -> State:
    """The state of lane ``lane`` of ``vectors`` from the track and vehicle displacements
    ``u`` (n_dofs,, into its column), ``z`` (n_vehicles, 38) and the contact forces
    ``forces`` (n_wheelsets, n_points, 4) at ``t = 0``, at rest; the work arrays zeroed."""
    n = u.size
    n_ws, n_p = forces.shape[:2]
    m = 3 * n_p
    col = {name: getattr(vectors, name)[:, lane] for name in Block._fields}
    col["u"][:] = u

    def per_point(*shape: int) -> np.ndarray:
        return np.zeros((n_ws, n_p, *shape))

    motion = Motion(col["u"], col["ud"], col["ua"], z, np.zeros_like(z), np.zeros_like(z),
                    col["u_new"], np.zeros_like(z), col["tmp1"], col["tmp2"])
    points = Points(per_point(N_STATE), forces, per_point(5), per_point(3), per_point(5),
                    per_point(3), per_point(4), per_point(3), np.zeros((n_ws, m, m)))
    work = Work(col["rhs"], np.zeros(n), col["corr"], np.zeros((n_ws, 2, 10)),
                np.zeros((n_ws, 2, 10)), np.zeros(z.shape[1]), np.zeros((2, 5)), np.zeros(11),
                np.zeros(4), np.zeros((n_p, 4)), np.zeros(10), np.zeros((n_p, 3, 10)),
                np.zeros((n_p, 3, 5)), np.zeros((n_p, 3, 3)), np.zeros((n_p, 3, 5)),
                np.zeros((n_p, 3, 10)), np.zeros((m, m)),
                np.zeros((4, m)), np.zeros(n_ws))
    return State(motion, wheels(n_ws), points, work)

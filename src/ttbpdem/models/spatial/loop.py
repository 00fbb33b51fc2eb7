"""The spatial model's time loop: average-acceleration Newmark with the contact iteration,
for up to :data:`~ttbpdem.linalg.LANES` samples at once.

The samples run in lockstep, each a lane: the train is at the same place in every lane,
so the rows a step solves are the same, and the track-bridge vectors of all lanes are
the columns of one :class:`~ttbpdem.models.spatial.structures.Block`, which the
structure's solves take in one pass of the lane kernels of :mod:`ttbpdem.linalg` over
the factor (a lane's :class:`~ttbpdem.models.spatial.structures.Motion` views its
column). The track factorisation and the vehicles' effective inverses are computed once
(:mod:`ttbpdem.models.spatial.assembly`). In a step (:func:`time_loop`), each lane's
wheelsets are placed on the rails and its irregularities (:func:`locate_train`); track
and vehicles are solved with the previous step's contact forces (:func:`predict_track`,
:func:`predict_vehicles`); then each lane's contact forces are iterated
(:func:`iterate_contact`, :func:`contact_round`): those of each wheelset's contact
points (tread, and flange where the table has a flange region, of both wheels) by a
Newton with the exact point compliances along their contact directions
(:func:`point_compliance`: wheelset, from the vehicle's inverse; rail, from the inverse
of the effective track matrix at the contact element), each iteration's update relaxed
by Aitken's factor (:func:`aitken`) and followed by a local solve of the track
(:func:`local_rail_update`) and the vehicles (:func:`vehicle_update`) with the force
increments, until every contact's normal and creep forces change by less than
``contact_tolerance`` times the largest static wheel load (:func:`contact_states`);
converged on the local updates, the lanes' rows from the lowest rail row under the
train on are solved exactly for them, all lanes in one solve
(:func:`exact_rail_update`), and the forces checked again. The step ends with the
Newmark update (:func:`advance`) and, in an output step, the responses
(:func:`ttbpdem.models.spatial.responses.record`). A lane's operations are those of its
run alone, in the same order, so its results do not depend on the lanes beside it; a
lane that fails ends (:func:`retire`) and the others go on; a run on its own takes the
single kernels on its column (:func:`~ttbpdem.models.common.alone`). A flange impact
within one step (a wheelset hitting its flange at 0.2 m/s loads it with about 300 kN in
4 ms) converges only with a shorter ``simulation.dt``; the error says so.

In step ``s`` the structure's DOFs from ``run.active_end[s]`` on (non-decreasing) are
held at rest (:func:`ttbpdem.models.active_rows`): they are zero in ``block.u`` and
solved for from the step they enter the range on; so are those below
``run.active_start[s]`` (non-decreasing; zero but with ``simulation.solver: fast``,
:func:`ttbpdem.models.rest_behind`), zeroed in the step they leave the range
(:func:`hold_behind`).

References
----------
Newmark N.M. (1959), J. Eng. Mech. Div. ASCE 85(EM3), 67-94.
Irons B.M., Tuck R.C. (1969), A version of the Aitken accelerator for computer
iteration, Int. J. Numer. Meth. Eng. 1, 275-277; Kuettler U., Wall W.A. (2008), Fixed-point
fluid-structure interaction solvers with dynamic relaxation, Comput. Mech. 43, 61-72.
"""

from __future__ import annotations

import numpy as np

from ttbpdem.contact.kernels import (
    hermite_into,
    hermite_slope_into,
    interp_slope_uniform,
    interp_uniform,
    locate,
)
from ttbpdem.jit import kernel
from ttbpdem.linalg import (
    LANES,
    backward_solve,
    backward_solve_lanes,
    forward_solve,
    forward_solve_lanes,
    hold_at_rest,
    newmark_advance,
    newmark_operands,
    newmark_rhs,
    newmark_rhs_lanes,
)

from ..common import alone, vehicle_rhs, vehicle_solve
from .contact import (
    carrier,
    contact_newton,
    directions,
    state_forces,
    wheel_forces,
    wheel_state,
)
from .rails import pair_index, rail_at_wheel, spread
from .responses import record
from .structures import (
    Block,
    Contact,
    Diagnostics,
    Excitation,
    Lanes,
    Motion,
    Points,
    Rails,
    Run,
    State,
    System,
    Track,
    Vehicles,
    Wheels,
    Work,
    inlined,
)
from .table import WheelState

__all__ = ["advance", "aitken", "back_substitute", "contact_loads", "contact_round",
           "contact_states", "exact_rail_update", "first_live", "forward_substitute",
           "hold_behind", "iterate_contact", "local_rail_update", "locate_train",
           "point_compliance", "point_compliance_factored", "predict_track",
           "predict_vehicles", "rail_load_increments", "relax", "retire", "SETTLED",
           "time_loop", "vehicle_update", "DONE", "NOT_CONVERGED", "NOT_FINITE",
           "OFF_TABLE", "EXACT_DUE"]

#: Status of a lane's contact round (:func:`contact_round`) and of a lane's end
#: (``Lanes.status``): converged, not converged, non-finite state, a wheel off the
#: contact table; and converged on the local rail updates, the exact update due.
DONE, NOT_CONVERGED, NOT_FINITE, OFF_TABLE, EXACT_DUE = 0, 1, 2, 3, 4


@kernel
def locate_train(run: Run, rails: Rails, excitation: Excitation, step: int,
                 wheels: Wheels) -> None:
    """Every wheelset's rail element, Hermite weights and irregularities in ``step``,
    and the step's rows: the lowest rail DOF under the train and the active rows' end
    and start."""
    t = step * run.dt
    le, dofs, offsets = rails.element_length, rails.dofs, run.offsets
    x0, dx, values = excitation
    element, irr = wheels.element, wheels.irregularity
    for k in range(offsets.size):
        x = run.x_start + run.speed * t - offsets[k]
        e, xk = locate(x, rails.x0, le, dofs.shape[1])
        element[k] = e
        wheels.xi[k] = xk
        hermite_into(xk, le, wheels.shape[k])
        hermite_slope_into(xk, le, wheels.slope[k])
        for side in range(2):
            irr[k, side, 0] = interp_uniform(x, x0, dx, values[2 + side])
            irr[k, side, 1] = interp_uniform(x, x0, dx, values[side])
            irr[k, side, 2] = interp_slope_uniform(x, x0, dx, values[side])
    lo = dofs[0, element[0], 0]
    for k in range(offsets.size):
        for side in range(2):
            for a in range(10):
                lo = min(lo, dofs[side, element[k], a])
    wheels.rows[0] = lo
    wheels.rows[1] = run.active_end[step]
    wheels.rows[2] = run.active_start[step]


@kernel
def hold_behind(block: Block, start: int, stop: int) -> None:
    """The DOFs ``start`` to ``stop - 1``, which leave the active rows, held at rest in
    every lane: their state, trial solution, right-hand side and Newmark operands
    zeroed."""
    hold_at_rest((block.u, block.ud, block.ua, block.u_new, block.tmp1, block.tmp2,
                  block.rhs), start, stop)


@kernel
def first_live(lanes: Lanes) -> int:
    """The first lane that runs (-1: none)."""
    for c in range(LANES):
        if lanes.live[c]:
            return c
    return -1


@inlined
def forward_substitute(track: Track, b: np.ndarray, start: int, end: int, single: bool
                       ) -> None:
    """The track's forward substitution of the rows ``start`` to ``end - 1`` of every lane
    of ``b`` (n_dofs, LANES) (:func:`ttbpdem.linalg.forward_solve_lanes`; ``single``: of
    lane 0 alone, :func:`~ttbpdem.linalg.forward_solve`, on a one-column block
    contiguous)."""
    f = track.effective
    if single and b.shape[1] == 1:
        forward_solve(f.first, f.lo_ptr, f.lo_val, f.inv_diag, b.reshape(-1), start, end)
    elif single:
        forward_solve(f.first, f.lo_ptr, f.lo_val, f.inv_diag, b[:, 0], start, end)
    else:
        forward_solve_lanes(f.first, f.lo_ptr, f.lo_val, f.inv_diag, b, start, end)


@inlined
def back_substitute(track: Track, b: np.ndarray, stop: int, end: int, single: bool) -> None:
    """The track's back substitution of the rows ``end - 1`` down to ``stop`` of every lane
    of ``b`` (:func:`ttbpdem.linalg.backward_solve_lanes`; ``single``: lane 0 alone,
    :func:`~ttbpdem.linalg.backward_solve`, on a one-column block contiguous)."""
    f = track.effective
    if single and b.shape[1] == 1:
        backward_solve(f.up_ptr, f.up_val, f.inv_diag, b.reshape(-1), stop, end)
    elif single:
        backward_solve(f.up_ptr, f.up_val, f.inv_diag, b[:, 0], stop, end)
    else:
        backward_solve_lanes(f.up_ptr, f.up_val, f.inv_diag, b, stop, end)


@kernel
def retire(block: Block, lanes: Lanes, lane: int, status: int, step: int, wheel: int
           ) -> None:
    """Lane ``lane`` ends with ``status`` at ``step`` (``wheel``: the failed wheel, or -1):
    its columns of the block zeroed (a failed sample's state, which the lane kernels
    would otherwise carry on solving)."""
    lanes.live[lane] = False
    lanes.running[lane] = False
    lanes.status[lane] = status
    lanes.step[lane] = step
    lanes.wheel[lane] = wheel
    for v in block:
        v[:, lane] = 0.0


@kernel
def predict_track(track: Track, rails: Rails, states: tuple, block: Block, lanes: Lanes,
                  lo: int, start: int, end: int, single: bool) -> None:
    """Every lane's trial solution ``block.u_new`` under the previous step's contact loads:
    the forward substitution of the active rows ``start`` to ``end - 1``; the back
    substitution of the rows under and ahead of the train (from ``lo``) now, of those
    behind it once the contact forces have converged (the forward result stays there
    till then). ``single``: lane 0 runs alone (:func:`~ttbpdem.models.common.alone`)."""
    rhs, dofs = block.rhs, rails.dofs
    if single and rhs.shape[1] == 1:
        newmark_rhs(track.indptr, track.indices, track.mass, track.damping,
                    block.tmp1.reshape(-1), block.tmp2.reshape(-1), rhs.reshape(-1), start, end)
    elif single:
        newmark_rhs(track.indptr, track.indices, track.mass, track.damping, block.tmp1[:, 0],
                    block.tmp2[:, 0], rhs[:, 0], start, end)
    else:
        newmark_rhs_lanes(track.indptr, track.indices, track.mass, track.damping, block.tmp1,
                          block.tmp2, rhs, start, end)
    for c in range(LANES):
        if not lanes.live[c]:
            continue
        wheels, points, work = states[c].wheels, states[c].points, states[c].work
        load, on_rail, element, shape, xi = (work.spread, points.on_rail, wheels.element,
                                             wheels.shape, wheels.xi)
        for k in range(element.size):
            for p in range(on_rail.shape[1]):
                spread(on_rail[k, p], shape[k], xi[k], load)
                for a in range(10):
                    rhs[dofs[p % 2, element[k], a], c] += load[a]
    forward_substitute(track, rhs, start, end, single)
    block.u_new[start:end] = rhs[start:end]     # the rest is zero in both
    back_substitute(track, block.u_new, lo, end, single)


@kernel
def predict_vehicles(vehicles: Vehicles, points: Points, motion: Motion, work: Work,
                     dt: float) -> None:
    """The vehicles' trial solution ``motion.z_new`` under the previous step's contact
    loads: ``inv(K + a0 M + a1 C) (g + M (a0 z + a2 zd + za) + C (a1 z + zd) + f)``
    (:func:`ttbpdem.models.common.vehicle_rhs`, :func:`~ttbpdem.models.common.
    vehicle_solve`)."""
    z, vrhs, ws, gw = motion.z, work.vrhs, vehicles.wheelset_dofs, points.on_wheelset
    for iv in range(z.shape[0]):
        vehicle_rhs(vehicles.mass[iv], vehicles.damping[iv], vehicles.gravity[iv], z[iv],
                    motion.zd[iv], motion.za[iv], dt, vrhs)
        for w in range(4):
            for p in range(gw.shape[1]):
                for c in range(5):
                    vrhs[ws[iv, w, c]] += gw[iv * 4 + w, p, c]
        vehicle_solve(vehicles.effective_inverse[iv], vrhs, motion.z_new[iv])


@inlined
def contact_states(system: System, state: State, step: int) -> tuple[bool, float, int]:
    """Every contact point's state and forces at the trial solution (at ``step`` 0, at
    rest: the applied forces become those of the initial state).

    Returns whether a wheel left the contact table, the largest change of a contact
    force against the applied one (N) and the wheel (``2 k + side``) it has, or the
    wheel that left; each wheelset's largest change into ``work.change``.
    """
    run, rails, vehicles, contact = system.run, system.rails, system.vehicles, system.contact
    motion, wheels, points, work = state
    a1 = 2.0 / run.dt
    u, ud, u_new, z, zd, z_new = (motion.u, motion.ud, motion.u_new, motion.z, motion.zd,
                                  motion.z_new)
    ws, r0, element, dofs_of = (vehicles.wheelset_dofs, vehicles.nominal_radius,
                                wheels.element, rails.dofs)
    wheelset, rail, vel, f_state = work.wheelset, work.rail, work.vel, work.force
    states, forces = points.state, points.force
    q, qd = wheelset[0], wheelset[1]
    worst = 0.0
    worst_wheel = -1
    for k in range(element.size):
        iv, w = k // 4, k % 4
        work.change[k] = 0.0
        for c in range(5):
            d = ws[iv, w, c]
            q[c] = z_new[iv, d]
            qd[c] = a1 * (z_new[iv, d] - z[iv, d]) - zd[iv, d] if step > 0 else 0.0
        for side in range(2):
            dofs = dofs_of[side, element[k]]
            for a in range(10):
                vel[dofs[a]] = (a1 * (u_new[dofs[a]] - u[dofs[a]]) - ud[dofs[a]]
                                if step > 0 else 0.0)
            rail_at_wheel(rails, wheels, k, side, u_new, vel, rail)
            for p in range(side, states.shape[1], 2):
                st = states[k, p]
                wheel_state(contact, p // 2, side, wheelset, rail, run.speed, r0[k], st)
                if st[WheelState.VALID] == 0.0:
                    return True, worst, k * 2 + side
                state_forces(st, contact, f_state)
                for c in range(4):
                    change = abs(f_state[c] - forces[k, p, c])
                    work.change[k] = max(work.change[k], change)
                    if change > worst:
                        worst = change
                        worst_wheel = k * 2 + side
                    if step == 0:
                        forces[k, p, c] = f_state[c]
    return False, worst, worst_wheel


@inlined
def point_compliance(vehicles: Vehicles, rails: Rails, wheels: Wheels, k: int, work: Work,
                     out: np.ndarray) -> None:
    """Point compliances (m/N) along the contact directions (``work.dw``, ``work.dr``)
    of wheelset ``k``'s contact points into ``out`` (m, m): through the vehicle
    between all, through the rail between those on one rail."""
    iv, w = k // 4, k % 4
    ws, inv, dw, dr, sp = (vehicles.wheelset_dofs, vehicles.effective_inverse, work.dw,
                           work.dr, work.spreads)
    shape, xi = wheels.shape[k], wheels.xi[k]
    n_p = dw.shape[0]
    m = 3 * n_p
    for i in range(m):
        p1, j1 = i // 3, i % 3
        for j in range(i, m):
            p2, j2 = j // 3, j % 3
            c = 0.0
            for a in range(5):
                da = ws[iv, w, a]
                for b in range(5):
                    c += dw[p1, j1, a] * inv[iv, da, ws[iv, w, b]] * dw[p2, j2, b]
            out[i, j] = c
            out[j, i] = c
    for p in range(n_p):
        for j in range(3):
            spread(dr[p, j], shape, xi, sp[p, j])
    block = rails.compliance[wheels.element[k], 0]
    for p1 in range(n_p):
        for p2 in range(p1 % 2, n_p, 2):
            for j1 in range(3):
                for j2 in range(3):
                    c = 0.0
                    for a in range(10):
                        ia = pair_index(p1 % 2, a)
                        for b in range(10):
                            c += sp[p1, j1, a] * block[ia, pair_index(p1 % 2, b)] * sp[p2, j2, b]
                    out[3 * p1 + j1, 3 * p2 + j2] += c


@inlined
def point_compliance_factored(vehicles: Vehicles, rails: Rails, wheels: Wheels, k: int,
                              work: Work, out: np.ndarray) -> None:
    """:func:`point_compliance` by factored products, the solver ``fast``'s: each
    direction through the vehicle's inverse (``work.through_wheelset``) and the rail's
    compliance block (``work.through_rail``) once, then its dot products with the
    others; about a quarter of the operations. The rounding differs, which moves the
    contact iteration's path within its tolerance (the compliances are the Newton's
    coupling, not its residual), so the exact solver keeps :func:`point_compliance`."""
    iv, w = k // 4, k % 4
    ws, inv, dw, dr, sp = (vehicles.wheelset_dofs, vehicles.effective_inverse, work.dw,
                           work.dr, work.spreads)
    tw, tr = work.through_wheelset, work.through_rail
    shape, xi = wheels.shape[k], wheels.xi[k]
    n_p = dw.shape[0]
    block = rails.compliance[wheels.element[k], 0]
    for p in range(n_p):
        for j in range(3):
            spread(dr[p, j], shape, xi, sp[p, j])
            for a in range(5):
                s = 0.0
                for b in range(5):
                    s += inv[iv, ws[iv, w, a], ws[iv, w, b]] * dw[p, j, b]
                tw[p, j, a] = s
            for a in range(10):
                ia = pair_index(p % 2, a)
                s = 0.0
                for b in range(10):
                    s += block[ia, pair_index(p % 2, b)] * sp[p, j, b]
                tr[p, j, a] = s
    for i in range(3 * n_p):
        p1, j1 = i // 3, i % 3
        for j in range(i, 3 * n_p):
            p2, j2 = j // 3, j % 3
            c = 0.0
            for a in range(5):
                c += dw[p1, j1, a] * tw[p2, j2, a]
            if p1 % 2 == p2 % 2:
                for a in range(10):
                    c += sp[p1, j1, a] * tr[p2, j2, a]
            out[i, j] = c
            out[j, i] = c


@inlined
def aitken(points: Points, it: int, omega: float) -> float:
    """Aitken's relaxation factor of iteration ``it`` (Irons & Tuck 1969; Kuettler &
    Wall 2008) on the updates ``r = newton - force`` of the forces,
    ``omega_k = -omega_(k-1) r_(k-1).(r_k - r_(k-1)) / |r_k - r_(k-1)|^2`` within
    [1/16, 1] (1 in the first iteration); keeps ``r`` in ``points.update``."""
    f_new, f_app, r_prev = points.newton, points.force, points.update
    num = 0.0
    den = 0.0
    for k in range(f_app.shape[0]):
        for p in range(f_app.shape[1]):
            for c in range(3):
                r = f_new[k, p, c] - f_app[k, p, c]
                num += r_prev[k, p, c] * (r - r_prev[k, p, c])
                den += (r - r_prev[k, p, c]) ** 2
                r_prev[k, p, c] = r
    if it == 1:
        return 1.0
    if den > 0.0:
        return min(1.0, max(1.0 / 16.0, -omega * num / den))
    return omega


@inlined
def contact_loads(points: Points, forces: np.ndarray, head: float, gw: np.ndarray,
                  pr: np.ndarray, work: Work) -> None:
    """The loads ``gw`` on the wheelsets and ``pr`` on the rails of the contact forces
    ``forces`` (n_wheelsets, n_points, 4) along the points' current directions."""
    states, dw, dr = points.state, work.dw[0], work.dr[0]
    for k in range(forces.shape[0]):
        for p in range(forces.shape[1]):
            wheel_forces(states[k, p], p % 2, forces[k, p], head, gw[k, p], pr[k, p], dw, dr)


@inlined
def relax(points: Points, omega: float, contact: Contact, work: Work) -> None:
    """The applied forces moved by ``omega`` towards the Newton's, and their loads into
    ``points.next_on_wheelset``, ``points.next_on_rail``."""
    f_app, f_new = points.force, points.newton
    for k in range(f_app.shape[0]):
        for p in range(f_app.shape[1]):
            for c in range(4):
                f_app[k, p, c] += omega * (f_new[k, p, c] - f_app[k, p, c])
    contact_loads(points, f_app, contact.head_height, points.next_on_wheelset,
                  points.next_on_rail, work)


@inlined
def rail_load_increments(rails: Rails, wheels: Wheels, points: Points, work: Work) -> None:
    """The rail loads' increments (next less applied) as element loads of each wheel
    into ``work.loads``, and added into ``work.corr`` (the exact update's load)."""
    loads, corr, increment, load = work.loads, work.corr, work.force, work.spread
    pr, pr_new, dofs = points.on_rail, points.next_on_rail, rails.dofs
    element, shape, xi = wheels.element, wheels.shape, wheels.xi
    for k in range(element.size):
        for side in range(2):
            for a in range(10):
                loads[k, side, a] = 0.0
            for p in range(side, pr.shape[1], 2):
                for c in range(3):
                    increment[c] = pr_new[k, p, c] - pr[k, p, c]
                spread(increment, shape[k], xi[k], load)
                for a in range(10):
                    loads[k, side, a] += load[a]
                    corr[dofs[side, element[k], a]] += load[a]


@inlined
def local_rail_update(rails: Rails, wheels: Wheels, motion: Motion, work: Work) -> None:
    """The rail under each wheel moved by the element loads ``work.loads``: by the
    compliance blocks between its element and those of the wheels on both rails within
    the reach (:data:`ttbpdem.models.spatial.rails.LOCAL_REACH`); the motion is kept in
    ``work.local`` for the exact update to replace."""
    elem, acc, loads, local = wheels.element, work.spread, work.loads, work.local
    comp, reach, dofs, u_new = rails.compliance, rails.reach, rails.dofs, motion.u_new
    for k in range(elem.size):
        for side in range(2):
            for a in range(10):
                acc[a] = 0.0
            for j in range(elem.size):
                d = elem[j] - elem[k]
                if d > reach or d < -reach:
                    continue
                block = comp[elem[k], d] if d >= 0 else comp[elem[j], -d].T
                load = loads[j]
                for a in range(10):
                    ia = pair_index(side, a)
                    s = 0.0
                    for other in range(2):
                        for b in range(10):
                            s += block[ia, pair_index(other, b)] * load[other, b]
                    acc[a] += s
            for a in range(10):
                u_new[dofs[side, elem[k], a]] += acc[a]
                local[k, side, a] += acc[a]


@kernel
def exact_rail_update(track: Track, rails: Rails, states: tuple, block: Block, lanes: Lanes,
                      lo: int, end: int, single: bool) -> None:
    """The local updates of every lane with ``lanes.pending`` replaced by the exact solve
    of the rows ``lo`` to ``end - 1`` (under and ahead of the train) for its accumulated
    rail load increments ``block.corr`` (then zeroed), all lanes in one solve (the other
    lanes' columns are zero)."""
    dofs, corr, u_new = rails.dofs, block.corr, block.u_new
    for c in range(LANES):
        if not lanes.pending[c]:
            continue
        wheels, motion, work = states[c].wheels, states[c].motion, states[c].work
        element, local, lane_u = wheels.element, work.local, motion.u_new
        for k in range(element.size):
            for side in range(2):
                for a in range(10):
                    lane_u[dofs[side, element[k], a]] -= local[k, side, a]
                    local[k, side, a] = 0.0
    forward_substitute(track, corr, lo, end, single)
    back_substitute(track, corr, lo, end, single)
    for c in range(LANES):
        if not lanes.pending[c]:
            continue
        for i in range(lo, end):
            u_new[i, c] += corr[i, c]
            corr[i, c] = 0.0
        lanes.pending[c] = False


@inlined
def vehicle_update(vehicles: Vehicles, points: Points, motion: Motion) -> None:
    """The vehicles moved by the wheelset load increments (next less applied) through
    their effective inverses; the next loads become the applied ones."""
    ws, inv, z_new = vehicles.wheelset_dofs, vehicles.effective_inverse, motion.z_new
    gw, gw_new, pr, pr_new = (points.on_wheelset, points.next_on_wheelset, points.on_rail,
                              points.next_on_rail)
    for k in range(gw.shape[0]):
        iv, w = k // 4, k % 4
        for i in range(z_new.shape[1]):
            s = 0.0
            for p in range(gw.shape[1]):
                for c in range(5):
                    s += inv[iv, i, ws[iv, w, c]] * (gw_new[k, p, c] - gw[k, p, c])
            z_new[iv, i] += s
        for p in range(gw.shape[1]):
            for c in range(5):
                gw[k, p, c] = gw_new[k, p, c]
            for c in range(3):
                pr[k, p, c] = pr_new[k, p, c]


#: With ``simulation.solver: fast``, a wheelset whose contact forces at the trial
#: solution differ from the applied ones by at most this fraction of the contact
#: tolerance keeps them from its second iteration on: its Newton is skipped (its
#: update would be about as small; the forces are checked at the true motion either way).
SETTLED = 0.1


@kernel
def contact_round(system: System, state: State, step: int, diagnostics: Diagnostics,
                  lanes: Lanes, lane: int) -> tuple[int, int]:
    """Lane ``lane``'s contact iteration of ``step`` up to its next exact update or its
    end; returns ``(status, wheel)``: :data:`DONE` (converged, its iterations into
    ``diagnostics.iterations``), :data:`EXACT_DUE` (converged on the local rail updates:
    the exact update of :func:`exact_rail_update` is due, ``lanes.pending``, and the next
    round goes on from it), :data:`NOT_CONVERGED` (``diagnostics.failure``: the carrying
    point's contact angle and normal force) or :data:`OFF_TABLE`, at wheel ``2 k + side``.
    The iteration's count and Aitken factor are the lane's ``lanes.it``, ``lanes.omega``.

    The force update is relaxed by Aitken's factor: near the flange the contact
    geometry changes steeply with the shift, which the wheelset Newton does not see, and
    plain updates alternate slowly. The track moves by local updates; converged on them,
    the rows from the train's lowest on are solved exactly for the increments of the
    rail loads in their place, and the forces checked again. With the fast solver the
    wheelsets settled to :data:`SETTLED` of the tolerance skip their Newton.
    """
    run, track, rails, vehicles, contact = system
    motion, wheels, points, work = state
    states, comp, dw, dr, f_v = points.state, points.compliance, work.dw, work.dr, work.forces
    beta = (2.0 / run.dt) / run.speed
    it = lanes.it[lane]
    omega = lanes.omega[lane]
    while True:
        left, worst, wheel = contact_states(system, state, step)
        if left:
            return OFF_TABLE, wheel
        if step == 0 or (worst <= contact.tolerance and not lanes.pending[lane]):
            break
        if worst <= contact.tolerance:
            lanes.it[lane] = it
            lanes.omega[lane] = omega
            return EXACT_DUE, -1
        if it == contact.max_iterations:
            k = wheel // 2
            p = carrier(points.force[k], wheel % 2)
            diagnostics.failure[0] = points.state[k, p, WheelState.DT]
            diagnostics.failure[1] = points.force[k, p, 0]
            return NOT_CONVERGED, wheel
        it += 1
        for k in range(states.shape[0]):
            if contact.fast and it > 1 and work.change[k] <= SETTLED * contact.tolerance:
                points.newton[k] = points.force[k]
                continue
            for p in range(states.shape[1]):
                directions(states[k, p], p % 2, contact.head_height, dw[p], dr[p])
            if it == 1 and contact.fast:   # kept through the step's iterations
                point_compliance_factored(vehicles, rails, wheels, k, work, comp[k])
            elif it == 1:
                point_compliance(vehicles, rails, wheels, k, work, comp[k])
            for p in range(states.shape[1]):
                state_forces(states[k, p], contact, f_v[p])
            contact_newton(contact, states[k], points.force[k], comp[k], beta, f_v, work.newton,
                           work.jacobian)
            for p in range(states.shape[1]):
                for c in range(4):
                    points.newton[k, p, c] = f_v[p, c]
        omega = aitken(points, it, omega)
        relax(points, omega, contact, work)
        rail_load_increments(rails, wheels, points, work)
        local_rail_update(rails, wheels, motion, work)
        vehicle_update(vehicles, points, motion)
        lanes.pending[lane] = True
    diagnostics.iterations[step] = it
    return DONE, -1


@kernel
def iterate_contact(system: System, states: tuple, block: Block, step: int,
                    diagnostics: tuple, lanes: Lanes, lo: int, end: int, single: bool
                    ) -> None:
    """The contact forces of ``step`` of every lane and the trial solutions under them:
    each lane's :func:`contact_round` until it is done, the exact updates of the lanes
    due one solve for all (:func:`exact_rail_update`); a lane that fails ends
    (:func:`retire`). A lane's operations are those of its run alone, in the same order."""
    for c in range(LANES):
        lanes.running[c] = lanes.live[c]
        lanes.pending[c] = False
        lanes.it[c] = 0
        lanes.omega[c] = 1.0
    while True:
        due = False
        for c in range(LANES):
            if not lanes.running[c]:
                continue
            status, wheel = contact_round(system, states[c], step, diagnostics[c], lanes, c)
            if status == EXACT_DUE:
                due = True
                continue
            lanes.running[c] = False
            if status != DONE:
                retire(block, lanes, c, status, step, wheel)
        if not due:
            return
        exact_rail_update(system.track, system.rails, states, block, lanes, lo, end, single)


@kernel
def advance(block: Block, states: tuple, lanes: Lanes, dt: float, start: int, end: int,
            step: int) -> None:
    """The Newmark update of the active rows (``start`` to ``end - 1``) of every lane and
    of its vehicles to the step's solution, and the next right-hand side's vectors; a
    lane whose state is no longer finite ends (:data:`NOT_FINITE`)."""
    u, ud, ua = block.u[start:end], block.ud[start:end], block.ua[start:end]
    total = newmark_advance(block.u_new[start:end].reshape(-1), u.reshape(-1), ud.reshape(-1),
                            ua.reshape(-1), dt)
    newmark_operands(u.reshape(-1), ud.reshape(-1), ua.reshape(-1), dt,
                     block.tmp1[start:end].reshape(-1), block.tmp2[start:end].reshape(-1))
    for c in range(LANES):
        if not lanes.live[c]:
            continue
        motion = states[c].motion
        vehicles = newmark_advance(motion.z_new.reshape(-1), motion.z.reshape(-1),
                                   motion.zd.reshape(-1), motion.za.reshape(-1), dt)
        track = np.isfinite(total) or np.isfinite(np.sum(u[:, c]))
        if not (track and np.isfinite(vehicles)):
            retire(block, lanes, c, NOT_FINITE, step, -1)


@kernel
def time_loop(system: System, excitations: tuple, states: tuple, block: Block, outs: tuple,
              diagnostics: tuple, lanes: Lanes) -> None:
    """Average-acceleration Newmark loop of every running lane (``excitations``,
    ``states``, ``outs``, ``diagnostics``: a :class:`Excitation`, :class:`State`,
    :class:`~ttbpdem.models.spatial.responses.Responses` and :class:`Diagnostics` per
    lane), to the end or to its failure: ``lanes.status`` :data:`DONE`,
    :data:`NOT_CONVERGED` (``diagnostics.failure``: the wheel's contact angle and normal
    force), :data:`NOT_FINITE` or :data:`OFF_TABLE`, at ``lanes.step`` and ``lanes.wheel``.

    The lanes run in lockstep: the train is at the same place in each, so the rows a
    step solves are the same, and the structure's solves of all lanes are one pass of
    the lane kernels of :mod:`ttbpdem.linalg` over the factor. ``state.points.force``
    holds the contact forces ``(N, F_xi, F_eta, M_zeta)`` of every contact point at the
    start, ``block.u`` the displacements at rest (zero from ``run.active_end[0]`` on).
    The responses of every ``run.output_every``-th step go into ``outs``.
    """
    run, track, rails, vehicles, contact = system
    newmark_operands(block.u.reshape(-1), block.ud.reshape(-1), block.ua.reshape(-1), run.dt,
                     block.tmp1.reshape(-1), block.tmp2.reshape(-1))
    n_out = 0
    for step in range(run.n_steps + 1):
        first = first_live(lanes)
        if first < 0:
            return
        for c in range(LANES):
            if lanes.live[c]:
                locate_train(run, rails, excitations[c], step, states[c].wheels)
                lanes.step[c] = step
        rows = states[first].wheels.rows
        lo, end, start = rows[0], rows[1], rows[2]
        if step > 0 and run.active_start[step] > run.active_start[step - 1]:
            hold_behind(block, run.active_start[step - 1], run.active_start[step])
        single = alone(lanes.live)
        if step > 0:
            # structure and vehicles with the previous step's contact forces
            predict_track(track, rails, states, block, lanes, lo, start, end, single)
            for c in range(LANES):
                if lanes.live[c]:
                    predict_vehicles(vehicles, states[c].points, states[c].motion,
                                     states[c].work, run.dt)
        else:
            block.u_new[:] = block.u
            for c in range(LANES):
                if lanes.live[c]:
                    states[c].motion.z_new[:, :] = states[c].motion.z
        iterate_contact(system, states, block, step, diagnostics, lanes, lo, end, single)
        if step > 0:
            back_substitute(track, block.u_new, start, lo, single)
        for c in range(LANES):
            if lanes.live[c]:
                # the forces the next step starts from
                points = states[c].points
                contact_loads(points, points.force, contact.head_height, points.on_wheelset,
                              points.on_rail, states[c].work)
        if step > 0:
            advance(block, states, lanes, run.dt, start, end, step)
        if step % run.output_every == 0:
            for c in range(LANES):
                if lanes.live[c]:
                    record(outs[c], n_out, track, vehicles, states[c].points,
                           states[c].motion, diagnostics[c].lifted)
            n_out += 1

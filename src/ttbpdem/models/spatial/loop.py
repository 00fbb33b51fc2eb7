"""The spatial model's time loop: average-acceleration Newmark with the contact iteration.

The track factorisation and the vehicles' effective inverses are computed once
(:mod:`ttbpdem.models.spatial.assembly`). In a step (:func:`time_loop`), the wheelsets
are placed on the rails and the irregularities (:func:`locate_train`); track and
vehicles are solved with the previous step's contact forces (:func:`predict_track`,
:func:`predict_vehicles`); then the contact forces are iterated
(:func:`contact_iteration`): those of each wheelset's contact points (tread, and
flange where the table has a flange region, of both wheels) by a Newton with the exact
point compliances along their contact directions (:func:`point_compliance`: wheelset,
from the vehicle's inverse; rail, from the inverse of the effective track matrix at the
contact element), each iteration's update relaxed by Aitken's factor (:func:`aitken`)
and followed by a solve of the track (from the lowest rail row under the train:
:func:`local_rail_update`, exact once converged: :func:`exact_rail_update`) and the
vehicles (:func:`vehicle_update`) with the force increments, until every contact's
normal and creep forces change by less than ``contact_tolerance`` times the largest
static wheel load (:func:`contact_states`). The step ends with the Newmark update
(:func:`advance`) and, in an output step, the responses
(:func:`ttbpdem.models.spatial.responses.record`). A flange impact within one step (a
wheelset hitting its flange at 0.2 m/s loads it with about 300 kN in 4 ms) converges
only with a shorter ``simulation.dt``; the error says so.

In step ``s`` the structure's DOFs from ``run.active_end[s]`` on (non-decreasing) are
held at rest (:func:`ttbpdem.models.active_rows`): they are zero in ``motion.u`` and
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
    backward_solve,
    backward_solve_reassociated,
    forward_solve,
    hold_at_rest,
    newmark_advance,
    newmark_operands,
    newmark_rhs,
)

from ..common import vehicle_rhs, vehicle_solve
from .contact import (
    carrier,
    contact_newton,
    directions,
    state_forces,
    wheel_forces,
    wheel_state,
)
from .rails import pair_index, rail_at_wheel, spread
from .responses import Responses, record
from .structures import (
    Contact,
    Diagnostics,
    Excitation,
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

__all__ = ["advance", "aitken", "back_substitute", "contact_iteration", "contact_loads",
           "contact_states", "exact_rail_update", "hold_behind", "local_rail_update",
           "locate_train", "point_compliance", "point_compliance_factored", "predict_track",
           "predict_vehicles", "rail_load_increments", "relax", "SETTLED", "time_loop",
           "vehicle_update"]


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
def hold_behind(motion: Motion, work: Work, start: int, stop: int) -> None:
    """The DOFs ``start`` to ``stop - 1``, which leave the active rows, held at rest: their
    state, trial solution, right-hand side and Newmark operands zeroed."""
    hold_at_rest((motion.u, motion.ud, motion.ua, motion.u_new, motion.tmp1, motion.tmp2,
                  work.rhs), start, stop)


@inlined
def back_substitute(track: Track, fast: bool, b: np.ndarray, stop: int, end: int) -> None:
    """The track's back substitution of ``b``'s rows ``end - 1`` down to ``stop``
    (:func:`ttbpdem.linalg.backward_solve`; reassociated with ``fast``, the fast solver's:
    :func:`~ttbpdem.linalg.backward_solve_reassociated`)."""
    factor = track.effective
    if fast:
        backward_solve_reassociated(factor.up_ptr, factor.up_val, factor.inv_diag, b, stop,
                                    end)
    else:
        backward_solve(factor.up_ptr, factor.up_val, factor.inv_diag, b, stop, end)


@kernel
def predict_track(track: Track, rails: Rails, wheels: Wheels, points: Points, motion: Motion,
                  work: Work, fast: bool) -> None:
    """The track's trial solution ``motion.u_new`` under the previous step's contact
    loads: the forward substitution of every active row; the back substitution of the
    rows under and ahead of the train (from ``wheels.rows[0]``) now, of those behind it
    once the contact forces have converged (the forward result stays there till then;
    ``fast``: :func:`back_substitute`'s)."""
    lo, end, start, factor = wheels.rows[0], wheels.rows[1], wheels.rows[2], track.effective
    rhs, load, on_rail, dofs = work.rhs, work.spread, points.on_rail, rails.dofs
    element, shape, xi = wheels.element, wheels.shape, wheels.xi
    newmark_rhs(track.indptr, track.indices, track.mass, track.damping, motion.tmp1,
                motion.tmp2, rhs, start, end)
    for k in range(element.size):
        for p in range(on_rail.shape[1]):
            spread(on_rail[k, p], shape[k], xi[k], load)
            for a in range(10):
                rhs[dofs[p % 2, element[k], a]] += load[a]
    forward_solve(factor.first, factor.lo_ptr, factor.lo_val, factor.inv_diag, work.rhs, start,
                  end)
    motion.u_new[:] = work.rhs
    back_substitute(track, fast, motion.u_new, lo, end)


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


@inlined
def exact_rail_update(track: Track, rails: Rails, wheels: Wheels, motion: Motion,
                      work: Work, fast: bool) -> None:
    """The local updates replaced by the exact solve of the rows under and ahead of the
    train for the accumulated rail load increments ``work.corr`` (then zeroed; ``fast``:
    :func:`back_substitute`'s)."""
    lo, end, factor = wheels.rows[0], wheels.rows[1], track.effective
    u_new, local, corr, dofs, element = (motion.u_new, work.local, work.corr, rails.dofs,
                                         wheels.element)
    for k in range(element.size):
        for side in range(2):
            for a in range(10):
                u_new[dofs[side, element[k], a]] -= local[k, side, a]
                local[k, side, a] = 0.0
    forward_solve(factor.first, factor.lo_ptr, factor.lo_val, factor.inv_diag, corr, lo, end)
    back_substitute(track, fast, corr, lo, end)
    for i in range(lo, end):
        u_new[i] += corr[i]
        corr[i] = 0.0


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
def contact_iteration(system: System, state: State, step: int,
                      diagnostics: Diagnostics) -> tuple[int, int]:
    """The contact forces of ``step`` and the trial solution under them; returns
    ``(status, wheel)``: 0 converged (iterations into ``diagnostics.iterations``), 1 not
    converged (``diagnostics.failure``: the carrying point's contact angle and normal
    force) and 3 off the contact table, at wheel ``2 k + side``.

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
    it = 0
    omega = 1.0
    pending = False
    while True:
        left, worst, wheel = contact_states(system, state, step)
        if left:
            return 3, wheel
        if step == 0 or (worst <= contact.tolerance and not pending):
            break
        if worst <= contact.tolerance:
            exact_rail_update(track, rails, wheels, motion, work, contact.fast)
            pending = False
            continue
        if it == contact.max_iterations:
            k = wheel // 2
            p = carrier(points.force[k], wheel % 2)
            diagnostics.failure[0] = points.state[k, p, WheelState.DT]
            diagnostics.failure[1] = points.force[k, p, 0]
            return 1, wheel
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
        pending = True
    diagnostics.iterations[step] = it
    return 0, -1


@kernel
def advance(motion: Motion, dt: float, start: int, end: int) -> bool:
    """The Newmark update of the active rows (``start`` to ``end - 1``) and the vehicles
    to the step's solution, and the next right-hand side's vectors; whether the state is
    finite."""
    u, ud, ua = motion.u[start:end], motion.ud[start:end], motion.ua[start:end]
    total = newmark_advance(motion.u_new[start:end], u, ud, ua, dt)
    newmark_operands(u, ud, ua, dt, motion.tmp1[start:end], motion.tmp2[start:end])
    total += newmark_advance(motion.z_new.reshape(-1), motion.z.reshape(-1),
                             motion.zd.reshape(-1), motion.za.reshape(-1), dt)
    return np.isfinite(total)


@kernel
def time_loop(system: System, excitation: Excitation, state: State, out: Responses,
              diagnostics: Diagnostics) -> tuple[int, int, int]:
    """Average-acceleration Newmark loop; returns ``(status, step, wheel)``: 0 ok,
    1 contact did not converge (``diagnostics.failure``: the wheel's contact angle and
    normal force), 2 non-finite state, 3 a wheel left the contact table.

    ``state.points.force`` holds the contact forces ``(N, F_xi, F_eta, M_zeta)`` of every
    contact point at the start, ``state.motion`` the displacements at rest (zero from
    ``run.active_end[0]`` on). The responses of every ``run.output_every``-th step go
    into ``out``.
    """
    run, track, rails, vehicles, contact = system
    motion, wheels, points, work = state
    newmark_operands(motion.u, motion.ud, motion.ua, run.dt, motion.tmp1, motion.tmp2)
    n_out = 0
    for step in range(run.n_steps + 1):
        locate_train(run, rails, excitation, step, wheels)
        if step > 0 and run.active_start[step] > run.active_start[step - 1]:
            hold_behind(motion, work, run.active_start[step - 1], run.active_start[step])
        if step > 0:
            # structure and vehicles with the previous step's contact forces
            predict_track(track, rails, wheels, points, motion, work, contact.fast)
            predict_vehicles(vehicles, points, motion, work, run.dt)
        else:
            motion.u_new[:] = motion.u
            motion.z_new[:, :] = motion.z
        status, wheel = contact_iteration(system, state, step, diagnostics)
        if status != 0:
            return status, step, wheel
        if step > 0:
            back_substitute(track, contact.fast, motion.u_new, wheels.rows[2], wheels.rows[0])
        # the forces the next step starts from
        contact_loads(points, points.force, contact.head_height, points.on_wheelset,
                      points.on_rail, work)
        if step > 0 and not advance(motion, run.dt, wheels.rows[2], wheels.rows[1]):
            return 2, step, -1
        if step % run.output_every == 0:
            record(out, n_out, track, vehicles, points, motion, diagnostics.lifted)
            n_out += 1
    return 0, run.n_steps, -1

"""The planar model's time loop: average-acceleration Newmark steps with the contact
forces iterated in each.

A step (:func:`time_loop`) finds the wheels' contact points and compliances
(:func:`contact_geometry`), solves the structure and the vehicles with the previous
step's contact forces (:func:`predict`), iterates the contact forces
(:func:`iterate_contact`), completes the structure's solve behind the train and
advances the Newmark state (:func:`advance`), and records the outputs (:func:`record`).
A step solves the rows from ``newmark.start[step]`` on and below ``newmark.end[step]``
(all of them but with ``simulation.solver: fast``, :func:`ttbpdem.models.solve_rows`),
the rest held at rest (:func:`hold_behind`). Every kernel keeps the floating-point
operation order of the single loop it was cut from, so the results are bit for bit
those of that loop.

A kernel reads the arrays of its structures once, at its start: each array read from a
structure is a new reference that numba counts (an atomic increment and decrement, where
an array argument costs nothing), so the kernels are cut per step, not per phase of the
contact iteration. Measured on one core against the single loop with 44 arguments it
was cut from (a tractor, a trailer and a tractor on two spans, 2066 steps, best of 30):
3-5 % slower as cut here, 9 % cut per phase.

References: Yu & Mao (2017), Eq. (2) and the Newmark-beta integration of their section
3; Newmark (1959), average acceleration (:mod:`ttbpdem.models.planar`).
"""

from __future__ import annotations

import numpy as np

from ttbpdem import linalg
from ttbpdem.contact.hertz import normal_force
from ttbpdem.contact.kernels import interp_uniform
from ttbpdem.linalg import kernel

from ..common import EnvelopeFactor, vehicle_rhs, vehicle_solve
from .contact import contact_newton, rigid_increment, tridiagonal_row
from .rail import follow_rail, locate_wheels
from .structures import Contact, Newmark, Outputs, State, Track, Vehicles, Wheels, Work

#: Status of :func:`time_loop`: finished, the contact iteration did not converge, the
#: state became non-finite.
OK, NOT_CONVERGED, NOT_FINITE = 0, 1, 2


@kernel
def contact_geometry(x_front: float, track: Track, vehicles: Vehicles,
                     wheels: Wheels) -> int:
    """The contact points of the step, the leading wheelset at ``x_front`` (m); returns
    the lowest track-bridge row that their forces load.

    Sets each wheelset's rail element and Hermite weights, the irregularities under its
    wheels and the tridiagonal point compliance ``comp``, ``comp_off`` (m/N) of rail and
    wheelsets: the rail's from the effective inverse blocks between the elements under
    them (``comp_off[k]`` between wheelsets ``k`` and ``k + 1`` within the blocks'
    reach), each wheelset's own and those between the wheelsets of a vehicle from the
    vehicle's effective inverse; the rail's part alone in ``rail_comp``,
    ``rail_comp_off``.
    """
    compliance, inverse = track.element_compliance, vehicles.effective_inverse
    element_dofs, offsets, ws_dofs = track.element_dofs, vehicles.offsets, vehicles.wheelset_dofs
    x0, dx, left, right = track.profile
    elem, shape, comp, comp_off = wheels.elem, wheels.shape, wheels.comp, wheels.comp_off
    r_left, r_right = wheels.r_left, wheels.r_right
    n_ws = elem.size
    reach = compliance.shape[1] - 1
    locate_wheels(x_front, track, offsets, elem, shape)
    for k in range(n_ws):
        x = x_front - offsets[k]
        e = elem[k]
        r_left[k] = interp_uniform(x, x0, dx, left)
        r_right[k] = interp_uniform(x, x0, dx, right)
        c = 0.0
        for a in range(4):
            for b in range(4):
                c += shape[k, a] * compliance[e, 0, a, b] * shape[k, b]
        iv, j = k // 4, ws_dofs[k // 4, k % 4]
        wheels.rail_comp[k] = c
        comp[k] = c + inverse[iv, j, j]
    for k in range(n_ws - 1):
        d = elem[k] - elem[k + 1]
        c = 0.0
        if 0 <= d <= reach:
            for a in range(4):
                for b in range(4):
                    c += shape[k + 1, a] * compliance[elem[k + 1], d, a, b] * shape[k, b]
        wheels.rail_comp_off[k] = c
        if k // 4 == (k + 1) // 4:
            c += inverse[k // 4, ws_dofs[k // 4, k % 4], ws_dofs[k // 4, (k + 1) % 4]]
        comp_off[k] = c
    lo = element_dofs[elem[0], 0]
    for k in range(n_ws):
        for a in range(4):
            lo = min(lo, element_dofs[elem[k], a])
    return lo


@kernel
def hold_behind(state: State, work: Work, start: int, stop: int) -> None:
    """The DOFs ``start`` to ``stop - 1``, which leave the solved rows, held at rest: their
    state, the step's solution, right-hand side and Newmark operands zeroed."""
    linalg.hold_at_rest((state.u, state.ud, state.ua, work.u_new, work.tmp1, work.tmp2,
                         work.rhs), start, stop)


@kernel
def predict(newmark: Newmark, track: Track, vehicles: Vehicles, state: State, work: Work,
            wheels: Wheels, start: int, end: int, fast: bool) -> None:
    """The step's solution ``work.u_new``, ``work.z_new`` under the previous step's
    contact forces.

    The structure: ``K_eff u = M tmp1 + C tmp2 + sum_k S_k N_k`` (``N_k`` the Hermite
    weights of wheelset ``k``, ``S_k`` its force, N, positive down). Each vehicle: its
    Newmark right-hand side (:func:`~ttbpdem.models.common.vehicle_rhs`) less the forces
    (the wheels push their wheelset up), times its effective inverse
    (:func:`~ttbpdem.models.common.vehicle_solve`). The structure's rows ``start`` to
    ``end - 1``; those below are zero in ``work.rhs``, those from ``end`` on too. With
    ``fast`` (``simulation.solver: fast``) the right-hand side's products are fused
    into the forward substitution (:func:`~ttbpdem.linalg.newmark_forward_solve`).
    """
    e, rhs, z_new, vrhs = newmark.effective, work.rhs, work.z_new, work.vrhs
    element_dofs, elem, shape = track.element_dofs, wheels.elem, wheels.shape
    mass, damping, gravity = vehicles.mass, vehicles.damping, vehicles.gravity
    inverse, ws_dofs = vehicles.effective_inverse, vehicles.wheelset_dofs
    z, zd, za, force = state.z, state.zd, state.za, state.force
    if fast:
        rhs[start:end] = 0.0
    else:
        linalg.newmark_rhs(newmark.indptr, newmark.indices, newmark.mass, newmark.damping,
                           work.tmp1, work.tmp2, rhs, start, end)
    for k in range(elem.size):
        s = force[k, 0] + force[k, 1]
        for a in range(4):
            rhs[element_dofs[elem[k], a]] += s * shape[k, a]
    if fast:
        linalg.newmark_forward_solve(newmark.indptr, newmark.indices, newmark.mass,
                                     newmark.damping, work.tmp1, work.tmp2, e.first, e.lo_ptr,
                                     e.lo_val, e.inv_diag, rhs, start, end)
    else:
        linalg.forward_solve(e.first, e.lo_ptr, e.lo_val, e.inv_diag, rhs, start, end)
    linalg.backward_solve(e.up_ptr, e.up_val, e.inv_diag, rhs, start, end)
    work.u_new[:] = rhs
    for iv in range(z.shape[0]):
        vehicle_rhs(mass[iv], damping[iv], gravity[iv], z[iv], zd[iv], za[iv], newmark.dt, vrhs)
        for w in range(4):
            vrhs[ws_dofs[iv, w]] -= force[iv * 4 + w, 0] + force[iv * 4 + w, 1]
        vehicle_solve(inverse[iv], vrhs, z_new[iv])


@kernel
def structure_correction(e: EnvelopeFactor, element_dofs: np.ndarray, work: Work,
                         wheels: Wheels, lo: int, end: int, it: int) -> None:
    """The structure's response to correction ``it``'s wheelset force increments
    ``wheels.d_s`` (N) added to ``work.u_new``, rows ``lo`` to ``end - 1``, and summed in
    ``work.corr_sum`` (the rows below, behind the train, are completed once per step
    from it: :func:`advance`)."""
    corr, corr_sum, u_new, elem, shape, d_s = (work.corr, work.corr_sum, work.u_new,
                                               wheels.elem, wheels.shape, wheels.d_s)
    corr[:] = 0.0
    for k in range(elem.size):
        for a in range(4):
            corr[element_dofs[elem[k], a]] += d_s[k] * shape[k, a]
    linalg.forward_solve(e.first, e.lo_ptr, e.lo_val, e.inv_diag, corr, lo, end)
    linalg.backward_solve(e.up_ptr, e.up_val, e.inv_diag, corr, lo, end)
    for i in range(lo, end):
        u_new[i] += corr[i]
        corr_sum[i] = corr[i] if it == 1 else corr_sum[i] + corr[i]


@kernel
def iterate_contact(newmark: Newmark, track: Track, vehicles: Vehicles, contact: Contact,
                    state: State, work: Work, wheels: Wheels, lo: int, end: int) -> int:
    """Correct the step's solution until every contact residual is within the tolerance;
    returns the number of corrections, or -1 if ``max_iterations`` did not do. With
    prescribed forces nothing is iterated (0).

    A correction: the approaches ``d`` (m) of every wheel in the step's solution and the
    largest residual, of Hertz's law ``|F - H(d)|`` (Eq. 2) or with rigid contact of the
    force increment that closes the contacts
    (:func:`~ttbpdem.models.planar.contact.rigid_increment`); the new forces (rigid: the
    increments halved between the wheels; Hertz: the linearised contact problem,
    :func:`~ttbpdem.models.planar.contact.contact_newton`, each wheel at Hertz's law of
    its approach shifted by the rail and wheelset compliance); the response to the
    wheelset force increments ``d_s`` added, the structure's rows ``lo`` to ``end - 1``
    (:func:`structure_correction`), each vehicle's through its effective inverse. With
    ``contact.local`` (``simulation.solver: fast``) the structure takes the first
    correction only; the later ones, a small fraction of the first, move the rail
    under the wheels by the rail's tridiagonal compliance alone (``wheels.local``, m).
    """
    e, element_dofs, u_new, z_new, local = (newmark.effective, track.element_dofs, work.u_new,
                                            work.z_new, wheels.local)
    ws_dofs, inverse = vehicles.wheelset_dofs, vehicles.effective_inverse
    hertz_g, rigid, force_tol, max_iter = (contact.hertz_g, contact.rigid, contact.tolerance,
                                           contact.max_iterations)
    force, elem, shape, comp, comp_off = (state.force, wheels.elem, wheels.shape, wheels.comp,
                                          wheels.comp_off)
    r_left, r_right, d_l, d_r = wheels.r_left, wheels.r_right, wheels.d_left, wheels.d_right
    s_cur, s_new, d_s, scratch = wheels.s_cur, wheels.s_new, wheels.d_s, wheels.scratch
    n_ws, nv = elem.size, z_new.shape[1]
    it = 0
    local[:] = 0.0
    while not contact.prescribed:
        worst = 0.0
        for k in range(n_ws):
            wc = 0.0
            for a in range(4):
                wc += shape[k, a] * u_new[element_dofs[elem[k], a]]
            if contact.local:
                wc += local[k]
            zw = z_new[k // 4, ws_dofs[k // 4, k % 4]]
            d_l[k] = zw - wc - r_left[k]
            d_r[k] = zw - wc - r_right[k]
            s_cur[k] = force[k, 0] + force[k, 1]
            if not rigid:
                worst = max(worst, abs(force[k, 0] - normal_force(d_l[k], hertz_g[k])),
                            abs(force[k, 1] - normal_force(d_r[k], hertz_g[k])))
                s_new[k] = s_cur[k]
        if rigid:
            worst = rigid_increment(d_l, d_r, comp, comp_off, d_s, scratch)
        if worst <= force_tol:
            break
        if it == max_iter:
            return -1
        it += 1
        if rigid:
            for k in range(n_ws):
                force[k, 0] = force[k, 1] = 0.5 * (s_cur[k] + d_s[k])
        else:
            contact_newton(d_l, d_r, s_cur, comp, comp_off, hertz_g, 1e-3 * force_tol,
                           max_iter, s_new, scratch)
            for k in range(n_ws):
                shift = tridiagonal_row(comp, comp_off, s_new, s_cur, k)
                force[k, 0] = normal_force(d_l[k] - shift, hertz_g[k])
                force[k, 1] = normal_force(d_r[k] - shift, hertz_g[k])
                d_s[k] = force[k, 0] + force[k, 1] - s_cur[k]
        if it == 1 or not contact.local:
            structure_correction(e, element_dofs, work, wheels, lo, end, it)
        else:
            for k in range(n_ws):
                s_new[k] = s_cur[k] + d_s[k]
            for k in range(n_ws):
                local[k] += tridiagonal_row(wheels.rail_comp, wheels.rail_comp_off, s_new,
                                            s_cur, k)
        for k in range(n_ws):
            iv, w = k // 4, ws_dofs[k // 4, k % 4]
            for i in range(nv):
                z_new[iv, i] -= inverse[iv, i, w] * d_s[k]
    return it


@kernel
def advance(newmark: Newmark, state: State, work: Work, lo: int, it: int, start: int,
            end: int) -> float:
    """Complete the step and advance the state to it; returns the sum of the new ``u``
    (a finiteness check).

    The rows ``start`` to ``lo - 1`` (behind the train; the contact check does not need
    them) are back-substituted once for the sum of the step's ``it`` corrections; then
    the Newmark update of the structure's rows ``start`` to ``end - 1`` and the
    vehicles, and the operands of the next step's right-hand side.
    """
    e, dt, u_new, corr_sum = newmark.effective, newmark.dt, work.u_new, work.corr_sum
    if it > 0:
        corr_sum[start:lo] = 0.0
        linalg.backward_solve(e.up_ptr, e.up_val, e.inv_diag, corr_sum, start, lo)
        for i in range(start, lo):
            u_new[i] += corr_sum[i]
    u, ud, ua = state.u[start:end], state.ud[start:end], state.ua[start:end]
    total = linalg.newmark_advance(u_new[start:end], u, ud, ua, dt)
    linalg.newmark_operands(u, ud, ua, dt, work.tmp1[start:end], work.tmp2[start:end])
    linalg.newmark_advance(work.z_new.reshape(-1), state.z.reshape(-1),
                           state.zd.reshape(-1), state.za.reshape(-1), dt)
    return total


@kernel
def record(out: Outputs, n_out: int, track: Track, state: State) -> None:
    """Output step ``n_out`` of every response (:data:`~ttbpdem.models.planar.model.
    RESPONSES`): the girders' mid-span deflections and accelerations, each car body's
    vertical displacement and acceleration (its DOF 0), every wheel's force."""
    midspan, u, ua, z, za, force = (track.midspan_dofs, state.u, state.ua, state.z, state.za,
                                    state.force)
    deflection, deck_acceleration = out.bridge_midspan_deflection, out.bridge_midspan_acceleration
    carbody, carbody_acceleration = (out.carbody_vertical_displacement,
                                     out.carbody_vertical_acceleration)
    wheel_force = out.wheel_rail_normal_force
    for sp_ in range(midspan.size):
        deflection[n_out, sp_] = u[midspan[sp_]]
        deck_acceleration[n_out, sp_] = ua[midspan[sp_]]
    for iv in range(z.shape[0]):
        carbody[n_out, iv] = z[iv, 0]
        carbody_acceleration[n_out, iv] = za[iv, 0]
        for w in range(4):
            for side in range(2):
                wheel_force[n_out, iv, w, side] = force[iv * 4 + w, side]


@kernel
def time_loop(newmark: Newmark, track: Track, vehicles: Vehicles, contact: Contact,
              state: State, work: Work, wheels: Wheels, out: Outputs,
              iterations: np.ndarray) -> tuple[int, int]:
    """Average-acceleration Newmark loop from ``state`` (at rest, the static
    equilibrium); returns ``(status, step)``: :data:`OK`, :data:`NOT_CONVERGED` (the
    contact iteration at ``step``) or :data:`NOT_FINITE`.

    ``contact.rigid``: the wheels follow the rail (and their velocities and
    accelerations are those of the contact points, :func:`~ttbpdem.models.planar.rail.
    follow_rail`) instead of Hertz's law; the rest of the iteration is the same.
    ``iterations[step]`` receives the step's contact corrections, ``out`` every
    ``output_every``-th step.
    """
    dt, u = newmark.dt, state.u
    a0, a1 = 4.0 / dt**2, 2.0 / dt
    for i in range(u.size):
        work.tmp1[i] = a0 * u[i]
        work.tmp2[i] = a1 * u[i]
    follow = contact.rigid and not contact.prescribed
    if follow:      # start at the wheel speeds of the contact points
        locate_wheels(vehicles.x_start, track, vehicles.offsets, wheels.elem, wheels.shape)
        follow_rail(vehicles.x_start, dt, track, vehicles, state, wheels)
    n_out = 0
    for step in range(newmark.n_steps + 1):
        if step > 0:
            start, end = newmark.start[step], newmark.end[step]
            if start > newmark.start[step - 1]:
                hold_behind(state, work, newmark.start[step - 1], start)
            t = step * dt
            x_front = vehicles.x_start + vehicles.speed * t
            lo = contact_geometry(x_front, track, vehicles, wheels)
            predict(newmark, track, vehicles, state, work, wheels, start, end, contact.local)
            it = iterate_contact(newmark, track, vehicles, contact, state, work, wheels, lo,
                                 end)
            if it < 0:
                return NOT_CONVERGED, step
            iterations[step] = it
            total = advance(newmark, state, work, lo, it, start, end)
            if follow:
                follow_rail(x_front, dt, track, vehicles, state, wheels)
            if not (np.isfinite(total) and np.isfinite(np.sum(state.z))):
                return NOT_FINITE, step
        if step % newmark.output_every == 0:
            record(out, n_out, track, state)
            n_out += 1
    return OK, newmark.n_steps

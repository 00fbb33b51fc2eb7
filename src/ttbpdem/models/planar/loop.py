"""The planar model's time loop: average-acceleration Newmark steps with the contact
forces iterated in each, for up to :data:`~ttbpdem.linalg.LANES` samples at once.

The samples run in lockstep, each a lane (a column of the track-bridge vectors, the
first index of the rest, :mod:`~ttbpdem.models.planar.structures`): the train is at
the same place in every lane, so the rows a step solves and the contact points'
elements and compliances are the same, and the structure's solves of all lanes are one
pass of the lane kernels of :mod:`ttbpdem.linalg` over the factor (on the planar paper
case's rows four lanes cost 1.4-1.6 times one). A step (:func:`time_loop`) finds the
contact points and compliances and each lane's irregularities under them
(:func:`contact_geometry`), solves the structure and the vehicles with the previous
step's contact forces (:func:`predict`), iterates each lane's contact forces until it
converges (:func:`iterate_contact`: the lanes' structure corrections solved together,
:func:`structure_correction`), completes the structure's solve behind the train and
advances the Newmark state (:func:`advance`), and records the outputs (:func:`record`).
A step solves the rows from ``newmark.start[step]`` on and below ``newmark.end[step]``
(all of them but with ``simulation.solver: fast``, :func:`ttbpdem.models.solve_rows`),
the rest held at rest (:func:`hold_behind`). A lane's operations are those of the
single-sample loop these kernels were cut from, in the same order (the lane kernels
keep the single kernels' order), so with ``simulation.solver: exact`` its results are
bit for bit that loop's, and a sample's results do not depend on the samples beside
it; a lane whose sample fails stops (:func:`retire`), and the others go on.

A kernel reads the arrays of its structures once, at its start: each array read from a
structure is a new reference that numba counts (an atomic increment and decrement, where
an array argument costs nothing), so the kernels are cut per step, not per phase of the
contact iteration, and loop over the lanes inside (a structure per lane, read in each
lane's calls, spent a third of a sample in those counts). Measured on one core against
the single loop with 44 arguments it was cut from (a tractor, a trailer and a tractor on
two spans, 2066 steps, best of 30): 3-5 % slower as cut here, 9 % cut per phase.

References: Yu & Mao (2017), Eq. (2) and the Newmark-beta integration of their section
3; Newmark (1959), average acceleration (:mod:`ttbpdem.models.planar`).
"""

from __future__ import annotations

import numpy as np

from ttbpdem import linalg
from ttbpdem.contact.hertz import normal_force
from ttbpdem.contact.kernels import interp_uniform
from ttbpdem.linalg import LANES, kernel

from ..common import EnvelopeFactor, alone, vehicle_rhs, vehicle_solve
from .contact import contact_newton, rigid_increment, tridiagonal_row
from .rail import follow_rail, locate_wheels
from .structures import Contact, Lanes, Newmark, Outputs, State, Track, Vehicles, Wheels, Work

#: Status of a lane of :func:`time_loop`: finished, the contact iteration did not
#: converge, the state became non-finite.
OK, NOT_CONVERGED, NOT_FINITE = 0, 1, 2


@kernel
def contact_geometry(x_front: float, track: Track, vehicles: Vehicles, wheels: Wheels,
                     lanes: Lanes) -> int:
    """The contact points of the step, the leading wheelset at ``x_front`` (m); returns
    the lowest track-bridge row that their forces load.

    Sets each wheelset's rail element and Hermite weights, the tridiagonal point
    compliance ``comp``, ``comp_off`` (m/N) of rail and wheelsets: the rail's from the
    effective inverse blocks between the elements under them (``comp_off[k]`` between
    wheelsets ``k`` and ``k + 1`` within the blocks' reach), each wheelset's own and
    those between the wheelsets of a vehicle from the vehicle's effective inverse; the
    rail's part alone in ``rail_comp``, ``rail_comp_off``; and each live lane's
    irregularities under the wheels.
    """
    compliance, inverse = track.element_compliance, vehicles.effective_inverse
    element_dofs, offsets, ws_dofs = track.element_dofs, vehicles.offsets, vehicles.wheelset_dofs
    x0, dx, left, right = track.profile
    elem, shape, comp, comp_off = wheels.elem, wheels.shape, wheels.comp, wheels.comp_off
    rail_comp, rail_comp_off = wheels.rail_comp, wheels.rail_comp_off
    r_left, r_right = wheels.r_left, wheels.r_right
    n_ws = elem.size
    reach = compliance.shape[1] - 1
    locate_wheels(x_front, track, offsets, elem, shape)
    for c in range(LANES):
        if lanes.live[c]:
            lane_left, lane_right = left[c], right[c]
            for k in range(n_ws):
                x = x_front - offsets[k]
                r_left[c, k] = interp_uniform(x, x0, dx, lane_left)
                r_right[c, k] = interp_uniform(x, x0, dx, lane_right)
    for k in range(n_ws):
        e = elem[k]
        cc = 0.0
        for a in range(4):
            for b in range(4):
                cc += shape[k, a] * compliance[e, 0, a, b] * shape[k, b]
        iv, j = k // 4, ws_dofs[k // 4, k % 4]
        rail_comp[k] = cc
        comp[k] = cc + inverse[iv, j, j]
    for k in range(n_ws - 1):
        d = elem[k] - elem[k + 1]
        cc = 0.0
        if 0 <= d <= reach:
            for a in range(4):
                for b in range(4):
                    cc += shape[k + 1, a] * compliance[elem[k + 1], d, a, b] * shape[k, b]
        rail_comp_off[k] = cc
        if k // 4 == (k + 1) // 4:
            cc += inverse[k // 4, ws_dofs[k // 4, k % 4], ws_dofs[k // 4, (k + 1) % 4]]
        comp_off[k] = cc
    lo = element_dofs[elem[0], 0]
    for k in range(n_ws):
        for a in range(4):
            lo = min(lo, element_dofs[elem[k], a])
    return lo


@kernel
def hold_behind(state: State, work: Work, start: int, stop: int) -> None:
    """The DOFs ``start`` to ``stop - 1``, which leave the solved rows, held at rest in
    every lane: their state, the step's solution, right-hand side and Newmark operands
    zeroed."""
    linalg.hold_at_rest((state.u, state.ud, state.ua, work.u_new, work.tmp1, work.tmp2,
                         work.rhs), start, stop)


@kernel
def retire(state: State, work: Work, lanes: Lanes, lane: int, status: int, step: int
           ) -> None:
    """Lane ``lane`` ends with ``status`` at ``step``: its track-bridge vectors and forces
    zeroed (a failed sample's state, which the lane kernels would otherwise carry on
    solving)."""
    lanes.live[lane] = False
    lanes.status[lane] = status
    lanes.step[lane] = step
    for v in (state.u, state.ud, state.ua, work.u_new, work.rhs, work.tmp1, work.tmp2,
              work.corr, work.corr_sum):
        v[:, lane] = 0.0
    state.force[lane] = 0.0


@kernel
def solve_lanes(e: EnvelopeFactor, b: np.ndarray, start: int, lo: int, end: int,
                single: bool) -> None:
    """The forward substitution of the rows ``lo`` to ``end - 1`` of every lane of ``b``
    (n_dofs, LANES) and the back substitution of the rows ``start`` to ``end - 1``
    (:func:`~ttbpdem.linalg.forward_solve_lanes`, :func:`~ttbpdem.linalg.
    backward_solve_lanes`; ``single``: of lane 0 alone, :func:`~ttbpdem.linalg.
    forward_solve`)."""
    if single:
        x = b[:, 0]
        linalg.forward_solve(e.first, e.lo_ptr, e.lo_val, e.inv_diag, x, lo, end)
        linalg.backward_solve(e.up_ptr, e.up_val, e.inv_diag, x, start, end)
    else:
        linalg.forward_solve_lanes(e.first, e.lo_ptr, e.lo_val, e.inv_diag, b, lo, end)
        linalg.backward_solve_lanes(e.up_ptr, e.up_val, e.inv_diag, b, start, end)


@kernel
def predict(newmark: Newmark, track: Track, vehicles: Vehicles, state: State, work: Work,
            wheels: Wheels, lanes: Lanes, start: int, end: int, single: bool) -> None:
    """Every live lane's step solution ``work.u_new``, ``work.z_new`` under the previous
    step's contact forces.

    The structure: ``K_eff u = M tmp1 + C tmp2 + sum_k S_k N_k`` (``N_k`` the Hermite
    weights of wheelset ``k``, ``S_k`` its force, N, positive down), all lanes in one
    pass of the lane kernels. Each vehicle: its Newmark right-hand side
    (:func:`~ttbpdem.models.common.vehicle_rhs`) less the forces (the wheels push their
    wheelset up), times its effective inverse
    (:func:`~ttbpdem.models.common.vehicle_solve`). The structure's rows ``start`` to
    ``end - 1``; those below are zero in ``work.rhs``, those from ``end`` on too.
    ``single``: lane 0 runs alone (:func:`~ttbpdem.models.common.alone`).
    """
    e, rhs, z_new, vrhs = newmark.effective, work.rhs, work.z_new, work.vrhs
    element_dofs, elem, shape, live = track.element_dofs, wheels.elem, wheels.shape, lanes.live
    mass, damping, gravity = vehicles.mass, vehicles.damping, vehicles.gravity
    inverse, ws_dofs = vehicles.effective_inverse, vehicles.wheelset_dofs
    z, zd, za, force = state.z, state.zd, state.za, state.force
    if single:
        linalg.newmark_rhs(newmark.indptr, newmark.indices, newmark.mass, newmark.damping,
                           work.tmp1[:, 0], work.tmp2[:, 0], rhs[:, 0], start, end)
    else:
        linalg.newmark_rhs_lanes(newmark.indptr, newmark.indices, newmark.mass,
                                 newmark.damping, work.tmp1, work.tmp2, rhs, start, end)
    for c in range(LANES):
        if live[c]:
            for k in range(elem.size):
                s = force[c, k, 0] + force[c, k, 1]
                for a in range(4):
                    rhs[element_dofs[elem[k], a], c] += s * shape[k, a]
    solve_lanes(e, rhs, start, start, end, single)
    work.u_new[start:end] = rhs[start:end]      # the rest is zero in both
    for c in range(LANES):
        if live[c]:
            for iv in range(z.shape[1]):
                vehicle_rhs(mass[iv], damping[iv], gravity[iv], z[c, iv], zd[c, iv],
                            za[c, iv], newmark.dt, vrhs)
                for w in range(4):
                    vrhs[ws_dofs[iv, w]] -= force[c, iv * 4 + w, 0] + force[c, iv * 4 + w, 1]
                vehicle_solve(inverse[iv], vrhs, z_new[c, iv])


@kernel
def structure_correction(e: EnvelopeFactor, element_dofs: np.ndarray, work: Work,
                         wheels: Wheels, lanes: Lanes, start: int, lo: int, end: int,
                         single: bool) -> None:
    """The structure's response to the wheelset force increments ``wheels.d_s[c]`` (N)
    of every lane ``c`` with ``lanes.structure[c]``, added to its ``u_new``, rows ``lo``
    to ``end - 1``, and summed in its ``corr_sum`` (its ``lanes.it[c]``-th correction;
    the rows below, behind the train, are completed once per step from it:
    :func:`advance`). The other lanes' columns are solved as zeros and left alone; the
    rows below ``start`` are not read. ``single``: lane 0 runs alone
    (:func:`~ttbpdem.models.common.alone`)."""
    corr, corr_sum, u_new, structure, it = (work.corr, work.corr_sum, work.u_new,
                                            lanes.structure, lanes.it)
    elem, shape, d_s = wheels.elem, wheels.shape, wheels.d_s
    corr[start:end] = 0.0
    for c in range(LANES):
        if structure[c]:
            for k in range(elem.size):
                for a in range(4):
                    corr[element_dofs[elem[k], a], c] += d_s[c, k] * shape[k, a]
    solve_lanes(e, corr, lo, lo, end, single)
    for c in range(LANES):
        if structure[c]:
            first = it[c] == 1
            for i in range(lo, end):
                u_new[i, c] += corr[i, c]
                corr_sum[i, c] = corr[i, c] if first else corr_sum[i, c] + corr[i, c]


@kernel
def lane_residual(element_dofs: np.ndarray, ws_dofs: np.ndarray, rigid: bool,
                  local_rail: bool, hertz_g: np.ndarray, u_new: np.ndarray,
                  z_new: np.ndarray, force: np.ndarray, elem: np.ndarray, shape: np.ndarray,
                  comp: np.ndarray, comp_off: np.ndarray, scratch: np.ndarray,
                  r_left: np.ndarray, r_right: np.ndarray, local: np.ndarray,
                  d_l: np.ndarray, d_r: np.ndarray, s_cur: np.ndarray, s_new: np.ndarray,
                  d_s: np.ndarray, c: int) -> float:
    """Lane ``c``'s approaches ``d`` (m) of every wheel in the step's solution and the
    largest residual (N): of Hertz's law ``|F - H(d)|`` (Eq. 2) or, with ``rigid``
    contact, of the force increment that closes the contacts
    (:func:`~ttbpdem.models.planar.contact.rigid_increment`, into ``d_s``). With
    ``local_rail`` the rail under each wheelset has moved by ``local`` more. The arrays
    are :class:`~ttbpdem.models.planar.structures.Wheels`' and the state's, whole (a
    lane's rows or columns read with ``c``) or, for the 1-D ones, the lane's."""
    worst = 0.0
    for k in range(elem.size):
        wc = 0.0
        for a in range(4):
            wc += shape[k, a] * u_new[element_dofs[elem[k], a], c]
        if local_rail:
            wc += local[k]
        zw = z_new[c, k // 4, ws_dofs[k // 4, k % 4]]
        d_l[k] = zw - wc - r_left[k]
        d_r[k] = zw - wc - r_right[k]
        s_cur[k] = force[c, k, 0] + force[c, k, 1]
        if not rigid:
            worst = max(worst, abs(force[c, k, 0] - normal_force(d_l[k], hertz_g[k])),
                        abs(force[c, k, 1] - normal_force(d_r[k], hertz_g[k])))
            s_new[k] = s_cur[k]
    if rigid:
        worst = rigid_increment(d_l, d_r, comp, comp_off, d_s, scratch)
    return worst


@kernel
def lane_forces(rigid: bool, tolerance: float, max_iterations: int, hertz_g: np.ndarray,
                force: np.ndarray, comp: np.ndarray, comp_off: np.ndarray,
                scratch: np.ndarray, d_l: np.ndarray, d_r: np.ndarray, s_cur: np.ndarray,
                s_new: np.ndarray, d_s: np.ndarray) -> None:
    """A lane's new contact forces ``force`` (n_wheelsets, 2) and the wheelset force
    increments ``d_s`` (N) from :func:`lane_residual`'s approaches: rigid, the
    increments halved between the wheels; Hertz, the linearised contact problem
    (:func:`~ttbpdem.models.planar.contact.contact_newton` to ``1e-3 tolerance``, each
    wheel at Hertz's law of its approach shifted by the rail and wheelset
    compliance)."""
    if rigid:
        for k in range(d_s.size):
            force[k, 0] = force[k, 1] = 0.5 * (s_cur[k] + d_s[k])
        return
    contact_newton(d_l, d_r, s_cur, comp, comp_off, hertz_g, 1e-3 * tolerance,
                   max_iterations, s_new, scratch)
    for k in range(d_s.size):
        shift = tridiagonal_row(comp, comp_off, s_new, s_cur, k)
        force[k, 0] = normal_force(d_l[k] - shift, hertz_g[k])
        force[k, 1] = normal_force(d_r[k] - shift, hertz_g[k])
        d_s[k] = force[k, 0] + force[k, 1] - s_cur[k]


@kernel
def iterate_contact(newmark: Newmark, track: Track, vehicles: Vehicles, contact: Contact,
                    state: State, work: Work, wheels: Wheels, lanes: Lanes, start: int,
                    lo: int, end: int, step: int, single: bool) -> None:
    """Correct every live lane's step solution until its contact residuals are within
    the tolerance (its corrections into ``lanes.it``); a lane that takes more than
    ``max_iterations`` ends as :data:`NOT_CONVERGED`. With prescribed forces nothing is
    iterated.

    A lane's correction: the residuals (:func:`lane_residual`), the new forces
    (:func:`lane_forces`), the response to the wheelset force increments ``d_s`` added,
    the structure's rows ``lo`` to ``end - 1`` (:func:`structure_correction`, every
    lane's together; the solved rows from ``start``), each vehicle's through its
    effective inverse. With ``contact.local`` (``simulation.solver: fast``) the
    structure takes a lane's first correction only; the later ones, a small fraction of
    the first, move the rail under the wheels by the rail's tridiagonal compliance alone
    (``wheels.local``, m).
    """
    element_dofs, u_new, z_new, force = track.element_dofs, work.u_new, work.z_new, state.force
    ws_dofs, inverse = vehicles.wheelset_dofs, vehicles.effective_inverse
    hertz_g, rigid, local_rail = contact.hertz_g, contact.rigid, contact.local
    elem, shape, comp, comp_off, scratch = (wheels.elem, wheels.shape, wheels.comp,
                                            wheels.comp_off, wheels.scratch)
    rail_comp, rail_comp_off = wheels.rail_comp, wheels.rail_comp_off
    r_left, r_right, local, d_l, d_r = (wheels.r_left, wheels.r_right, wheels.local,
                                        wheels.d_left, wheels.d_right)
    s_cur, s_new, d_s = wheels.s_cur, wheels.s_new, wheels.d_s
    it, pending, structure, live = lanes.it, lanes.pending, lanes.structure, lanes.live
    n_ws, nv = elem.size, z_new.shape[2]
    local[:] = 0.0
    for c in range(LANES):
        it[c] = 0
        pending[c] = live[c] and not contact.prescribed
    while True:
        running = False
        solve = False
        for c in range(LANES):
            structure[c] = False
            if not pending[c]:
                continue
            worst = lane_residual(element_dofs, ws_dofs, rigid, local_rail, hertz_g, u_new,
                                  z_new, force, elem, shape, comp, comp_off, scratch,
                                  r_left[c], r_right[c], local[c], d_l[c], d_r[c],
                                  s_cur[c], s_new[c], d_s[c], c)
            if worst <= contact.tolerance:
                pending[c] = False
            elif it[c] == contact.max_iterations:
                pending[c] = False
                retire(state, work, lanes, c, NOT_CONVERGED, step)
            else:
                it[c] += 1
                lane_forces(rigid, contact.tolerance, contact.max_iterations, hertz_g,
                            force[c], comp, comp_off, scratch, d_l[c], d_r[c], s_cur[c],
                            s_new[c], d_s[c])
                structure[c] = it[c] == 1 or not local_rail
                solve = solve or structure[c]
                running = True
        if not running:
            return
        if solve:
            structure_correction(newmark.effective, element_dofs, work, wheels, lanes, start,
                                 lo, end, single)
        for c in range(LANES):
            if not pending[c]:
                continue
            if not structure[c]:
                for k in range(n_ws):
                    s_new[c, k] = s_cur[c, k] + d_s[c, k]
                lane_s_new, lane_s_cur = s_new[c], s_cur[c]
                for k in range(n_ws):
                    local[c, k] += tridiagonal_row(rail_comp, rail_comp_off, lane_s_new,
                                                   lane_s_cur, k)
            for k in range(n_ws):
                iv, w = k // 4, ws_dofs[k // 4, k % 4]
                for i in range(nv):
                    z_new[c, iv, i] -= inverse[iv, i, w] * d_s[c, k]


@kernel
def advance(newmark: Newmark, state: State, work: Work, lanes: Lanes, lo: int, start: int,
            end: int, step: int, single: bool) -> None:
    """Complete the step and advance every live lane's state to it; a lane whose state
    is no longer finite ends as :data:`NOT_FINITE`.

    The rows ``start`` to ``lo - 1`` (behind the train; the contact check does not need
    them) are back-substituted once for the sum of each lane's corrections (zero for a
    lane without one); then the Newmark update of the structure's rows ``start`` to
    ``end - 1`` and the vehicles, and the operands of the next step's right-hand side.
    """
    e, dt, u_new, corr_sum, it, live = (newmark.effective, newmark.dt, work.u_new,
                                        work.corr_sum, lanes.it, lanes.live)
    corrected = False
    for c in range(LANES):
        if live[c] and it[c] > 0:
            corrected = True
        else:
            corr_sum[lo:end, c] = 0.0
    if corrected:
        corr_sum[start:lo] = 0.0
        if single:
            linalg.backward_solve(e.up_ptr, e.up_val, e.inv_diag, corr_sum[:, 0], start, lo)
        else:
            linalg.backward_solve_lanes(e.up_ptr, e.up_val, e.inv_diag, corr_sum, start, lo)
        for i in range(start, lo):
            for c in range(LANES):
                u_new[i, c] += corr_sum[i, c]
    u, ud, ua = state.u[start:end], state.ud[start:end], state.ua[start:end]
    total = linalg.newmark_advance(u_new[start:end].reshape(-1), u.reshape(-1),
                                   ud.reshape(-1), ua.reshape(-1), dt)
    linalg.newmark_operands(u.reshape(-1), ud.reshape(-1), ua.reshape(-1), dt,
                            work.tmp1[start:end].reshape(-1), work.tmp2[start:end].reshape(-1))
    for c in range(LANES):
        if live[c]:
            linalg.newmark_advance(work.z_new[c].reshape(-1), state.z[c].reshape(-1),
                                   state.zd[c].reshape(-1), state.za[c].reshape(-1), dt)
            finite = np.isfinite(total) or np.isfinite(np.sum(u[:, c]))
            if not (finite and np.isfinite(np.sum(state.z[c]))):
                retire(state, work, lanes, c, NOT_FINITE, step)


@kernel
def record(out: Outputs, n_out: int, track: Track, state: State, lanes: Lanes) -> None:
    """Output step ``n_out`` of every response of every live lane
    (:data:`~ttbpdem.models.planar.model.RESPONSES`): the girders' mid-span deflections
    and accelerations, each car body's vertical displacement and acceleration (its DOF
    0), every wheel's force."""
    midspan, u, ua, z, za, force = (track.midspan_dofs, state.u, state.ua, state.z, state.za,
                                    state.force)
    deflection, deck_acceleration = out.bridge_midspan_deflection, out.bridge_midspan_acceleration
    carbody, carbody_acceleration = (out.carbody_vertical_displacement,
                                     out.carbody_vertical_acceleration)
    wheel_force = out.wheel_rail_normal_force
    for c in range(LANES):
        if not lanes.live[c]:
            continue
        for sp_ in range(midspan.size):
            deflection[c, n_out, sp_] = u[midspan[sp_], c]
            deck_acceleration[c, n_out, sp_] = ua[midspan[sp_], c]
        for iv in range(z.shape[1]):
            carbody[c, n_out, iv] = z[c, iv, 0]
            carbody_acceleration[c, n_out, iv] = za[c, iv, 0]
            for w in range(4):
                for side in range(2):
                    wheel_force[c, n_out, iv, w, side] = force[c, iv * 4 + w, side]


@kernel
def time_loop(newmark: Newmark, track: Track, vehicles: Vehicles, contact: Contact,
              state: State, work: Work, wheels: Wheels, lanes: Lanes, out: Outputs,
              iterations: np.ndarray) -> None:
    """Average-acceleration Newmark loop of every live lane from its state (at rest, the
    static equilibrium), to the end or to its failure (``lanes.status``, ``lanes.step``:
    :data:`OK`, :data:`NOT_CONVERGED` at the step's contact iteration or
    :data:`NOT_FINITE`).

    ``contact.rigid``: the wheels follow the rail (and their velocities and
    accelerations are those of the contact points, :func:`~ttbpdem.models.planar.rail.
    follow_rail`) instead of Hertz's law; the rest of the iteration is the same.
    ``iterations[lane, step]`` receives the step's contact corrections, ``out`` every
    ``output_every``-th step.
    """
    dt, live = newmark.dt, lanes.live
    a0, a1 = 4.0 / dt**2, 2.0 / dt
    u, tmp1, tmp2 = state.u.reshape(-1), work.tmp1.reshape(-1), work.tmp2.reshape(-1)
    for i in range(u.size):
        tmp1[i] = a0 * u[i]
        tmp2[i] = a1 * u[i]
    follow = contact.rigid and not contact.prescribed
    if follow:      # start at the wheel speeds of the contact points
        locate_wheels(vehicles.x_start, track, vehicles.offsets, wheels.elem, wheels.shape)
        for c in range(LANES):
            if live[c]:
                follow_rail(vehicles.x_start, dt, track, vehicles, state, wheels, c)
    n_out = 0
    for step in range(newmark.n_steps + 1):
        if step > 0:
            if not np.any(live):
                return
            start, end = newmark.start[step], newmark.end[step]
            if start > newmark.start[step - 1]:
                hold_behind(state, work, newmark.start[step - 1], start)
            t = step * dt
            x_front = vehicles.x_start + vehicles.speed * t
            lo = contact_geometry(x_front, track, vehicles, wheels, lanes)
            single = alone(lanes.live)
            predict(newmark, track, vehicles, state, work, wheels, lanes, start, end, single)
            iterate_contact(newmark, track, vehicles, contact, state, work, wheels, lanes,
                            start, lo, end, step, single)
            for c in range(LANES):
                iterations[c, step] = lanes.it[c]
            advance(newmark, state, work, lanes, lo, start, end, step, single)
            if follow:
                for c in range(LANES):
                    if live[c]:
                        follow_rail(x_front, dt, track, vehicles, state, wheels, c)
        if step % newmark.output_every == 0:
            record(out, n_out, track, state, lanes)
            n_out += 1

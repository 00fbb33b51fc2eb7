"""Wheel/rail contact of the spatial model: each wheel's state, forces and Newton.

Per wheel, from the contact table (:mod:`ttbpdem.models.spatial.table`): each wheel
alone on its rail (``region_*``: :func:`ttbpdem.contact.geometry.wheel_contact`), at its
own shift on the rail ``u = y_w - Y_r + r0 theta``, ``Y_r`` the rail head's lateral
position with the rail's elastic motion and the lateral irregularity, and ``r0 theta``
the lateral motion of its profile with the wheelset's roll ``theta``: rolling radius,
contact angle, contact position on rail and wheel, Hertz constant and ellipse, Kalker's
coefficients and the height ``h(u)`` of the wheelset centre at which the wheel touches.
Each wheel on its own: the rigid two-rail contact of the table's other variables has a
roll that runs away once a contact angle exceeds ``atan(a / r)`` (58 degrees) and a
height that jumps there by millimetres, no base for an elastic wheelset in flange
contact. The vertical interpenetration
``d_v = h(u) - z_w + Z_r - sigma (a - r tan delta + r0 tan delta) theta`` (the turn of
the profile about its tape circle, to first order), with ``Z_r`` the rail's height at
the contact (elastic motion, roll times the contact's offset on the head, vertical
irregularity), gives the normal compression ``d_n = d_v cos delta`` and Hertz's normal
force ``N = (d_n / G)^1.5`` (Eq. 2, :func:`ttbpdem.contact.hertz.normal_force`) along
the contact normal ``n = (0, -sigma sin delta, cos delta)`` (``sigma`` +1 left, -1
right, ``delta`` the track-frame contact angle, positive towards the flange); a lifted
wheel carries nothing. Where a wheel's contact jumps towards its flange (S1002/UIC60:
10.5 mm at 8.5 mm shift), the table has a tread and a flange region, each its own
contact point with its own Hertz and Kalker law, loaded together in two-point contact
(Sec. 2.1.2); flange contact is the same law at the flange's large contact angles.

Creepages from the velocity of the wheel's material point at the contact relative to
the rail's (Eqs. 19-22, derived here in the track frame):

``xi_x = (x_w' - sigma a psi' + V (1 - r / r0)) / V``,
``xi_y = ((y_w' + r theta' - V psi r / r0 - Y_r') cos delta
+ sigma (z_w' + sigma a theta' - Z_r') sin delta) / V``,
``phi = psi' cos delta / V - sigma sin(delta_a) / r0``

with ``delta_a`` the contact angle to the axle. The last term of ``phi`` is the
*geometric spin* of a rolling wheel whose contact normal is tilted: Eqs. (19)-(21) of
the paper lack it. Kalker's linear law (Eqs. 17-18) with the table's coefficients, and
optionally Shen, Hedrick & Elkins' saturation (``contact.saturation``): the kernels of
:mod:`ttbpdem.contact.creep`.

References
----------
Yu Z., Mao J. (2017), Eng. Struct. 144, 120-138, Sec. 2.1 and Eqs. (2), (17)-(22).
Kalker J.J. (1967), On the rolling contact of two elastic bodies in the presence of
dry friction, PhD thesis, Delft (linear theory, spin).
Shen Z.Y., Hedrick J.K., Elkins J.A. (1983), Proc. 8th IAVSD Symposium, 591-605.
"""

from __future__ import annotations

import numpy as np

from ttbpdem.contact.creep import linear_coefficients, linear_creep, saturation
from ttbpdem.contact.hertz import normal_force, normal_stiffness
from ttbpdem.jit import kernel

from .structures import Contact, inlined
from .table import WheelState, lookup

__all__ = ["FAST_NEWTON_TOLERANCE", "carrier", "contact_newton", "contact_point", "creep",
           "directions", "roll_arm", "state_forces", "wheel_forces", "wheel_state"]

#: The wheel state's indices, short.
S = WheelState

#: The wheelset Newton's tolerance with ``simulation.solver: fast``, of the contact
#: iteration's (the exact solver's 1e-3): the outer iteration checks the forces at the
#: true motion to the contact tolerance either way, and on the paper case it takes as
#: many iterations (2.94 a step) while the Newtons take a quarter less time.
FAST_NEWTON_TOLERANCE = 3e-2


@kernel
def contact_point(st: np.ndarray, sigma: float) -> tuple[float, float]:
    """Lateral and vertical position (m) of the contact on the wheel from the wheelset
    centre, track frame: the wheelset-frame point ``(0, sigma a, -r)`` rolled by the
    wheelset's roll (state ``TH0``); ``sigma`` +1 left, -1 right."""
    c, s = np.cos(st[S.TH0]), np.sin(st[S.TH0])
    return sigma * st[S.A] * c + st[S.R] * s, sigma * st[S.A] * s - st[S.R] * c


@kernel
def roll_arm(st: np.ndarray, sigma: float) -> float:
    """Rise of the wheel's contact over the rail per unit wheelset roll, m/rad: the
    contact point moves by ``(-p_z, p_y)`` per radian, and a lateral move changes the
    vertical gap by the rail slope ``-sigma tan(delta)``."""
    py, pz = contact_point(st, sigma)
    return py + sigma * np.tan(st[S.DT]) * pz


@inlined
def wheel_state(contact: Contact, region: int, side: int, wheelset: np.ndarray,
                rail: np.ndarray, speed: float, r0: float, out: np.ndarray) -> None:
    """Contact geometry, normal compression and creepages of one wheel region into
    ``out`` (:class:`~ttbpdem.models.spatial.table.WheelState`).

    ``region`` the table region (0 tread, 1 flange) and ``side`` the wheel (0 left, 1
    right). ``wheelset`` (2, 5): the wheelset's ``x, y, z, roll, yaw`` (m, rad) and
    their rates; ``rail`` (11, :func:`ttbpdem.models.spatial.rails.rail_at_wheel`): the
    rail's ``y, z, roll`` at the contact, their rates, the slopes along the track of
    its height and roll, ``dz/dx`` and ``droll/dx`` (elastic, from the track DOFs), its
    lateral irregularity (positive left), its vertical one (positive down) and that
    one's slope. ``speed`` is the train's (m/s), ``r0`` the wheelset's nominal rolling
    radius (m). The wheelset's roll ``theta`` moves the wheel's profile with its tape
    circle by ``r0 theta`` laterally, where the wheel reads the table, and turns it
    about that circle, which lifts the contact by ``sigma (a - r tan(delta) + ...)`` to
    first order (the contact point ``(p_y, p_z)`` of :func:`contact_point` for the
    moment arms). ``out[VALID]`` is 0 when that shift leaves the table.
    """
    tab, dy, head, w = contact.table, contact.dy, contact.head_height, wheelset
    sigma = 1.0 if side == 0 else -1.0
    y_rail = rail[0] - head * rail[2] + rail[8]
    y_rel = w[0, 1] - y_rail
    out[S.YR] = y_rail
    out[S.TH0] = w[0, 3]
    # the roll moves the profile as a whole with its tape circle, laterally by r0 theta
    u = y_rel + r0 * np.sin(w[0, 3])
    rise = lookup(contact, region, side, u, out)
    if not np.isfinite(rise):
        out[S.VALID] = 0.0
        return
    out[S.VALID] = 1.0
    i = int(np.floor((u - contact.y0) / dy))
    out[S.DT] = out[S.DA] + sigma * w[0, 3]
    out[S.GX] = -(tab[region, S.R, i + 1, side] - tab[region, S.R, i, side]) / (dy * r0)
    out[S.GPHI] = (-sigma * np.cos(out[S.DA])
                   * (tab[region, S.DA, i + 1, side] - tab[region, S.DA, i, side]) / (dy * r0))
    p0 = tab[region, S.SA, i, side] * tab[region, S.SB, i, side]
    p1 = tab[region, S.SA, i + 1, side] * tab[region, S.SB, i + 1, side]
    out[S.DK11] = (p1 * tab[region, S.C11, i + 1, side] - p0 * tab[region, S.C11, i, side]) / dy
    out[S.DK22] = (p1 * tab[region, S.C22, i + 1, side] - p0 * tab[region, S.C22, i, side]) / dy
    out[S.DK23] = (p1 * np.sqrt(p1) * tab[region, S.C23, i + 1, side]
                   - p0 * np.sqrt(p0) * tab[region, S.C23, i, side]) / dy
    out[S.GPEN] = rise * np.cos(out[S.DT]) - sigma * np.sin(out[S.DT])
    delta = out[S.DT]
    r = out[S.R]
    py, pz = contact_point(out, sigma)
    e = sigma * out[S.E]                     # track-frame offset from the rail centre
    z_rail = rail[1] + e * rail[2] - rail[9]
    # ... and turns it about the tape circle: the contact point rises by sigma (a - b0)
    # theta and moves out by (r - r0) theta, on the rail's slope sigma tan(delta)
    turn = sigma * (out[S.A] - np.tan(out[S.DA]) * (r - r0)) * np.sin(w[0, 3])
    out[S.PEN] = (out[S.H0] - w[0, 2] + z_rail - turn) * np.cos(delta)
    cd, sd = np.cos(delta), np.sin(delta)
    # wheel material point at the contact relative to the rail's; vertically the contact
    # runs along the rail's slope, where the rolling wheel's point sinks at V times it
    vx = w[1, 0] - py * w[1, 4] + speed * (1.0 - r / r0)
    vy = w[1, 1] - pz * w[1, 3] - speed * w[0, 4] * r / r0 - (rail[3] - head * rail[5])
    vz = (w[1, 2] + py * w[1, 3] - (rail[4] + e * rail[5])
          - speed * (rail[6] + e * rail[7] - rail[10]))
    out[S.XI_X] = vx / speed
    out[S.XI_Y] = (vy * cd + sigma * vz * sd) / speed
    out[S.PHI] = w[1, 4] * cd / speed - sigma * np.sin(out[S.DA]) / r0


@inlined
def creep(st: np.ndarray, normal: float, contact: Contact, out: np.ndarray) -> None:
    """Creep forces ``(F_xi, F_eta, M_zeta)`` (N, N, N m) of a wheel at normal force
    ``normal`` (N) into ``out``, contact frame, from the state's creepages: Kalker's law
    (Eqs. 17-18) with the state's ellipse at that force (semi-axes growing as
    ``N^(1/3)``), saturated by Shen-Hedrick-Elkins with ``contact.friction > 0``."""
    out[0] = 0.0
    out[1] = 0.0
    out[2] = 0.0
    if not normal > 0.0:
        return
    c = normal ** (1.0 / 3.0)
    f11, f22, f23, f33 = linear_coefficients(st[S.SA] * st[S.SB] * c * c, st[S.C11],
                                             st[S.C22], st[S.C23], st[S.C33],
                                             contact.shear_modulus)
    fx, fy, mz = linear_creep(st[S.XI_X], st[S.XI_Y], st[S.PHI], f11, f22, f23, f33)
    eps = saturation(fx, fy, normal, contact.friction)
    out[0] = fx * eps
    out[1] = fy * eps
    out[2] = mz * eps


@inlined
def state_forces(st: np.ndarray, contact: Contact, f: np.ndarray) -> None:
    """Contact forces ``(N, F_xi, F_eta, M_zeta)`` (N, N m) of a wheel at its state."""
    f[0] = normal_force(st[S.PEN], st[S.G])
    creep(st, f[0], contact, f[1:])


@kernel
def directions(st: np.ndarray, side: int, head: float, dw: np.ndarray,
               dr: np.ndarray) -> None:
    """Unit force directions of a wheel's normal force and its two creep forces.

    ``dw`` (3, 5): generalized force on the wheelset (``x, y, z``, roll, yaw) of a unit
    normal force ``n``, longitudinal creep force ``x`` and lateral creep force along
    ``t = (0, cos delta, sigma sin delta)``; ``dr`` (3, 3): the rail's point loads
    (lateral, vertical, roll about its torsion axis, ``head`` m below the head) of the
    same unit forces acting on the wheel (the rail gets their reactions). The same
    vectors map the wheelset's and the rail's motion to the normal approach and the
    relative motion along ``x`` and ``t`` (work-conjugate), which is what the contact
    Newton needs.
    """
    sigma = 1.0 if side == 0 else -1.0
    delta = st[S.DT]
    cd, sd = np.cos(delta), sigma * np.sin(delta)
    py, pz = contact_point(st, sigma)
    e = sigma * st[S.E]
    # normal n = (0, -sigma sin, cos) at the contact point (0, py, pz)
    dw[0, 0] = 0.0
    dw[0, 1] = -sd
    dw[0, 2] = cd
    dw[0, 3] = py * cd + pz * sd
    dw[0, 4] = 0.0
    # longitudinal creep
    dw[1, 0] = 1.0
    dw[1, 1] = 0.0
    dw[1, 2] = 0.0
    dw[1, 3] = 0.0
    dw[1, 4] = -py
    # lateral creep along t = (0, cos, sigma sin)
    dw[2, 0] = 0.0
    dw[2, 1] = cd
    dw[2, 2] = sd
    dw[2, 3] = py * sd - pz * cd
    dw[2, 4] = 0.0
    for j in range(3):
        fy, fz = dw[j, 1], dw[j, 2]
        dr[j, 0] = -fy
        dr[j, 1] = -fz
        dr[j, 2] = -e * fz + head * fy


@kernel
def wheel_forces(st: np.ndarray, side: int, f: np.ndarray, head: float, gw: np.ndarray,
                 pr: np.ndarray, dw: np.ndarray, dr: np.ndarray) -> None:
    """Generalized forces of a wheel's contact forces ``f = (N, F_xi, F_eta, M_zeta)``.

    ``gw`` (5): on the wheelset (``x, y, z``: N; roll and yaw moments about its centre:
    N m); ``pr`` (3): of the wheel on the rail (lateral, vertical, roll about its
    torsion axis). ``dw``, ``dr`` are work arrays of :func:`directions`' shapes.
    """
    directions(st, side, head, dw, dr)
    cd = np.cos(st[S.DT])
    for c in range(5):
        gw[c] = f[0] * dw[0, c] + f[1] * dw[1, c] + f[2] * dw[2, c]
    gw[4] += f[3] * cd                          # spin moment about n, its yaw component
    for c in range(3):
        pr[c] = f[0] * dr[0, c] + f[1] * dr[1, c] + f[2] * dr[2, c]


@kernel
def carrier(forces: np.ndarray, side: int) -> int:
    """The contact point of wheel ``side`` that carries most of its normal force, among a
    wheelset's points ``forces`` (n_points, 4)."""
    best = side
    for p in range(side, forces.shape[0], 2):
        if forces[p, 0] > forces[best, 0]:
            best = p
    return best


@kernel
def _solve_small(a: np.ndarray, b: np.ndarray) -> None:
    """Solve ``a x = b`` in place (``b`` receives ``x``) by Gaussian elimination with
    partial pivoting; ``a`` is overwritten."""
    n = b.size
    for col in range(n):
        p = col
        for i in range(col + 1, n):
            if abs(a[i, col]) > abs(a[p, col]):
                p = i
        if p != col:
            for j in range(n):
                a[col, j], a[p, j] = a[p, j], a[col, j]
            b[col], b[p] = b[p], b[col]
        for i in range(col + 1, n):
            w = a[i, col] / a[col, col]
            for j in range(col, n):
                a[i, j] -= w * a[col, j]
            b[i] -= w * b[col]
    for i in range(n - 1, -1, -1):
        s = b[i]
        for j in range(i + 1, n):
            s -= a[i, j] * b[j]
        b[i] = s / a[i, i]


@kernel
def _increments(f: np.ndarray, f_app: np.ndarray, comp: np.ndarray, dfv: np.ndarray,
                cdf: np.ndarray) -> None:
    """The force increments ``df = f - f_app`` of ``N, F_xi, F_eta`` into ``dfv`` and
    the contact motion ``comp df`` they cause into ``cdf``."""
    m = comp.shape[0]
    for i in range(m):
        dfv[i] = f[i // 3, i % 3] - f_app[i // 3, i % 3]
    for i in range(m):
        s = 0.0
        for j in range(m):
            s += comp[i, j] * dfv[j]
        cdf[i] = s


@kernel
def contact_newton(contact: Contact, st: np.ndarray, f_app: np.ndarray, comp: np.ndarray,
                   beta: float, f: np.ndarray, work: np.ndarray, jac: np.ndarray) -> None:
    """Contact forces of a wheelset's contact points, consistent with their local motion.

    The unknowns are ``N``, ``F_xi`` and ``F_eta`` of every point (``m = 3 n_points``;
    left and right tread, then flange). A change ``df = f - f_app`` of the forces moves
    the wheelset and the rails by the point compliances ``comp`` (m x m, m/N, along the
    directions of :func:`directions`: the wheelset's from the vehicle's effective
    inverse, each rail point's only for the points on its rail; the cross-compliances to
    other wheelsets, 1e-4 of these through the vehicle, are left to the outer
    iteration): the normal approach decreases by ``(comp df)_N`` and the relative
    displacement along ``x`` and ``t`` grows by ``(comp df)_xi``, ``(comp df)_eta``,
    i.e. the creepages by ``beta = 2 / (dt V)`` (1/m) times those (Newmark velocities);
    the longitudinal creepage also changes with the rolling radius as the relative
    shift ``cos(delta) (comp df)_eta - sigma sin(delta) (comp df)_N`` moves the contact
    on the profiles (steeply near the flange). Solves ``N = H(d - (comp df)_N)``
    (Eq. 2) and Kalker's law with those creepages by Newton (the saturation factor
    frozen in the Jacobian), to ``1e-3 contact.tolerance`` (with the fast solver
    :data:`FAST_NEWTON_TOLERANCE` times it) or ``contact.max_iterations``. ``st``
    (n_points, N_STATE) and ``f_app``, ``f`` (n_points, 4): ``f`` holds the start and
    receives the result, with the spin moments ``M_zeta`` at the final creepages.
    ``work`` (4, m) and ``jac`` (m, m) are work arrays.
    """
    n_w = st.shape[0]
    m = 3 * n_w
    tol = (FAST_NEWTON_TOLERANCE if contact.fast else 1e-3) * contact.tolerance
    dfv, cdf, res, eps_w = work[0], work[1], work[2], work[3]
    shear = contact.shear_modulus
    for _ in range(contact.max_iterations):
        _increments(f, f_app, comp, dfv, cdf)
        for wheel in range(n_w):
            s0 = st[wheel]
            i0 = 3 * wheel
            sigma = 1.0 if wheel % 2 == 0 else -1.0
            cd, sd = np.cos(s0[S.DT]), sigma * np.sin(s0[S.DT])
            shift = cd * cdf[i0 + 2] - sd * cdf[i0]
            xi_x = s0[S.XI_X] + beta * cdf[i0 + 1] + s0[S.GX] * shift
            xi_y = s0[S.XI_Y] + beta * cdf[i0 + 2]
            phi = s0[S.PHI] + s0[S.GPHI] * shift
            d = s0[S.PEN] - cdf[i0] + s0[S.GPEN] * shift
            n_new = normal_force(d, s0[S.G])
            slope = normal_stiffness(d, s0[S.G])
            k11 = k22 = k23 = g11 = g22 = g23 = 0.0
            eps = 1.0
            if n_new > 0.0:
                c = n_new ** (1.0 / 3.0)
                ab = s0[S.SA] * s0[S.SB] * c * c
                k11 = shear * c * c * (s0[S.SA] * s0[S.SB] * s0[S.C11] + s0[S.DK11] * shift)
                k22 = shear * c * c * (s0[S.SA] * s0[S.SB] * s0[S.C22] + s0[S.DK22] * shift)
                k23 = shear * n_new * (ab * np.sqrt(ab) / n_new * s0[S.C23]
                                       + s0[S.DK23] * shift)
                g11 = shear * c * c * s0[S.DK11]
                g22 = shear * c * c * s0[S.DK22]
                g23 = shear * n_new * s0[S.DK23]
                fx, fy, _ = linear_creep(xi_x, xi_y, phi, k11, k22, k23, 0.0)
                eps = saturation(fx, fy, n_new, contact.friction)
            eps_w[wheel] = eps
            res[i0] = f[wheel, 0] - n_new
            res[i0 + 1] = f[wheel, 1] + eps * k11 * xi_x
            res[i0 + 2] = f[wheel, 2] + eps * k22 * xi_y + eps * k23 * phi
            # d(creep)/dN through the ellipse (k11, k22 ~ N^(2/3), k23 ~ N)
            dn1 = dn2 = 0.0
            if n_new > 0.0:
                dn1 = -eps * (2.0 / 3.0) * k11 / n_new * xi_x
                dn2 = -eps * ((2.0 / 3.0) * k22 / n_new * xi_y + k23 / n_new * phi)
            for r in range(3):
                row = slope if r == 0 else (eps * k11 * beta if r == 1 else eps * k22 * beta)
                cross = 0.0 if r == 0 else (dn1 if r == 1 else dn2)
                for j in range(m):
                    jac[i0 + r, j] = row * comp[i0 + r, j] + cross * slope * comp[i0, j]
                jac[i0 + r, i0 + r] += 1.0
            # the relative shift moves the contact on the profiles: creepages and creep
            # coefficients follow the table
            d1 = eps * (k11 * s0[S.GX] + g11 * xi_x)
            d2 = eps * (g22 * xi_y + g23 * phi + k23 * s0[S.GPHI])
            d0 = -slope * s0[S.GPEN]
            for j in range(m):
                dshift = cd * comp[i0 + 2, j] - sd * comp[i0, j]
                jac[i0, j] += d0 * dshift
                jac[i0 + 1, j] += (d1 + dn1 * d0) * dshift
                jac[i0 + 2, j] += (d2 + dn2 * d0) * dshift
        worst = 0.0
        for i in range(m):
            worst = max(worst, abs(res[i]))
        _solve_small(jac, res)
        for i in range(m):
            f[i // 3, i % 3] -= res[i]
        if worst <= tol:
            break
    # spin moments at the final creepages
    _increments(f, f_app, comp, dfv, cdf)
    for wheel in range(n_w):
        s0 = st[wheel]
        f[wheel, 3] = 0.0
        if f[wheel, 0] > 0.0:
            c = f[wheel, 0] ** (1.0 / 3.0)
            _, _, k23, k33 = linear_coefficients(s0[S.SA] * s0[S.SB] * c * c, s0[S.C11],
                                                 s0[S.C22], s0[S.C23], s0[S.C33], shear)
            _, _, mz = linear_creep(0.0, s0[S.XI_Y] + beta * cdf[3 * wheel + 2], s0[S.PHI],
                                    0.0, 0.0, k23, k33)
            f[wheel, 3] = eps_w[wheel] * mz

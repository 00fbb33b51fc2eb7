"""Where the wheels are on the rail beam, and how a wheel that follows the rail moves.

The rail is a chain of cubic Hermite beam elements (:func:`ttbpdem.track.hermite_shape`):
a wheelset at ``x`` reads and loads the four DOFs ``(w1, theta1, w2, theta2)`` of the
element under it with the Hermite weights at its local coordinate.

References
----------
Bayo E., Ledesma R. (1996), Augmented Lagrangian and mass-orthogonal projection methods
for constrained multibody dynamics, Nonlinear Dyn. 9, 113-130 (velocity and
acceleration projections of an index-3 constraint).
"""

from __future__ import annotations

import numpy as np

from ttbpdem.contact.kernels import (
    hermite_into,
    hermite_slope_into,
    interp_slope_uniform,
    locate,
)
from ttbpdem.linalg import kernel

from .structures import State, Track, Vehicles, Wheels


@kernel
def locate_wheels(x_front: float, track: Track, offsets: np.ndarray, elem: np.ndarray,
                  shape: np.ndarray) -> None:
    """Rail element ``elem[k]`` under each wheelset and its Hermite weights ``shape[k]``,
    the leading wheelset at ``x_front`` (m), wheelset ``k`` ``offsets[k]`` (m) behind."""
    n_el = track.element_dofs.shape[0]
    for k in range(offsets.size):
        e, xi = locate(x_front - offsets[k], track.x0, track.element_length, n_el)
        elem[k] = e
        hermite_into(xi, track.element_length, shape[k])


@kernel
def hermite_curvature_into(xi: float, le: float, out: np.ndarray) -> None:
    """Second derivatives ``d2/dx2`` of the cubic Hermite weights of
    :func:`~ttbpdem.contact.kernels.hermite_into` at ``xi`` (1/m2 for the deflections,
    1/m for the rotations)."""
    out[0] = (-6.0 + 12.0 * xi) / le**2
    out[1] = (-4.0 + 6.0 * xi) / le
    out[2] = (6.0 - 12.0 * xi) / le**2
    out[3] = (-2.0 + 6.0 * xi) / le


@kernel
def follow_rail(x_front: float, dt: float, track: Track, vehicles: Vehicles, state: State,
                wheels: Wheels, lane: int) -> None:
    """Set each rigid wheelset's velocity and acceleration to those of its contact point,
    in lane ``lane``.

    A wheel that follows the rail at ``x = x_front - offset`` moving at ``v`` has
    ``z' = w_t + v (w_x + r_x)`` and ``z'' = w_tt + 2 v w_xt + v^2 (w_xx + r_xx)`` (``w``
    the rail deflection, ``r`` the irregularity; ``v^2 r_xx`` of the piecewise-linear
    profile is its slope change over the step, ``v (r_x(x) - r_x(x - v dt)) / dt``).
    Newmark's own update of a position-constrained DOF keeps an undamped alternating
    error in them, which the moving contact point pumped up by 6 % a step (an index-3
    constraint under the trapezoidal rule: a single tractor diverged within 0.45 s);
    projecting them on the constraint, as index-3 multibody integrators do (Bayo &
    Ledesma 1996), removes it. ``wheels.elem`` and ``wheels.shape`` must hold the
    contact points at ``x_front`` (:func:`locate_wheels`).
    """
    offsets, speed, ws_dofs = vehicles.offsets, vehicles.speed, vehicles.wheelset_dofs
    rail_x0, rail_le, element_dofs = track.x0, track.element_length, track.element_dofs
    x0, dx, left, right = track.profile
    left, right = left[lane], right[lane]
    elem, shape = wheels.elem, wheels.shape
    u, ud, ua, zd, za = state.u, state.ud, state.ua, state.zd, state.za
    slope, curv = wheels.scratch[2, :4], wheels.scratch[3, :4]
    for k in range(offsets.size):
        x = x_front - offsets[k]
        xi = min(max((x - rail_x0) / rail_le - elem[k], 0.0), 1.0)
        hermite_slope_into(xi, rail_le, slope)
        hermite_curvature_into(xi, rail_le, curv)
        w_t = w_tt = w_x = w_xt = w_xx = 0.0
        for a in range(4):
            dof = element_dofs[elem[k], a]
            w_t += shape[k, a] * ud[dof, lane]
            w_tt += shape[k, a] * ua[dof, lane]
            w_x += slope[a] * u[dof, lane]
            w_xt += slope[a] * ud[dof, lane]
            w_xx += curv[a] * u[dof, lane]
        r_x = 0.5 * (interp_slope_uniform(x, x0, dx, left)
                     + interp_slope_uniform(x, x0, dx, right))
        before = x - speed * dt
        r_x_before = 0.5 * (interp_slope_uniform(before, x0, dx, left)
                            + interp_slope_uniform(before, x0, dx, right))
        iv, j = k // 4, ws_dofs[k // 4, k % 4]
        zd[lane, iv, j] = w_t + speed * (w_x + r_x)
        za[lane, iv, j] = (w_tt + 2.0 * speed * w_xt + speed**2 * w_xx
                     + speed * (r_x - r_x_before) / dt)

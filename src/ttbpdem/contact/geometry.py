"""Rigid wheelset contact geometry: trace-line search and a brute-force minimum gap.

Both methods solve the same problem (Yu & Mao 2017, section 2.1.2, Eq. (3) and
Fig. 5): a rigid wheelset with lateral shift ``y`` and yaw ``psi`` rests on two rigid
rails; its roll ``theta`` and vertical position ``z_w`` follow from the condition that
both wheels touch their rails, and on each side the contact point is where the
vertical gap between wheel and rail is smallest, which for smooth profiles is where
their slopes are equal.

*Trace line* (:func:`trace_line_contact`). A rail is prismatic along the track, so its
surface normal has no longitudinal component; at contact the wheel normal must share
this property. On every wheel circle, the point whose normal is perpendicular to the
track axis is found in closed form (the geometry behind Eq. (3)); these points form
the trace line, whose projection on the track cross-section is compared with the rail
profile. The minimum of the vertical gap is located on a 0.1 mm grid of wheel circles
and refined by bisection of the equal-slope condition ``dz_trace/dq = dh_rail/dq``.

*Minimum gap* (:func:`min_gap_contact`). The wheel surface is sampled on a fine grid
of circles (and of angles around each circle when the wheelset is yawed), the rail
head is tabulated on a finer grid, and the smallest vertical distance is taken over
all samples; no slopes are used. It is an independent check of the trace line.

Conventions: track frame ``x`` forward, ``y`` to the left, ``z`` up; ``y > 0`` moves the
wheelset towards the left rail; roll ``theta > 0`` lifts the left wheel; yaw
``psi > 0`` turns the wheelset counter-clockwise seen from above. Each side is solved
in its mirrored side frame (see :mod:`ttbpdem.contact.profiles`), in which the shift,
roll and yaw are multiplied by ``sigma = +1`` (left) or ``-1`` (right). Results are
arrays of shape ``(n_shift, 2)``, the last axis being (left, right).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from .profiles import PlacedPair

#: Side signs in the order of the ``side`` axis (left, right).
SIDES = np.array([1.0, -1.0])
#: Wheel-circle spacing of the trace-line grid (m).
TRACE_GRID = 1.0e-4
#: Bracket for the wheelset roll (rad).
ROLL_BRACKET = 0.05
#: Roll step of the search for the two-rail contact root nearest to zero (rad).
ROLL_STEP = 1.0e-4
#: Wheel regions of the two-point contact (:func:`flange_zone`), in axis order.
REGIONS = ("tread", "flange")


@dataclass(frozen=True)
class ContactGeometry:
    """Contact points of a rigid wheelset, per shift and side.

    All lengths in m, angles in rad; arrays ``(n_shift, 2)`` unless noted.

    Attributes
    ----------
    lateral_shift, yaw : ndarray
        Wheelset lateral shift ``(n_shift,)`` and yaw (scalar) given.
    roll, vertical : ndarray
        Wheelset roll and height of its centre above the rail-top level ``(n_shift,)``.
    wheel_lateral : ndarray
        Wheelset-frame lateral position of the contact circle, from the axle centre,
        outwards.
    rail_q, rail_z : ndarray
        Side-frame position of the contact point on the rail.
    slope : ndarray
        Common slope ``dz/dq`` of wheel and rail at the contact, side frame.
    """

    lateral_shift: np.ndarray
    yaw: float
    roll: np.ndarray
    vertical: np.ndarray
    wheel_lateral: np.ndarray
    rail_q: np.ndarray
    rail_z: np.ndarray
    slope: np.ndarray


def _validate(pair: PlacedPair, lateral_shift: ArrayLike, yaw: float) -> np.ndarray:
    y = np.atleast_1d(np.asarray(lateral_shift, dtype=float))
    if y.ndim != 1 or not np.all(np.isfinite(y)):
        raise ValueError("lateral_shift must be a finite 1-D array (m)")
    if np.any(np.abs(y) > 0.03):
        raise ValueError("lateral_shift must be within [-0.03, 0.03] m")
    if not (np.isfinite(yaw) and abs(yaw) <= 0.05):
        raise ValueError(f"yaw must be within [-0.05, 0.05] rad, got {yaw}")
    return y


def trace_point_angle(slope: ArrayLike, roll: ArrayLike, yaw: ArrayLike) -> np.ndarray:
    """Angle around a wheel circle of its trace-line point (rad).

    Solves ``n . e_x = 0`` for the outward normal ``n`` of a surface of revolution with
    radius slope ``dr/dq`` = ``slope``, after the rotation ``Rz(yaw) Rx(roll)`` (the
    axle direction of Eq. (3), ``l = (-cos(theta) sin(psi), cos(theta) cos(psi),
    sin(theta))``). The angle is measured from the lowest point of the circle,
    positive forwards; it is zero for a wheelset without yaw.

    Parameters
    ----------
    slope : array_like
        ``dr/dq`` of the wheel radius along the axle (-).
    roll, yaw : array_like
        Side-frame roll and yaw (rad).
    """
    slope, roll, yaw = np.broadcast_arrays(*(np.asarray(v, float) for v in (slope, roll, yaw)))
    a = np.cos(yaw)
    b = -np.sin(yaw) * np.sin(roll)
    c = -np.sin(yaw) * np.cos(roll) * slope
    return np.arcsin(np.clip(c / np.hypot(a, b), -1.0, 1.0)) - np.arctan2(b, a)


def _wheel_points(
    q_wheel: np.ndarray, r: np.ndarray, phi: np.ndarray, roll: np.ndarray, yaw: float
) -> tuple[np.ndarray, np.ndarray]:
    """Side-frame (q, z) of wheel points relative to the wheelset centre.

    ``q_wheel``, ``r``, ``phi`` broadcast against ``roll`` (rad, side frame).
    """
    px = r * np.sin(phi)
    pz = -r * np.cos(phi)
    cr, sr = np.cos(roll), np.sin(roll)
    ylat = cr * q_wheel - sr * pz
    z = sr * q_wheel + cr * pz
    return np.sin(yaw) * px + np.cos(yaw) * ylat, z


class _TraceSide:
    """Trace-line gap of one side for arrays of side-frame shift and roll."""

    def __init__(self, pair: PlacedPair, yaw_side: float, wheel_min: float | None = None):
        self.pair = pair
        self.yaw = yaw_side
        lo, hi = pair.wheel_domain
        lo = lo if wheel_min is None else max(lo, wheel_min)
        n = int(np.ceil((hi - lo) / TRACE_GRID)) + 1
        self.qw = np.linspace(lo, hi, n)
        self.r = pair.radius(self.qw)
        self.dr = pair.radius(self.qw, 1)
        self.rail_lo, self.rail_hi = pair.rail.domain

    def trace(self, qw, r, dr, shift, roll):
        phi = trace_point_angle(dr, roll, self.yaw) if self.yaw else 0.0
        q, z = _wheel_points(qw, r, phi, roll, self.yaw)
        return q + shift, z

    def gap(self, qw, shift, roll):
        """Vertical gap (m, without the wheelset height) at wheel circles ``qw``."""
        q, z = self.trace(qw, self.pair.radius(qw), self.pair.radius(qw, 1), shift, roll)
        inside = (q >= self.rail_lo) & (q <= self.rail_hi)
        h = self.pair.rail(np.clip(q, self.rail_lo, self.rail_hi))
        return np.where(inside, z - h, np.inf), q, z

    def slope_mismatch(self, qw, shift, roll, step=1.0e-6):
        """Equal-slope residual ``dz/dqw - h'(q) dq/dqw`` (the derivative of the gap)."""
        _, qp, zp = self.gap(qw + step, shift, roll)
        _, qm, zm = self.gap(qw - step, shift, roll)
        _, q, _ = self.gap(qw, shift, roll)
        h1 = self.pair.rail(np.clip(q, self.rail_lo, self.rail_hi), 1)
        return (zp - zm) / (2 * step) - h1 * (qp - qm) / (2 * step)

    def grid_gap(self, shift, roll):
        """Gap on the wheel-circle grid, shape ``(n_shift, n_grid)``."""
        q, z = self.trace(self.qw, self.r, self.dr, shift[:, None], roll[:, None])
        inside = (q >= self.rail_lo) & (q <= self.rail_hi)
        h = self.pair.rail(np.clip(q, self.rail_lo, self.rail_hi))
        return np.where(inside, z - h, np.inf)

    def refine(self, index, shift, roll, iterations=36):
        """Bisect the equal-slope condition around grid indices ``index``."""
        n = self.qw.size
        lo = self.qw[np.clip(index - 1, 0, n - 1)]
        hi = self.qw[np.clip(index + 1, 0, n - 1)]
        for _ in range(iterations):
            mid = 0.5 * (lo + hi)
            neg = self.slope_mismatch(mid, shift, roll) < 0
            lo = np.where(neg, mid, lo)
            hi = np.where(neg, hi, mid)
        qw = 0.5 * (lo + hi)
        g, q, z = self.gap(qw, shift, roll)
        g_grid, q_grid, z_grid = self.gap(self.qw[index], shift, roll)
        better = g <= g_grid
        return (
            np.where(better, qw, self.qw[index]),
            np.where(better, g, g_grid),
            np.where(better, q, q_grid),
            np.where(better, z, z_grid),
        )

    def min_gap(self, shift, roll):
        """Refined minimum gap and its wheel circle, per shift."""
        index = np.argmin(self.grid_gap(shift, roll), axis=1)
        return self.refine(index, shift, roll)


def _roll_bracket(gap_left, gap_right, n: int):
    """Bracket of the two-rail contact roll nearest to zero, per shift:
    ``(a, b, f(a), f(b))``.

    ``gap_side(roll, index)`` returns the minimum gap of that side at track roll
    ``roll`` for the shifts ``index``, ``f`` is left minus right. The wheelset rests on
    both rails where the gaps are equal, its centre at minus that gap. On the tread
    ``f`` grows with roll and the root is unique; but near the flange, rolling lifts the
    wheel by ``a theta`` and swings its bottom outwards by ``r theta``, which against a
    steep flank lowers its gap, so further roots appear at larger rolls: the wheelset
    perched on its flank, millimetres higher (on LMA/CHN60 from 8.8 mm shift). The
    wheelset coming from the centred position stays on the root nearest to zero roll
    until that one vanishes: the search steps from zero towards the root and stops at
    the first sign change, each step 0.9 times the secant's distance to the root, within
    [1, 10] :data:`ROLL_STEP` (a hump of ``f`` narrower than that may be stepped over).
    """
    index = np.arange(n)
    f0 = gap_left(np.zeros(n), index) - gap_right(np.zeros(n), index)
    direction = np.where(f0 < 0, 1.0, -1.0)
    a, fa = np.zeros(n), f0
    b, fb = np.zeros(n), f0.copy()
    active = np.flatnonzero(f0 != 0)
    step = np.full(n, ROLL_STEP)
    while active.size:
        c = b[active] + direction[active] * step[active]
        if np.any(np.abs(c) > ROLL_BRACKET):
            raise ValueError(f"no roll within +-{ROLL_BRACKET} rad brings both wheels into "
                             "contact")
        fc = gap_left(c, active) - gap_right(c, active)
        secant = (fc - fb[active]) / (step[active] * direction[active])   # df/droll
        ahead = -fc / np.where(secant != 0, secant, np.inf) * direction[active]
        step[active] = np.clip(0.9 * ahead, ROLL_STEP, 10 * ROLL_STEP)
        a[active], fa[active] = b[active], fb[active]
        b[active], fb[active] = c, fc
        active = active[np.sign(fc) == np.sign(f0[active])]
    return a, b, fa, fb


def _solve_roll(min_gap_left, min_gap_right, coarse_left, coarse_right, n: int,
                tol: float = 1.0e-15) -> np.ndarray:
    """Roll of the two-rail contact nearest to zero (:func:`_roll_bracket` on the
    grid-only gaps ``coarse_left``, ``coarse_right``), refined by Illinois regula falsi
    on ``min_gap_left(roll) - min_gap_right(roll)`` until below ``tol`` (m) or the
    bracket below 1e-14 rad everywhere."""
    a, b, _, _ = _roll_bracket(coarse_left, coarse_right, n)
    fa = min_gap_left(a) - min_gap_right(a)
    fb = min_gap_left(b) - min_gap_right(b)
    # the grid-only and the refined gaps differ by ~1e-9 m: a root at a bracket end
    fb = np.where(np.sign(fa) == np.sign(fb), 0.0, fb)
    side = np.zeros(n)
    c = 0.5 * (a + b)
    for _ in range(100):
        c = np.where(fb != fa, (a * fb - b * fa) / np.where(fb != fa, fb - fa, 1.0),
                     0.5 * (a + b))
        fc = min_gap_left(c) - min_gap_right(c)
        left = fc * fb > 0  # c replaces b
        a_new = np.where(left, a, c)
        b_new = np.where(left, c, b)
        fa_new = np.where(left, fa, fc)
        fb_new = np.where(left, fc, fb)
        # Illinois modification: halve the retained end's value after a repeat.
        fa_new = np.where(left & (side == 1), fa_new * 0.5, fa_new)
        fb_new = np.where(~left & (side == -1), fb_new * 0.5, fb_new)
        side = np.where(left, 1, -1)
        a, b, fa, fb = a_new, b_new, fa_new, fb_new
        if np.all((np.abs(fc) < tol) | (np.abs(b - a) < 1e-14)):
            break
    return c


def trace_line_contact(pair: PlacedPair, lateral_shift: ArrayLike, yaw: float = 0.0,
                       wheel_min: float | None = None):
    """Contact points by the trace line method with equal slopes (Eq. (3), Fig. 5).

    Parameters
    ----------
    pair : PlacedPair
        Wheel and rail placed on the track.
    lateral_shift : array_like
        Wheelset lateral shifts ``y`` (m), within [-0.03, 0.03], positive to the left.
    yaw : float
        Wheelset yaw ``psi`` (rad), within [-0.05, 0.05].
    wheel_min : float, optional
        Only the wheel outside this wheelset-frame lateral position (m, from the axle
        centre) may touch: the tread of :func:`flange_boundary`, for the reference of
        the two-point contact (:func:`flange_contact`). Default: the whole wheel.

    Returns
    -------
    ContactGeometry
    """
    y = _validate(pair, lateral_shift, yaw)
    sides = [_TraceSide(pair, s * yaw, wheel_min) for s in SIDES]

    def side_gap(k):
        return lambda roll: sides[k].min_gap(SIDES[k] * y, SIDES[k] * roll)[1]

    def coarse_gap(k):
        return lambda roll, i: np.min(sides[k].grid_gap(SIDES[k] * y[i], SIDES[k] * roll),
                                      axis=1)

    roll = _solve_roll(side_gap(0), side_gap(1), coarse_gap(0), coarse_gap(1), y.size)
    out = {k: np.empty((y.size, 2)) for k in ("qw", "g", "q", "z")}
    for k, s in enumerate(SIDES):
        qw, g, q, z = sides[k].min_gap(s * y, s * roll)
        out["qw"][:, k], out["g"][:, k], out["q"][:, k], out["z"][:, k] = qw, g, q, z
    vertical = -0.5 * (out["g"][:, 0] + out["g"][:, 1])
    slope = np.column_stack(
        [pair.rail(np.clip(out["q"][:, k], *pair.rail.domain), 1) for k in range(2)]
    )
    return ContactGeometry(
        lateral_shift=y,
        yaw=float(yaw),
        roll=roll,
        vertical=vertical,
        wheel_lateral=out["qw"],
        rail_q=out["q"],
        rail_z=out["z"] + vertical[:, None],
        slope=slope,
    )


def min_gap_contact(
    pair: PlacedPair,
    lateral_shift: ArrayLike,
    yaw: float = 0.0,
    *,
    resolution: float = 1.0e-5,
    n_angle: int = 41,
):
    """Contact points by a brute-force minimum vertical gap on a fine grid.

    Parameters
    ----------
    pair : PlacedPair
        Wheel and rail placed on the track.
    lateral_shift : array_like
        Wheelset lateral shifts (m), within [-0.03, 0.03].
    yaw : float
        Wheelset yaw (rad), within [-0.05, 0.05].
    resolution : float
        Spacing of the wheel circles (m), in [1e-6, 1e-3]; the rail is tabulated at
        half this spacing and interpolated linearly.
    n_angle : int
        Number of angles sampled around each circle when ``yaw != 0`` (>= 3), over the
        range the trace line can reach.

    Returns
    -------
    ContactGeometry
        The slope is the rail slope at the contact point.
    """
    y = _validate(pair, lateral_shift, yaw)
    if not 1e-6 <= resolution <= 1e-3:
        raise ValueError(f"resolution must be in [1e-6, 1e-3] m, got {resolution}")
    if n_angle < 3:
        raise ValueError(f"n_angle must be >= 3, got {n_angle}")
    lo, hi = pair.wheel_domain
    qw = np.linspace(lo, hi, int(np.ceil((hi - lo) / resolution)) + 1)
    r = pair.radius(qw)
    if yaw == 0.0:
        phi = np.zeros(1)
    else:
        reach = 1.5 * abs(np.tan(yaw)) * np.max(np.abs(pair.radius(qw, 1)))
        phi = np.linspace(-reach, reach, n_angle)
    rl, rh = pair.rail.domain
    q_rail = np.linspace(rl, rh, int(np.ceil((rh - rl) / (0.5 * resolution))) + 1)
    h_rail = pair.rail(q_rail)

    def side_search(k, roll, index=slice(None)):
        s = SIDES[k]
        ys = y[index]
        best_g = np.full(ys.size, np.inf)
        best_qw = np.full(ys.size, np.nan)
        best_q = np.full(ys.size, np.nan)
        for p in phi:  # a handful of angles; each step is vectorised over shifts and circles
            q, z = _wheel_points(qw[None, :], r[None, :], p, (s * roll)[:, None], s * yaw)
            q = q + s * ys[:, None]
            h = np.interp(q, q_rail, h_rail, left=np.nan, right=np.nan)
            g = np.where(np.isnan(h), np.inf, z - h)
            i = np.argmin(g, axis=1)
            gi = g[np.arange(ys.size), i]
            take = gi < best_g
            best_g = np.where(take, gi, best_g)
            best_qw = np.where(take, qw[i], best_qw)
            best_q = np.where(take, q[np.arange(ys.size), i], best_q)
        return best_g, best_qw, best_q

    a, b, fa, _ = _roll_bracket(lambda c, i: side_search(0, c, i)[0],
                                lambda c, i: side_search(1, c, i)[0], y.size)
    a, b = np.where(fa < 0, a, b), np.where(fa < 0, b, a)    # f(a) < 0 < f(b)
    for _ in range(40):  # plain bisection: 1e-4 rad / 2**40 ~ 1e-16 rad
        c = 0.5 * (a + b)
        f = side_search(0, c)[0] - side_search(1, c)[0]
        a = np.where(f < 0, c, a)
        b = np.where(f < 0, b, c)
    roll = 0.5 * (a + b)
    res = [side_search(k, roll) for k in range(2)]
    g = np.column_stack([res[k][0] for k in range(2)])
    vertical = -0.5 * (g[:, 0] + g[:, 1])
    rail_q = np.column_stack([res[k][2] for k in range(2)])
    rail_z = np.interp(rail_q, q_rail, h_rail)
    return ContactGeometry(
        lateral_shift=y,
        yaw=float(yaw),
        roll=roll,
        vertical=vertical,
        wheel_lateral=np.column_stack([res[k][1] for k in range(2)]),
        rail_q=rail_q,
        rail_z=rail_z,
        slope=pair.rail(rail_q, 1),
    )


def solve_contact(
    pair: PlacedPair, lateral_shift: ArrayLike, yaw: float = 0.0, method: str = "trace_line"
) -> ContactGeometry:
    """Contact geometry by ``method`` ``"trace_line"`` (default) or ``"min_gap"``."""
    if method == "trace_line":
        return trace_line_contact(pair, lateral_shift, yaw)
    if method == "min_gap":
        return min_gap_contact(pair, lateral_shift, yaw)
    raise ValueError(f"method must be 'trace_line' or 'min_gap', got {method!r}")


# --------------------------------------------------------------------------------------
# Independent wheels: each wheel on its own rail, per region (two-point contact)
# --------------------------------------------------------------------------------------

def wheel_contact(pair: PlacedPair, lateral_shift: ArrayLike,
                  region: tuple[float | None, float | None] = (None, None)
                  ) -> tuple[ContactGeometry, np.ndarray]:
    """Contact of each wheel alone on its rail, wheelset without roll and yaw.

    A wheel of an elastic wheelset touches its rail where its own gap closes, whatever
    the other wheel does; the wheelset's roll moves the wheel's profile as a whole, to
    first order by ``r theta`` laterally and ``sigma a theta`` vertically at the contact
    (see :mod:`ttbpdem.models.spatial`). So a wheel's contact is a function of its
    lateral position on its rail alone: the rigid two-rail solution
    (:func:`trace_line_contact`), whose roll becomes ill-defined once a contact angle
    exceeds ``atan(a / r)`` (about 58 degrees), is not needed. Minimum vertical gap on
    the trace-line grid, refined by the equal-slope bisection, over the wheel circles
    within ``region`` (wheelset-frame lateral positions ``(min, max)``, m).

    Parameters
    ----------
    pair : PlacedPair
    lateral_shift : array_like
        Wheelset lateral shifts (m), positive to the left: the left wheel moves outwards
        on its rail, the right one inwards.
    region : (float or None, float or None)
        Wheel circles considered, from the axle centre (m); None: the profile's end.

    Returns
    -------
    geometry : ContactGeometry
        Contact points per side (``roll`` zero; ``vertical`` unused, zero).
    height : ndarray, shape (n_shift, 2)
        Height of the wheelset centre above the rail-top level at which the wheel
        touches (m).
    """
    y = _validate(pair, lateral_shift, 0.0)
    out = {k: np.empty((y.size, 2)) for k in ("qw", "g", "q", "z")}
    zero = np.zeros(y.size)
    lo, hi = region
    for k, sgn in enumerate(SIDES):
        side = _TraceSide(pair, 0.0, lo)
        rows = side.grid_gap(sgn * y, zero)
        if hi is not None:
            rows = np.where(side.qw[None, :] <= hi, rows, np.inf)
        qw, g, q, z = side.refine(np.argmin(rows, axis=1), sgn * y, zero)
        out["qw"][:, k], out["g"][:, k], out["q"][:, k], out["z"][:, k] = qw, g, q, z
    height = -out["g"]
    geo = ContactGeometry(
        lateral_shift=y, yaw=0.0, roll=zero, vertical=zero, wheel_lateral=out["qw"],
        rail_q=out["q"], rail_z=out["z"] + height,
        slope=pair.rail(np.clip(out["q"], *pair.rail.domain), 1))
    return geo, height


#: Contact angle (degrees) from which a wheel touches its rail with its flange (the tread
#: runs below about 15 degrees, the flank at 60-80 on LMA/CHN60 and S1002/UIC60).
FLANGE_ANGLE_DEG = 45.0


def flange_contact_shifts(pair: PlacedPair, step: float = 2.5e-4
                          ) -> tuple[float | None, float | None]:
    """The wheelset's lateral shifts (m, their size) that bring the left and the right
    wheel onto its flange: the first of a grid of ``step`` from 0 outwards (the left
    wheel at positive shifts, the right one at negative) at which the contact angle of
    :func:`wheel_contact` reaches :data:`FLANGE_ANGLE_DEG`; None where none is up to
    0.03 m. One :func:`wheel_contact` over both directions."""
    half = np.linspace(0.0, 0.03, int(round(0.03 / step)) + 1)
    y = np.concatenate([half, -half])
    slope = wheel_contact(pair, y)[0].slope
    out = []
    for k, rows in enumerate((slice(0, half.size), slice(half.size, None))):
        angle = np.degrees(np.arctan(np.abs(slope[rows, k])))
        reached = np.flatnonzero(angle >= FLANGE_ANGLE_DEG)
        out.append(float(half[reached[0]]) if reached.size else None)
    return out[0], out[1]


def flange_zone(pair: PlacedPair, lateral_shift: ArrayLike, threshold: float = 3.0e-3,
                iterations: int = 24) -> tuple[float, float] | None:
    """The throat a wheel's contact jumps over towards its flange: ``(tread_min,
    flange_max)``, wheelset-frame lateral positions (m), or None without a jump.

    As a wheel moves outwards on its rail (:func:`wheel_contact`), its contact runs up
    the flange root; where the throat is tighter than the rail's gauge corner it jumps
    to the flank (LMA on CHN60: from 57.7 degrees, 38.4 mm from the tape circle, to 60.8
    degrees, 40.5 mm), with wheel and rail touching at two points. The tread is the
    wheel outside the jump, the flange inside; the throat between never touches. The
    largest jump by more than ``threshold`` (m) between neighbouring shifts is bisected
    to 1e-7 of the shift step.
    """
    y = _validate(pair, lateral_shift, 0.0)
    y = y[y > 0]                                   # the left wheel moving outwards
    if y.size < 2:
        return None
    w = wheel_contact(pair, y)[0].wheel_lateral[:, 0]
    steps = w[:-1] - w[1:]                         # towards the flange: decreasing
    i = int(np.argmax(steps))
    if steps[i] <= threshold:
        return None
    lo, hi, w_lo, w_hi = y[i], y[i + 1], w[i], w[i + 1]
    for _ in range(iterations):
        mid = 0.5 * (lo + hi)
        w_mid = wheel_contact(pair, np.array([mid]))[0].wheel_lateral[0, 0]
        if abs(w_mid - w_lo) < abs(w_mid - w_hi):
            lo, w_lo = mid, w_mid
        else:
            hi, w_hi = mid, w_mid
    return float(w_lo), float(w_hi)

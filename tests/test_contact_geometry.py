"""Contact search: exact conical-wheel solution, brute-force second method, symmetry."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import brentq

from ttbpdem.contact.geometry import (
    flange_contact_shifts,
    min_gap_contact,
    solve_contact,
    trace_line_contact,
)
from ttbpdem.contact.profiles import (
    pair_from_config,
    place_pair,
    profile_from_points,
    resolved_geometry,
)
from ttbpdem.contact.table import contact_jumps

CONE = 1.0 / 40.0  # tan(gamma)
CROWN = 0.300  # crown radius (m)
HALF_CROWN = 0.025  # crown arc |y| <= 25 mm, then 45-degree side lines
GAUGE, B2B, R0 = 1.435, 1.353, 0.46


def _cone_pair(cant: float):
    yw = np.linspace(-0.05, 0.06, 1101)
    wheel = profile_from_points("cone", "wheel", yw, -CONE * yw, rms=0.0)
    yr = np.linspace(-0.045, 0.045, 1801)
    crown = np.sqrt(CROWN**2 - np.minimum(np.abs(yr), HALF_CROWN) ** 2) - CROWN
    h = crown - np.maximum(np.abs(yr) - HALF_CROWN, 0.0)
    rail = profile_from_points("crown", "rail", yr, h, rms=0.0)
    return place_pair(wheel, rail, rail_cant=cant, gauge=GAUGE, back_to_back=B2B,
                      nominal_radius=R0, gauge_depth=0.014)


def _rot(v, a):
    c, s = np.cos(a), np.sin(a)
    return np.array([c * v[0] - s * v[1], s * v[0] + c * v[1]])


def _crown_centre(cant: float) -> np.ndarray:
    """Side-frame centre of the canted crown, placed by hand (gauge 14 mm below the top)."""
    beta = np.arctan(cant)
    centre = _rot(np.array([0.0, -CROWN]), beta)
    z_top = centre[1] + CROWN  # the canted crown's highest point is above its centre
    h25 = np.sqrt(CROWN**2 - HALF_CROWN**2) - CROWN
    p1 = _rot(np.array([-HALF_CROWN, h25]), beta)  # start of the gauge-side line
    d = _rot(np.array([-1.0, -1.0]), beta)
    t = (z_top - 0.014 - p1[1]) / d[1]
    q_gauge = p1[0] + t * d[0]
    return centre + np.array([GAUGE / 2 - q_gauge, -z_top])


def _exact(y: float, cant: float):
    """Exact rigid-wheelset contact of a cone on two crowns (line tangent to circle)."""
    gamma, beta = np.arctan(CONE), np.arctan(cant)
    c = _crown_centre(cant)
    tape = B2B / 2 + 0.070

    def z_w(theta, s):
        phi = gamma + s * theta  # side-frame angle of the cone generator
        n = np.array([-np.sin(phi), np.cos(phi)])
        p0 = np.array([s * y, 0.0]) + _rot(np.array([tape, -R0]), s * theta)
        return (CROWN - (p0 - c) @ n) / np.cos(phi), n

    theta = brentq(lambda t: z_w(t, 1)[0] - z_w(t, -1)[0], -0.01, 0.01, xtol=1e-16, rtol=1e-15)
    out = []
    for s in (1, -1):
        zw, n = z_w(theta, s)
        xc = c + CROWN * n
        q_hat = _rot(xc - np.array([s * y, zw]), -s * theta)[0]
        radius = R0 - CONE * (q_hat - tape)
        rail_lateral = -CROWN * np.sin(gamma + s * theta - beta)
        out.append((radius, rail_lateral, q_hat - tape))
    return theta, np.array(out)


@pytest.mark.parametrize("cant", [0.0, 1.0 / 40.0])
def test_cone_on_crown_matches_exact_solution(cant):
    """Trace line vs exact: 1e-4 mm in delta r, 0.01 mm in contact positions."""
    pair = _cone_pair(cant)
    shifts = np.linspace(-0.008, 0.008, 17)
    geo = trace_line_contact(pair, shifts)
    radius = pair.radius(geo.wheel_lateral)
    rail = pair.rail_frame_lateral(geo.rail_q, geo.rail_z)
    for i, y in enumerate(shifts):
        theta, ex = _exact(y, cant)
        assert abs(geo.roll[i] - theta) < 1e-9
        d_r = radius[i, 0] - radius[i, 1]
        assert abs(d_r - (ex[0, 0] - ex[1, 0])) < 1e-7
        assert np.all(np.abs(rail[i] - ex[:, 1]) < 1e-5)
        assert np.all(np.abs(geo.wheel_lateral[i] - pair.tape_offset - ex[:, 2]) < 1e-5)


def test_cone_roll_correction_is_a_few_percent():
    """The exact delta r departs from 2 tan(gamma) y by a few per cent (roll effect)."""
    y = 0.004
    _, ex = _exact(y, 1.0 / 40.0)
    first_order = 2 * CONE * y
    rel = (ex[0, 0] - ex[1, 0]) / first_order - 1.0
    assert 0.005 < abs(rel) < 0.1
    geo = trace_line_contact(_cone_pair(1.0 / 40.0), [y])
    r = _cone_pair(1.0 / 40.0).radius(geo.wheel_lateral)[0]
    assert abs((r[0] - r[1]) - (ex[0, 0] - ex[1, 0])) < 1e-7


def _jump_free(pair, geo):
    """Shifts farther than one step from a contact jump (located by bisection)."""
    jumps = np.array([j["shift"] for j in contact_jumps(pair, geo)])
    step = geo.lateral_shift[1] - geo.lateral_shift[0]
    if jumps.size == 0:
        return np.ones(geo.lateral_shift.size, dtype=bool)
    return np.min(np.abs(geo.lateral_shift[:, None] - jumps[None, :]), axis=1) > step


@pytest.mark.parametrize("wheel,rail", [("lma", "chn60"), ("s1002", "uic60")])
def test_trace_line_agrees_with_brute_force(wheel, rail):
    """Two methods: 0.1 mm in contact positions, 1 % in delta r (plus grid resolution)."""
    pair = pair_from_config({"wheel_profile": wheel, "rail_profile": rail})
    shifts = np.linspace(-0.012, 0.012, 97)
    tl = solve_contact(pair, shifts, method="trace_line")
    resolution = 1e-5
    bf = min_gap_contact(pair, shifts, resolution=resolution)
    ok = _jump_free(pair, tl)
    assert ok.sum() >= 85
    assert np.max(np.abs(tl.rail_q - bf.rail_q)[ok]) < 1e-4
    assert np.max(np.abs(tl.wheel_lateral - bf.wheel_lateral)[ok]) < 1e-4
    r_tl, r_bf = pair.radius(tl.wheel_lateral), pair.radius(bf.wheel_lateral)
    d_tl, d_bf = r_tl[:, 0] - r_tl[:, 1], r_bf[:, 0] - r_bf[:, 1]
    # A grid point of the brute force is off by up to resolution/2 along the wheel.
    slope = np.abs(pair.radius(tl.wheel_lateral, 1)).sum(axis=1)
    tol = 0.01 * np.abs(d_tl) + 0.5 * resolution * slope
    assert np.all(np.abs(d_tl - d_bf)[ok] <= tol[ok])
    assert np.max(np.abs(tl.roll - bf.roll)[ok]) < 1e-5


@pytest.mark.parametrize("wheel,rail", [("lma", "chn60"), ("s1002", "uic60")])
def test_mirror_symmetry(wheel, rail):
    """Left at y equals right at -y; zero rolling radius difference at y = 0."""
    pair = pair_from_config({"wheel_profile": wheel, "rail_profile": rail})
    shifts = np.linspace(-0.01, 0.01, 41)
    geo = trace_line_contact(pair, shifts)
    assert np.allclose(geo.wheel_lateral[:, 0], geo.wheel_lateral[::-1, 1], atol=1e-9)
    assert np.allclose(geo.rail_q[:, 0], geo.rail_q[::-1, 1], atol=1e-9)
    assert np.allclose(geo.roll, -geo.roll[::-1], atol=1e-12)
    r = pair.radius(geo.wheel_lateral[20])
    assert abs(r[0] - r[1]) < 1e-12


def test_flange_approach_jumps_depend_on_the_representation():
    """LMA/CHN60 jumps between tread and flange root: real minima, partly of the rounding.

    With interpolating profiles the trace line jumps by more than 0.4 mm on the wheel at
    y = 6.66, 7.49 and 8.28 mm, and the brute-force search finds the same contacts
    (within 10 um; its grid is 5 um): they are minima of that representation, not a
    solver artefact. With both profiles smoothed to the LMA file's rounding noise (3e-8
    m), only the one at 6.67 mm is left (0.5 mm: the end of the wheel's R450 tread arc on
    the rail's R300/R80 fade); the 7.49 mm one comes from the LMA rounding and the 8.28
    mm one from a curvature undershoot (8 1/m between R80 and R13) in the CHN60 file.
    """
    interp = pair_from_config({})
    brackets = np.array([6.650, 6.660, 7.480, 7.490, 8.275, 8.285]) * 1e-3
    tl = trace_line_contact(interp, brackets)
    bf = min_gap_contact(interp, brackets, resolution=5e-6)
    assert np.max(np.abs(tl.wheel_lateral - bf.wheel_lateral)) < 1e-5
    assert np.all(np.abs(np.diff(tl.wheel_lateral[:, 0]))[::2] > 4e-4)
    smooth = pair_from_config({"profile_smoothing": 3e-8})
    shifts = np.round(np.arange(120, 176) * 5e-5, 12)  # 6.00 ... 8.75 mm
    for pair, expected in ((interp, [6.657, 7.487, 8.280]), (smooth, [6.671])):
        jumps = contact_jumps(pair, trace_line_contact(pair, shifts), threshold=2e-4)
        left = sorted(j["shift"] for j in jumps if j["side"] == 0)
        assert np.allclose(left, np.array(expected) * 1e-3, atol=3e-6), left


def test_yawed_wheelset_brute_force_agrees():
    """With yaw, the trace line matches a brute-force search over the wheel surface."""
    pair = pair_from_config({"wheel_profile": "s1002", "rail_profile": "uic60"})
    shifts = np.array([-0.002, 0.0, 0.002])
    tl = trace_line_contact(pair, shifts, yaw=0.01)
    bf = min_gap_contact(pair, shifts, yaw=0.01, resolution=2e-5, n_angle=61)
    assert np.max(np.abs(tl.rail_q - bf.rail_q)) < 1e-4
    assert np.max(np.abs(tl.vertical - bf.vertical)) < 1e-7
    # Yaw moves the contact off the circles' lowest points, so the table changes.
    flat = trace_line_contact(pair, shifts)
    assert np.max(np.abs(tl.vertical - flat.vertical)) > 0


def test_invalid_inputs_are_rejected():
    pair = pair_from_config({})
    with pytest.raises(ValueError, match="lateral_shift"):
        trace_line_contact(pair, [0.05])
    with pytest.raises(ValueError, match="yaw"):
        trace_line_contact(pair, [0.0], yaw=0.2)
    with pytest.raises(ValueError, match="method"):
        solve_contact(pair, [0.0], method="newton")


@pytest.mark.parametrize("wheel, rail", [("lma", "chn60"), ("s1002", "uic60")])
def test_flange_contact_moves_out_by_half_the_gauge_widening(wheel, rail):
    # the rails translate outwards by half the widening, so a wheel reaches the same
    # contact angle on its flange that much further out (to the grid step)
    def flange(gauge_widening):
        nominal = resolved_geometry({"wheel_profile": wheel, "rail_profile": rail})
        pair = pair_from_config({"wheel_profile": wheel, "rail_profile": rail,
                                 "gauge": nominal["gauge"] + gauge_widening})
        return flange_contact_shifts(pair, step=1e-4)

    base, wide = flange(0.0), flange(0.004)
    assert base[0] == base[1] and wide[0] == wide[1]        # the pairs are symmetric
    assert abs(wide[0] - base[0] - 0.002) <= 1e-4 + 1e-12
    # the tread runs below 15 degrees; the flange is reached within the default table
    assert 0.005 < base[0] < 0.012

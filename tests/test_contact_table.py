"""Contact table stage, equivalent conicity and the shipped profiles."""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr
from scipy.signal import savgol_filter

from ttbpdem.config import load_config
from ttbpdem.contact.conicity import harmonic_conicity
from ttbpdem.contact.creep import kalker_coefficients
from ttbpdem.contact.geometry import trace_line_contact, wheel_contact
from ttbpdem.contact.hertz import hertz_ellipse
from ttbpdem.contact.profiles import (
    CURVATURE_SMOOTHING,
    GAUGE_DEPTHS,
    PROFILE_SMOOTHING,
    load_rail,
    load_wheel,
    pair_from_config,
)
from ttbpdem.contact.table import contact_table, wheel_regions
from ttbpdem.figures.contact import plot_contact_table
from ttbpdem.storage import read_dataset, write_dataset

#: The embedded default config's contact section (LMA on CHN60), its unset keys left
#: out: the section of the session's ``default_contact_table``, which the tests below
#: vary one key at a time.
SECTION = {key: value for key, value in load_config()["contact"].items() if value is not None}


@pytest.fixture(scope="module")
def table(default_contact_table):
    return default_contact_table


def test_default_stage_is_complete_and_round_trips(table, tmp_path, png_pixels):
    # (what the stage costs is a benchmark's business, not a test's)
    ds = table
    assert ds.sizes == {"lateral_shift": 481, "yaw": 1, "side": 2, "amplitude": 10,
                        "jump": ds.sizes["jump"], "region": 2}
    for name, var in {**ds.data_vars, **ds.coords}.items():
        if var.dtype.kind in "fiu" and "flag_values" not in var.attrs:
            assert {"units", "long_name"} <= set(var.attrs), name
    assert "LMA" in ds.attrs["wheel_profile_identity"]
    assert "CHN60" in ds.attrs["rail_profile_identity"]
    path = write_dataset(ds, tmp_path / "contact_table.nc")
    back = read_dataset(path)
    for name in ("rolling_radius", "contact_angle", "semi_axis_a", "kalker_c11",
                 "equivalent_conicity"):
        np.testing.assert_array_equal(back[name].values, ds[name].values, err_msg=name)
    pngs = plot_contact_table(back, tmp_path / "figures")
    # the four figures, each a drawing of its own shape (figsize width / height)
    assert [p.name for p in pngs] == ["contact_profiles.png", "contact_rolling_radius.png",
                                      "contact_position_on_rail.png", "contact_conicity.png"]
    for path, aspect in zip(pngs, (7 / 7, 7 / 6, 7 / 4, 6 / 4), strict=True):
        height, width, _ = png_pixels(path).shape
        assert width / height == pytest.approx(aspect, rel=0.01), path.name


def test_table_symmetry_and_jumps(table):
    ds = table
    left = ds.rolling_radius.sel(side="left").values[:, 0]
    right = ds.rolling_radius.sel(side="right").values[::-1, 0]
    assert np.allclose(left, right, atol=1e-12)
    dr = ds.rolling_radius_difference.values[:, 0]
    assert abs(dr[240]) < 1e-12 and np.allclose(dr, -dr[::-1], atol=1e-12)
    # The flange contact appears as a jump located on both sides, at +-y*.
    shifts = ds.jump_shift.values
    assert shifts.size >= 2 and np.allclose(np.sort(shifts), -np.sort(shifts)[::-1], atol=1e-8)
    assert np.all(np.abs(ds.jump_wheel_after - ds.jump_wheel_before) > 5e-4)
    # Inside the flangeway the contact stays on the tread (angle below 10 deg).
    centre = np.abs(ds.lateral_shift) <= 0.004
    assert np.degrees(ds.contact_angle.where(centre, drop=True)).max() < 10


def test_contact_angle_equals_wheel_profile_angle(table):
    """Equal slopes: the contact angle is the wheel profile angle at the contact (1e-8 rad)."""
    ds = table
    pair = pair_from_config({**SECTION, "nominal_radius": 0.46})
    qw = ds.contact_position_on_wheel.values[:, 0, :] + pair.tape_offset
    alpha_wheel = np.arctan(-pair.radius(qw, 1))
    assert np.allclose(ds.contact_angle.values[:, 0, :], alpha_wheel, atol=1e-8)


def test_conicity_of_a_linear_and_a_cubic_law():
    """Harmonic linearisation: exact for dr = 2 g y; for dr = c y^3, g_e = 3 c A^2 / 8."""
    y = np.linspace(-0.012, 0.012, 2401)
    amp = np.array([0.001, 0.003, 0.01])
    assert np.allclose(harmonic_conicity(y, 2 * 0.05 * y, amp), 0.05, rtol=1e-9)
    c = 400.0
    assert np.allclose(harmonic_conicity(y, c * y**3, amp), 3 * c * amp**2 / 8, rtol=1e-4)
    with pytest.raises(ValueError, match="amplitudes"):
        harmonic_conicity(y, y, [0.02])


def test_cone_table_gives_the_cone_conicity():
    """A 1:40 cone on the LMA rail pair's geometry gives gamma_e near 1/40 (roll: 1-5 %)."""
    from ttbpdem.contact.profiles import place_pair, profile_from_points

    yw = np.linspace(-0.05, 0.06, 1101)
    wheel = profile_from_points("cone", "wheel", yw, -yw / 40, rms=0.0)
    pair = place_pair(wheel, load_rail("chn60"))
    y = np.linspace(-0.004, 0.004, 81)
    r = pair.radius(trace_line_contact(pair, y).wheel_lateral)
    ge = harmonic_conicity(y, r[:, 0] - r[:, 1], [0.003])[0]
    assert 0.95 / 40 < ge < 1.1 / 40


def test_shipped_profiles():
    """Profiles load with their sources; rails have a ~300 mm crown and the gauge fits."""
    for name in ("lma", "s1002"):
        w = load_wheel(name)
        assert w.domain[1] > 0.05 and -0.056 < w.domain[0] < -0.053  # flange tip
        assert abs(w(0.0)) < 2e-5  # radius increase is zero at the tape circle
        assert "source" in w.attrs and w.attrs["source"]
    for name in ("chn60", "uic60"):
        r = load_rail(name)
        y = np.linspace(-0.004, 0.004, 81)
        radius = -1.0 / np.polyfit(y, r(y), 2)[0] / 2
        assert 280 < radius * 1e3 < 320  # R300 crown
        # Uncanted and centred: the head is symmetric (0.02 mm).
        yy = np.linspace(0, 0.03, 31)
        assert np.max(np.abs(r(yy) - r(-yy))) < 2e-5
        pair = pair_from_config({"rail_profile": name})
        assert pair.gauge_depth == GAUGE_DEPTHS[name]
        q = np.linspace(*pair.rail.domain, 200001)
        z = pair.rail(q)
        gauge_point = q[np.argmax(z >= -GAUGE_DEPTHS[name])]
        assert abs(gauge_point - 0.7175) < 1e-6


def test_config_validation():
    with pytest.raises(ValueError, match="hertz_formula"):
        contact_table({**SECTION, "hertz_formula": "lm"})
    with pytest.raises(ValueError, match="lateral_shift"):
        contact_table({**SECTION, "lateral_shift": {"min": 0.01, "max": -0.01, "step": 1e-4}})
    with pytest.raises(ValueError, match="wheel_profile"):
        contact_table({**SECTION, "wheel_profile": "lm"})


PAIRS = [({"wheel_profile": "lma", "rail_profile": "chn60"}),
         ({"wheel_profile": "s1002", "rail_profile": "uic60"})]
PAIR_IDS = ["lma-chn60", "s1002-uic60"]
#: Tables computed once per module, by (wheel profile, overridden keys).
_TABLES: dict[tuple, xr.Dataset] = {}


def _pair_table(pair: dict, table=None, **overrides) -> xr.Dataset:
    """Contact table of ``SECTION`` with ``pair`` and ``overrides`` (cached)."""
    key = (pair["wheel_profile"], tuple(sorted(overrides.items())))
    if key == ("lma", ()) and table is not None:
        _TABLES.setdefault(key, table)
    if key not in _TABLES:
        _TABLES[key] = contact_table({**SECTION, **pair, **overrides})
    return _TABLES[key]


def _conicity(section: dict, shifts: np.ndarray) -> np.ndarray:
    """gamma_e of the section's contact-location geometry, as the contact table does it."""
    pair = pair_from_config({**section, "nominal_radius": section["nominal_rolling_radius"]})
    r = pair.radius(trace_line_contact(pair, shifts).wheel_lateral)
    return harmonic_conicity(shifts, r[:, 0] - r[:, 1], section["conicity_amplitudes"])


#: Location smoothings (m) that must break the 0.5 % conicity bound: the old 1e-6, and
#: for LMA/CHN60 the curvature representation's own 3e-8.
SMOOTHED_GEOMETRY = {"lma": (1e-6, 3e-8), "s1002": (1e-6,)}


@pytest.mark.slow  # 8 s a pair: each table built afresh
@pytest.mark.parametrize("pair", PAIRS, ids=PAIR_IDS)
def test_default_table_keeps_the_conicity_of_the_points(pair, table):
    """The default table's gamma_e is within 0.5 % of the interpolating profiles' one.

    At every configured amplitude (1-10 mm), for both shipped pairs. The bound tells a
    smoothed geometry apart: the same computation on splines smoothed by 1e-6 m (the old
    default; up to 11 % off at 1-3 mm) or, for LMA/CHN60, by the 3e-8 m of the curvature
    splines (+3.2 % at 2 mm) breaks it. The default's curvatures do differ from the
    interpolated ones (LMA/CHN60) while its contact points, radii and angles are those of
    the interpolating table, bit for bit; inside the flangeway (|y| <= 8 mm) every
    contact is Hertzian.
    """
    section = {**SECTION, **pair}
    assert "profile_smoothing" not in section and "curvature_smoothing" not in section
    wheel, rail = pair["wheel_profile"], pair["rail_profile"]
    default = _pair_table(pair, table)
    assert default.attrs["wheel_profile_smoothing_m"] == PROFILE_SMOOTHING[wheel] == 0.0
    assert default.attrs["rail_profile_smoothing_m"] == PROFILE_SMOOTHING[rail] == 0.0
    assert default.attrs["wheel_curvature_smoothing_m"] == CURVATURE_SMOOTHING[wheel]
    assert default.attrs["rail_curvature_smoothing_m"] == CURVATURE_SMOOTHING[rail]
    interpolating = _pair_table(pair, profile_smoothing=0.0, curvature_smoothing=0.0)
    assert interpolating.attrs["wheel_curvature_smoothing_m"] == 0.0
    g_default = default.equivalent_conicity.values
    g_interp = interpolating.equivalent_conicity.values
    assert g_default.size == 10 and np.all(g_interp > 0)
    assert np.all(np.abs(g_default / g_interp - 1) < 0.005)
    for name in ("rolling_radius", "contact_angle", "contact_position_on_wheel",
                 "contact_position_on_rail", "jump_shift"):
        assert np.array_equal(default[name].values, interpolating[name].values), name
    if CURVATURE_SMOOTHING[wheel] > 0:
        dk = np.abs(default.wheel_lateral_curvature - interpolating.wheel_lateral_curvature)
        assert float(dk.max()) > 1.0  # 1/m: the split is in effect
    # The same check on a smoothed geometry fails.
    shifts = default.lateral_shift.values
    assert np.allclose(_conicity(section, shifts), g_default, rtol=1e-12, atol=0)
    for rms in SMOOTHED_GEOMETRY[wheel]:
        g_smoothed = _conicity({**section, "profile_smoothing": rms}, shifts)
        assert np.max(np.abs(g_smoothed / g_interp - 1)) > 0.005, rms
    centre = np.abs(default.lateral_shift) <= 0.008
    assert np.all(np.isfinite(default.semi_axis_a.where(centre, drop=True)))
    ky = default.wheel_lateral_curvature + default.rail_lateral_curvature
    assert float(ky.where(centre, drop=True).min()) > 0


#: Window of the local quadratic fit along the shift (points; 1.0 mm at 0.05 mm steps).
FIT_WINDOW = 21
#: Bound on the relative step-to-step change of a*b on the tread, |y| <= 6 mm. Measured
#: with the default curvature splines: 6.3 % (LMA/CHN60, where the contact leaves the
#: rail crown for the wheel's R450 arc, y = 1.8-2.2 mm), 2.1 % (S1002/UIC60); with
#: interpolated LMA/CHN60 curvatures 45 %.
AB_STEP_BOUND = 0.08
#: Bounds on the rms relative deviation from the local quadratic fit on the tread.
#: Measured (default LMA/CHN60 | default S1002/UIC60 | interpolated LMA/CHN60), %:
#: a 0.37 | 0.07 | 4.7, b 1.05 | 0.25 | 14.6, a*b 0.66 | 0.18 | 8.9,
#: a*b*C11 0.38 | 0.09 | 5.2, a*b*C22 0.23 | 0.06 | 3.3, (a*b)**1.5*C23 0.03 | 0.03 |
#: 0.8, (a*b)**2*C33 2.4 | 0.6 | 37.
LOCAL_FIT_BOUNDS = {"a": 0.015, "b": 0.015, "ab": 0.015, "ab_c11": 0.015, "ab_c22": 0.015,
                    "ab15_c23": 0.015, "ab2_c33": 0.03}


def _tread_smoothness(ds: xr.Dataset) -> tuple[float, dict[str, float]]:
    """Largest relative step of a*b and rms deviations from the local fit, |y| <= 6 mm.

    Per side, on the stretches between that side's contact jumps (a jump is a real
    discontinuity of the contact), for the Hertz semi-axes and the products with which
    Kalker's coefficients enter the creep forces (Kalker 1967; Yu & Mao 2017, Eq. 18):
    ``a b C11``, ``a b C22``, ``(a b)**1.5 C23``, ``(a b)**2 C33``.
    """
    d = ds.isel(yaw=0)
    y = d.lateral_shift.values
    a, b = d.semi_axis_a.values, d.semi_axis_b.values
    ab = a * b
    quantities = {"a": a, "b": b, "ab": ab, "ab_c11": ab * d.kalker_c11.values,
                  "ab_c22": ab * d.kalker_c22.values, "ab15_c23": ab**1.5 * d.kalker_c23.values,
                  "ab2_c33": ab**2 * d.kalker_c33.values}
    step, dev = 0.0, {k: [] for k in quantities}
    for side in range(2):
        cuts = d.jump_shift.values[(d.jump_side.values == side)
                                   & (np.abs(d.jump_shift.values) < 0.006)]
        edges = np.concatenate(([-0.006 - 1e-9], np.sort(cuts), [0.006 + 1e-9]))
        for lo, hi in zip(edges[:-1], edges[1:], strict=True):
            part = (y > lo) & (y < hi)
            v = ab[part, side]
            step = max(step, float(np.max(np.abs(np.diff(v)) / v[:-1])))
            if part.sum() >= FIT_WINDOW:
                for name, q in quantities.items():
                    v = q[part, side]
                    dev[name].append(v / savgol_filter(v, FIT_WINDOW, 2) - 1)
    return step, {k: float(np.sqrt(np.mean(np.concatenate(v) ** 2))) for k, v in dev.items()}


@pytest.mark.parametrize("pair", PAIRS, ids=PAIR_IDS)
def test_tread_ellipse_and_kalker_products_vary_smoothly(pair, table):
    """On the tread (|y| <= 6 mm) the table's ellipse varies smoothly with the shift.

    The relative step of a*b from one 0.05 mm shift to the next stays below
    :data:`AB_STEP_BOUND`, and the semi-axes and Kalker products deviate from a local
    quadratic fit over 1 mm (Savitzky-Golay) by less than :data:`LOCAL_FIT_BOUNDS` rms.
    A global polynomial would not do: the LMA/CHN60 contact crosses a real curvature
    change (the rail crown centre to the wheel's R450 arc) at y = 1.8-2.2 mm, S1002/UIC60
    jumps at 3.67 mm. The interpolated LMA/CHN60 curvatures break both bounds.
    """
    step, dev = _tread_smoothness(_pair_table(pair, table))
    assert step < AB_STEP_BOUND
    for name, bound in LOCAL_FIT_BOUNDS.items():
        assert dev[name] < bound, (name, dev[name])
    if pair["wheel_profile"] == "lma":
        step, dev = _tread_smoothness(_pair_table(pair, profile_smoothing=0.0,
                                                  curvature_smoothing=0.0))
        assert step > AB_STEP_BOUND
        assert dev["ab"] > LOCAL_FIT_BOUNDS["ab"] and dev["ab_c11"] > LOCAL_FIT_BOUNDS["ab_c11"]


def _fitted_curvature(y: np.ndarray, v: np.ndarray) -> float:
    """Curvature ``-v''`` sign convention (1/m) of the circle fitted to points (m).

    Algebraic least-squares circle (Kasa 1976, IEEE Trans. Instrum. Meas. 25, 8-14);
    positive where the centre lies below the points (convex, as a rail crown).
    """
    design = np.column_stack([y, v, np.ones_like(y)])
    c = np.linalg.lstsq(design, y**2 + v**2, rcond=None)[0]
    yc, vc = c[0] / 2, c[1] / 2
    radius = np.sqrt(c[2] + yc**2 + vc**2)
    return float(np.sign(np.mean(v) - vc) / radius)


def test_tread_ellipse_agrees_with_hand_computed_hertz(table):
    """LMA/CHN60: table ellipse against Hertz for the fitted tread arcs (Johnson 1985, 4.2).

    At y = 0 the left contact lies on the wheel's 1:40 cone (tape circle +4.5 ... +25 mm,
    straight: fitted curvature below 0.01 1/m) and on the rail crown, whose points fit
    R300 (2-8 mm either side of the centre). The curvature splines give a +1.9 %,
    b -6.3 %, a*b*C11 -2.0 % against that hand value: the CHN60 file fades a 0.66 mrad
    kink at the crown centre, and its 3e-8 m spline still reads 3.72 1/m there for the
    R300's 3.33 (tolerances 2.5 %, 7 %, 2.5 %). At y = 4 mm the contact lies on the
    wheel's tread arc (circle fit of the points: R 449.7 mm) and the R300 flank of the
    crown, conformal (sum of lateral curvatures 1.1 1/m): a and a*b*C11 within 0.5 %, b
    within 1 % (measured +0.2 %, -0.5 %, -0.2 %). The interpolating splines miss both:
    b -9.9 % at y = 0 (5.83 1/m on the rail, -1.75 on the straight cone), -23 % at 4 mm.
    """
    ds = _pair_table(PAIRS[0], table).isel(yaw=0).sel(side="left")
    interp = _pair_table(PAIRS[0], profile_smoothing=0.0,
                         curvature_smoothing=0.0).isel(yaw=0).sel(side="left")
    wheel, rail = load_wheel("lma", 0.0, 0.0), load_rail("chn60", 0.0, 0.0)

    def points(profile, lo, hi):
        keep = (profile.y >= lo) & (profile.y <= hi)
        return profile.y[keep], profile.value[keep]

    cone = np.polyfit(*points(wheel, 0.0045, 0.025), 2)
    assert abs(2 * cone[0]) < 0.01 and abs(cone[1] + 1 / 40) < 2e-4  # straight, 1:40
    k_crown = [_fitted_curvature(*points(rail, lo, hi)) for lo, hi in
               ((0.002, 0.008), (-0.008, -0.002))]
    assert np.allclose(k_crown, 1 / 0.300, rtol=1e-4)
    k_arc = _fitted_curvature(*points(wheel, -0.0095, 0.003))
    assert abs(-1 / k_arc - 0.4497) < 5e-4  # a concave arc of R 449.7 mm

    cases = [(0.0, 0.0, (0.0045, 0.025), (-0.0015, 0.0015), (0.025, 0.07, 0.025)),
             (0.004, k_arc, (-0.0095, 0.003), (-0.008, -0.002), (0.005, 0.01, 0.005))]
    for shift, k_wheel, on_wheel, on_rail, (tol_a, tol_b, tol_c) in cases:
        p = ds.sel(lateral_shift=shift)
        assert on_wheel[0] < float(p.contact_position_on_wheel) < on_wheel[1]
        assert on_rail[0] < float(p.contact_position_on_rail) < on_rail[1]
        kx = np.cos(float(p.contact_angle)) / float(p.rolling_radius)
        a, b = hertz_ellipse(kx, k_wheel + np.mean(k_crown), 1.0)
        c11 = kalker_coefficients(a / b)[0]
        assert abs(float(p.semi_axis_a) / a - 1) < tol_a
        assert abs(float(p.semi_axis_b) / b - 1) < tol_b
        assert abs(float(p.semi_axis_a * p.semi_axis_b * p.kalker_c11) / (a * b * c11) - 1) < tol_c
        # The interpolated curvatures miss it: b by -9.9 % at y = 0, -23 % at 4 mm.
        q = interp.sel(lateral_shift=shift)
        assert float(q.contact_position_on_wheel) == float(p.contact_position_on_wheel)
        assert abs(float(q.semi_axis_b) / b - 1) > tol_b


def test_contact_position_on_wheelset(table):
    """Distance of the contact from the axle midpoint, outwards: tape offset + wheel position."""
    ds = table
    var = ds.contact_position_on_wheelset
    assert var.dims == ("lateral_shift", "yaw", "side") and var.attrs["units"] == "m"
    assert "wheelset centre" in var.attrs["long_name"]
    pair = pair_from_config({**SECTION, "nominal_radius": 0.46})
    assert np.allclose(var, ds.contact_position_on_wheel + pair.tape_offset, atol=1e-15)
    geo = trace_line_contact(pair, ds.lateral_shift.values[::40])
    assert np.allclose(var.values[::40, 0, :], geo.wheel_lateral, atol=1e-12)
    # Mirror symmetry, and a positive arm near half the contact-circle spacing (~0.75 m).
    assert np.allclose(var.values[:, 0, 0], var.values[::-1, 0, 1], atol=1e-9)
    assert np.all((var > 0.70) & (var < 0.80))


def test_gauge_depth_and_smoothing_keys():
    """Standard gauge depths by rail profile; values outside the ranges name the key."""
    assert GAUGE_DEPTHS == {"chn60": 0.016, "uic60": 0.014}
    assert pair_from_config({"gauge_depth": None}).gauge_depth == 0.016
    assert pair_from_config({"rail_profile": "uic60"}).gauge_depth == 0.014
    en = pair_from_config({"gauge_depth": 0.014})
    assert en.gauge_depth == 0.014
    # At 16 mm the canted head is wider than at 14 mm, so with the same gauge the
    # CHN60 head centre lies farther out (0.10 mm) and the flangeway is wider.
    shift = pair_from_config({}).rail_pivot[0] - en.rail_pivot[0]
    assert 5e-5 < shift < 2e-4
    for bad in (0.001, 0.05, "deep", True):
        with pytest.raises(ValueError, match="contact.gauge_depth"):
            pair_from_config({"gauge_depth": bad})
    for bad in (-1e-9, 1e-3, "smooth"):
        with pytest.raises(ValueError, match="contact.profile_smoothing"):
            pair_from_config({"profile_smoothing": bad})
    smoothed = pair_from_config({"profile_smoothing": 1e-6})
    assert smoothed.wheel.rms == smoothed.rail.rms == 1e-6
    assert load_wheel("lma").rms == PROFILE_SMOOTHING["lma"]
    for bad in (-1e-9, 1e-3, "smooth", True):
        with pytest.raises(ValueError, match="contact.curvature_smoothing"):
            pair_from_config({"curvature_smoothing": bad})


def test_curvature_smoothing_key():
    """``curvature_smoothing`` picks the curvature spline only, per profile by default.

    Defaults at the files' noise (LMA, CHN60: 3e-8 m; S1002, UIC60: interpolating); a
    given value applies to wheel and rail, including the placed (canted) rail; the
    location splines stay those of ``profile_smoothing``.
    """
    assert CURVATURE_SMOOTHING == {"lma": 3e-8, "s1002": 0.0, "chn60": 3e-8, "uic60": 0.0}
    default = pair_from_config({})
    assert default.wheel.curvature_smoothing == default.rail.curvature_smoothing == 3e-8
    assert default.wheel.rms == default.rail.rms == 0.0
    assert pair_from_config({"wheel_profile": "s1002", "rail_profile": "uic60"}
                            ).wheel.curvature_spline is None
    given = pair_from_config({"curvature_smoothing": 1e-7})
    assert given.wheel.curvature_smoothing == given.rail.curvature_smoothing == 1e-7
    for a, b in ((default.wheel, given.wheel), (default.rail, given.rail)):
        assert np.array_equal(a.spline.c, b.spline.c)  # same location spline
        assert not np.array_equal(a.curvature_spline.c, b.curvature_spline.c)
    # On the LMA tread arc (R 449.7 mm) the smoothed curvature is clean, the
    # interpolated one carries the 0.1 um rounding (+-2 1/m).
    y = np.linspace(-0.009, 0.003, 2001)
    k_smooth = default.wheel.lateral_curvature(y)
    k_interp = pair_from_config({"curvature_smoothing": 0.0}).wheel.lateral_curvature(y)
    assert abs(k_smooth.mean() + 1 / 0.4497) < 0.01 and k_smooth.std() < 0.03
    assert k_interp.std() > 0.5


@pytest.mark.parametrize("wheel, rail", [("lma", "chn60"), ("s1002", "uic60")])
def test_wheel_regions_cover_the_whole_profile(wheel, rail):
    # each wheel alone on its rail (the spatial model's contact): the tread and the
    # flange regions together must touch where the whole profile does, the rail
    # reaching the higher of the two; S1002/UIC60 has two regions (its contact jumps
    # 10.5 mm from the tread to the flange root at 8.5 mm shift), LMA/CHN60 one (its
    # largest jump, 0.7 mm, is a single patch moving); to round-off
    pair = pair_from_config({**SECTION, "wheel_profile": wheel, "rail_profile": rail,
                             "nominal_radius": 0.46})
    y = np.round(np.arange(-0.012, 0.0120001, 1e-4), 12)
    whole = wheel_contact(pair, y)[1] - 0.46
    regions = wheel_regions(pair, y, "paper_lm", 2.06e11, 0.3, 0.25)
    assert (regions["zone"] is not None) == (wheel == "s1002")
    np.testing.assert_allclose(np.max(regions["height"], axis=-1), whole, rtol=0, atol=1e-12)
    if regions["zone"] is not None:
        tread_min, flange_max = regions["zone"]
        assert 0.010 < tread_min - flange_max < 0.011
        # both regions within 0.1 mm of the rail over a range of shifts: two-point contact
        close = np.abs(regions["height"][..., 0] - regions["height"][..., 1]) < 1e-4
        assert close[:, 0].sum() >= 3


def test_a_wheel_alone_rises_on_its_contact_slope():
    # envelope theorem for the independent wheel: d(height)/dy = sigma tan(delta) with
    # delta the contact angle to the axle; finite difference of 1e-7 m against the
    # angle on the tread and the flange, relative 1e-5
    pair = pair_from_config({**SECTION, "nominal_radius": 0.46})
    y = np.array([-0.006, 0.0, 0.004, 0.0092, 0.0097])
    h = 1e-7
    geo, height = wheel_contact(pair, y)
    up = wheel_contact(pair, y + h)[1]
    down = wheel_contact(pair, y - h)[1]
    slope = (up - down) / (2 * h)
    np.testing.assert_allclose(slope, np.array([1.0, -1.0]) * geo.slope, rtol=1e-5,
                               atol=1e-7)

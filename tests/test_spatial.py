"""Spatial model (ttbpdem.models.spatial) against independent answers.

References: Klingel W. (1883), Organ Fortschr. Eisenbahnwes. 38, 113-123 (kinematic
wavelength 2 pi sqrt(r0 b0 / lambda)); Wickens A.H. (1965), Int. J. Mech. Sci. 7, 1-20
and Garg V.K., Dukkipati R.V. (1984), Dynamics of Railway Vehicle Systems, ch. 6
(linear hunting stability, here :mod:`ttbpdem.stability`); Hetenyi M. (1946), Beams on
Elastic Foundation (the Winkler beam).
"""

import dataclasses

import numpy as np
import pytest

from ttbpdem import stability, stages
from ttbpdem.contact.conicity import harmonic_conicity
from ttbpdem.contact.table import contact_table
from ttbpdem.linalg import envelope_solve
from ttbpdem.models import SimulationDiverged, active_rows, planar, spatial
from ttbpdem.models.spatial.contact import wheel_forces, wheel_state
from ttbpdem.models.spatial.rails import gather, pair_index, rail_points, spread
from ttbpdem.models.spatial.simulation import fade_in
from ttbpdem.models.spatial.structures import system
from ttbpdem.models.spatial.table import N_STATE, WheelState

from configs import planar_config

ONE_CAR = {"train": {"composition": ["tractor"]}, "bridge": {"n_spans": 1},
           "track": {"margin": 10.0},
           "simulation": {"start_before_bridge": 10.0, "lateral_ramp": 10.0},
           "responses": {"carbody3_displacement": None, "carbody4_acceleration": None}}
#: A stiff, undamped track: the rigid track of the stability checks.
STIFF_TRACK = {"fastener": {"stiffness": 1e10, "damping": 0.0, "lateral_stiffness": 1e10,
                            "lateral_damping": 0.0, "torsional_stiffness": 1e9},
               "layers": [{"name": "slab", "mass": 398.0, "stiffness": 1e11, "damping": 0.0}],
               "margin": 10.0}


def config(model="spatial", **sections):
    """One tractor on one span, 10 m of approach; ``sections`` override (merged)."""
    overrides = {key: dict(value) for key, value in ONE_CAR.items()}
    overrides["simulation"]["model"] = model
    for key, value in sections.items():
        overrides[key] = {**overrides.get(key, {}), **value}
    return planar_config(overrides=overrides)


@pytest.fixture(scope="module")
def model(default_contact_table):
    return spatial.build_model(config(), default_contact_table)


def smooth_rails(x):
    zero = np.zeros_like(x)
    return {"vertical_left": zero, "vertical_right": zero, "lateral_left": zero,
            "lateral_right": zero}


def test_static_loads_and_no_lateral_force_on_a_centred_wheelset(model):
    # smooth track, t = 0: the vertical wheel forces carry the masses (Mc/4 + Mt/2 + mw)
    # per wheelset, equally on both wheels; the lateral forces of the two wheels (normal
    # force tilted by the contact angle, spin creep) cancel on the wheelset, and nothing
    # moves laterally during the run
    out = spatial.simulate(model, None, None)
    v = planar_config()["train"]["vehicle_types"]["tractor"]
    axle = (v["Mc"] / 4 + v["Mt"] / 2 + v["mw"]) * 9.81
    vertical = out["wheel_rail_normal_force"][0] * np.cos(0.0251)   # N cos(delta0)
    u, z, forces = spatial.static_equilibrium(model, np.zeros((4, 6)))
    gw = np.zeros((4, 2, 5))
    elem, xi, h = rail_points(model, model.wheelset_positions(0.0))
    contact = system(model).contact
    for k in range(4):
        for side in range(2):
            st = np.zeros(N_STATE)
            rail = np.zeros(11)
            gather(u, model.rail_dofs[side, elem[k]], h[k], float(xi[k]), rail)
            wheelset = np.stack([z[0, model.wheelset_dofs[0, k]], np.zeros(5)])
            wheel_state(contact, 0, side, wheelset, rail, model.speed, model.nominal_radius[k],
                        st)
            wheel_forces(st, side, forces[k, side], model.head_height, gw[k, side],
                         np.zeros(3), np.zeros((3, 5)), np.zeros((3, 3)))
    np.testing.assert_allclose(gw[:, :, 2].sum(axis=1), axle, rtol=1e-7)
    np.testing.assert_allclose(forces[:, 0, 0], forces[:, 1, 0], rtol=1e-12)
    assert np.max(np.abs(gw[:, :, 1].sum(axis=1))) < 1e-9 * axle
    np.testing.assert_allclose(vertical.sum(axis=-1), axle, rtol=2e-3)
    assert np.max(np.abs(out["carbody_lateral_acceleration"])) < 1e-9
    assert np.max(np.abs(out["wheelset_lateral_displacement"])) < 1e-12


def test_vertical_responses_match_the_planar_model(default_contact_table):
    # vertical profile only (both rails alike): the spatial model's vertical responses
    # are the planar model's (same masses, suspensions, track per rail, Hertz law):
    # within 2 % of the peak of their dynamic part (measured: car body 0.004 %, wheel
    # force 0.33 %; the spatial normal force acts along the contact normal at 1.4 deg)
    x = np.arange(-60.0, 100.0, 0.25)
    v = 2e-3 * np.sin(2 * np.pi * x / 15) + 0.4e-3 * np.sin(2 * np.pi * x / 4 + 1.0)
    flat = planar.simulate(planar.build_model(config("planar")), x,
                           {"vertical_left": v, "vertical_right": v})
    rails = {**smooth_rails(x), "vertical_left": v, "vertical_right": v}
    space = spatial.simulate(spatial.build_model(config(), default_contact_table), x, rails)
    for key in ("carbody_vertical_displacement", "wheel_rail_normal_force",
                "bridge_midspan_deflection", "carbody_vertical_acceleration"):
        a = flat[key] - flat[key][0]
        b = space[key] - space[key][0]
        assert np.max(np.abs(a - b)) < 0.02 * np.max(np.abs(a)), key


def test_mirrored_lateral_irregularity_mirrors_the_responses(model):
    # left and right exchanged and lateral signs flipped: lateral responses change sign,
    # per-wheel responses exchange sides, to round-off (1e-9 of their peaks)
    x = np.arange(-60.0, 100.0, 0.25)
    rails = {"vertical_left": 1e-3 * np.sin(2 * np.pi * x / 11),
             "vertical_right": 0.8e-3 * np.sin(2 * np.pi * x / 13 + 1),
             "lateral_left": 1.5e-3 * np.sin(2 * np.pi * x / 23 + 0.3),
             "lateral_right": 1.2e-3 * np.sin(2 * np.pi * x / 17)}
    mirror = {"vertical_left": rails["vertical_right"], "vertical_right": rails["vertical_left"],
              "lateral_left": -rails["lateral_right"], "lateral_right": -rails["lateral_left"]}
    a = spatial.simulate(model, x, rails)
    b = spatial.simulate(model, x, mirror)
    for key in ("carbody_lateral_acceleration", "wheelset_lateral_displacement"):
        assert np.max(np.abs(a[key])) > 0
        assert np.max(np.abs(a[key] + b[key])) < 1e-9 * np.max(np.abs(a[key])), key
    for key in ("wheel_rail_normal_force", "wheel_rail_lateral_force",
                "contact_position_on_rail", "derailment_coefficient"):
        assert np.max(np.abs(a[key] - b[key][..., ::-1])) < 1e-9 * np.max(np.abs(a[key])), key
    for key in ("carbody_vertical_displacement", "bridge_midspan_deflection"):
        assert np.max(np.abs(a[key] - b[key])) < 1e-9 * np.max(np.abs(a[key])), key


def test_kinematic_wavelength_is_klingels(default_contact_table):
    # a vehicle on (nearly) free suspensions at 30 km/h released 2 mm off centre sways
    # like a free wheelset: wavelength 2 pi sqrt(r0 b0 / lambda_e), lambda_e the
    # table's equivalent conicity at the motion's amplitude; measured 1.1 % longer
    # (gravitational stiffness and spin), tolerance 2 %
    soft = {k: 1.0e3 for k in ("k1x", "k1y", "k2x", "k2y")}
    soft.update({k: 0.0 for k in ("c1x", "c1y", "c2x", "c2y")})
    cfg = config(train={"speed_kmh": 30.0, "vehicle_types": {"tractor": soft}},
                 simulation={"start_before_bridge": 60.0, "output_every": 10})
    m = spatial.build_model(cfg, default_contact_table)
    out = spatial.run(m, None, None, initial_lateral_shift=0.002)
    y = out["wheelset_lateral_displacement"][:, 0, 0]
    s = out["time"] * m.speed
    i = np.flatnonzero(np.sign(y[1:]) * np.sign(y[:-1]) < 0)
    crossing = s[i] - y[i] * (s[i + 1] - s[i]) / (y[i + 1] - y[i])
    wavelength = 2 * np.mean(np.diff(crossing))
    sel = default_contact_table.isel(yaw=0)
    shift = sel["lateral_shift"].values
    r = sel["rolling_radius"].values
    amplitude = np.mean([np.max(np.abs(y[a:b])) for a, b in zip(i[:-1], i[1:], strict=True)])
    lam = harmonic_conicity(shift, r[:, 0] - r[:, 1], [amplitude])[0]
    r0 = np.interp(0.0, shift, r[:, 0])
    b0 = np.interp(0.0, shift, sel["contact_position_on_wheelset"].values[:, 0])
    assert i.size >= 6
    assert abs(wavelength / (2 * np.pi * np.sqrt(r0 * b0 / lam)) - 1) < 0.02


def _growth_rate(table, vtype, kmh, release=5e-4, length=200.0, window=(0.3, 1.0)):
    """Exponential growth rate (1/s) of the leading wheelset's sway after a release of
    ``release`` (m), on the stiff track, from its peaks within ``window`` (fractions of
    the run's time) of a run over ``length`` (m)."""
    cfg = config(train={"composition": [vtype], "speed_kmh": kmh}, track=STIFF_TRACK,
                 simulation={"start_before_bridge": length, "output_every": 2})
    m = spatial.build_model(cfg, table)
    out = spatial.run(m, None, None, initial_lateral_shift=release)
    a = np.abs(out["wheelset_lateral_displacement"][:, 0, 0])
    t = out["time"]
    peak = np.flatnonzero((a[1:-1] > a[:-2]) & (a[1:-1] >= a[2:])) + 1
    peak = peak[(t[peak] > window[0] * t[-1]) & (t[peak] <= window[1] * t[-1])]
    assert peak.size > 3
    return np.polyfit(t[peak], np.log(a[peak]), 1)[0]


@pytest.fixture(scope="module")
def s1002_table():
    return contact_table(planar_config(overrides={"contact": {
        "wheel_profile": "s1002", "rail_profile": "uic60"}})["contact"])


@pytest.mark.slow
@pytest.mark.parametrize(("pair", "vtype", "amplitude", "length", "window"), [
    ("lma", "tractor", 5e-4, 200.0, (0.3, 1.0)), ("lma", "trailer", 5e-4, 200.0, (0.3, 1.0)),
    ("lma", "tractor", 3e-3, 100.0, (0.1, 0.7)), ("s1002", "tractor", 3e-3, 200.0, (0.1, 0.7))])
def test_hunting_speed_agrees_with_the_linear_eigenvalues(default_contact_table, s1002_table,
                                                          pair, vtype, amplitude, length,
                                                          window):
    # linear critical speed from the eigenvalues of the linearised vehicle on rigid track,
    # the contact linearised at the release's amplitude by its describing function
    # (0.5 mm: LMA/CHN60 tractor 376 km/h, trailer 342 km/h; 3 mm: LMA/CHN60 tractor
    # 337 km/h, S1002/UIC60 at its nominal 1.360 m 145 km/h); released at that amplitude
    # the sway decays at 5 % below it and grows at 5 % above it: exponentially from
    # 0.5 mm (the run's last 70 %), towards the limit cycle from 3 mm (the early trend:
    # on S1002/UIC60 towards 2.2 and 3.4 mm; on LMA/CHN60 it grows to flange contact
    # within 2 s, 100 m here)
    tab = default_contact_table if pair == "lma" else s1002_table
    cfg = planar_config()
    v_lin = 3.6 * stability.critical_speed(cfg["train"]["vehicle_types"][vtype], tab,
                                           cfg["contact"], bracket=(5.0, 300.0),
                                           amplitude=amplitude)
    assert 60 < v_lin < 600
    assert _growth_rate(tab, vtype, 0.95 * v_lin, amplitude, length, window) < 0
    assert _growth_rate(tab, vtype, 1.05 * v_lin, amplitude, length, window) > 0


def _state(model, side, q=None, qd=None, rail=None, vert_slope=0.0, region=0):
    """A wheel's state (WheelState) on the smooth rail (``rail``: its elastic y, z, roll,
    their rates and slopes, 8 values), ``vert_slope`` the vertical irregularity's slope."""
    st = np.zeros(N_STATE)
    at_wheel = np.zeros(11)
    if rail is not None:
        at_wheel[:8] = rail
    at_wheel[10] = vert_slope
    wheelset = np.stack([np.zeros(5) if q is None else q, np.zeros(5) if qd is None else qd])
    wheel_state(system(model).contact, region, side, wheelset, at_wheel, model.speed,
                model.nominal_radius[0], st)
    return st


@pytest.mark.parametrize("shift", [0.0, 0.003, 0.0095])
def test_geometric_spin_of_a_steadily_rolling_wheel(model, shift):
    # the wheelset's spin V/r0 about its axle, rolled by theta0, projected on the contact
    # normal n = (0, -sigma sin d, cos d): phi = (V/r0) axle . n / V, the spin creepage
    # of a steadily rolling wheelset (the term Eqs. 19-21 of the paper lack); on the
    # tread, in flange contact and centred, both wheels, to round-off
    q = np.array([0.0, shift, 0.0, 0.0, 0.0])
    for side, sigma in ((0, 1.0), (1, -1.0)):
        st = _state(model, side, q=q)
        d, roll = st[WheelState.DT], st[WheelState.TH0]
        axle = np.array([0.0, np.cos(roll), np.sin(roll)])
        n = np.array([0.0, -sigma * np.sin(d), np.cos(d)])
        assert st[WheelState.PHI] == pytest.approx(axle @ n / model.nominal_radius[0],
                                                   rel=1e-9, abs=1e-12)


def test_no_creep_when_rolling_along_a_vertical_slope(model):
    # a wheel rolling without slip along a rail that rises at alpha (its own elastic
    # deflection, or the vertical irregularity) has z' = V alpha and zero creepage: the
    # contact runs along the slope while the rolling wheel's material point there sinks
    # at V alpha; checked in flange contact, where sin(delta) makes it count most
    alpha = 0.01
    q = np.array([0.0, 0.0098, 0.0, 0.0, 0.0])
    qd = np.array([0.0, 0.0, model.speed * alpha, 0.0, 0.0])
    elastic = np.zeros(8)
    elastic[6] = alpha
    flat = _state(model, 0, q=q)
    for st in (_state(model, 0, q=q, qd=qd, rail=elastic),
               _state(model, 0, q=q, qd=qd, vert_slope=-alpha)):
        assert st[WheelState.DT] > 0.8
        assert abs(st[WheelState.XI_Y]) < 1e-15
        assert st[WheelState.XI_X] == flat[WheelState.XI_X]    # the flange's own radius slip


def test_contact_kinematics_and_force_directions_are_consistent(model):
    # the normal force acts along n = (0, -sigma sin d, cos d): for the work it does to
    # balance the interpenetration's, a wheel's contact height must rise with its shift
    # on the rail at dh/dy = sigma tan d (the envelope theorem of the minimum gap),
    # which the table's heights and angles, computed apart, must satisfy: the secant of
    # the height over a cell against the mean of the tangents at its ends, on the tread
    # and up the flange root to 60 degrees (|y| <= 9.75 mm), except the two cells where
    # the contact jumps by more than 1 mm on the wheel (6.8 mm, 8.5 mm); measured
    # < 1.6 %, tolerance 2 %
    tab, y0, dy = model.table[0], model.table_y0, model.table_dy
    y = y0 + dy * np.arange(tab.shape[1])
    for side, sigma in ((0, 1.0), (1, -1.0)):
        d, h, a = (tab[i, :, side] for i in (WheelState.DA, WheelState.H0, WheelState.A))
        secant = np.diff(h) / dy
        mean = 0.5 * sigma * (np.tan(d[1:]) + np.tan(d[:-1]))
        mid = 0.5 * (y[1:] + y[:-1])
        where = (sigma * mid <= 0.00975) & (np.abs(np.diff(a)) < 1e-3)
        assert where.sum() == where.size - 2 - np.sum(sigma * mid > 0.00975)
        rel = np.abs(secant - mean) / np.maximum(np.abs(mean), 1e-3)
        assert np.max(rel[where]) < 0.02


def test_derailment_is_reported_by_name(model):
    # a 30 mm lateral step of both rails throws the wheelsets beyond the table
    x = np.arange(-60.0, 100.0, 0.25)
    step = np.where(x > 0.0, 0.03, 0.0)
    rails = {**smooth_rails(x), "lateral_left": step, "lateral_right": step}
    with pytest.raises(SimulationDiverged, match=r"vehicle 1 wheelset \d \((left|right) "
                                                 r"wheel\) left the contact table"):
        spatial.simulate(model, x, rails)


def test_lateral_rail_deflection_is_the_winkler_beams(default_contact_table):
    # a lateral force on the left rail far from the ends: the rail on its lateral
    # fasteners (slab held laterally) deflects like the Winkler beam w = P beta / (2 k)
    # (k the foundation modulus, beta = (k / 4 EI)^(1/4)). Supports every 0.2 m with the
    # default modulus (beta s = 0.37): measured 0.2 %, tolerance 1 %
    spacing = 0.2
    lateral = 3.0e7 * spacing / 0.625
    cfg = config(track={"support_spacing": spacing,
                        "fastener": {"stiffness": 6.0e7 * spacing / 0.625,
                                     "lateral_stiffness": lateral}})
    m = spatial.build_model(cfg, default_contact_table)
    k = lateral / spacing
    ei = cfg["track"]["rail"]["E"] * cfg["track"]["rail"]["I_lateral"]
    beta = (k / (4 * ei)) ** 0.25
    x = m.rail_x0 + m.rail_element_length * (m.rail_dofs.shape[1] // 2 + 0.5)
    e, xi, h = rail_points(m, np.array([x]))
    f = np.zeros(m.n_dofs)
    load = np.zeros(10)
    spread(np.array([1.0e4, 0.0, 0.0]), h[0], float(xi[0]), load)
    np.add.at(f, m.rail_dofs[0, e[0]], load)
    envelope_solve(*m.static, f)
    out = np.zeros(3)
    gather(f, m.rail_dofs[0, e[0]], h[0], float(xi[0]), out)
    assert out[0] == pytest.approx(1.0e4 * beta / (2 * k), rel=0.01)
    # the right rail does not move (the slab is held laterally)
    gather(f, m.rail_dofs[1, e[0]], h[0], float(xi[0]), out)
    assert abs(out[0]) < 1e-15


def test_lateral_irregularity_fades_in_ahead_of_the_start():
    # before the start the track is laterally smooth (zero lateral, equal vertical
    # irregularity on both rails, their mean kept); past start + length, untouched
    x = np.linspace(-50.0, 50.0, 401)
    irr = np.stack([np.sin(x), np.cos(x), 0.5 * np.sin(2 * x), np.cos(3 * x)])
    out = fade_in(irr, x, -20.0, 10.0)
    before, after = x <= -20.0, x >= -10.0
    np.testing.assert_array_equal(out[2:, before], 0.0)
    np.testing.assert_allclose(out[0, before], out[1, before])
    np.testing.assert_allclose(out[0] + out[1], irr[0] + irr[1], rtol=0, atol=1e-15)
    np.testing.assert_allclose(out[:, after], irr[:, after], rtol=0, atol=1e-15)
    assert np.all(np.abs(out[2]) <= np.abs(irr[2]))


def test_spatial_batch_holds_every_response_and_names_a_derailed_sample(default_contact_table):
    # the simulate stage on the spatial model: every variable of RESPONSES with its CF
    # units and long name, in the data contract's dims; a sample whose wheels leave the
    # table (a 25 mm alignment step) fails the batch, named by its point index
    import xarray as xr

    from ttbpdem.batch import SampleFailure

    cfg = config(irregularity={"components": ["vertical_profile", "cross_level",
                                              "alignment", "gauge"], "n_harmonics": 1},
                 points={"n_points": 11, "voronoi_samples": 2000})
    irr = stages.irregularities(cfg, stages.point_set(cfg)).isel(point=slice(0, 2))
    ds = stages.simulate_batch(cfg, irr, 0, 1, default_contact_table)
    for name, spec in spatial.RESPONSES.items():
        assert ds[name].dims == ("point", "time", *spec.dims)
        assert ds[name].attrs["units"] == spec.units
        assert ds[name].attrs["long_name"] == spec.long_name
        assert np.all(np.isfinite(ds[name].values))
    assert np.max(np.abs(ds["carbody_lateral_acceleration"].values)) > 0
    bad = irr.copy(deep=True)
    step = np.where(bad["x"].values > 20.0, 0.025, 0.0)
    for name in ("lateral_left", "lateral_right"):
        bad[name] = xr.DataArray(np.where(bad["point"].values[:, None] == 1, step, 0.0)
                                 + bad[name].values, dims=bad[name].dims)
    with pytest.raises(SampleFailure, match=r"1 of 2 samples failed:\n  point 1: "
                                            r"SimulationDiverged: vehicle 1"):
        stages.simulate_batch(cfg, bad, 0, 1, default_contact_table)


def test_active_rows_hold_the_track_ahead_and_take_the_bridge_whole():
    # DOFs at 1 m spacing from -100 to 200 m, a 50 m bridge at [0, 50]
    position = np.repeat(np.arange(-100.0, 201.0), 3)
    front = np.array([-90.0, -40.0, -30.5, -30.0, 10.0, 30.0, 150.0, 180.0])
    end = active_rows(position, front, 50.0, ahead=30.0)
    reach = [-60.0, -10.0, -0.5, 80.0, 80.0, 80.0, 180.0, 210.0]
    np.testing.assert_array_equal(end, [np.count_nonzero(position <= r) for r in reach])
    assert end[-1] == position.size


def test_holding_the_track_ahead_at_rest_changes_no_response(default_contact_table):
    # a 60 m approach (the track ahead is held until the train is 45 m from the bridge,
    # the bridge enters whole, the track beyond it later), vertical and lateral
    # irregularity, a tight contact tolerance: against the whole track solved in every
    # step, each response within 3e-8 of its peak (measured: 6e-9, the car-body vertical
    # acceleration, the round-off of its second difference; 3e-10 the wheel unloading
    # ratio, which moves most at 30 m: 1e-5); holding all but 5 m ahead changes them by
    # more than 1e-4 (measured 7e-3)
    cfg = config(simulation={"start_before_bridge": 60.0, "contact_tolerance": 1e-11})
    model = spatial.build_model(cfg, default_contact_table)
    assert model.active_end[0] < 0.5 * model.n_dofs
    x = np.linspace(-200.0, 200.0, 8001)
    wave = 2e-3 * np.sin(2 * np.pi * x / 17.0)
    rails = {"vertical_left": wave, "vertical_right": 0.5 * wave, "lateral_left": wave,
             "lateral_right": wave}
    whole = dataclasses.replace(model, active_end=np.full_like(model.active_end,
                                                               model.n_dofs))
    front = model.wheelset_positions(np.arange(model.n_steps + 1) * model.dt)[:, 0]
    short = dataclasses.replace(model, active_end=active_rows(
        model.dof_position, front, cfg["bridge"]["span_length"], ahead=5.0))
    reference = spatial.simulate(whole, x, rails)

    def change(case):
        out = spatial.simulate(case, x, rails)
        return max(np.max(np.abs(out[name] - reference[name]))
                   / np.max(np.abs(reference[name])) for name in spatial.RESPONSES)

    assert change(model) < 3e-8
    assert change(short) > 1e-4


def test_local_rail_update_is_the_exact_solve_within_its_reach(model):
    # the contact iteration moves the rail under each wheel by the compliance blocks of
    # the wheels within reach on both rails (Model.rail_compliance): for loads on the
    # elements under a tractor's wheels, against the solve of the whole track (measured
    # 2e-14 of the displacement: its bogies, 15 m apart, beyond the reach, move each
    # other's rails by nothing measurable; 9e-3 with each wheel's own element alone)
    reach = model.rail_compliance.shape[1] - 1
    positions = model.wheelset_positions(0.3)
    elem, _, _ = rail_points(model, positions)
    loads = np.random.default_rng(3).standard_normal((positions.size, 2, 10))
    f = np.zeros(model.n_dofs)
    for k in range(positions.size):
        for side in range(2):
            np.add.at(f, model.rail_dofs[side, elem[k]], loads[k, side])
    envelope_solve(*model.effective, f)
    pair = [[pair_index(side, a) for a in range(10)] for side in range(2)]
    for k in range(positions.size):
        for side in range(2):
            local = np.zeros(10)
            for j in range(positions.size):
                d = int(elem[j] - elem[k])
                for other in range(2):
                    if 0 <= d <= reach:
                        block = model.rail_compliance[elem[k], d][np.ix_(pair[side],
                                                                         pair[other])]
                    elif -reach <= d < 0:
                        block = model.rail_compliance[elem[j], -d][np.ix_(pair[other],
                                                                          pair[side])].T
                    else:
                        continue
                    local += block @ loads[j, other]
            exact = f[model.rail_dofs[side, elem[k]]]
            np.testing.assert_allclose(local, exact, rtol=0, atol=1e-10 * np.abs(exact).max())

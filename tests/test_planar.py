"""Planar model (ttbpdem.models.planar) against closed forms and independent references.

References: Fryba L. (1999), Vibration of Solids and Structures under Moving Loads, 3rd
ed., Thomas Telford, ch. 1 (moving constant force, modal series); Yang Y.B., Yau J.D.
(1997), J. Struct. Eng. 123(11), 1512-1518 (sprung-mass benchmark parameters); Yang
Y.B., Yau J.D., Hsu L.C. (1997), Eng. Struct. 19(11), 936-944 (resonance v = f1 d / i).
"""

import copy
import dataclasses
import warnings
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from ttbpdem.config import ConfigError, load_config
from ttbpdem.contact.hertz import hertz_coefficient
from ttbpdem.models import SimulationDiverged
from ttbpdem.models.planar import (
    CONTACT_STEP_MAX,
    ContactChatterWarning,
    build_model,
    contact_step,
    simulate,
    simulate_moving_loads,
    static_equilibrium,
    static_response,
)

from configs import planar_config

CONFIG = planar_config()
G = 9.81


def small_config(**changes):
    """One 32 m span, one tractor, short approach; ``changes`` as 'section.key' = value."""
    cfg = copy.deepcopy(CONFIG)
    cfg["bridge"]["n_spans"] = 1
    cfg["train"]["composition"] = ["tractor"]
    cfg["simulation"]["start_before_bridge"] = 10.0
    cfg["track"]["margin"] = 10.0
    for key, value in changes.items():
        section, name = key.split(".", 1)
        cfg[section][name] = value
    return cfg


def rigid_track(cfg):
    """Nearly massless, stiff, undamped track: loads reach the girder undistorted."""
    cfg["track"]["rail"]["mass_per_length"] = 0.5
    cfg["track"]["fastener"] = {"stiffness": 1e11, "damping": 0.0}
    cfg["track"]["layers"] = [{"name": "slab", "mass": 0.5, "stiffness": 1e11, "damping": 0.0}]
    return cfg


def f1(bridge):
    return np.pi / (2 * bridge["span_length"]**2) * np.sqrt(bridge["E"] * bridge["I"]
                                                            / bridge["mass_per_length"])


@pytest.mark.parametrize("alpha", [0.1, 0.95])
def test_moving_force_matches_fryba_series(alpha):
    # alpha = v / (2 f1 L): slow (0.1) and near-resonant (0.95); undamped beam
    cfg = rigid_track(small_config(**{"bridge.damping_ratio": 0.0, "simulation.output_every": 1,
                                      "simulation.start_before_bridge": 2.0}))
    b = cfg["bridge"]
    length, ei, m = b["span_length"], b["E"] * b["I"], b["mass_per_length"]
    v = alpha * 2 * f1(b) * length
    cfg["train"]["speed_kmh"] = v * 3.6
    model = build_model(cfg)
    p = 1.0e5
    loads = np.zeros((1, 4))
    loads[0, 0] = p
    out = simulate_moving_loads(model, loads)
    t = out["time"] - 2.0 / v
    on = (t >= 0) & (t <= length / v)
    n = np.arange(1, 120)[:, None]
    wn = (n * np.pi / length)**2 * np.sqrt(ei / m)
    big = n * np.pi * v / length
    q = (2 * p / (m * length) / (wn**2 - big**2)
         * (np.sin(big * t[on]) - big / wn * np.sin(wn * t[on])))
    reference = np.sum(q * np.sin(n * np.pi / 2), axis=0)
    static = p * length**3 / (48 * ei)
    error = np.max(np.abs(out["bridge_midspan_deflection"][on, 0] - reference))
    assert error < 0.01 * static


@pytest.mark.slow  # 8 s each: a long free decay
@pytest.mark.parametrize("contact", ["hertz", "rigid"])
def test_sprung_mass_matches_modal_reference(contact):
    # Yang & Yau (1997): L = 25 m, E = 2.943e10 Pa, I = 3.81 m4, m = 2303 kg/m,
    # Mv = 5750 kg, kv = 1.595e6 N/m, v = 100 km/h. Reference: 20-mode beam with the
    # sprung mass on a massless rigid contact, DOP853 (rtol 1e-10). Tolerances: 2 % of the
    # peak deflection, 5 % of the peak mass acceleration. Hertz contact: the 1 kg
    # wheelsets give omega dt = 35, so the model warns (their forces chatter; the sprung
    # mass does not see it); rigid contact is the reference's own contact.
    mv, kv, v = 5750.0, 1.595e6, 100 / 3.6
    cfg = rigid_track(small_config(**{"bridge.damping_ratio": 0.0, "simulation.output_every": 1,
                                      "simulation.start_before_bridge": 3.0,
                                      "train.speed_kmh": 100.0, "simulation.contact": contact,
                                      "train.composition": ["quarter"]}))
    cfg["bridge"].update(span_length=25.0, E=2.943e10, I=3.81, mass_per_length=2303.0)
    cfg["track"]["support_spacing"] = 0.125   # no sleeper-passing ripple (absent in reference)
    cfg["train"]["vehicle_types"]["quarter"] = dict(
        Mc=mv, Jcy=1000.0, Mt=1.0, Jty=1.0, mw=1.0, k1z=1e9, c1z=0.0, k2z=kv / 4, c2z=0.0,
        L=1.0, Lc=0.01, Lt=0.01, Rw0=0.46)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        model = build_model(cfg)
    assert [w.category for w in caught] == ([ContactChatterWarning] if contact == "hertz" else [])
    out = simulate(model, None, None)
    length, ei, m = 25.0, 2.943e10 * 3.81, 2303.0
    n = np.arange(1, 21)
    wn = (n * np.pi / length)**2 * np.sqrt(ei / m)

    def rhs(t, s):
        y, yd, q, qd = s[0], s[1], s[2:22], s[22:]
        phi = np.sin(n * np.pi * v * t / length)
        force = kv * (y - phi @ q)
        beam = -wn**2 * q + 2 / (m * length) * phi * force
        return np.concatenate([[yd, G - force / mv], qd, beam])

    t0 = (3.0 + 0.02) / v           # load centre 0.02 m behind the leading wheelset
    t = out["time"][(out["time"] >= t0) & (out["time"] <= t0 + length / v)]
    s0 = np.zeros(42)
    s0[0] = mv * G / kv
    sol = solve_ivp(rhs, (0, length / v), s0, t_eval=t - t0, method="DOP853", rtol=1e-10,
                    atol=1e-13)
    ref_defl = np.sin(n * np.pi / 2) @ sol.y[2:22]
    ref_acc = np.array([rhs(ti, si)[1] for ti, si in zip(sol.t, sol.y.T, strict=True)])
    sel = np.isin(out["time"], t)
    defl = out["bridge_midspan_deflection"][sel, 0]
    acc = out["carbody_vertical_acceleration"][sel, 0]
    assert np.max(np.abs(defl - ref_defl)) < 0.02 * np.max(np.abs(ref_defl))
    assert np.max(np.abs(acc - ref_acc)) < 0.05 * np.max(np.abs(ref_acc))


def test_static_girder_deflection_and_wheel_loads_by_hand():
    cfg = copy.deepcopy(CONFIG)
    cfg["train"]["composition"] = ["tractor", "trailer"]
    cfg["simulation"]["start_before_bridge"] = -60.0      # leading wheelset at x = 60 m
    model = build_model(cfg)
    u, z, force = static_equilibrium(model, np.zeros(8), np.zeros(8))
    types = cfg["train"]["vehicle_types"]
    axle = np.repeat([G * (t["mw"] + t["Mt"] / 2 + t["Mc"] / 4)
                      for t in (types["tractor"], types["trailer"])], 4)
    np.testing.assert_allclose(force.sum(axis=1), axle, rtol=1e-9)
    np.testing.assert_allclose(force[:, 0], force[:, 1], rtol=1e-12)
    total = sum(G * (t["Mc"] + 2 * t["Mt"] + 4 * t["mw"])
                for t in (types["tractor"], types["trailer"]))
    assert force.sum() == pytest.approx(total, rel=1e-9)
    # hand calculation: point loads on simply supported spans, w(L/2) = P a (3L^2 - 4a^2)/(48 EI)
    length, ei = cfg["bridge"]["span_length"], cfg["bridge"]["E"] * cfg["bridge"]["I"]
    x = model.wheelset_positions(0.0)
    expected = np.zeros(3)
    for xi, p in zip(x, axle, strict=True):
        span = int(xi // length)
        a = xi - span * length
        a = min(a, length - a)
        if 0 <= span < 3:
            expected[span] += p * a * (3 * length**2 - 4 * a**2) / (48 * ei)
    got = u[model.midspan_dofs]
    assert np.max(np.abs(got - expected)) < 0.01 * np.max(expected)


def test_static_response_matches_girder_influence_line():
    # Hand calculation: the axle loads g (mw + Mt/2 + Mc/4) as point loads on simply
    # supported spans, w(L/2) = P a (3L^2 - 4a^2) / (48 EI) for a load a from the nearer
    # support. The track spreads each load over a few sleepers and adds its own
    # compliance between rail and girder, which does not reach the girder: 1 % of the
    # peak, as for static_equilibrium above.
    cfg = copy.deepcopy(CONFIG)
    cfg["train"]["composition"] = ["tractor", "trailer"]
    model = build_model(cfg)
    length, ei = cfg["bridge"]["span_length"], cfg["bridge"]["E"] * cfg["bridge"]["I"]
    types = cfg["train"]["vehicle_types"]
    axle = np.repeat([G * (t["mw"] + t["Mt"] / 2 + t["Mc"] / 4)
                      for t in (types["tractor"], types["trailer"])], 4)
    front = np.linspace(-20.0, 3 * length + model.offsets.max() + 20.0, 301)
    got = static_response(model, front)["bridge_midspan_deflection"]
    expected = np.zeros((front.size, 3))
    for i, x0 in enumerate(front):
        for xi, p in zip(x0 - model.offsets, axle, strict=True):
            span = int(xi // length)
            a = xi - span * length
            if 0 <= span < 3:
                a = min(a, length - a)
                expected[i, span] += p * a * (3 * length**2 - 4 * a**2) / (48 * ei)
    assert got.shape == (front.size, 3)
    assert np.max(np.abs(got - expected)) < 0.01 * np.max(expected)
    assert np.max(got) == pytest.approx(np.max(expected), rel=0.01)
    # same linear problem as the static equilibrium of the run's first step (level
    # wheelsets on a smooth rail: the wheel loads are the static ones)
    u, _, _ = static_equilibrium(model, np.zeros(8), np.zeros(8))
    start = static_response(model, [model.x_start])["bridge_midspan_deflection"][0]
    np.testing.assert_allclose(start, u[model.midspan_dofs], rtol=1e-6, atol=1e-12)
    with pytest.raises(ValueError, match="on the rail"):
        static_response(model, [1e4])
    with pytest.raises(ValueError, match="finite"):
        static_response(model, [np.nan])


def test_wheel_loads_stay_static_on_smooth_track_at_low_speed():
    # 20 km/h on the smooth subgrade (first 0.3 s): within 0.5 % of g (mw + Mt/2 + Mc/4) / 2
    out = simulate(build_model(small_config(**{"train.speed_kmh": 20.0})), None, None)
    t = CONFIG["train"]["vehicle_types"]["tractor"]
    wheel = G * (t["mw"] + t["Mt"] / 2 + t["Mc"] / 4) / 2
    early = out["wheel_rail_normal_force"][out["time"] < 0.3]
    assert np.max(np.abs(early / wheel - 1)) < 0.005
    assert np.all(out["wheel_lift"] == 0)


def uneven(x):
    left = 2e-3 * np.sin(2 * np.pi * x / 15) + 0.4e-3 * np.sin(2 * np.pi * x / 4 + 1.0)
    right = 2e-3 * np.sin(2 * np.pi * x / 15 + 0.3) + 0.4e-3 * np.sin(2 * np.pi * x / 3 + 2.0)
    return {"vertical_left": left, "vertical_right": right}


def peaks(out):
    return np.array([np.max(np.abs(out["bridge_midspan_deflection"])),
                     np.max(np.abs(out["carbody_vertical_acceleration"])),
                     np.max(out["wheel_rail_normal_force"])])


def test_halving_the_time_step_changes_peaks_below_one_percent():
    x = np.arange(-80.0, 120.0, 0.25)
    res = []
    for dt in (1e-3, 5e-4):
        cfg = small_config(**{"train.composition": ["tractor", "trailer"], "simulation.dt": dt,
                              "simulation.output_every": 1})
        res.append(peaks(simulate(build_model(cfg), x, uneven(x))))
    assert np.max(np.abs(res[1] / res[0] - 1)) < 0.01


def test_contact_iteration_converges_and_is_deterministic():
    x = np.arange(-80.0, 120.0, 0.25)
    base = small_config()
    model = build_model(base)
    a = simulate(model, x, uneven(x))
    b = simulate(model, x, uneven(x))
    for key in a:
        assert np.array_equal(a[key], b[key])
    assert a["contact_iterations"][1:].max() <= 3
    tight = build_model(small_config(**{"simulation.contact_tolerance": 1e-12}))
    c = simulate(tight, x, uneven(x))
    scale = np.max(np.abs(a["wheel_rail_normal_force"]))
    change = np.abs(a["wheel_rail_normal_force"] - c["wheel_rail_normal_force"])
    assert np.max(change) < 1e-7 * scale
    with pytest.raises(SimulationDiverged, match="did not converge"):
        simulate(build_model(small_config(**{"simulation.max_iterations": 1})), x, uneven(x))


def test_wheel_lift_gives_zero_force_and_is_reported():
    x = np.arange(-80.0, 120.0, 0.25)
    left = 8e-3 * np.sin(2 * np.pi * x / 3.0)
    out = simulate(build_model(small_config()), x, {"vertical_left": left, "vertical_right": left})
    f = out["wheel_rail_normal_force"]
    assert np.all(f >= 0) and np.any(f == 0)
    np.testing.assert_array_equal(out["wheel_lift"], np.sum(f == 0, axis=0))
    assert out["wheel_lift"].sum() > 0


def test_resonance_peak_near_f1_d_over_i():
    # 8 cars on one span: the first resonance v = f1 d (i = 1) within 5 %
    speeds = np.arange(380.0, 501.0, 15.0)
    peak = []
    for kmh in speeds:
        cfg = small_config(**{"train.composition": CONFIG["train"]["composition"],
                              "train.speed_kmh": float(kmh), "simulation.start_before_bridge": 2.0,
                              "simulation.dt": 1e-3, "track.margin": 5.0})
        out = simulate(build_model(cfg), None, None)
        peak.append(np.max(out["bridge_midspan_deflection"]))
    i = int(np.argmax(peak))
    assert 0 < i < len(speeds) - 1
    c = np.polyfit(speeds[i - 1:i + 2], peak[i - 1:i + 2], 2)
    v_peak = -c[1] / (2 * c[0]) / 3.6
    v_res = f1(CONFIG["bridge"]) * CONFIG["train"]["vehicle_types"]["tractor"]["L"]
    assert abs(v_peak / v_res - 1) < 0.05


def test_results_equal_the_case_stored_before_the_model_split():
    # tests/data/planar_reference.npz was written by the solver before it moved into
    # ttbpdem.models.planar (2 cars, one span, four-harmonic rails), on another machine.
    # Its responses (not x and the rails) were regenerated when the girders' Rayleigh
    # damping was fitted to the coupled modes (ttbpdem.damping.coupled_rayleigh: 5 % in
    # the first two bridge modes, 4.845 % and 4.960 % before): with the old coefficients
    # put back the new code gave the stored arrays bit for bit, so the damping is all
    # that moved them, by (of each peak) deck deflection 0.25 %, deck acceleration 1.6 %,
    # car-body displacement 1e-6, acceleration 0.19 %, wheel/rail force 0.005 %.
    # A refactor's bit-identity is checked on one machine by benchmarks/bit_identity.py,
    # not here: this file only guards the physics, at a tolerance that survives another
    # CPU's floating point. BLAS kernels and summation orders differ between processors
    # (the vehicles' inverses, the girders' modes), by about 1e-16 relative; the run
    # carries that to 2e-12 of each peak (measured on an AMD EPYC with
    # OPENBLAS_CORETYPE=Haswell, Zen or Sandybridge against the file's SkylakeX), hence
    # 1e-9 of the peak. The car-body acceleration loses more: it is the Newmark
    # difference of a displacement from the unloaded vehicle (0.27 m, the static
    # settlement) whose peak is 0.064 m s-2, so the same rounding is 1.4e-8 of its
    # peak, hence 1e-7 (6e-9 m s-2). Both far below any physical effect (the smallest
    # change above: 1e-6).
    ref = np.load(Path(__file__).parent / "data" / "planar_reference.npz")
    cfg = small_config(**{"train.composition": ["tractor", "trailer"]})
    out = simulate(build_model(cfg), ref["x"], {"vertical_left": ref["vertical_left"],
                                                 "vertical_right": ref["vertical_right"]})
    for key in ("time", "bridge_midspan_deflection", "bridge_midspan_acceleration",
                "carbody_vertical_displacement", "carbody_vertical_acceleration",
                "wheel_rail_normal_force", "wheel_lift"):
        tol = 1e-7 if key == "carbody_vertical_acceleration" else 1e-9
        np.testing.assert_allclose(out[key], ref[key], rtol=0,
                                   atol=tol * np.max(np.abs(ref[key])), err_msg=key)


def long_wave(x):
    """A 2 mm, 15 m wave faded in over 20 m from x = -5 m: smooth where the train starts."""
    fade = np.clip((x + 5.0) / 20.0, 0.0, 1.0)
    left = 2e-3 * np.sin(2 * np.pi * x / 15) * (3 * fade**2 - 2 * fade**3)
    return {"vertical_left": left, "vertical_right": left}


def test_rigid_contact_matches_a_stiff_hertz_contact():
    # Hertz with a 100 times stiffer contact (G / 100), integrated at dt = 2e-5 s (omega dt
    # 0.2), against rigid contact at dt = 1e-4 s: two cars on one span, smooth and over a
    # 15 m wave. Measured, largest difference over the run in % of the peak, smooth /
    # wave: deck deflection 0.003 / 2.1 (the wave leaves the deck vibrating at f1, 0.02 mm
    # apart, after the train), car-body displacement 0.0004 / 0.001, car-body acceleration
    # 0.14 / 0.8, wheel/rail force 2.6 / 5.6 (the stiff Hertz contact rings at sleeper
    # passing, +-4 kN, which rigid contact cannot).
    x = np.arange(-80.0, 150.0, 0.05)
    cfg = small_config(**{"train.composition": ["tractor", "trailer"],
                          "simulation.output_every": 10})
    stiff = build_model({**cfg, "simulation": {**cfg["simulation"], "dt": 2e-5,
                                               "output_every": 50}})
    stiff = dataclasses.replace(stiff, hertz_G=stiff.hertz_G / 100)
    rigid = build_model({**cfg, "simulation": {**cfg["simulation"], "dt": 1e-4,
                                               "contact": "rigid"}})
    for rails in (None, long_wave(x)):
        a, b = simulate(stiff, x, rails), simulate(rigid, x, rails)
        np.testing.assert_allclose(b["time"], a["time"], rtol=0, atol=1e-9)
        for key, tol in (("bridge_midspan_deflection", 0.03),
                         ("carbody_vertical_displacement", 0.001),
                         ("carbody_vertical_acceleration", 0.015),
                         ("wheel_rail_normal_force", 0.07)):
            error = np.max(np.abs(b[key] - a[key])) / np.max(np.abs(a[key]))
            assert error < tol, key
        assert rigid.rigid_contact and b["wheel_lift"].sum() == 0


def test_contact_step_by_hand_and_the_chatter_warning():
    # Default tractor wheelset: load P = 156.96 kN, each wheel P/2 compressed by
    # dz0 = G (P/2)^(2/3), stiffness 1.5 (P/2) / dz0; omega = sqrt(2 k / 2400 kg).
    g = float(hertz_coefficient(0.46))
    p = (48000 + 2 * 3200 + 4 * 2400) / 4 * G
    k = 1.5 * (p / 2) / (g * (p / 2) ** (2 / 3))
    assert contact_step(np.array([g]), np.array([p]), np.array([2400.0]), 1e-3)[0] == (
        pytest.approx(np.sqrt(2 * k / 2400) * 1e-3, rel=1e-12))
    assert 1.0 < np.sqrt(2 * k / 2400) * 1e-3 < CONTACT_STEP_MAX       # 1.02: no warning
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        build_model(small_config())
    # a 100 times lighter wheelset: omega dt 9.94 (its load is 1.5 % lower; about the
    # chatter of a 100 times stiffer contact); the warning names omega dt, the bound and
    # both remedies
    light = small_config()
    light["train"]["vehicle_types"]["tractor"]["mw"] = 24.0
    with pytest.warns(ContactChatterWarning, match=r"omega dt = 9\.94 > 2\.0 .* "
                                                   r"simulation\.dt <= 0\.0002 s or "
                                                   r"simulation\.contact: rigid"):
        build_model(light)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        build_model({**light, "simulation": {**light["simulation"], "dt": 1.5e-4}})
        build_model({**light, "simulation": {**light["simulation"], "contact": "rigid"}})


def test_chattering_contact_reports_its_lift_offs():
    # the case: a 1000 times stiffer contact at dt = 1e-3 s (omega dt 32) on the
    # test track: spurious lift-offs, every one counted in wheel_lift (none at the
    # default stiffness)
    x = np.arange(-80.0, 120.0, 0.25)
    model = build_model(small_config())
    assert simulate(model, x, uneven(x))["wheel_lift"].sum() == 0
    stiff = dataclasses.replace(model, hertz_G=model.hertz_G / 1000)
    out = simulate(stiff, x, uneven(x))
    lifted = np.sum(out["wheel_rail_normal_force"] <= 0, axis=0)
    np.testing.assert_array_equal(out["wheel_lift"], lifted)
    assert out["wheel_lift"].sum() > 100


def test_rigid_contact_is_refused_by_the_spatial_model():
    with pytest.raises(ConfigError, match=r"simulation\.contact must be one of \['hertz'\] "
                                          r"for simulation\.model 'spatial'"):
        load_config(overrides={"simulation": {"model": "spatial", "contact": "rigid"}})

"""Spatial bridge (ttbpdem.bridge3d): Table 1 of Yu & Mao (2017), closed-form checks."""

import copy

import numpy as np
import pytest

from ttbpdem.bridge import simply_supported_frequency
from ttbpdem.bridge3d import bridge_modes, deck_attachment, deck_named_modes, spatial_bridge
from ttbpdem.config import ConfigError
from ttbpdem.models import get
from ttbpdem.modes import model_modes

from configs import planar_config

BRIDGE = planar_config()["bridge"]

#: Yu & Mao (2017) Table 1: frequency (Hz) and what the name must say. The paper's
#: "Beam, longitudinal bending" of mode 5 is bending in the longitudinal (vertical)
#: plane: the first vertical bending mode, near the 4.95 Hz of the span alone.
TABLE_1 = [(2.731, ("pier/beam", "longitudinal")), (3.711, ("lateral", "symmetric")),
           (4.061, ("lateral", "asymmetric")), (5.026, ("lateral", "symmetric")),
           (5.139, ("vertical",))]


def _bridge(**spatial):
    """The config's bridge with ``spatial`` merged one level down (``pier={...}``)."""
    b = copy.deepcopy(BRIDGE)
    for key, value in spatial.items():
        if isinstance(value, dict):
            b["spatial"][key].update(value)
        else:
            b["spatial"][key] = value
    return b


def _single_span(**spatial):
    """One prismatic span on practically rigid bearings on the ground, one end sliding:
    the simply supported beam of the closed forms (fork supports for the torsion)."""
    spatial = {"bearing": {"sliding_end": "right", "vertical_stiffness": 1e13,
                           "lateral_stiffness": 1e13}} | spatial
    b = _bridge(taper_length=0.0, pier={"rigid": True}, **spatial)
    b["n_spans"] = 1
    return b


def test_table1_frequencies_and_mode_names():
    # Yu & Mao (2017) Table 1, 3 x 32 m on piers: each within 10 %, named the same way
    modes = bridge_modes(spatial_bridge(BRIDGE), 5)
    for f, name, (paper, words) in zip(modes.frequency, modes.description, TABLE_1,
                                       strict=True):
        assert abs(f / paper - 1) < 0.10, (f, paper, name)
        assert all(w in name.split() for w in words), (name, words)
    # the lateral modes are lateral: nearly all their kinetic energy
    assert np.all(modes.energy[1:4, 1] > 0.9)
    assert modes.energy[0, 0] > 0.99 and modes.energy[4, 2] > 0.99


def test_single_span_vertical_frequency_matches_closed_form():
    # f1 = pi / (2 L^2) sqrt(E Iy / m) = 4.95 Hz with the paper-case deck mass
    # (reference/paper-case.yaml: 36.3 t/m, Iy = 10.95 m4), within 0.5 %
    b = _single_span()
    exact = simply_supported_frequency(b["E"] * b["spatial"]["mid_section"]["Iy"],
                                       b["mass_per_length"], b["span_length"], 1)
    assert exact == pytest.approx(4.95, abs=0.01)
    modes = bridge_modes(spatial_bridge(b), 6)
    vertical = [f for f, d in zip(modes.frequency, modes.description, strict=True)
                if "vertical" in d]
    assert abs(vertical[0] / exact - 1) < 0.005


def test_eccentric_point_load_deflection_and_twist():
    # P at mid-span on the rail level, e = 2.5 m off the axis: deflection P L^3 / (48 E Iy)
    # and twist T L / (4 G It) with T = P e (fork supports), relative to the supports
    b = _single_span()
    model = spatial_bridge(b)
    p, length = 1.0e5, b["span_length"]
    dofs, w = deck_attachment(model, length / 2, model.track_eccentricity, model.rail_height)
    force = np.zeros(model.n_dofs)
    force[dofs] -= p * w[2]                                  # downwards
    u = np.linalg.solve(model.stiffness.toarray(), force)
    nodes = model.girder_nodes[0]
    ends, mid = nodes[[0, -1]], nodes[len(nodes) // 2]
    deflection = u[model.dof(mid, "uz")] - u[model.dof(ends, "uz")].mean()
    twist = u[model.dof(mid, "rx")] - u[model.dof(ends, "rx")].mean()
    sec = b["spatial"]["mid_section"]
    expected_w = -p * length**3 / (48 * b["E"] * sec["Iy"])
    expected_t = -p * model.track_eccentricity * length / (4 * sec["GIt"])
    assert deflection / expected_w - 1 == pytest.approx(0.0, abs=1e-6)
    assert twist / expected_t - 1 == pytest.approx(0.0, abs=1e-6)


def test_attachment_follows_a_rigid_rotation():
    # a roll theta of the whole girder moves the point (0, e, h) by (0, -theta h, theta e)
    model = spatial_bridge(BRIDGE)
    u = np.zeros(model.n_dofs)
    theta = 1e-3
    u[model.dof(model.girder_nodes.ravel(), "rx")] = theta
    for x in (0.0, 7.3, 32.0, 50.1, 96.0):
        dofs, w = deck_attachment(model, x, 2.5, 1.8)
        assert w @ u[dofs] == pytest.approx([0.0, -theta * 1.8, theta * 2.5], abs=1e-15)
    # a pitch rotation about y with the matching vertical deflection: the point moves
    # along x by theta h (u = ry z)
    u[:] = 0.0
    nodes = model.girder_nodes[1]
    u[model.dof(nodes, "ry")] = theta
    u[model.dof(nodes, "uz")] = -theta * (model.node_xyz[nodes, 0] - 32.0)
    dofs, w = deck_attachment(model, 40.0, 0.0, 1.8)
    assert w @ u[dofs] == pytest.approx([theta * 1.8, 0.0, -theta * 8.0], rel=1e-12)
    assert deck_attachment(model, -1.0, 0.0, 0.0)[0].size == 0
    assert deck_attachment(model, 96.5, 0.0, 0.0)[0].size == 0


def test_lateral_moving_force_matches_fryba():
    # Fryba (1999), Vibration of Solids and Structures under Moving Loads, 3rd ed.,
    # Eq. (1.29) undamped: v(x, t) = v0 sum_j [sin(j w t) - (alpha / j) sin(w_j t)]
    # sin(j pi x / L) / (j^2 (j^2 - alpha^2)), w = pi c / L, alpha = w / w_1,
    # v0 = 2 F L^3 / (pi^4 E Iz); lateral bending, within 1 % of the static deflection.
    # A longitudinally fixed bearing pair clamps the girder's lateral slope (its couple
    # at +-half_spacing), so here both ends slide (a 1 N/m spring keeps K regular)
    b = _single_span(bearing={"sliding_end": "right", "vertical_stiffness": 1e13,
                              "lateral_stiffness": 1e13, "longitudinal_stiffness": 1.0})
    b["damping_ratio"] = 0.0
    model = spatial_bridge(b)
    k, m = model.stiffness.toarray(), model.mass.toarray()
    length, speed, force = b["span_length"], 100.0, 1.0e5
    ei = b["E"] * b["spatial"]["mid_section"]["Iz"]
    mass = b["mass_per_length"]
    dt, n_steps = 2.0e-4, int(round(length / 100.0 / 2.0e-4))
    mid = model.dof(model.girder_nodes[0, len(model.girder_nodes[0]) // 2], "uy")

    def load(t):
        f = np.zeros(model.n_dofs)
        dofs, w = deck_attachment(model, min(speed * t, length), 0.0, 0.0)
        f[dofs] += force * w[1]
        return f

    # Newmark average acceleration
    beta, gamma = 0.25, 0.5
    eff = m / (beta * dt**2) + k
    lu = np.linalg.inv(eff)
    x, v, a = np.zeros(model.n_dofs), np.zeros(model.n_dofs), np.zeros(model.n_dofs)
    fe = np.zeros(n_steps + 1)
    for n in range(1, n_steps + 1):
        rhs = load(n * dt) + m @ (x / (beta * dt**2) + v / (beta * dt) + (0.5 / beta - 1) * a)
        x_new = lu @ rhs
        a_new = (x_new - x) / (beta * dt**2) - v / (beta * dt) - (0.5 / beta - 1) * a
        v = v + dt * ((1 - gamma) * a + gamma * a_new)
        x, a = x_new, a_new
        fe[n] = x[mid]
    t = dt * np.arange(n_steps + 1)
    omega = np.pi * speed / length
    w1 = np.pi**2 / length**2 * np.sqrt(ei / mass)
    alpha = omega / w1
    j = np.arange(1, 60)[:, None]
    wj = j**2 * w1
    exact = (2 * force * length**3 / (np.pi**4 * ei)
             * np.sum(np.sin(j * np.pi / 2) * (np.sin(j * omega * t) - alpha / j
                                                * np.sin(wj * t))
                      / (j**2 * (j**2 - alpha**2)), axis=0))
    static = force * length**3 / (48 * ei)
    assert np.max(np.abs(fe - exact)) < 0.01 * static
    assert np.max(exact) > 0.9 * static                      # the force did cross


def test_rayleigh_gives_the_configured_modes_the_damping_ratio():
    model = spatial_bridge(BRIDGE)
    modes = bridge_modes(model, 5)
    for i in (0, 4):                                       # rayleigh_modes [1, 5]
        phi = modes.shape[i]
        zeta = phi @ (model.damping @ phi) / (2 * 2 * np.pi * modes.frequency[i])
        assert zeta == pytest.approx(BRIDGE["damping_ratio"], rel=1e-6)


def test_pier_layouts_and_bad_values():
    assert spatial_bridge(BRIDGE).pier_nodes.shape[0] == 4
    assert spatial_bridge(_bridge(pier={"abutments": True})).pier_nodes.shape[0] == 2
    assert spatial_bridge(_bridge(pier={"rigid": True})).pier_nodes.size == 0
    with pytest.raises(ValueError, match="taper_length"):
        spatial_bridge(_bridge(taper_length=17.0))
    with pytest.raises(ValueError, match="mass_per_length"):
        spatial_bridge(BRIDGE, track_mass_per_length=2e4)
    with pytest.raises(ConfigError, match="bridge.spatial.bearing"):
        planar_config(overrides={"bridge": {"spatial": {"bearing": {"kbbz": 1e9}}}})
    with pytest.raises(ConfigError, match="sliding_end"):
        planar_config(overrides={"bridge": {"spatial": {"bearing": {"sliding_end": "both"}}}})


def test_coupled_modes_on_the_3d_bridge_are_named_as_the_bridges_own(default_contact_table):
    # one 3D span on its piers under the spatial model's track: the coupled model's 6
    # lowest modes are the bridge's 6 lowest, each with > 90 % of its kinetic energy in
    # the girders (all six DOFs of their nodes), named as the bridge alone names its own
    # (describe_mode); the plain track-bridge modes are the same modes
    config = planar_config(overrides={
        "train": {"composition": ["tractor"]},
        "bridge": {"n_spans": 1, "spatial": {"enabled": True}},
        "simulation": {"model": "spatial", "start_before_bridge": 30.0},
        "responses": {"carbody3_displacement": None, "carbody4_acceleration": None}})
    model = get("spatial").build(config, default_contact_table)
    named = deck_named_modes(model, 6)
    assert sorted(named.description) == sorted(bridge_modes(model.deck, 6).description)
    assert named.description[0] == "pier/beam longitudinal"
    assert np.all(named.energy[:, :-1].sum(axis=1) > 0.9)
    np.testing.assert_array_equal(named.frequency, model_modes(model, 6).frequency)


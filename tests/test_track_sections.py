"""Section stacks: the supports on the bridge take the stack of ``track.bridge`` merged over
the subgrade's ``track`` (:func:`ttbpdem.track.support_stacks`), in both models.

Reference: Hetenyi M. (1946), Beams on Elastic Foundation, University of Michigan Press
(the Winkler beam); Clough R.W., Penzien J. (1993), Dynamics of Structures, Eq. (18-14).
"""

import copy

import numpy as np
import pytest

from ttbpdem.config import ConfigError
from ttbpdem.linalg import envelope_solve
from ttbpdem.models import planar, spatial
from ttbpdem.models.spatial.rails import gather, rail_points, spread
from ttbpdem.modes import model_modes
from ttbpdem.totals import deck_masses
from ttbpdem.track import section_track, support_positions, support_stacks

from configs import planar_config

#: A ballasted stack for the bridge (Zhai, Wang & Lin 2004, as config/ballasted-track.yaml
#: gives it): rail pad, half sleeper on the ballast spring, ballast on the deck spring.
BALLAST = {"fastener": {"stiffness": 7.8e7, "damping": 5.0e4},
           "layers": [{"name": "sleeper", "mass": 125.5, "stiffness": 1.8e8, "damping": 5.88e4},
                      {"name": "ballast", "mass": 405.7, "stiffness": 6.5e7,
                       "damping": 3.1e4}]}


def config(model="planar", track=None, bridge=None, start=10.0):
    """One tractor on one 32 m span of the default slab track; ``track`` and ``bridge``
    merged into their sections."""
    return planar_config(overrides={
        "train": {"composition": ["tractor"]}, "bridge": {"n_spans": 1, **(bridge or {})},
        "track": {"margin": 10.0, **(track or {})},
        "simulation": {"start_before_bridge": start, "lateral_ramp": min(start, 20.0),
                       "model": model},
        "responses": {"carbody3_displacement": None, "carbody4_acceleration": None}})


def build(cfg, table):
    if cfg["simulation"]["model"] == "spatial":
        return spatial.build_model(cfg, table)
    return planar.build_model(cfg)


def test_the_bridge_override_merges_fastener_keys_and_replaces_the_layers():
    track = planar_config()["track"]
    bridge = section_track({**track, "bridge": {"fastener": {"stiffness": 7.0e7},
                                                "layers": BALLAST["layers"]}}, "bridge")
    assert bridge["fastener"] == {**track["fastener"], "stiffness": 7.0e7}
    assert bridge["layers"] == BALLAST["layers"]
    assert "bridge" not in bridge and bridge["rail"] == track["rail"]
    only_layers = section_track({**track, "bridge": {"layers": BALLAST["layers"]}}, "bridge")
    assert only_layers["fastener"] == track["fastener"]
    for override in (None, {}):
        assert section_track({**track, "bridge": override}, "bridge") == track
    assert section_track({**track, "bridge": BALLAST}, "subgrade") == track


def test_supports_on_the_spans_take_the_bridge_stack_both_ends_included():
    # 3 x 10 m spans, supports every 0.1 m: 0 <= x <= 30 (301 supports, the ends within
    # rounding of k * 0.1) have the bridge's two layers, the others the slab
    track = {**planar_config()["track"], "bridge": BALLAST}
    xs = support_positions(-2.0, 32.0, 0.1)
    stacks = support_stacks(track, xs, 30.0, n_rails=2)
    bridge = np.array([s.section == "bridge" for s in stacks])
    assert bridge.sum() == 301
    np.testing.assert_allclose(xs[bridge][[0, -1]], [0.0, 30.0], atol=1e-12)
    assert all(s.n_layers == (2 if b else 1) for s, b in zip(stacks, bridge, strict=True))
    assert stacks[int(np.argmax(bridge))].stiffness[0] == 2 * 7.8e7  # planar: both rails


@pytest.mark.parametrize("model", ["planar", "spatial"])
def test_a_bridge_stack_equal_to_the_subgrade_one_changes_no_bit(model, default_contact_table):
    # every array of the built model, and for the planar model a run's responses
    plain = config(model)
    same = config(model, track={"bridge": {"fastener": plain["track"]["fastener"],
                                           "layers": plain["track"]["layers"]}})
    a, b = build(plain, default_contact_table), build(same, default_contact_table)
    for key, value in vars(a).items():
        other = vars(b)[key]
        if isinstance(value, tuple):
            assert all(np.array_equal(u, v) for u, v in zip(value, other, strict=True)), key
        else:
            assert np.array_equal(value, other), key
    if model == "planar":
        x = np.arange(-40.0, 80.0, 0.25)
        rails = {"vertical_left": 1e-3 * np.sin(x / 3.0), "vertical_right": np.zeros_like(x)}
        out_a, out_b = planar.simulate(a, x, rails), planar.simulate(b, x, rails)
        for key in out_a:
            assert np.array_equal(out_a[key], out_b[key]), key


def _winkler(stack, rail_ei, spacing, load):
    """Rail deflection under a point load on the Winkler beam of a stack (per rail):
    ``w = P beta / (2 k)``, ``k`` the stack's springs in series per metre."""
    k = 1.0 / sum(1.0 / s for s in stack) / spacing
    beta = (k / (4.0 * rail_ei)) ** 0.25
    return load * beta / (2.0 * k)


def _springs(track):
    return [track["fastener"]["stiffness"]] + [lay["stiffness"] for lay in track["layers"]]


def test_planar_rail_deflection_on_each_section_is_its_own_winkler_beam():
    # a 100 kN wheelset load at x = -30 m (slab subgrade) and at mid-span (ballast on the
    # deck) against the Winkler beam of that section's stack, both rails lumped (per
    # rail: half the load); on the bridge the rail's deflection less the girder's under
    # it (the girder, 16 times the Winkler length 1/beta long, is a flat foundation to
    # 1e-5). Discrete supports at 0.625 m (beta s = 0.85 slab, 0.72 ballast) make the
    # track softer between supports and stiffer over one: measured -0.50 % on the slab
    # (load over a support), -1.00 % on the ballast (0.6 of a bay from one); tolerance
    # 1.5 % (tests/test_track.py's Winkler test). The section boundary 16 m away moves
    # nothing: the bridge's rail deflects as that of a line ballasted throughout (1e-9)
    cfg = config(track={"bridge": BALLAST}, start=60.0)
    model = planar.build_model(cfg)
    tr = cfg["track"]
    ei = tr["rail"]["E"] * tr["rail"]["I"]

    def deflection(model, x):
        dofs, shape = planar.rail_operator(model, np.array([x]))
        u = planar.static_track(model, np.array([x]), np.array([1.0e5]))
        return float(shape[0] @ u[dofs[0]]) - (u[model.midspan_dofs[0]] if x > 0 else 0.0)

    for x, section in ((-30.0, tr), (16.0, section_track(tr, "bridge"))):
        closed = _winkler(_springs(section), ei, tr["support_spacing"], 0.5e5)
        assert deflection(model, x) == pytest.approx(closed, rel=0.015), x
    ballasted = planar.build_model(config(track=BALLAST, start=60.0))
    assert deflection(model, 16.0) == pytest.approx(deflection(ballasted, 16.0), rel=1e-9)


def test_spatial_rail_deflection_on_each_section_is_its_own_winkler_beam(default_contact_table):
    # the same on the spatial model's left rail (50 kN down, its own stack per rail); on
    # the subgrade the right rail stays (rails on separate stacks); measured -0.50 % and
    # -1.00 % as in the planar model
    cfg = config("spatial", track={"bridge": BALLAST}, start=60.0)
    model = spatial.build_model(cfg, default_contact_table)
    tr = cfg["track"]
    ei = tr["rail"]["E"] * tr["rail"]["I"]
    for x, section in ((-30.0, tr), (16.0, section_track(tr, "bridge"))):
        e, xi, h = rail_points(model, np.array([x]))
        f = np.zeros(model.n_dofs)
        load = np.zeros(10)
        spread(np.array([0.0, -5.0e4, 0.0]), h[0], float(xi[0]), load)
        np.add.at(f, model.rail_dofs[0, e[0]], load)
        envelope_solve(*model.static, f)
        out = np.zeros(3)
        gather(f, model.rail_dofs[0, e[0]], h[0], float(xi[0]), out)
        closed = _winkler(_springs(section), ei, tr["support_spacing"], 5.0e4)
        girder = -f[model.midspan_dofs[0]] if x > 0 else 0.0
        assert -out[1] - girder == pytest.approx(closed, rel=0.015), x
        if x < 0:
            gather(f, model.rail_dofs[1, e[0]], h[0], float(xi[0]), out)
            assert abs(out[1]) < 1e-12 * closed


@pytest.mark.parametrize("model", ["planar", "spatial"])
def test_the_girders_carry_the_deck_less_the_bridge_stacks_track(model, default_contact_table):
    # a heavy ballast on the deck (1500 kg per rail and support) on the slab subgrade:
    # the girder beams get bridge.mass_per_length less the bridge's track, 2 (rail mass +
    # layer masses / spacing) = 5322.9 kg/m (the slab's is 1394.9 kg/m), and the span's
    # first frequency is the closed form with the whole deck mass (the track moves with
    # the girder): measured 4.9411 Hz (planar and spatial) against 4.9495 Hz, -0.17 %;
    # tolerance 0.5 % as tests/test_modes.py (had the girders kept the slab's track
    # subtracted, the span would be 10.8 % heavier, its frequency 5.0 % lower)
    heavy = copy.deepcopy(BALLAST)
    heavy["layers"][1]["mass"] = 1500.0
    cfg = config(model, track={"bridge": heavy})
    tr, b = cfg["track"], cfg["bridge"]
    track = 2 * (tr["rail"]["mass_per_length"]
                 + sum(lay["mass"] for lay in heavy["layers"]) / tr["support_spacing"])
    masses = deck_masses(cfg)
    assert masses["track_mass_per_length"].value == pytest.approx(track, rel=1e-12)
    assert masses["girder_mass_per_length"].value == pytest.approx(b["mass_per_length"] - track,
                                                                   rel=1e-12)

    def closed_form(mass):  # Clough & Penzien (1993), Eq. (18-14)
        return np.pi / (2 * b["span_length"]**2) * np.sqrt(b["E"] * b["I"] / mass)

    assert masses["girder_alone_frequencies"].value[0] == pytest.approx(
        closed_form(b["mass_per_length"] - track), rel=1e-12)
    modes = model_modes(build(cfg, default_contact_table), 6)
    first = list(modes.description).index("span 1 vertical bending 1")
    assert modes.frequency[first] == pytest.approx(closed_form(b["mass_per_length"]), rel=5e-3)


@pytest.mark.parametrize(("override", "names"), [
    ({"fastner": {"stiffness": 7.0e7}}, ["'track.bridge'", "fastner"]),
    ({"fastener": {"stiffness": -1.0}}, ["'track.bridge.fastener.stiffness'", "> 0"]),
    ({"fastener": {"rail": {}}}, ["'track.bridge.fastener'", "rail"]),
    ({"layers": [{"name": "ballast", "mass": 405.7, "stiffness": 6.5e7}]},
     ["'track.bridge.layers.0'", "damping"]),
    ({"layers": {"name": "ballast"}}, ["'track.bridge.layers'", "wrong type"]),
    ({"support_spacing": 0.6}, ["'track.bridge'", "support_spacing"]),
])
def test_the_schema_refuses_a_malformed_bridge_override_naming_the_key(override, names):
    with pytest.raises(ConfigError) as err:
        config(track={"bridge": override})
    for name in names:
        assert name in str(err.value)


def test_a_bridge_stack_heavier_than_the_deck_is_refused_at_validation():
    heavy = copy.deepcopy(BALLAST)
    heavy["layers"][1]["mass"] = 20000.0
    with pytest.raises(ConfigError, match="bridge.mass_per_length"):
        config(track={"bridge": heavy})


def test_the_commented_example_of_config_yaml_is_a_valid_override_shown_by_show_config():
    # config/config.yaml's commented track.bridge, uncommented, validates; the totals
    # show-config prints give the bridge's stack per track beside the subgrade's
    import yaml

    from ttbpdem.config import default_config_path
    from ttbpdem.totals import model_totals

    lines = default_config_path().read_text().splitlines()
    start = lines.index(next(line for line in lines if line.startswith("  # bridge:")))
    block = [lines[start]] + [line for line in lines[start + 1:]
                              if line.startswith("  #   ")]
    example = yaml.safe_load("\n".join(line.replace("# ", "", 1)[2:] for line in block))
    cfg = config(track=example)
    assert cfg["track"]["bridge"] == planar_config(overrides={"track": {"bridge": BALLAST}}
                                                 )["track"]["bridge"]
    totals = model_totals(cfg)["track"]
    assert list(totals["bridge"]) == [*list(totals)[:4], "layer_sleeper", "layer_ballast",
                                      "mass_per_length"]
    assert totals["bridge"]["layer_ballast"]["mass"].value == 2 * 405.7
    assert totals["bridge"]["fastener_stiffness"].value == 2 * 7.8e7
    assert totals["layer_slab"]["mass"].value == 2 * 398.0

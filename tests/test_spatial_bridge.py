"""The spatial model on the 3D bridge (bridge.spatial.enabled): attachment, static
twist of the eccentric deck, and consistency with the vertical girders."""

from __future__ import annotations

import numpy as np
import pytest

from ttbpdem.bridge3d import bridge_modes, deck_attachment, spatial_bridge
from ttbpdem.config import load_config
from ttbpdem.linalg import envelope_solve
from ttbpdem.models import spatial
from ttbpdem.models.spatial.rails import HEAD_HALF_WIDTH, rail_points, spread
from ttbpdem.track import bridge_track_mass

from configs import planar_config

BASE = {
    "train": {"composition": ["tractor"]},
    "bridge": {"n_spans": 1},
    "simulation": {"model": "spatial", "start_before_bridge": 30.0,
                   "contact_tolerance": 1.0e-6},
    "responses": {"carbody3_displacement": None, "carbody4_acceleration": None},
}


def _config(**bridge_spatial):
    return planar_config(overrides={**BASE, "bridge": {
        **BASE["bridge"], "spatial": {"enabled": True, **bridge_spatial}}})


def _static(model, config, front):
    """Track and bridge static displacements under the train's static wheel loads (as
    :func:`ttbpdem.models.spatial.static_response` loads them), leading wheelset at
    ``front``; also the wheels' positions and loads."""
    positions = front - model.offsets
    elem, xi, h = rail_points(model, positions)
    f = np.zeros(model.n_dofs)
    load = np.zeros(10)
    for k in range(positions.size):
        for side in range(2):
            spread(np.array([0.0, -0.5 * model.static_loads[k], 0.0]), h[k], float(xi[k]),
                   load)
            np.add.at(f, model.rail_dofs[side, elem[k]], load)
    envelope_solve(*model.static, f)
    return f, positions, 0.5 * model.static_loads


def test_eccentric_train_bends_and_twists_the_deck_as_its_loads_on_the_bridge_alone(
        default_contact_table):
    # the tractor's bogie over mid-span of a 32 m girder carrying the track at e = 2.5 m:
    # the coupled model's deck deflection and twist at mid-span against the 3D bridge
    # alone under the same wheel loads at the rails' deck points (Fig. 7's rigid arms;
    # the track between only spreads each load over a few sleepers): measured 0.03 %
    # and 0.57 %, tolerance 1 %; the twist turns towards the track's side
    cfg = _config()
    model = spatial.build_model(cfg, default_contact_table)
    front = 16.0 + 8.6875 + 1.25            # the front bogie centred over mid-span
    u, positions, loads = _static(model, cfg, front)
    deck = spatial_bridge(cfg["bridge"], bridge_track_mass(cfg["track"]))
    f = np.zeros(deck.n_dofs)
    offset = 0.5 * cfg["contact"]["gauge"] + HEAD_HALF_WIDTH
    for x, p in zip(positions, loads, strict=True):
        for sigma in (1.0, -1.0):
            dofs, w = deck_attachment(deck, float(x), deck.track_eccentricity + sigma * offset,
                                      deck.rail_height)
            f[dofs] -= p * w[2]
    alone = np.linalg.solve(deck.stiffness.toarray(), f)
    mid = deck.girder_nodes[0, deck.girder_nodes.shape[1] // 2]
    coupled = u[model.bridge_dofs]
    for name in ("uz", "rx"):
        dof = deck.dof(mid, name)
        assert coupled[dof] == pytest.approx(alone[dof], rel=0.01)
    assert coupled[deck.dof(mid, "uz")] < 0
    assert coupled[deck.dof(mid, "rx")] * deck.track_eccentricity < 0   # e > 0: left down


def test_centred_track_on_rigid_supports_gives_the_girders_responses(default_contact_table):
    # the 3D bridge made the planar girder (prismatic mid section, track centred on the
    # axis, rigid piers, stiff bearings, one end sliding) under the tractor on a
    # vertical irregularity: the deck deflection and the car body's vertical response
    # agree with the vertical girders' within 3 % of peak (measured 0.15 % and 2e-5 %);
    # nothing moves laterally (measured 3e-13 of the vertical, tolerance 1e-9)
    x = np.arange(-60.0, 120.0, 0.25)
    wave = 1.5e-3 * np.sin(2 * np.pi * x / 12.0)
    rails = {"vertical_left": wave, "vertical_right": wave,
             "lateral_left": np.zeros_like(x), "lateral_right": np.zeros_like(x)}
    girders = planar_config(overrides=BASE)
    plain = spatial.simulate(spatial.build_model(girders, default_contact_table), x, rails)
    cfg = _config(taper_length=0.0, track_eccentricity=0.0,
                  end_section=girders["bridge"]["spatial"]["mid_section"],
                  pier={"rigid": True},
                  bearing={"vertical_stiffness": 1e13, "lateral_stiffness": 1e13,
                           "longitudinal_stiffness": 1e13, "sliding_end": "right"})
    deck = spatial.simulate(spatial.build_model(cfg, default_contact_table), x, rails)
    for name in ("bridge_midspan_deflection", "carbody_vertical_displacement"):
        peak = np.max(np.abs(plain[name]))
        assert np.max(np.abs(deck[name] - plain[name])) < 0.03 * peak, name
    assert np.max(np.abs(deck["wheelset_lateral_displacement"])) < 1e-9 * np.max(
        np.abs(deck["bridge_midspan_deflection"]))


def test_coupled_modes_are_named_as_the_bridges_own(default_contact_table):
    # the default spatial model (config/config.yaml: three 3D spans on piers): its 8 lowest
    # modes (the model's modes(): bridge3d.deck_named_modes on the 3D bridge) are the
    # bridge's 8 lowest, named by the bridge's own naming from the deck
    # part of their shapes (before: "track", the girders taken from the mass graph,
    # which on the 3D deck holds the vertical DOFs only), each carrying > 90 % of its
    # kinetic energy in the girders. Paired in order of name with the bridge alone
    # carrying the whole deck mass (the track's included), as Table 1's model: the
    # vertical modes agree (measured 0.016 %: at these frequencies the track moves with
    # the deck), the longitudinal one too (the track moves with the deck along its axis;
    # 11 % high before its mass was kept on the deck's axial DOFs), and the lateral ones
    # are up to 3 % stiffer (measured +1.7 to +2.6 %: the rails' lateral bending runs on
    # past the abutments onto the ground)
    config = load_config()
    model = spatial.build_model(config, default_contact_table)
    coupled = spatial.MODEL.modes(model, 8)
    whole = bridge_modes(spatial_bridge(config["bridge"]), 8)
    assert coupled.description[0] == "pier/beam longitudinal"
    assert sorted(coupled.description) == sorted(bridge_modes(model.deck, 8).description)
    assert sorted(coupled.description) == sorted(whole.description)
    assert np.all(coupled.energy[:, :-1].sum(axis=1) > 0.9)
    for name in set(whole.description):
        ratio = (coupled.frequency[np.array(coupled.description) == name]
                 / whole.frequency[np.array(whole.description) == name])
        if "lateral" in name:
            np.testing.assert_array_less(1.0, ratio)
            np.testing.assert_array_less(ratio, 1.03)
        else:
            np.testing.assert_allclose(ratio, 1.0, rtol=1e-3)

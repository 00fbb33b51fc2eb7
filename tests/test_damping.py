"""Modal damping of the coupled track-bridge model: the girders' Rayleigh damping
(:func:`ttbpdem.damping.coupled_rayleigh`) gives the bridge modes the configured ratio in
both models, by the modal ratio ``phi^T C phi / (2 omega phi^T M phi)`` and by the free
decay of the deck after the train has left it.

Before the coefficients were fitted to the coupled modes (from the whole-deck closed-form
frequencies, applied to the girder matrices alone) the first mode had 4.845 % and the
second 4.960 % of the configured 5 % in both models (the girder carries 96 % of the
first mode's kinetic energy), and the free decay gave 4.845 %. The same for the spatial
model on the 3D bridge (:func:`ttbpdem.damping.deck_rayleigh`): its reference modes
(``bridge.spatial.rayleigh_modes``) are found in the coupled model by MAC against the
bridge alone's.

Reference: Chopra A.K. (2012), Dynamics of Structures, 4th ed., Prentice Hall, Sec. 2.2
(logarithmic decrement) and Sec. 11.4.1 (Rayleigh damping).
"""

from pathlib import Path

import numpy as np
import pytest
import scipy.sparse as sp

from ttbpdem import layout
from ttbpdem.bridge3d import spatial_bridge
from ttbpdem.config import load_config
from ttbpdem.models import build, get
from ttbpdem.modes import Modes, bridge_modes, matched_modes, model_modes
from ttbpdem.track import bridge_track_mass

from configs import planar_config

ROOT = Path(__file__).resolve().parents[1]
CASES = {"planar, 3 spans": ["config/config.yaml", "config/planar.yaml"],
         "planar, config/ci.yaml": ["config/config.yaml", "config/planar.yaml", "config/ci.yaml"],
         "spatial, config/spatial-ci.yaml": ["config/config.yaml", "config/spatial-ci.yaml"]}
#: The test's tolerance on a modal damping ratio: 0.05 percentage points.
TOLERANCE = 5e-4


def _newmark(model) -> tuple[sp.csr_matrix, sp.csr_matrix]:
    """The model's ``M`` (kg) and ``C`` (N s/m) from its Newmark values."""
    indptr, indices, mass, damping = model.newmark
    n = model.n_dofs
    return (sp.csr_matrix((mass, indices, indptr), shape=(n, n)),
            sp.csr_matrix((damping, indices, indptr), shape=(n, n)))


def modal_damping(model, modes: Modes) -> np.ndarray:
    """``phi^T C phi / (2 omega phi^T M phi)`` of each mode, from the model's Newmark
    ``M`` and ``C`` values."""
    m, c = _newmark(model)
    phi = modes.shape
    return (np.einsum("ij,ij->i", phi, (c @ phi.T).T)
            / (4 * np.pi * modes.frequency * np.einsum("ij,ij->i", phi, (m @ phi.T).T)))


@pytest.fixture(scope="module", params=list(CASES))
def case(request, default_contact_table):
    # the spatial model reads the contact table of the default profiles (no case
    # changes them); the planar model ignores it
    config = load_config(*[ROOT / path for path in CASES[request.param]])
    return config, build(config, default_contact_table)


def test_bridge_modes_of_the_coupled_model_have_the_configured_damping(case):
    # measured (%): planar 3 spans, bending 1 cluster 5.0000 / 4.9996 / 4.9991, bending 2
    # 5.0003; planar and spatial CI (one span): 5.0001 and 5.0004 (the track's dampers
    # add 1e-4 and 4e-4 percentage points)
    config, model = case
    zeta = config["bridge"]["damping_ratio"]
    modes = model_modes(model, 2 * model.n_spans)
    first, second = bridge_modes(modes, (1, 2))
    ratio = modal_damping(model, modes)
    assert modes.order[first] == 1 and modes.order[second] == 2
    assert ratio[first] == pytest.approx(zeta, abs=TOLERANCE)
    assert ratio[second] == pytest.approx(zeta, abs=TOLERANCE)
    # every mode of the two clusters of equal spans, not the lowest alone
    np.testing.assert_allclose(ratio, zeta, rtol=0, atol=TOLERANCE)


#: The spatial model on the 3D bridge: the CI case (one span, the default reference modes
#: 1 and 5 of that bridge: the pier/beam longitudinal mode and, at 11.5 Hz, a higher one)
#: and the default three spans (Table 1's modes 1 and 5, the first vertical bending mode).
DECK_CASES = {
    "3D bridge, config/spatial-ci.yaml": (["config/config.yaml", "config/spatial-ci.yaml"],
                                          {}),
    "3D bridge, 3 spans": (["config/config.yaml", "config/spatial-ci.yaml"],
                           {"n_spans": 3}),
}


@pytest.mark.parametrize("name", list(DECK_CASES))
def test_3d_bridge_reference_modes_of_the_coupled_model_have_the_configured_damping(
        name, default_contact_table):
    # measured (%), bridge-alone reference mode 1 / 5 in the coupled model:
    #   one span:    before 5.0000 / 4.9484 (fitted to the bridge alone), after 5.0000 /
    #                5.0012 (the track's dampers add 1e-3 points to the second)
    #   three spans: before 5.0000 / 4.9091, after 5.0000 / 5.0001
    # the longitudinal mode 1 has no track in it (the rails carry no axial DOF), mode 5
    # 2.0 % (one span) and 3.6 % (three spans) of its kinetic energy. On three spans the
    # coupled modes come in another order: the bridge's mode 5 is the coupled model's
    # mode 4, so the reference modes are found by MAC, not by number
    files, bridge = DECK_CASES[name]
    config = load_config(*[ROOT / path for path in files], overrides={
        "bridge": {**bridge, "spatial": {"enabled": True}}})
    zeta = config["bridge"]["damping_ratio"]
    model = build(config, default_contact_table)
    deck = spatial_bridge(config["bridge"], bridge_track_mass(config["track"]))
    m, c = _newmark(model)
    k = sp.csr_matrix((model.stiffness[2], model.stiffness[1], model.stiffness[0]),
                      shape=m.shape)
    shapes, frequency, mac, share = matched_modes(k, m, model.bridge_dofs, deck.mass,
                                                  deck.reference_shapes,
                                                  deck.reference_frequency)
    assert np.all(mac > 0.99) and np.all(share > 0.95)
    np.testing.assert_allclose(frequency, deck.reference_frequency, rtol=0.03)
    ratio = (np.einsum("ij,ij->i", shapes, (c @ shapes.T).T)
             / (4 * np.pi * frequency * np.einsum("ij,ij->i", shapes, (m @ shapes.T).T)))
    np.testing.assert_allclose(ratio, zeta, rtol=0, atol=TOLERANCE)


def test_girders_alone_give_the_reference_modes_exactly_the_ratio():
    # with the track's dampers off, the only damping is the girders' Rayleigh damping,
    # fitted to the two reference modes: their ratio is the configured one to the
    # eigensolver's accuracy
    config = planar_config("config/ci.yaml")
    config["track"]["fastener"]["damping"] = 0.0
    for layer in config["track"]["layers"]:
        layer["damping"] = 0.0
    model = build(config)
    modes = model_modes(model, 3)
    ratio = modal_damping(model, modes)[bridge_modes(modes, (1, 2))]
    np.testing.assert_allclose(ratio, config["bridge"]["damping_ratio"], rtol=1e-8)


def decay_damping(time: np.ndarray, deflection: np.ndarray) -> float:
    """Damping ratio of a free decay from the logarithmic decrement of its half-cycle
    peaks: ``ln |u|`` of the peaks (parabola through each sampled peak) against their
    times by least squares, slope ``-zeta omega_n``, with ``omega_d`` from the peaks'
    spacing (Chopra 2012, Sec. 2.2)."""
    a = np.abs(deflection)
    i = np.flatnonzero((a[1:-1] >= a[:-2]) & (a[1:-1] > a[2:])) + 1
    left, mid, right = a[i - 1], a[i], a[i + 1]
    shift = 0.5 * (left - right) / (left - 2 * mid + right)
    peaks = mid - 0.25 * (left - right) * shift
    at = time[i] + shift * (time[1] - time[0])
    slope = np.polyfit(at, np.log(peaks), 1)[0]
    omega_d = np.pi / np.mean(np.diff(at))
    return -slope / np.hypot(slope, omega_d)


@pytest.mark.parametrize("name", ["planar", "spatial", "spatial, 3D bridge"])
def test_free_decay_after_the_train_has_left_has_the_configured_damping(name,
                                                                       default_contact_table):
    # one tractor at 250 km/h on one span over a smooth track, run on until its trailing
    # wheelset is 100 m past the bridge (1.4 s, 14 half-cycles of the first mode after
    # 0.05 s of the higher modes' decay); measured 4.9994 % in both models (4.8445 %
    # before the fit to the coupled modes), the tolerance 0.02 percentage points takes
    # in the higher modes and the track's dampers. On the 3D bridge (its one span's
    # first vertical bending mode is its mode 3, made a reference mode here) 5.0021 %
    # (4.9112 % with the coefficients fitted to the bridge alone); 3 s more
    kind = "planar" if name == "planar" else "spatial"
    spatial = ({"spatial": {"enabled": True, "rayleigh_modes": [1, 3]}}
               if name == "spatial, 3D bridge" else {})
    config = planar_config(overrides={
        "train": {"composition": ["tractor"]}, "bridge": {"n_spans": 1, **spatial},
        "track": {"margin": 10.0}, "responses": {"carbody3_displacement": None,
                                                "carbody4_acceleration": None},
        "simulation": {"model": kind, "start_before_bridge": 10.0, "lateral_ramp": 10.0,
                       "exit_margin": 100.0}})
    out = get(kind).simulate(build(config, default_contact_table), None, None)
    sim = config["simulation"]
    exit_time = (sim["start_before_bridge"] + config["bridge"]["span_length"]
                 + layout.axle_offsets(config).max()) / layout.speed(config)
    free = out["time"] > exit_time + 0.05
    zeta = decay_damping(out["time"][free], out["bridge_midspan_deflection"][free, 0])
    assert zeta == pytest.approx(config["bridge"]["damping_ratio"], abs=2e-4)

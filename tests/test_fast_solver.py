"""``simulation.solver: fast`` against the exact solver (``ttbpdem.models.solve_rows``).

The fast solver holds at rest the track more than ``simulation.window_behind`` behind
the rear wheelset (before the bridge) and more than ``simulation.window_ahead`` ahead of
the train (the exact solver: the spatial model's 45 m ahead,
:data:`ttbpdem.models.REST_AHEAD`, nothing of the planar model's); the planar model's
structure takes a step's first contact correction only (the later ones move the rail
under the wheels by its compliance), the spatial model computes the point compliances
by factored products and each wheelset's Newton to a looser tolerance. On rough track,
each response of the fast solver must stay within 0.3 % of the exact solver's peak of
that series for displacements and forces and 1 % for accelerations, and the samples'
mean and standard deviation within 0.5 % of theirs (issue 20). The cases have
approaches long enough that both held regions are nonempty, so the two solvers
genuinely differ.
"""

import numpy as np
import pytest

from ttbpdem.config import load_config
from ttbpdem.models import planar, rest_behind, spatial

from configs import planar_config

#: Relative tolerances of a response class (of the exact series' peak).
TOLERANCE = {"acceleration": 1e-2, "other": 3e-3}
#: Of the samples' mean and standard deviation (of their peaks).
MOMENT_TOLERANCE = 5e-3


def case(model: str, cars: int, spans: int, solver: str, **simulation) -> dict:
    """``cars`` vehicles (tractors, trailers between) on ``spans`` spans, 80 m of
    approach and 20 m of track beyond the bridge."""
    composition = ["tractor"] + ["trailer"] * (cars - 2) + ["tractor"] * (cars > 1)
    return planar_config(overrides={
        "train": {"composition": composition}, "bridge": {"n_spans": spans},
        "track": {"margin": 20.0},
        "simulation": {"model": model, "start_before_bridge": 80.0, "solver": solver,
                       "contact_tolerance": 1e-8 if model == "planar" else 1e-6,
                       **simulation},
        "responses": {"carbody3_displacement": None, "carbody4_acceleration": None}})


def rough_rails(seed: int, lateral: bool) -> tuple[np.ndarray, dict]:
    """A rough track: 30 harmonics of 3-80 m wavelength with random phases, about 1 mm
    rms, independent on the two rails, vertical (and lateral)."""
    rng = np.random.default_rng(seed)
    x = np.arange(-400.0, 400.0, 0.25)
    wavelengths = np.geomspace(3.0, 80.0, 30)

    def profile() -> np.ndarray:
        amplitude = 1e-4 * (wavelengths / 3.0) ** 0.5
        phase = rng.uniform(0.0, 2 * np.pi, wavelengths.size)
        return np.sum(amplitude[:, None] * np.sin(2 * np.pi * x / wavelengths[:, None]
                                                 + phase[:, None]), axis=0)

    names = ["vertical_left", "vertical_right"] + ["lateral_left", "lateral_right"] * lateral
    return x, {name: profile() for name in names}


def runs(module, model, n_samples: int, lateral: bool) -> list[dict]:
    """The model's runs of ``n_samples`` rough tracks, together where the model runs
    samples together (the planar model's lanes)."""
    tracks = [rough_rails(seed, lateral) for seed in range(n_samples)]
    out = module.MODEL.simulate_samples(model, tracks[0][0], [rails for _, rails in tracks])
    failed = [r for r in out if isinstance(r, Exception)]
    assert not failed, failed
    return out


def deviation(exact: list[dict], fast: list[dict], name: str) -> float:
    """Largest difference of any series of ``name``, in units of its exact peak."""
    e, f = np.stack([r[name] for r in exact]), np.stack([r[name] for r in fast])
    peak = np.maximum(np.max(np.abs(e), axis=1, keepdims=True), 1e-300)
    return float(np.max(np.abs(f - e) / peak))


def moment_deviation(exact: list[dict], fast: list[dict], name: str) -> float:
    """Largest difference of the samples' mean and standard deviation of ``name`` over
    time, in units of the exact solver's peak of each."""
    e, f = np.stack([r[name] for r in exact]), np.stack([r[name] for r in fast])
    return max(float(np.max(np.abs(stat(f, axis=0) - stat(e, axis=0))
                            / np.maximum(np.max(np.abs(stat(e, axis=0)), axis=0), 1e-300)))
               for stat in (np.mean, np.std))


def check_against_exact(module, exact_model, fast_model, n_samples: int, lateral: bool
                        ) -> dict[str, float]:
    """The fast model took the fast path and meets the tolerances; its deviations."""
    assert fast_model.solver == "fast" and exact_model.solver == "exact"
    assert fast_model.active_start[-1] > 0 and not np.any(exact_model.active_start)
    exact = runs(module, exact_model, n_samples, lateral)
    fast = runs(module, fast_model, n_samples, lateral)
    errors = {name: deviation(exact, fast, name) for name in module.RESPONSES}
    assert max(errors.values()) > 0.0      # two different solvers, not one twice
    for name, error in errors.items():
        kind = "acceleration" if "acceleration" in name else "other"
        assert error < TOLERANCE[kind], (name, error)
        assert moment_deviation(exact, fast, name) < MOMENT_TOLERANCE, name
    return errors


def test_rest_behind_holds_the_track_left_behind_and_never_the_bridge():
    # DOFs at 1 m spacing from -100 to 200 m, the bridge from 0 on
    position = np.repeat(np.arange(-100.0, 201.0), 3)
    rear = np.array([-120.0, -90.0, -60.0, -30.0, -10.0, 5.0, 150.0])
    start = rest_behind(position, rear, 20.0)
    reach = [-140.0, -110.0, -80.0, -50.0, -30.0, -20.0, -20.0]
    np.testing.assert_array_equal(start, [np.count_nonzero(position < r) for r in reach])
    assert np.all(position[start[-1]:] >= -20.0)


@pytest.mark.parametrize("cars, spans", [(1, 1), (2, 3)])
def test_planar_fast_solver_matches_the_exact_one(cars, spans):
    # measured, 6 samples: the wheel force 3.4e-5 (1 car, 1 span) and 2.2e-5 (2 cars, 3
    # spans) of its peak, the deck acceleration 9e-7 and 6e-6, the rest below 5e-7; the
    # samples' mean and std 8e-5 and 7e-5 of theirs
    exact = planar.build_model(case("planar", cars, spans, "exact"))
    fast = planar.build_model(case("planar", cars, spans, "fast"))
    assert fast.active_end[0] < fast.n_dofs          # the track ahead is held too
    errors = check_against_exact(planar, exact, fast, 6, lateral=False)
    assert max(errors.values()) < 1e-4


@pytest.mark.slow  # 7 s each: a sweep of window lengths, both solvers
@pytest.mark.parametrize("key, other", [("window_behind", "window_ahead"),
                                        ("window_ahead", "window_behind")])
def test_planar_window_sweep_the_error_falls_and_the_default_meets_the_tolerance(key, other):
    # the wheel/rail force, the most sensitive response, of 6 samples on 2 cars and 3
    # spans, the other window at 45 m; measured behind 2 m 3.3e-3 (over the tolerance;
    # the samples' mean and std 1.3e-2), 5 m 8.4e-4, 10 m 2.6e-4, 20 m (the default)
    # 2.2e-5; ahead 2 m 1.7e-2 (mean and std 2.2e-2), 5 m 8.1e-4, 10 m 1.4e-4, 20 m (the
    # default) 1.6e-5
    exact_model = planar.build_model(case("planar", 2, 3, "exact"))
    exact = runs(planar, exact_model, 6, lateral=False)
    errors = []
    for window in (2.0, 5.0, 10.0, 20.0):
        model = planar.build_model(case("planar", 2, 3, "fast", **{key: window, other: 45.0}))
        errors.append(deviation(exact, runs(planar, model, 6, lateral=False),
                                "wheel_rail_normal_force"))
    assert all(a > b for a, b in zip(errors, errors[1:], strict=False)), errors
    assert errors[0] > TOLERANCE["other"] > 10 * errors[-1]
    assert load_config()["simulation"][key] == 20.0


def test_spatial_fast_solver_matches_the_exact_one(default_contact_table):
    # one tractor on one span of girders; measured, 3 samples: the wheel unloading ratio
    # (a difference of the wheel force over its static value) 1.9e-4 of its peak, the
    # wheel force 2.5e-5, the rest below 2e-5
    exact = spatial.build_model(case("spatial", 1, 1, "exact"), default_contact_table)
    fast = spatial.build_model(case("spatial", 1, 1, "fast"), default_contact_table)
    errors = check_against_exact(spatial, exact, fast, 3, lateral=True)
    assert max(errors.values()) < 1e-3


@pytest.mark.slow  # 7 s: both solvers on the 3D bridge
def test_spatial_fast_solver_matches_the_exact_one_on_the_3d_bridge(default_contact_table):
    # two cars on three spans of the 3D bridge; measured, 3 samples: the wheel unloading
    # ratio 1.7e-4 of its peak, the wheel force 2.2e-5, the rest below 1.3e-5; the
    # samples' mean and std 2.2e-4 of theirs
    configs = {solver: case("spatial", 2, 3, solver) for solver in ("exact", "fast")}
    for cfg in configs.values():
        cfg["bridge"]["spatial"]["enabled"] = True
    exact, fast = (spatial.build_model(configs[solver], default_contact_table)
                   for solver in ("exact", "fast"))
    errors = check_against_exact(spatial, exact, fast, 3, lateral=True)
    assert max(errors.values()) < 1e-3

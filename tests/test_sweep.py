"""Speed sweep: the dynamic coefficient tends to 1 at crawling speed (a static solve
against a time integration), and the dataset follows the contract."""

import numpy as np
import pytest

from ttbpdem.sweep import resonance_speeds, speed_sweep

from configs import planar_config


@pytest.fixture(scope="module")
def config():
    return planar_config(overrides={
        "train": {"composition": ["tractor"]},
        "bridge": {"n_spans": 1},
        "simulation": {"start_before_bridge": 10.0},
        "responses": {"carbody3_displacement": None, "carbody4_acceleration": None},
    })


def test_crawling_speed_gives_the_static_deflection(config):
    ds = speed_sweep(config, np.array([20.0, 300.0]))
    # At 20 km/h (speed parameter alpha = v / (2 f1 L) = 0.018) a moving load's dynamic
    # amplification is negligible (Fryba 1999, ch. 1: it grows from 1 with alpha); the
    # static reference is an independent static solve. Measured 1.0004; tolerance 0.2 %.
    daf = float(ds["dynamic_coefficient"].sel(speed=20.0, span=1))
    assert daf == pytest.approx(1.0, abs=2e-3)
    assert float(ds["dynamic_coefficient"].sel(speed=300.0, span=1)) > 1.0
    for name in ("max_deflection", "static_deflection", "dynamic_coefficient"):
        assert {"units", "long_name"} <= set(ds[name].attrs)


def test_resonance_speeds_follow_f1_d_over_i(config):
    v = resonance_speeds(config)
    f1 = 4.95  # Hz, the paper's girder (Fig. 19); d = 24.775 m
    np.testing.assert_allclose(v, 3.6 * f1 * 24.775 / np.arange(1, 5), rtol=2e-3)


def test_bad_speeds_rejected(config):
    with pytest.raises(ValueError, match="speeds_kmh"):
        speed_sweep(config, np.array([-5.0]))

"""The cases of config/examples/ give the numbers their comments state.

Each example is loaded on top of config/config.yaml and config/planar.yaml as the CLI and
Snakemake do, and its
deterministic stage is run (the smooth-track run, its static reference and the modes).
The expected values and their sources are in each example's header.
"""

from pathlib import Path

import numpy as np
import pytest

from ttbpdem import stages
from ttbpdem.config import load_config

ROOT = Path(__file__).parents[1] / "config"
AVE = ROOT / "examples" / "ave-s103-50m-girder.yaml"

#: example files (over config/planar.yaml) -> largest static mid-span deflection (m),
#: first frequency of the track and bridge (Hz), static wheel loads (N) of the train's
#: vehicle types in composition order (None: not checked)
CASES = {
    # the published case: 1.198 mm and about 3.16 Hz
    "ave-s103": ((AVE,), 1.198e-3, 3.16,
                 [152.1e3 / 2] * 3 + [135.9e3 / 2] * 2 + [152.1e3 / 2] * 3),
    # Iwnicki (1998) vehicle 1 on the same girder: hand-computed 0.5152 mm, 109.09 kN axle
    "manchester": ((AVE, ROOT / "examples" / "manchester-benchmark.yaml"), 0.5152e-3, 3.16,
                   [109.09e3 / 2]),
    # Yu & Mao (2017): hand-computed 0.997 mm, the paper's 4.95 Hz, 78.48 / 71.61 kN wheels
    "yu-mao-2017": ((ROOT / "examples" / "yu-mao-2017.yaml",), 0.9971e-3, 4.95,
                    [78.48e3] + [71.61e3] * 6 + [78.48e3]),
}


@pytest.mark.slow
@pytest.mark.parametrize("case", list(CASES))
def test_example_gives_its_stated_numbers(case):
    files, deflection, frequency, wheel_loads = CASES[case]
    config = load_config(ROOT / "config.yaml", ROOT / "planar.yaml", *files)
    ds = stages.deterministic(config)
    assert float(ds["static_deflection"].max()) == pytest.approx(deflection, rel=0.01)
    assert float(ds["frequency"][0]) == pytest.approx(frequency, rel=0.01)
    np.testing.assert_allclose(ds["static_wheel_load"].max("wheelset"), wheel_loads, rtol=0.01)
    assert ds["wheel_lift"].sum() == 0

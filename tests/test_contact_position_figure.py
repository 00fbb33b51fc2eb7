"""The contact-position figure (Yu & Mao 2017, Figs. 14-15): its stage on synthetic
pdem/mcm files, its sections, and the rule that only a contact-position config plans."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import pytest
import xarray as xr
import yaml

from ttbpdem import layout
from ttbpdem.config import load_config
from ttbpdem.figures.contact_position import marked_times, pdf_sections, zoom_range
from ttbpdem.stages import mcm_stage, pdem_stage, run_stage, wheel_on_bridge
from ttbpdem.storage import write_dataset

ROOT = Path(__file__).resolve().parents[1]
NAME = "wheel1_left_contact_position"
N_POINTS, N_SAMPLES = 41, 60


@pytest.fixture(scope="module")
def config():
    return load_config(ROOT / "config/config.yaml", ROOT / "config/spatial-ci.yaml",
                       overrides={"points": {"n_points": N_POINTS,
                                             "mcm": {"n_samples": N_SAMPLES}}})


def _samples(config, n: int, seed: int) -> xr.Dataset:
    """A ``samples/*.nc`` stand-in: ``contact_position_on_rail(point, time, vehicle,
    wheelset, side)`` over the run, e = 1 mm (theta1 sin(2 pi t / 0.3 s) + theta2 / 2),
    theta standard normal (std 0.5-1.1 mm, never a delta)."""
    time = np.arange(0.0, layout.duration(config), 0.005)
    theta = np.random.default_rng(seed).standard_normal((n, 2))
    e = 1e-3 * (theta[:, :1] * np.sin(2 * np.pi * time / 0.3) + 0.5 * theta[:, 1:])
    data = np.broadcast_to(e[:, :, None, None, None], (n, time.size, 2, 4, 2))
    return xr.Dataset(
        {"contact_position_on_rail": (("point", "time", "vehicle", "wheelset", "side"), data,
                                      {"units": "m", "long_name": "lateral position of the "
                                       "contact on the rail head from its centre line"})},
        coords={"point": ("point", np.arange(n), {"units": "1", "long_name": "sample index"}),
                "time": ("time", time, {"units": "s", "long_name": "time"}),
                "vehicle": ("vehicle", [1, 2], {"units": "1", "long_name": "vehicle"}),
                "wheelset": ("wheelset", [1, 2, 3, 4], {"units": "1", "long_name": "wheelset"}),
                "side": ("side", ["left", "right"], {"long_name": "wheel/rail side"})})


@pytest.fixture(scope="module")
def files(config, tmp_path_factory):
    """pdem/NAME.nc and mcm/NAME.nc written by the pdem and mcm stages from synthetic
    samples, and the MCM samples as two batch files."""
    tmp = tmp_path_factory.mktemp("contact_position")
    pdem_samples = _samples(config, N_POINTS, 1)
    points = xr.Dataset({"probability": ("point", np.full(N_POINTS, 1.0 / N_POINTS))},
                        coords={"point": np.arange(N_POINTS)})
    mcm_samples = _samples(config, N_SAMPLES, 2)
    batches = []
    for b, part in enumerate((slice(0, N_SAMPLES // 2), slice(N_SAMPLES // 2, None))):
        batch = mcm_samples.isel(point=part).assign_attrs(batch=b)
        batches.append(str(write_dataset(batch, tmp / f"samples/mcm/batch-{b:04d}.nc")))
    return {"pdem": str(write_dataset(pdem_stage(config, NAME, pdem_samples, points, 0.0),
                                      tmp / f"pdem/{NAME}.nc")),
            "mcm": str(write_dataset(mcm_stage(config, NAME, mcm_samples, 0.0),
                                     tmp / f"mcm/{NAME}.nc")),
            "samples": batches}


def test_the_stage_writes_the_figure(config, files, tmp_path, png_pixels):
    out = tmp_path / f"{NAME}_rail_head_pdf.png"
    run_stage("contact_position_figure", config, files, {"figure": str(out)},
              wildcards={"response": NAME})
    rgb = png_pixels(out)
    height, width, _ = rgb.shape
    assert width / height == pytest.approx(13.5 / 8.5, rel=0.01)  # the figure's figsize
    # (a), the upper half: the density's filled contours and colour bar, in the viridis
    # colour map. Zoomed to the density (zoom_range) they fill 16.3 % of the upper half's
    # pixels (measured); drawn over the whole 72 mm head, as before the zoom, 2.1 %: the
    # band of these contact positions is a few mm wide.
    viridis = plt.get_cmap("viridis")(np.linspace(0, 1, 256))[:, :3]
    upper = rgb[: height // 2].reshape(-1, 3)
    in_map = np.zeros(len(upper), dtype=bool)
    for colour in viridis[::8]:
        in_map |= np.abs(upper - colour).max(axis=-1) < 0.02
    assert in_map.mean() > 0.10


def test_the_zoom_follows_the_density_not_its_brief_excursions():
    # N(0.02 mm, 0.03 mm) at every time on a 4 mm grid: the central 99 % interval is
    # 0.02 -+ 2.5758 * 0.03 mm, widened by 25 % of its width on each side
    e = np.linspace(-2.0, 2.0, 2001)
    core = np.exp(-0.5 * ((e - 0.02) / 0.03) ** 2) / (0.03 * np.sqrt(2 * np.pi))
    pdf = np.tile(core, (100, 1))
    half = 2.5758 * 0.03
    want = (0.02 - half - 0.5 * half, 0.02 + half + 0.5 * half)
    np.testing.assert_allclose(zoom_range(e, pdf), want, atol=2 * (e[1] - e[0]))
    # a 1.5 mm excursion of the whole distribution at one of the 100 times (under the 2 %
    # of the record that ZOOM_TIME_SHARE = 0.96 leaves out at each end): the same zoom
    pdf[50] = np.exp(-0.5 * ((e + 1.5) / 0.03) ** 2) / (0.03 * np.sqrt(2 * np.pi))
    np.testing.assert_allclose(zoom_range(e, pdf), want, atol=2 * (e[1] - e[0]))
    # a distribution over the whole head: the head and 6 mm beyond it, no more
    wide = np.linspace(-60.0, 60.0, 1201)
    flat = np.tile(np.where(np.abs(wide) < 50.0, 0.01, 0.0), (10, 1))
    assert zoom_range(wide, flat) == (-42.0, 42.0)


def test_the_stage_refuses_another_variable(config, files, tmp_path):
    with pytest.raises(ValueError, match="not a contact_position_on_rail"):
        run_stage("contact_position_figure", config, files, {"figure": str(tmp_path / "x.png")},
                  wildcards={"response": "wheel1_left_lateral_force"})


def test_marked_times_before_on_and_after_the_bridge(config):
    # spatial-ci: 30 m approach, one 32 m span, 250 km/h; wheelset 1 of vehicle 1 is on
    # the bridge from 30 / v to 62 / v s, the run ends at 1.5358 s (layout.duration)
    v = 250.0 / 3.6
    enter, leave = wheel_on_bridge(config, config["responses"][NAME])
    assert (enter, leave) == pytest.approx((30.0 / v, 62.0 / v))
    t = np.array([0.0, layout.duration(config)])
    expected = [15.0 / v, (30.0 + 32.0 / 6) / v, 46.0 / v, (30.0 + 32.0 * 5 / 6) / v,
                0.5 * (62.0 / v + t[-1])]
    np.testing.assert_allclose(marked_times(t, (enter, leave)), expected, rtol=1e-12)
    with pytest.raises(ValueError, match="on_bridge"):
        marked_times(t, (leave, enter))


def test_sections_integrate_to_one_with_the_pdem_moments(config, files):
    pdem = xr.open_dataset(files["pdem"], engine="netcdf4").load()
    times = marked_times(pdem["time"].values, wheel_on_bridge(config, config["responses"][NAME]))
    sections = pdf_sections(pdem, times)
    e, p = sections["e"].values, sections.values                     # mm, mm-1
    assert sections.attrs["units"] == "mm-1" and sections["e"].attrs["units"] == "mm"
    mass = np.trapezoid(p, e, axis=1)
    np.testing.assert_allclose(mass, 1.0, rtol=0, atol=1e-3)
    mean = np.trapezoid(p * e, e, axis=1) / mass
    std = np.sqrt(np.trapezoid(p * (e[None] - mean[:, None]) ** 2, e, axis=1) / mass)
    at = pdem.sel(time=sections["time"])
    du = e[1] - e[0]                                                 # 0.022 mm here
    # Against the file's moments (midpoint sums over the same cells; the density is zero
    # at the grid's ends): within 1 % of a grid cell (measured: mean 1e-15 mm, std
    # 7e-5 mm = 0.3 % of a cell; the mass differs from 1 by 2e-14).
    np.testing.assert_allclose(mean, at["mean"].values * 1e3, rtol=0, atol=0.01 * du)
    np.testing.assert_allclose(std, at["std"].values * 1e3, rtol=0, atol=0.01 * du)
    # Against the points' weighted moments, which the GDEE's numerical diffusion and the
    # comoving frame's remap on the grid move (measured: mean 1.6e-3 mm, std 2.1e-3 mm,
    # a tenth of a cell, with std 0.53-0.98 mm); tolerance half a cell.
    np.testing.assert_allclose(mean, at["sample_mean"].values * 1e3, rtol=0, atol=0.5 * du)
    np.testing.assert_allclose(std, at["sample_std"].values * 1e3, rtol=0, atol=0.5 * du)


def _planned(tmp_path, *configs: str) -> dict[str, int]:
    study = tmp_path / "study.yaml"
    study.write_text(yaml.safe_dump({"study": {"results": str(tmp_path / "results")}}))
    res = subprocess.run([sys.executable, "-m", "snakemake", "--dry-run", "--cores", "1",
                          "--directory", str(ROOT), "--configfile",
                          *(str(ROOT / c) for c in configs), str(study)],
                         check=True, capture_output=True, text=True)
    block = (res.stdout + res.stderr).split("Job stats:")[1].split("total")[0]
    return {m[1]: int(m[2]) for m in re.finditer(r"^(\w+)\s+(\d+)\s*$", block, re.M)}


@pytest.mark.slow
def test_the_rule_is_planned_only_for_a_contact_position_response(tmp_path):
    spatial = _planned(tmp_path, "config/config.yaml", "config/spatial-ci.yaml")
    assert spatial["contact_position_figure"] == 1
    planar = _planned(tmp_path, "config/config.yaml", "config/planar.yaml", "config/ci.yaml")
    assert "contact_position_figure" not in planar and "response_figures" in planar

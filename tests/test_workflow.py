"""The Snakemake workflow: lint-free wiring, reruns limited to what a change touches."""

import functools
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest
import xarray as xr
import yaml

#: every test here runs Snakemake on the CI config: minutes, not seconds
pytestmark = pytest.mark.slow

ROOT = Path(__file__).resolve().parents[1]
SNAKEMAKE = [sys.executable, "-m", "snakemake", "--cores", "2", "--directory", str(ROOT)]
TARGETS = ["figures", "mcm_irregularities"]  # the first stages of both sample sets


def _jobs(output: str) -> dict[str, int]:
    """Job counts of a dry run ('Job stats' table)."""
    block = output.split("Job stats:")[1].split("total")[0]
    return {m[1]: int(m[2]) for m in re.finditer(r"^(\w+)\s+(\d+)\s*$", block, re.M)}


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("wf")
    cfg = tmp / "study.yaml"
    cfg.write_text(yaml.safe_dump({"study": {"results": str(tmp / "results")}}))
    files = ["--configfile", str(ROOT / "config/config.yaml"), str(ROOT / "config/planar.yaml"),
             str(ROOT / "config/ci.yaml"),
             str(cfg)]
    subprocess.run([*SNAKEMAKE, *TARGETS, *files], check=True, capture_output=True, text=True)
    return tmp, files


def _dry(args):
    res = subprocess.run([*SNAKEMAKE, "--dry-run", *args], check=True, capture_output=True,
                         text=True)
    return _jobs(res.stdout + res.stderr)


def test_first_stages_produce_their_files(study, png_pixels):
    tmp, _ = study
    for name in ("points.nc", "mcm_points.nc", "irregularities.nc", "mcm_irregularities.nc"):
        with xr.open_dataset(tmp / "results" / name, engine="netcdf4") as ds:
            assert ds.sizes["point"] > 0 and ds.attrs["code_hash"]
    for name in ("figures/spectra.png", "figures/irregularity_psd.png"):
        png_pixels(tmp / "results" / name)       # asserts a drawing


def test_nothing_to_do_after_a_run(study):
    _, files = study
    res = subprocess.run([*SNAKEMAKE, "--dry-run", *TARGETS, *files], check=True,
                         capture_output=True, text=True)
    assert "Nothing to be done" in res.stdout + res.stderr


def test_forcerun_reruns_just_that_stage_and_its_consumers(study):
    _, files = study
    jobs = _dry([*TARGETS, "--forcerun", "irregularities", *files])
    assert set(jobs) == {"irregularities", "figures"}


def test_changing_the_spectrum_reruns_only_what_depends_on_it(study):
    tmp, files = study
    spec = tmp / "spectrum.yaml"
    spec.write_text("irregularity:\n  spectrum: chinese_high_speed\n")
    jobs = _dry([*TARGETS, *files, str(spec)])
    # the adapted lattice is scored on the spectrum; the MCM points are not
    assert set(jobs) == {"points", "irregularities", "mcm_irregularities", "figures"}


def test_changing_the_pdem_point_set_leaves_monte_carlo_alone(study):
    tmp, files = study
    more = tmp / "more_points.yaml"
    more.write_text("points:\n  n_points: 37\n")
    jobs = _dry([*TARGETS, *files, str(more)])
    assert set(jobs) == {"points", "irregularities", "figures"}


def test_bad_config_fails_before_any_work(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("irregularity:\n  spectrum: swiss\n")
    res = subprocess.run([*SNAKEMAKE, "--dry-run", "--configfile",
                          str(ROOT / "config/config.yaml"), str(bad)],
                         capture_output=True, text=True)
    assert res.returncode != 0
    assert "irregularity.spectrum" in res.stdout + res.stderr
    assert "german_low_interference" in res.stdout + res.stderr


def test_every_rule_passes_the_params_and_code_of_its_own_stage():
    for smk in (ROOT / "workflow/rules").glob("*.smk"):
        rules = re.findall(r"^rule (\w+):\n(.*?)(?=^\S|\Z)", smk.read_text(), re.M | re.S)
        for name, body in rules:
            assert f'config=reads("{name}")' in body, (smk.name, name)
            assert f'code=stage_code("{name}")' in body, (smk.name, name)


@pytest.fixture(scope="module")
def recorded(tmp_path_factory):
    """A copy of the workflow and package whose every output is marked up to date
    (empty files, ``--touch``): its dry runs show what a change re-runs."""
    import shutil

    tmp = tmp_path_factory.mktemp("copy")
    for name in ("Snakefile", "workflow", "config", "profiles"):
        copy = shutil.copytree if (ROOT / name).is_dir() else shutil.copy
        copy(ROOT / name, tmp / name)
    shutil.copytree(ROOT / "src/ttbpdem", tmp / "src/ttbpdem",
                    ignore=shutil.ignore_patterns("__pycache__"))
    (tmp / "study.yaml").write_text(yaml.safe_dump({"study": {"results": str(tmp / "out")}}))
    files = ["--configfile", "config/config.yaml", "config/planar.yaml", "config/ci.yaml",
             "study.yaml"]
    env = {**os.environ, "PYTHONPATH": str(tmp / "src")}
    run = functools.partial(subprocess.run, cwd=tmp, env=env, check=True, capture_output=True,
                            text=True)
    base = [sys.executable, "-m", "snakemake", "--cores", "1", *files]
    summary = run([*base, "--summary"]).stdout.splitlines()[1:]
    for path in (Path(line.split("\t")[0]) for line in summary):
        path.parent.mkdir(parents=True, exist_ok=True)
        path.touch()
    run([*base, "--touch", "--forceall"])

    def triggered(*changes: str, config: dict | None = None) -> set[str]:
        """Rules a dry run re-runs for their params or code, after appending a comment
        to each package file of ``changes`` and merging ``config``."""
        extra = tmp / "change.yaml"
        extra.write_text(yaml.safe_dump(config or {}))
        texts = {name: (tmp / "src/ttbpdem" / name).read_text() for name in changes}
        try:
            for name, text in texts.items():
                (tmp / "src/ttbpdem" / name).write_text(text + "\n# an edit\n")
            out = run([*base, str(extra), "--dry-run"])
        finally:
            for name, text in texts.items():
                (tmp / "src/ttbpdem" / name).write_text(text)
        match = re.search(r"^Rules with provenance triggered jobs: (.*)$", out.stdout + out.stderr,
                          re.M)
        return set(match[1].split()) if match else set()

    assert triggered() == set()
    return triggered


SIMULATIONS = {"simulate", "deterministic", "speed_sweep"}


@pytest.mark.parametrize("module", ["linalg.py", "models/planar/loop.py",
                                    "models/spatial/loop.py"])
def test_editing_the_simulation_code_reruns_just_the_simulations(recorded, module):
    assert recorded(module) == SIMULATIONS


def test_editing_a_figure_module_reruns_just_its_figures(recorded):
    assert recorded("figures/pdem.py") == {"response_figures"}
    assert recorded("figures/style.py") == {"figures", "response_figures", "contact_figures",
                                            "speed_sweep"}  # speed_sweep draws its figure


def test_changing_the_limiter_leaves_monte_carlo_alone(recorded):
    # the reliability stage runs the same GDEE on the extremes, with the same limiter
    assert recorded(config={"pdem": {"limiter": "minmod"}}) == {"pdem", "reliability"}


def test_changing_the_limits_reruns_just_the_reliability(recorded):
    limits = {"responses": {"span1_acceleration": {"limits": {"en1990_ballasted": 3.0}}}}
    assert recorded(config=limits) == {"reliability"}


def test_changing_the_train_speed_leaves_the_points_alone(recorded):
    # and the smooth speed sweep, which runs at its own speeds (it is not given the train's)
    assert recorded(config={"train": {"speed_kmh": 300.0}}) == SIMULATIONS - {"speed_sweep"}


def test_null_clears_inherited_limits_in_a_snakemake_run(recorded):
    # an empty mapping merges into the base file's limits (nothing changes); null clears
    # them, in the Snakemake run as in ttbpdem show-config (tests/test_bad_config.py)
    def limits(value):
        return {"responses": {"span1_acceleration": {"limits": value}}}

    assert recorded(config=limits({})) == set()
    assert recorded(config=limits(None)) == {"reliability"}

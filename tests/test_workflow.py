"""The Snakemake workflow: lint-free wiring, reruns limited to what a change touches."""

import re
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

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
    files = ["--configfile", str(ROOT / "config/config.yaml"), str(ROOT / "config/ci.yaml"),
             str(cfg)]
    subprocess.run([*SNAKEMAKE, *TARGETS, *files], check=True, capture_output=True, text=True)
    return tmp, files


def _dry(args):
    res = subprocess.run([*SNAKEMAKE, "--dry-run", *args], check=True, capture_output=True,
                         text=True)
    return _jobs(res.stdout + res.stderr)


def test_first_stages_produce_their_files(study):
    tmp, _ = study
    for name in ("points.nc", "mcm_points.nc", "irregularities.nc", "mcm_irregularities.nc",
                 "figures/spectra.png",
                 "figures/irregularity_psd.png"):
        assert (tmp / "results" / name).stat().st_size > 0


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

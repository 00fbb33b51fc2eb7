"""Provenance: code hashes from import closures, config slices, the git commit, logs."""

from __future__ import annotations

import functools
import shutil
import subprocess

import numpy as np
import pandas as pd
import pytest
import xarray as xr

from ttbpdem import __version__, provenance, stages
from ttbpdem.storage import read_dataset, write_dataset

from configs import planar_config

FIELDS = {"ttbpdem_version", "git_commit", "code_hash", "config_hash"}


@pytest.fixture(scope="module")
def config():
    return planar_config()


def test_model_modules_loaded_by_name_are_in_the_closure():
    # models.get imports its modules with importlib: all of them are covered
    closure = provenance.import_closure(["ttbpdem.models"])
    assert {"ttbpdem.models.planar", "ttbpdem.models.spatial", "ttbpdem.linalg"} <= set(closure)


def test_each_stage_hashes_the_code_it_runs_and_no_other():
    _, simulate = provenance.function_code("ttbpdem.stages.simulation", "_run_simulate")
    _, figures = provenance.function_code("ttbpdem.stages.plots", "_run_response_figures")
    _, pdem = provenance.function_code("ttbpdem.stages.statistics", "_run_pdem")
    assert {"ttbpdem.models.spatial", "ttbpdem.linalg", "ttbpdem.contact.kernels",
            "ttbpdem.batch", "ttbpdem.storage"} <= set(simulate)
    assert not any(m.startswith("ttbpdem.figures") for m in simulate)
    assert "ttbpdem.figures.pdem" in figures and "ttbpdem.linalg" not in figures
    assert "ttbpdem.pdem" in pdem and "ttbpdem.mcm" not in pdem
    # the stages package gathers every family's names: a stage's closure holds the
    # package's own file and the jobs module, never another family's module
    families = {f"ttbpdem.stages.{m}" for m in ("sampling", "simulation", "statistics", "plots")}
    for closure in (simulate, figures, pdem):
        assert {"ttbpdem.stages", "ttbpdem.stages.jobs"} <= set(closure)
        assert not families & set(closure)
    assert stages.stage_code("irregularities") == stages.stage_code("mcm_irregularities")
    assert len({stages.stage_code(n) for n in ("simulate", "pdem", "figures")}) == 3
    assert set(stages.READS) == set(stages.STAGE_NAMES)     # every stage says what it reads


def test_a_stage_is_given_exactly_what_it_reads(config):
    mcm = stages.stage_params("mcm", config, {"response": "carbody3_displacement"})
    assert set(mcm["pdem"]) == {"n_cells", "grid_margin", "extreme_cells"}  # no limiter
    assert "limits" not in mcm["responses"]["carbody3_displacement"]
    assert list(mcm["responses"]) == ["carbody3_displacement"]
    points = stages.stage_params("points", config)
    assert "mcm" not in points["points"] and "speed_kmh" not in points["train"]
    for name in stages.STAGE_NAMES:                      # slicing a slice changes nothing
        wildcards = {"response": "span1_deflection", "batch": "0"}
        params = stages.stage_params(name, config, wildcards)
        assert stages.stage_params(name, params, wildcards) == params
    for sweep in ("speed_sweep", "random_sweep_speed"):  # all of train but the speed it sets
        train = stages.stage_params(sweep, config, {"speed": "300"})["train"]
        assert set(train) == set(config["train"]) - {"speed_kmh"}
        assert train == {k: v for k, v in config["train"].items() if k != "speed_kmh"}
    given = stages.with_runtime("simulate", stages.stage_params("simulate", config), config)
    assert given["dask"] == config["dask"]               # where it runs, not a param
    with pytest.raises(ValueError, match="response"):
        stages.stage_params("pdem", config)
    with pytest.raises(ValueError, match="unknown stage"):
        stages.stage_params("nope", config)


def _nc(path, config_hash):
    ds = xr.Dataset({"a": ("x", np.arange(3.0), {"units": "1", "long_name": "a"})},
                    attrs={"config_hash": config_hash})
    write_dataset(ds, path)
    return str(path)


def test_config_hash_covers_the_response_and_the_upstream_config(config, tmp_path):
    inputs = {"samples": [_nc(tmp_path / "b0.nc", "s")], "points": _nc(tmp_path / "p.nc", "p")}

    def config_hash(response, inputs=inputs):
        params = stages.stage_params("pdem", config, {"response": response})
        return stages.provenance("pdem", params, inputs)["config_hash"]

    assert config_hash("span1_deflection") != config_hash("carbody3_displacement")
    assert config_hash("span1_deflection") == config_hash("span1_deflection")
    other = {**inputs, "points": _nc(tmp_path / "q.nc", "q")}    # another upstream config
    assert config_hash("span1_deflection", other) != config_hash("span1_deflection")


def test_every_output_carries_the_provenance(config, tmp_path):
    out = tmp_path / "mcm_points.nc"
    stages.run_stage("mcm_points", config, {}, {"points": str(out)})
    attrs = read_dataset(out).attrs
    assert FIELDS <= set(attrs)
    assert attrs["ttbpdem_version"] == __version__
    assert attrs["code_hash"] == stages.stage_code("mcm_points")
    assert attrs["git_commit"] == provenance.git_commit()


def test_a_file_written_outside_a_git_checkout_says_unknown(config, tmp_path, monkeypatch):
    monkeypatch.setenv("GIT_CEILING_DIRECTORIES", str(tmp_path.parent))
    assert provenance.git_commit(tmp_path) == "unknown"
    monkeypatch.setattr(stages.runner, "git_commit",
                        functools.partial(provenance.git_commit, tmp_path))
    out = tmp_path / "mcm_points.nc"
    stages.run_stage("mcm_points", config, {}, {"points": str(out)})
    assert read_dataset(out).attrs["git_commit"] == "unknown"


def test_a_csv_carries_the_provenance_in_comment_lines(tmp_path):
    frame = pd.DataFrame({"response": ["a", "b"], "value": [1.0, 2.0]})
    prov = {"ttbpdem_version": "1", "git_commit": "unknown", "code_hash": "c",
            "config_hash": "h"}
    job = stages.Job({}, {}, {"csv": str(tmp_path / "comparison.csv")}, 1, {}, prov)
    job.write_table(frame, "csv")
    lines = (tmp_path / "comparison.csv").read_text().splitlines()
    assert lines[:4] == [f"# {k}: {v}" for k, v in prov.items()]
    pd.testing.assert_frame_equal(pd.read_csv(tmp_path / "comparison.csv", comment="#"), frame)


def test_a_failed_stage_leaves_its_traceback_in_the_log(config, tmp_path):
    log = tmp_path / "logs" / "irregularities.log"
    missing = tmp_path / "points.nc"
    with pytest.raises(Exception, match="points.nc"):
        stages.run_stage("irregularities", config, {"points": str(missing)},
                         {"irregularities": str(tmp_path / "irr.nc")}, log=str(log))
    text = log.read_text()
    assert "Traceback (most recent call last)" in text
    assert str(missing) in text


@pytest.fixture
def fresh_code_hashes():
    """Code hashes computed afresh in the test and after it (they are cached)."""
    provenance.code_hash.cache_clear()
    yield
    provenance.code_hash.cache_clear()


def test_a_changed_or_new_data_file_changes_the_hash_of_the_stages_that_read_it(
        tmp_path, monkeypatch, fresh_code_hashes):
    data = tmp_path / "data"
    shutil.copytree(provenance.DATA_ROOT, data)
    monkeypatch.setattr(provenance, "DATA_ROOT", data)
    names = ("contact_table", "simulate", "points", "pdem")

    def hashes():
        provenance.code_hash.cache_clear()
        return {name: stages.stage_code(name) for name in names}

    before = hashes()
    kalker = data / "kalker_coefficients.csv"
    kalker.write_text(kalker.read_text().replace("0.", "0.0", 1))
    edited = hashes()
    (data / "profiles" / "new_rail.csv").write_text("# source: a test\ny_mm,z_mm\n0,0\n")
    added = hashes()
    for name in ("contact_table", "simulate"):
        assert len({before[name], edited[name], added[name]}) == 3
    for name in ("points", "pdem"):
        assert before[name] == edited[name] == added[name]


def _git(repo, *args):
    subprocess.run(["git", "-C", str(repo), "-c", "user.name=t", "-c", "user.email=t@t",
                    *args], check=True, capture_output=True)


def test_git_commit_marks_a_tree_that_differs_from_head_dirty(tmp_path):
    _git(tmp_path, "init", "-q")
    (tmp_path / "a.py").write_text("x = 1\n")
    _git(tmp_path, "add", "a.py")
    _git(tmp_path, "commit", "-q", "-m", "a")
    head = subprocess.run(["git", "-C", str(tmp_path), "rev-parse", "HEAD"], check=True,
                          capture_output=True, text=True).stdout.strip()
    (tmp_path / "untracked.txt").write_text("not in the tree")
    assert provenance.git_commit(tmp_path) == head
    (tmp_path / "a.py").write_text("x = 2\n")
    assert provenance.git_commit(tmp_path) == f"{head}-dirty"
    _git(tmp_path, "add", "a.py")          # staged but not committed: still not HEAD
    assert provenance.git_commit(tmp_path) == f"{head}-dirty"

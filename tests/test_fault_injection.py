"""Damaged intermediates of the smoke workflow: each refused by name, each repaired by the
command its message gives, the results then those of the undamaged run.

One undamaged run of ``compare`` and ``reliability`` on the CI config; each case works on
a copy of its results (modification times kept, so Snakemake sees them up to date),
damages one file, runs Snakemake, follows the repair the message gives (parsed from it)
and compares every netCDF file with the undamaged run's, wall times aside.
"""

from __future__ import annotations

import re
import shlex
import shutil
import subprocess
import sys
from collections.abc import Callable
from pathlib import Path

import netCDF4
import pytest
import xarray as xr
import yaml

from ttbpdem.storage import UnreadableFileError, read_attributes, read_dataset, repair_command

#: every test here runs Snakemake on the CI config: minutes, not seconds
pytestmark = pytest.mark.slow

ROOT = Path(__file__).resolve().parents[1]
SNAKEMAKE = [sys.executable, "-m", "snakemake", "--cores", "2", "--directory", str(ROOT)]
TARGETS = ["compare", "reliability"]
#: the backquoted option a message tells to add to the command that stopped
REPAIR = re.compile(r"`(--forcerun [^`]+)` added")
#: variables that hold wall times, which differ from run to run
WALL_TIMES = re.compile(r"wall_time|speedup")


def _command(tmp: Path, name: str) -> list[str]:
    """The Snakemake command of a study whose results go to ``tmp/name``."""
    study = tmp / f"{name}.yaml"
    study.write_text(yaml.safe_dump({"study": {"results": str(tmp / name)}}))
    return [*SNAKEMAKE, *TARGETS, "--configfile", str(ROOT / "config/config.yaml"),
            str(ROOT / "config/planar.yaml"), str(ROOT / "config/ci.yaml"), str(study)]


def _run(command: list[str]) -> subprocess.CompletedProcess[str]:
    return subprocess.run(command, capture_output=True, text=True, check=False)


@pytest.fixture(scope="module")
def undamaged(tmp_path_factory) -> Path:
    """The results of an undamaged run."""
    tmp = tmp_path_factory.mktemp("fault")
    res = _run(_command(tmp, "undamaged"))
    assert res.returncode == 0, res.stderr[-3000:]
    return tmp / "undamaged"


def _truncate(path: Path) -> None:
    data = path.read_bytes()
    path.write_bytes(data[:len(data) // 2])


def _flip_bytes(path: Path) -> None:
    """Invert 64 bytes in the data of ``path``: the first of a few places past the middle
    of the file where the header still reads and the data do not."""
    original = path.read_bytes()
    for k in range(10):
        data = bytearray(original)
        at = len(data) * (10 + k) // 20
        data[at:at + 64] = bytes(b ^ 0xFF for b in data[at:at + 64])
        path.write_bytes(data)
        read_attributes(path)
        try:
            read_dataset(path)
        except UnreadableFileError:
            return
    raise AssertionError(f"no flip of 64 bytes made {path} unreadable")


def _copy_over(path: Path) -> None:
    shutil.copyfile(path.with_name("batch-0000.nc"), path)


#: each case: what is done to which file, and what the refusal says about it
CASES: dict[str, tuple[Callable[[Path], None], str, str]] = {
    "truncated MCM batch": (_truncate, "samples/mcm/batch-0001.nc", "unreadable netCDF file"),
    "flipped bytes in a pdem file": (_flip_bytes, "pdem/span1_deflection.nc",
                                     r"unreadable netCDF file \(NetCDF: HDF error\)"),
    "batch copied over another": (_copy_over, "samples/mcm/batch-0001.nc",
                                  "holds batch 0, not batch 1"),
}


def _assert_same_results(undamaged: Path, results: Path) -> None:
    """Every netCDF file (each group) of ``results`` holds the arrays of ``undamaged``,
    bit for bit, its wall times aside."""
    files = sorted(undamaged.rglob("*.nc"))
    assert sorted(results.rglob("*.nc")) == [results / f.relative_to(undamaged) for f in files]
    for file in files:
        with netCDF4.Dataset(file) as nc:
            groups = [None, *nc.groups]
        for group in groups:
            with (xr.open_dataset(file, group=group, engine="netcdf4") as want,
                  xr.open_dataset(results / file.relative_to(undamaged), group=group,
                                  engine="netcdf4") as got):
                drop = [v for v in want.variables if WALL_TIMES.search(str(v))]
                xr.testing.assert_equal(got.drop_vars(drop).load(), want.drop_vars(drop).load())


@pytest.mark.parametrize("case", list(CASES))
def test_a_damaged_file_is_refused_by_name_and_repaired_as_the_message_says(
        undamaged, tmp_path, case):
    damage, name, what = CASES[case]
    results = tmp_path / "results"
    shutil.copytree(undamaged, results)
    command = _command(tmp_path, "results")
    damage(results / name)
    res = _run(command)
    output = res.stdout + res.stderr
    assert res.returncode != 0
    message = re.search(rf"^\S*Error: ({re.escape(str(results / name))}\b.*)$", output, re.M)
    assert message, output[-3000:]
    assert re.search(what, message[1]), message[1]
    repair = REPAIR.search(message[1])
    assert repair and str(results / name) in shlex.split(repair[1]), message[1]
    res = _run([*command, *shlex.split(repair[1])])
    assert res.returncode == 0, (res.stdout + res.stderr)[-3000:]
    _assert_same_results(undamaged, results)


def test_a_deleted_intermediate_is_remade_by_the_documented_command(undamaged, tmp_path):
    results = tmp_path / "results"
    shutil.copytree(undamaged, results)
    command = _command(tmp_path, "results")
    batch = results / "samples/pdem/batch-0001.nc"
    batch.unlink()
    # what Snakemake 9 does: the files made from it are there, so nothing is planned
    res = _run(command)
    assert res.returncode == 0 and "Nothing to be done" in res.stdout + res.stderr
    assert not batch.exists()
    # the repair docs/pipeline.md gives (the messages' one): --forcerun the file
    repair = REPAIR.search(repair_command([batch]))
    assert repair and repair[1] in (ROOT / "docs/pipeline.md").read_text().replace(
        "PATH", str(batch))
    res = _run([*command, *shlex.split(repair[1])])
    assert res.returncode == 0, (res.stdout + res.stderr)[-3000:]
    _assert_same_results(undamaged, results)

"""Atomic netCDF writes with CF attributes and provenance."""

import hashlib
import re
import shutil
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

import ttbpdem
from ttbpdem.stages import run_stage
from ttbpdem.stages.runner import _input_config_hash
from ttbpdem.storage import (
    BatchMismatchError,
    UnreadableFileError,
    _reading,
    annotate,
    check_batch_points,
    open_batches,
    read_attributes,
    read_dataset,
    write_dataset,
)

from configs import planar_config


def _e(path):
    """``path`` as a regular expression matching it."""
    return re.escape(str(path))


def _ds():
    return xr.Dataset({"a": ("x", np.arange(3.0), {"units": "m", "long_name": "a thing"})},
                      coords={"x": ("x", np.arange(3), {"units": "1", "long_name": "index"})})


def test_round_trip_with_provenance(tmp_path):
    out = write_dataset(annotate(_ds(), title="t", config={"k": 1, "j": [2.5]}),
                        tmp_path / "f.nc")
    back = read_dataset(out)
    assert back.attrs["Conventions"] == "CF-1.11" and back.attrs["title"] == "t"
    assert back.attrs["source"] == f"ttbpdem {ttbpdem.__version__}"
    # the config hash is the first 16 hex digits of SHA-256 of the canonical JSON (keys
    # sorted), worked out here from the text
    assert back.attrs["config_hash"] == hashlib.sha256(
        b'{"j": [2.5], "k": 1}').hexdigest()[:16]
    np.testing.assert_array_equal(back["a"].values, np.arange(3.0))
    assert back["a"].attrs["units"] == "m" and back["x"].attrs["long_name"] == "index"


def test_config_hash_follows_the_content_not_the_key_order():
    def digest(config):
        return annotate(_ds(), title="t", config=config).attrs["config_hash"]

    assert digest({"a": 1, "b": {"c": 2, "d": 3}}) == digest({"b": {"d": 3, "c": 2}, "a": 1})
    assert digest({"a": 1}) != digest({"a": 2}) != digest({"a": 2, "b": None})
    assert "config_hash" not in annotate(_ds(), title="t").attrs


def test_missing_units_refused():
    ds = _ds()
    ds["b"] = ("x", np.ones(3))
    with pytest.raises(ValueError, match="'b'"):
        annotate(ds, title="t")


def test_failed_write_leaves_nothing_behind(tmp_path):
    target = tmp_path / "f.nc"
    write_dataset(_ds(), target)
    before = target.read_bytes()
    broken = _ds()
    broken["c"] = ("x", np.array([object(), 1, "s"], dtype=object))  # netCDF cannot store it
    with pytest.raises(Exception):  # noqa: B017 - whatever the engine raises
        write_dataset(broken, target)
    assert target.read_bytes() == before  # the old file is intact
    assert [p.name for p in tmp_path.iterdir()] == ["f.nc"]  # no temporary file is left


def _batch(points, batch):
    return xr.Dataset({"a": ("point", points.astype(float), {"units": "m", "long_name": "a"})},
                      coords={"point": ("point", points, {"units": "1", "long_name": "index"})},
                      attrs={"batch": batch})


@pytest.fixture
def batches(tmp_path):
    folder = tmp_path / "samples" / "mcm"
    return [write_dataset(_batch(np.arange(3 * b, 3 * b + 3), b), folder / f"batch-{b:04d}.nc")
            for b in range(3)]


def test_batches_tile_their_sample_set(batches):
    np.testing.assert_array_equal(open_batches(batches, n_points=9)["a"].values, np.arange(9.0))


def _wheel_batch(points, batch):
    """A batch of two spatial-like output variables: a car-body series on ``vehicle`` and a
    wheel series on ``vehicle, wheelset, side``, with values that name their indices."""
    dims = ("point", "time", "vehicle", "wheelset", "side")
    shape = (points.size, 5, 8, 4, 2)
    wheel = (np.arange(np.prod(shape[1:])).reshape(shape[1:]) + 1000.0 * points[:, None, None,
                                                                               None, None])
    coords = {"point": ("point", points), "time": ("time", 0.1 * np.arange(5)),
              "vehicle": ("vehicle", np.arange(1, 9)), "wheelset": ("wheelset", np.arange(1, 5)),
              "side": ("side", ["left", "right"])}
    return xr.Dataset({"force": (dims, wheel, {"units": "N", "long_name": "force"}),
                       "body": (dims[:3], wheel[..., 0, 0], {"units": "m", "long_name": "body"}),
                       "other": (dims[:3], -wheel[..., 0, 0], {"units": "m", "long_name": "o"})},
                      coords=coords, attrs={"batch": batch})


def test_batches_load_only_the_series_their_responses_read(tmp_path):
    """The statistics stages read a few series of batches that hold every vehicle's and
    wheel's (12 GB for the paper's 9999 samples): ``sample_batches`` loads the responses'
    variables at the indices they select, and each response's series is the same as from
    the whole set, to the bit."""
    from ttbpdem.stages.jobs import sample_batches, select_response

    folder = tmp_path / "samples" / "mcm"
    paths = [str(write_dataset(_wheel_batch(np.arange(3 * b, 3 * b + 3), b),
                               folder / f"batch-{b:04d}.nc")) for b in range(3)]
    responses = {"f": {"variable": "force", "vehicle": 3, "wheelset": 1, "side": "left"},
                 "g": {"variable": "force", "vehicle": 1, "wheelset": 1, "side": "right"},
                 "b": {"variable": "body", "vehicle": 4}}
    config = {"points": {"mcm": {"n_samples": 9}}, "responses": responses}
    whole = open_batches(paths, n_points=9)
    part = sample_batches(config, "mcm", paths)
    assert set(part.data_vars) == {"force", "body"}
    assert part.sizes["vehicle"] == 3 and part.sizes["wheelset"] == 1 and part.sizes["side"] == 2
    assert sum(da.nbytes for da in part.data_vars.values()) == 8 * 9 * 5 * (3 * 1 * 2 + 3)
    for spec in responses.values():
        np.testing.assert_array_equal(select_response(part, spec).values,
                                      select_response(whole, spec).values)
        assert select_response(part, spec).attrs == select_response(whole, spec).attrs
    one = sample_batches(config, "mcm", paths, ["g"])
    assert list(one.data_vars) == ["force"] and one.sizes["vehicle"] == 1
    assert one["force"].sel(vehicle=1, wheelset=1, side="right", time=0.2)[4] == 4000.0 + 128 + 1


def test_batch_overwritten_by_a_copy_of_another_is_refused_by_name(batches):
    shutil.copy(batches[0], batches[1])
    with pytest.raises(BatchMismatchError, match=rf"batch-0001\.nc holds batch 0, not batch 1 "
                                                 rf".*`--forcerun {_e(batches[1])}` added"):
        open_batches(batches)


def test_batches_that_repeat_skip_or_miss_points_are_refused():
    names = ["batch-0000.nc", "batch-0001.nc"]
    both = r"re-create them .*: run .* `--forcerun batch-000\d\.nc batch-000\d\.nc` added"
    with pytest.raises(BatchMismatchError, match=r"batch-0001\.nc holds points 2-4.*overlaps "
                                                 r"batch-0000\.nc: " + both):
        check_batch_points(names, [np.arange(3), np.arange(2, 5)], [None, None])
    with pytest.raises(BatchMismatchError, match="leaves points from 3 out: " + both):
        check_batch_points(names, [np.arange(3), np.arange(4, 6)], [0, 1])
    with pytest.raises(BatchMismatchError, match=r"batch-0000\.nc: its points are not unique.*: "
                                                 r"re-create it .*--forcerun batch-0000\.nc`"):
        check_batch_points(names, [np.array([0, 1, 1]), np.arange(3, 6)], [0, 1])
    with pytest.raises(BatchMismatchError, match="sample set has 7 points.*: " + both):
        check_batch_points(names, [np.arange(3), np.arange(3, 6)], [0, 1], n_points=7)


def test_truncated_file_named_with_the_command_that_re_creates_it(batches, tmp_path):
    data = batches[2].read_bytes()
    batches[2].write_bytes(data[:len(data) // 2])
    with pytest.raises(UnreadableFileError, match=rf"{_e(batches[2])}: unreadable netCDF file.*"
                                                  rf"rule simulate.*the snakemake command that "
                                                  rf"stopped with `--forcerun "
                                                  rf"{_e(batches[2])}` added"):
        open_batches(batches)
    points = write_dataset(_ds(), tmp_path / "points.nc")
    points.write_bytes(points.read_bytes()[:100])
    with pytest.raises(UnreadableFileError, match=rf"rule points.*--forcerun {_e(points)}`"):
        read_dataset(points)


def _flip_data(path):
    """Invert 64 bytes in the middle of a file: in the compressed data of a variable
    that fills most of it, so the header reads and the data do not."""
    data = bytearray(path.read_bytes())
    mid = len(data) // 2
    data[mid:mid + 64] = bytes(b ^ 0xFF for b in data[mid:mid + 64])
    path.write_bytes(data)
    return path


def _large(seed=0):
    noise = np.random.default_rng(seed).standard_normal(20000)
    return xr.Dataset({"a": ("x", noise, {"units": "m", "long_name": "noise"})},
                      attrs={"config_hash": "0123456789abcdef", "wall_time_s": 1.0})


def test_flipped_bytes_in_the_data_named_with_the_file(tmp_path):
    # the header reads, the data do not: netCDF4 raises RuntimeError('NetCDF: HDF error'),
    # which names no file
    path = _flip_data(write_dataset(_large(), tmp_path / "pdem" / "span1_deflection.nc"))
    assert read_attributes(path)["config_hash"] == "0123456789abcdef"
    with pytest.raises(UnreadableFileError, match=rf"{_e(path)}: unreadable netCDF file \(NetCDF: "
                                                  rf"HDF error\).*rule pdem.*--forcerun {_e(path)}`"
                       ) as err:
        read_dataset(path)
    assert isinstance(err.value.__cause__, RuntimeError)


def test_only_the_netcdf_library_s_errors_count_as_damage(tmp_path):
    path = tmp_path / "points.nc"
    for damage in (RuntimeError("NetCDF: HDF error"), OSError(-101, "NetCDF: HDF error"),
                   AttributeError("NetCDF: Can't open HDF5 attribute")):
        with pytest.raises(UnreadableFileError, match="points.nc: unreadable"), _reading(path):
            raise damage
    for other in (RuntimeError("no netCDF"), AttributeError("'Dataset' has no 'x'"),
                  FileNotFoundError(2, "No such file or directory"), KeyError("a")):
        with pytest.raises(type(other)) as err, _reading(path):
            raise other
        assert err.value is other
    with pytest.raises(FileNotFoundError):
        read_dataset(path)


def test_a_damaged_header_named_while_hashing_the_inputs(tmp_path):
    path = write_dataset(_large(), tmp_path / "samples" / "mcm" / "batch-0000.nc")
    assert _input_config_hash(str(path)) == "0123456789abcdef"
    path.write_bytes(path.read_bytes()[:2000])
    with pytest.raises(UnreadableFileError, match=rf"{_e(path)}: .*--forcerun {_e(path)}`"):
        _input_config_hash(str(path))


def test_compare_names_the_damaged_one_of_its_inputs(tmp_path):
    config = planar_config()
    inputs = {kind: [str(write_dataset(_large(k), tmp_path / kind / f"{name}.nc"))
                     for k, name in enumerate(config["responses"])] for kind in ("pdem", "mcm")}
    damaged = _flip_data(Path(inputs["mcm"][2]))
    with pytest.raises(UnreadableFileError, match=rf"^{_e(damaged)}: unreadable.*--forcerun "
                                                  rf"{_e(damaged)}`"):
        run_stage("compare", config, inputs, {"netcdf": str(tmp_path / "comparison.nc"),
                                              "csv": str(tmp_path / "comparison.csv")})


@pytest.mark.parametrize("stage", ["pdem", "mcm"])
def test_a_stage_refuses_a_batch_set_of_another_size(batches, tmp_path, stage):
    # the three files tile points 0-8, a whole set, but the configured sample set
    # (points.n_points, points.mcm.n_samples: keys the stage reads) is larger
    config = planar_config()
    with pytest.raises(BatchMismatchError, match="hold points 0-8, but the sample set has"):
        run_stage(stage, config, {"samples": [str(b) for b in batches], "points": str(batches[0])},
                  {"density": str(tmp_path / "d.nc"), "statistics": str(tmp_path / "s.nc")},
                  wildcards={"response": "span1_deflection"})

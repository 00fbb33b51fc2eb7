"""Batches on Dask: results independent of batch size, worker count and cluster; failures
named, the cluster's included."""

import json
import os
import signal
import socket
import subprocess
import sys
import threading
import time
import urllib.error
import urllib.request
from contextlib import contextmanager

import numpy as np
import psutil
import pytest

from ttbpdem import stages
from ttbpdem.batch import SINGLE_THREAD_ENV, ClusterError, SampleFailure, batch_slices, map_samples

from configs import planar_config

RESPONSES = ("bridge_midspan_deflection", "wheel_rail_normal_force",
             "carbody_vertical_acceleration")


@pytest.fixture(scope="module")
def small():
    cfg = planar_config(overrides={
        "points": {"n_points": 7, "voronoi_samples": 5000, "mcm": {"n_samples": 3}},
        "irregularity": {"n_harmonics": 2},
        "train": {"composition": ["tractor"]},
        "bridge": {"n_spans": 1},
        "simulation": {"start_before_bridge": 10.0},
        "responses": {"carbody3_displacement": None, "carbody4_acceleration": None},
    })
    irr = stages.irregularities(cfg, stages.point_set(cfg))
    return cfg, irr


def test_batch_slices_cover_every_point_once():
    sl = batch_slices(10, 4)
    assert [(s.start, s.stop) for s in sl] == [(0, 4), (4, 8), (8, 10)]
    with pytest.raises(ValueError, match="batch_size"):
        batch_slices(10, 0)


@pytest.mark.slow
def test_same_bits_whatever_batch_size_and_workers(small):
    cfg, irr = small
    whole = stages.simulate_batch(dict(cfg, dask={**cfg["dask"], "batch_size": 7}), irr, 0, 1)
    parts = [stages.simulate_batch(dict(cfg, dask={**cfg["dask"], "batch_size": 3}), irr, b, 2)
             for b in range(3)]
    for name in RESPONSES:
        joined = np.concatenate([p[name].values for p in parts])
        np.testing.assert_array_equal(joined, whole[name].values)
    np.testing.assert_array_equal(np.concatenate([p["point"].values for p in parts]),
                                  np.arange(7))


def test_failed_sample_is_named_not_dropped(small):
    cfg, irr = small
    bad = irr.copy(deep=True)
    bad["vertical_left"][4, 100] = np.nan
    with pytest.raises(SampleFailure, match=r"1 of 7 samples failed:\n  point 4: ValueError"):
        stages.simulate_batch(dict(cfg, dask={**cfg["dask"], "batch_size": 7}), bad, 0, 1)


def test_batch_index_out_of_range(small):
    cfg, irr = small
    with pytest.raises(ValueError, match="batch must be in"):
        stages.simulate_batch(cfg, irr, 5, 1)


@contextmanager
def _dask(*args):
    """A ``python -m dask ARGS`` process in its own session, killed on exit."""
    proc = subprocess.Popen([sys.executable, "-m", "dask", *args], start_new_session=True,
                            env={**os.environ, **SINGLE_THREAD_ENV},
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        yield proc
    finally:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()


@contextmanager
def _scheduler(tmp_path):
    """A scheduler on 127.0.0.1 started by the ``dask scheduler`` CLI; yields its address."""
    info = tmp_path / "scheduler.json"
    with _dask("scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard",
               "--scheduler-file", str(info)):
        deadline = time.monotonic() + 60
        while not info.exists() and time.monotonic() < deadline:
            time.sleep(0.2)
        time.sleep(0.2)  # the file is complete once written
        yield json.loads(info.read_text())["address"]


def _worker(address):
    return _dask("worker", address, "--nthreads", "1", "--no-nanny", "--no-dashboard",
                 "--host", "127.0.0.1")


def _wait_for_workers(address, n):
    from distributed import Client

    with Client(address, timeout=30) as client:
        client.wait_for_workers(n, timeout=60)


@pytest.mark.slow
def test_existing_cluster_gives_the_local_bits(small, tmp_path):
    cfg, irr = small
    cfg = dict(cfg, dask={**cfg["dask"], "batch_size": 7})
    local = stages.simulate_batch(cfg, irr, 0, 1)
    with _scheduler(tmp_path) as address, _worker(address), _worker(address):
        _wait_for_workers(address, 2)
        remote = stages.simulate_batch(dict(cfg, dask={**cfg["dask"],
                                                        "scheduler_address": address}), irr, 0, 1)
    for name in (*RESPONSES, "wheel_lift"):
        np.testing.assert_array_equal(remote[name].values, local[name].values)


def test_no_scheduler_or_no_worker_named_by_address(tmp_path):
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        port = sock.getsockname()[1]
    with pytest.raises(ClusterError, match=f"no Dask scheduler answers at .*127.0.0.1:{port}"):
        map_samples(time.sleep, 0.0, [()], 1, f"tcp://127.0.0.1:{port}", timeout=2)
    with _scheduler(tmp_path) as address:
        with pytest.raises(ClusterError, match=f"the Dask scheduler at {address} has no worker"):
            map_samples(time.sleep, 0.0, [()], 1, address, timeout=2)


def test_last_worker_dying_mid_batch_is_named(tmp_path):
    with _scheduler(tmp_path) as address, _worker(address) as worker:
        _wait_for_workers(address, 1)
        threading.Timer(2.0, os.killpg, (worker.pid, signal.SIGKILL)).start()
        with pytest.raises(ClusterError, match=f"scheduler at {address} lost its workers after "
                                               "0 of 3 samples"):
            map_samples(time.sleep, 5.0, [()] * 3, 1, address, timeout=5)


def _listening():
    """(ip, port) of every socket this process and its children listen on."""
    me = psutil.Process()
    found = set()
    for proc in [me, *me.children(recursive=True)]:
        try:
            found |= {(c.laddr.ip, c.laddr.port) for c in proc.net_connections("inet")
                      if c.status == psutil.CONN_LISTEN}
        except psutil.Error:
            pass
    return found


def _http_services():
    """(host, port) of the HTTP servers of the running cluster (its default client's)."""
    from distributed import default_client

    try:
        info = default_client().scheduler_info()
    except ValueError:  # no client yet
        return set()
    nodes = [info, *info["workers"].values()]
    return {(node["host"] if "host" in node else "127.0.0.1", port)
            for node in nodes for port in node.get("services", {}).values()}


def _serves_http(host, port):
    """Whether ``http://host:port/`` answers anything but 404 (Not Found)."""
    try:
        with urllib.request.urlopen(f"http://{host}:{port}/status", timeout=2):
            return True
    except urllib.error.HTTPError as err:
        return err.code != 404


def test_local_cluster_opens_no_dashboard_by_default():
    seen, http, served = set(), set(), set()
    stop = threading.Event()

    def watch():
        while not stop.is_set():
            seen.update(_listening())
            new = _http_services() - http
            served.update(address for address in new if _serves_http(*address))
            http.update(new)
            time.sleep(0.2)

    watcher = threading.Thread(target=watch)
    watcher.start()
    try:
        map_samples(time.sleep, 2.0, [()] * 2, 2)
    finally:
        stop.set()
        watcher.join()
    assert http and seen, "the watcher saw no cluster"
    assert {ip for ip, _ in seen} == {"127.0.0.1"}
    assert 8787 not in {port for _, port in seen}
    assert not served, f"HTTP pages served at {served}"

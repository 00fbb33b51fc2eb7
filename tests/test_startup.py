"""Start-up: numba caches its compiled kernels in the user's cache directory, not in the
installed package (a read-only site-packages would leave every process a cold cache), in a
folder of the package sources' own."""

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

import ttbpdem
from ttbpdem import source_key

PROBE = ("import ttbpdem, os, numba.core.config as c; "
         "print(os.environ['NUMBA_CACHE_DIR']); print(c.CACHE_DIR)")


def _probe(env: dict[str, str]) -> list[str]:
    res = subprocess.run([sys.executable, "-c", PROBE], env=env, capture_output=True,
                         text=True, check=True)
    return res.stdout.split()


@pytest.mark.skipif(sys.platform != "linux", reason="XDG cache location")
def test_importing_ttbpdem_sends_the_numba_cache_to_the_user_cache(tmp_path):
    env = {k: v for k, v in os.environ.items() if k != "NUMBA_CACHE_DIR"}
    env["XDG_CACHE_HOME"] = str(tmp_path)
    expected = str(tmp_path / "ttbpdem" / "numba" / source_key())
    assert _probe(env) == [expected, expected]


@pytest.mark.skipif(sys.platform != "linux", reason="XDG cache location")
def test_a_changed_source_file_gets_a_cache_of_its_own(tmp_path):
    # numba checks a cached kernel against its own file only: a copy of the package with
    # one module edited (a kernel's callee, say) must not find the original's cache
    copy = tmp_path / "src" / "ttbpdem"
    shutil.copytree(Path(ttbpdem.__file__).parent, copy,
                    ignore=shutil.ignore_patterns("__pycache__"))
    env = {k: v for k, v in os.environ.items() if k != "NUMBA_CACHE_DIR"}
    env.update(XDG_CACHE_HOME=str(tmp_path / "cache"), PYTHONPATH=str(copy.parent))
    same = _probe(env)
    assert same[0] == str(tmp_path / "cache" / "ttbpdem" / "numba" / source_key())
    linalg = copy / "linalg.py"
    linalg.write_text(linalg.read_text() + "\n# edited\n")
    edited = _probe(env)
    assert edited[0] == edited[1] != same[0]
    assert Path(edited[0]).parent == Path(same[0]).parent


def test_a_numba_cache_dir_the_user_set_is_kept(tmp_path):
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "mine")}
    assert _probe(env) == [str(tmp_path / "mine")] * 2

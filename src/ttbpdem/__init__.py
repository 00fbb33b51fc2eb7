"""Probability density evolution of train-track-bridge responses under random
track irregularities, after Yu & Mao (2017), Engineering Structures 144, 120-138.

Importing the package points numba's cache (``NUMBA_CACHE_DIR``) at the user's cache
directory, ``ttbpdem/numba/KEY`` under :func:`platformdirs.user_cache_dir`
(``$XDG_CACHE_HOME/ttbpdem/numba/KEY`` or ``~/.cache/ttbpdem/numba/KEY`` on Linux),
unless the variable is set and not empty: numba would otherwise write its cache into the
installed package (a read-only site-packages leaves every process a cold cache, about
9 s of compilation). ``KEY`` is a hash of the package's Python sources
(:func:`source_key`): numba checks a cached kernel against its own file only, so a
kernel whose callee in another module changed would otherwise run the old callee's
machine code. Child processes (Dask workers, Snakemake jobs) inherit it; a process that
imported numba before ttbpdem keeps numba's own choice.
"""

import hashlib
import os
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path

from platformdirs import user_cache_dir


def source_key(package: Path = Path(__file__).parent) -> str:
    """A 16-hex-digit hash of every ``.py`` file under ``package`` (names and contents)."""
    digest = hashlib.sha256()
    for path in sorted(package.rglob("*.py")):
        digest.update(path.relative_to(package).as_posix().encode() + b"\0")
        digest.update(path.read_bytes() + b"\0")
    return digest.hexdigest()[:16]


if not os.environ.get("NUMBA_CACHE_DIR"):
    os.environ["NUMBA_CACHE_DIR"] = str(Path(user_cache_dir("ttbpdem")) / "numba"
                                        / source_key())

try:
    __version__ = version("ttbpdem")
except PackageNotFoundError:  # pragma: no cover - running from a source tree
    __version__ = "0+unknown"

__all__ = ["__version__", "source_key"]

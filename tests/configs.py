"""The shipped config files the tests build on, as the CLI and Snakemake read them.

The embedded default (``config/config.yaml``) is the spatial model; the planar model's
default is ``config/planar.yaml`` over it, the base of the tests written for the planar
model and of the spatial tests that start from its vehicle, track and bridge data with a
few keys changed (their measured figures were taken on it).
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

from ttbpdem.config import load_config

ROOT = Path(__file__).resolve().parents[1]
DEFAULT = ROOT / "config" / "config.yaml"
#: the files of the planar default, in the order Snakemake merges them
PLANAR = (DEFAULT, ROOT / "config" / "planar.yaml")


def planar_config(*files: str | Path, overrides: Mapping[str, Any] | None = None
                  ) -> dict[str, Any]:
    """The planar default, then ``files`` (relative to the repository root) and
    ``overrides``, validated (:func:`ttbpdem.config.load_config`)."""
    return load_config(*PLANAR, *(ROOT / f for f in files), overrides=overrides)

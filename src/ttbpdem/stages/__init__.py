"""The pipeline's stages as plain functions: config (and input files) in, Datasets out.

Snakemake's thin script (``workflow/scripts/stage.py``) and the command line
(:mod:`ttbpdem.cli`) both call these, so a stage gives the same numbers whichever
way it is run. Nothing here imports Snakemake.

Each stage family's module holds its stages' computations and their adapters
(``_run_<stage>``: a :class:`Job` in, its files written):

- :mod:`.sampling`: ``points``, ``mcm_points``, ``irregularities``, ``mcm_irregularities``;
- :mod:`.simulation`: ``contact_table``, ``contact_figures``, ``simulate``,
  ``deterministic``;
- :mod:`.sweep`: ``speed_sweep``, ``random_sweep_speed``, ``random_sweep``;
- :mod:`.statistics`: ``pdem``, ``mcm``, ``compare``, ``reliability``, ``summary``;
- :mod:`.efficiency`: ``efficiency_pdem``, ``efficiency``;
- :mod:`.plots`: ``figures``, ``response_figures``, ``contact_position_figure``.

:mod:`.jobs` is what an adapter is given (the :class:`Job`, the sample batches and
their configured responses); :mod:`.params` what each stage is (its adapter, the config
keys it reads, :data:`READS`, and the hash of its code, :func:`stage_code`);
:mod:`.runner` runs one by name (:func:`run_stage`), every file it writes carrying its
:func:`provenance`. Each stage reads only the config keys :data:`READS` names (its
rule's params) and is given nothing else.

This file only gathers the public names. A stage's code hash covers its adapter, what
the adapter calls of its family's module, and the modules those import: this file
(Python runs it) but none of the other families (:func:`ttbpdem.provenance.import_closure`).
"""

from .jobs import Job, batch_wall_time, input_paths, sample_batches, select_response
from .params import (
    READS,
    RUNTIME,
    STAGE_NAMES,
    STAGES,
    adapter,
    config_slice,
    stage_code,
    stage_config,
    stage_params,
    with_runtime,
)
from .plots import wheel_on_bridge
from .runner import provenance, run_stage
from .sampling import _lattice_score as _lattice_score  # tests/test_irregularity.py reads it
from .sampling import bridge_extent, irregularities, mcm_point_set, point_set
from .simulation import deterministic, simulate_batch
from .statistics import compare_stage, mcm_stage, pdem_stage, reliability_stage

__all__ = ["Job", "batch_wall_time", "input_paths", "sample_batches", "select_response",
           "READS", "RUNTIME", "STAGE_NAMES", "STAGES", "adapter", "config_slice",
           "stage_code", "stage_config", "stage_params", "with_runtime", "wheel_on_bridge",
           "provenance", "run_stage", "bridge_extent", "irregularities", "mcm_point_set",
           "point_set", "deterministic", "simulate_batch", "compare_stage", "mcm_stage",
           "pdem_stage", "reliability_stage"]

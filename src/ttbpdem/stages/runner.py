"""Running one stage by name (:func:`run_stage`): the job it is given, the provenance
every file it writes carries (:func:`provenance`) and its log.
"""

from __future__ import annotations

import contextlib
import time
import traceback
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from .. import __version__
from ..provenance import git_commit
from ..storage import config_hash, read_attributes
from .jobs import Job, input_paths
from .params import adapter, stage_code, stage_config, stage_params


def _input_config_hash(path: str) -> str:
    """The ``config_hash`` of an input file (``"none"`` for a file that has none).

    Raises
    ------
    UnreadableFileError
        If the netCDF file is truncated or corrupt (naming it and its repair).
    """
    if not path.endswith(".nc"):
        return "none"
    return str(read_attributes(path).get("config_hash", "none"))


def provenance(name: str, params: Mapping[str, Any], inputs: Mapping[str, Any]
               ) -> dict[str, str]:
    """The provenance every output of a run of stage ``name`` carries.

    Returns
    -------
    dict
        ``ttbpdem_version``; ``git_commit`` (:func:`ttbpdem.provenance.git_commit`);
        ``code_hash`` (:func:`~ttbpdem.stages.params.stage_code`); ``config_hash``: of
        the stage's ``params`` and of the ``config_hash`` of each input file, so it
        covers the whole upstream configuration the output depends on.
    """
    upstream = {key: [_input_config_hash(p) for p in input_paths(value)]
                for key, value in sorted(inputs.items())}
    return {"ttbpdem_version": __version__, "git_commit": git_commit(),
            "code_hash": stage_code(name),
            "config_hash": config_hash({"params": params, "inputs": upstream})}


def run_stage(name: str, config: Mapping[str, Any], inputs: Mapping[str, Any],
              outputs: Mapping[str, str], threads: int = 1, log: str | None = None,
              wildcards: Mapping[str, str] | None = None) -> None:
    """Run stage ``name``: read ``inputs``, compute, write ``outputs`` atomically.

    The stage is given only :func:`~ttbpdem.stages.params.stage_config` of ``config``:
    what it reads. A failure's traceback goes to ``log`` before the exception
    propagates.

    Parameters
    ----------
    name : str
        One of :data:`~ttbpdem.stages.params.STAGE_NAMES` (a Snakemake rule's name).
    config : mapping
        The validated configuration, or the part of it the stage reads (a rule's
        params with the :data:`~ttbpdem.stages.params.RUNTIME` settings).
    inputs, outputs : mapping
        Named file paths (the rule's ``input`` and ``output``).
    threads : int
        Cores the stage may use.
    log : str, optional
        File that receives the stage's log (stdout and stderr), appended.
    wildcards : mapping, optional
        The rule's wildcards (``batch`` for ``simulate``, ``response`` for ``pdem``).
    """
    stage = adapter(name)
    wildcards = dict(wildcards or {})
    with contextlib.ExitStack() as stack:
        if log is not None:
            Path(log).parent.mkdir(parents=True, exist_ok=True)
            fh = stack.enter_context(open(log, "a"))
            stack.enter_context(contextlib.redirect_stdout(fh))
            stack.enter_context(contextlib.redirect_stderr(fh))
        start = time.perf_counter()
        try:
            job = Job(stage_config(name, config, wildcards), inputs, outputs, threads,
                      wildcards, provenance(name, stage_params(name, config, wildcards),
                                            inputs))
            stage(job)
        except BaseException:
            traceback.print_exc()
            raise
        print(f"stage {name} finished in {time.perf_counter() - start:.2f} s")

"""What each stage is: its adapter (:data:`STAGES`), the config keys it reads
(:data:`READS`: its rule's params), the runtime settings it is also given
(:data:`RUNTIME`) and the hash of the code it runs (:func:`stage_code`: its rule's
``code`` param).

The workflow's rules take their params from here (``workflow/rules/common.smk``), the
runner what a job is given (:func:`ttbpdem.stages.runner.run_stage`).
"""

from __future__ import annotations

import copy
from collections.abc import Callable, Iterable, Mapping, Sequence
from typing import Any

from ..provenance import code_hash
from . import efficiency, plots, sampling, simulation, statistics, sweep
from .jobs import Job

#: The adapter of each stage (a :class:`~ttbpdem.stages.jobs.Job` in, its files
#: written), by name, in pipeline order.
STAGES: dict[str, Callable[[Job], None]] = {
    **sampling.STAGES, **simulation.STAGES, **sweep.STAGES, **statistics.STAGES,
    **efficiency.STAGES, **plots.STAGES}

#: Names of the stages, in pipeline order.
STAGE_NAMES: tuple[str, ...] = tuple(STAGES)

_AXLES = ("train.composition", "train.vehicle_types.*.L", "train.vehicle_types.*.Lc",
          "train.vehicle_types.*.Lt", "train.vehicle_types.*.front_overhang",
          "train.vehicle_types.*.rear_overhang")
_LAYOUT = (*_AXLES, "bridge.n_spans", "bridge.span_length", "simulation.start_before_bridge",
           "simulation.exit_margin", "track.margin")
_SIMULATION = ("train", "track", "bridge", "simulation", "contact")
#: What a sweep over speed reads: the simulation's sections but the speed it replaces.
_SWEEP = ("train.composition", "train.vehicle_types", *_SIMULATION[1:])
_WHERE = tuple(f"responses.{{response}}.{key}"
               for key in ("variable", "span", "vehicle", "wheelset", "side"))
_SELECTION = (*_WHERE, "responses.{response}.peak")

#: The config keys each stage reads, as dotted paths (``*``: every key; ``{response}``:
#: the job's wildcard; a path the config lacks is left out): the rule's params, so a
#: change re-runs just the stages that read it, and all that the stage is given.
READS: dict[str, tuple[str, ...]] = {
    "points": (*(f"points.{key}" for key in (
        "n_points", "lattice", "generator_criterion", "cell_centred", "n_candidates",
        "voronoi_samples", "cell_topology", "score_dx", "score_filters")),
        "study.seed", "irregularity", *_LAYOUT),
    "mcm_points": ("points.mcm", "study.seed", "irregularity.n_harmonics",
                   "irregularity.components"),
    "contact_table": ("contact",),
    "contact_figures": (),
    "irregularities": ("irregularity", *_LAYOUT),
    "mcm_irregularities": ("irregularity", *_LAYOUT),
    "simulate": (*_SIMULATION, "dask.batch_size"),
    "deterministic": (*_SIMULATION, "deterministic"),
    "speed_sweep": (*_SWEEP, "speed_sweep"),
    "random_sweep_speed": _SWEEP,
    "random_sweep": ("random_sweep.quantile", "pdem.extreme_cells", "pdem.grid_margin",
                     "pdem.limiter", "pdem.cfl"),
    "pdem": (*_SELECTION, "pdem", "points.n_points"),
    "mcm": (*_SELECTION, "pdem.n_cells", "pdem.grid_margin", "pdem.extreme_cells", "mcm",
            "points.mcm.n_samples"),
    "compare": ("responses.*.variable",),
    "reliability": (*(f"responses.*.{key}" for key in (
        "variable", "span", "vehicle", "wheelset", "side", "peak", "limits")),
        "pdem.extreme_cells", "pdem.grid_margin", "pdem.limiter", "pdem.cfl",
        "points.n_points", "points.mcm.n_samples"),
    "summary": ("summary", "irregularity.spectrum", *_AXLES, "train.speed_kmh",
                "simulation.start_before_bridge", "bridge.E", "bridge.I",
                "bridge.mass_per_length", "bridge.span_length"),
    "efficiency_pdem": ("points", "study.seed", "irregularity", *_LAYOUT, *_SIMULATION,
                        "pdem", "responses"),
    "efficiency": ("efficiency", "responses", "points.mcm.n_samples"),
    "figures": ("irregularity.band", "irregularity.half_gauge"),
    "response_figures": (*_SELECTION, "points.mcm.n_samples"),
    "contact_position_figure": (*_WHERE, "points.mcm.n_samples", *_AXLES, "train.speed_kmh",
                                "bridge.n_spans", "bridge.span_length",
                                "simulation.start_before_bridge"),
}

#: Runtime settings a stage is also given: where and how it runs, never a reason to
#: re-run it (not params).
RUNTIME: dict[str, tuple[str, ...]] = {"simulate": ("dask",), "speed_sweep": ("dask",),
                                       "random_sweep_speed": ("dask",),
                                       "efficiency_pdem": ("dask",)}


_ABSENT = object()


def _prune(value: Any, path: Sequence[str]) -> Any:
    """The part of ``value`` on ``path`` (nested dicts), or ``_ABSENT``."""
    if not path:
        return copy.deepcopy(value)
    if not isinstance(value, Mapping):
        return _ABSENT
    keys = list(value) if path[0] == "*" else [path[0]] if path[0] in value else []
    parts = {k: _prune(value[k], path[1:]) for k in keys}
    parts = {k: v for k, v in parts.items() if v is not _ABSENT}
    return parts if parts or path[0] == "*" else _ABSENT


def _merge(into: dict[str, Any], part: Mapping[str, Any]) -> dict[str, Any]:
    """Merge nested dict ``part`` into ``into`` (in place) and return it."""
    for key, value in part.items():
        if isinstance(value, Mapping) and isinstance(into.get(key), dict):
            _merge(into[key], value)
        else:
            into[key] = value
    return into


def config_slice(config: Mapping[str, Any], paths: Iterable[str],
                 wildcards: Mapping[str, str] | None = None) -> dict[str, Any]:
    """The keys ``paths`` of ``config``, nested as in ``config``.

    Parameters
    ----------
    config : mapping
        A configuration (or a slice of one).
    paths : iterable of str
        Dotted key paths; ``*`` matches every key, ``{name}`` is wildcard ``name``.
    wildcards : mapping, optional
        The job's wildcards.

    Raises
    ------
    ValueError
        If a path names a wildcard that ``wildcards`` lacks.
    """
    out: dict[str, Any] = {}
    for path in paths:
        try:
            keys = path.format(**(wildcards or {})).split(".")
        except KeyError as err:
            raise ValueError(f"config path {path!r} needs the wildcard {err}") from None
        part = _prune(config, keys)
        if part is not _ABSENT:
            _merge(out, part)
    return out


def adapter(name: str) -> Callable[[Job], None]:
    """The adapter of stage ``name`` (:data:`STAGES`).

    Raises
    ------
    ValueError
        If ``name`` is not one of :data:`STAGE_NAMES`.
    """
    if name not in STAGES:
        raise ValueError(f"unknown stage {name!r}; allowed: {list(STAGE_NAMES)}")
    return STAGES[name]


def stage_params(name: str, config: Mapping[str, Any],
                 wildcards: Mapping[str, str] | None = None) -> dict[str, Any]:
    """What stage ``name`` reads from ``config`` (:data:`READS`): its rule's params."""
    adapter(name)
    return config_slice(config, READS[name], wildcards)


def stage_config(name: str, config: Mapping[str, Any],
                 wildcards: Mapping[str, str] | None = None) -> dict[str, Any]:
    """All that stage ``name`` is given of ``config``: its params and its
    :data:`RUNTIME` settings."""
    adapter(name)
    return config_slice(config, (*READS[name], *RUNTIME.get(name, ())), wildcards)


def with_runtime(name: str, params: Mapping[str, Any], config: Mapping[str, Any]
                 ) -> dict[str, Any]:
    """A rule's params (:func:`stage_params`) with the stage's :data:`RUNTIME`
    settings taken from ``config``: what Snakemake's adapter gives
    :func:`~ttbpdem.stages.runner.run_stage`."""
    adapter(name)
    return _merge(copy.deepcopy(dict(params)), config_slice(config, RUNTIME.get(name, ())))


def stage_code(name: str) -> str:
    """Hash of the code stage ``name`` runs (:func:`ttbpdem.provenance.code_hash`):
    its rule's ``code`` param."""
    run = adapter(name)
    return code_hash(run.__module__, run.__name__)

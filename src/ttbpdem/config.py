"""Configuration: load, fill defaults and validate against the JSON schema.

The schema is ``workflow/schemas/config.schema.yaml`` (shipped in the package as
``ttbpdem/schema/config.schema.yaml``). :func:`validate_config` is the one check: the
CLI and the Python API call it through :func:`load_config`, and the Snakefile calls it on
the config Snakemake loaded (then ``snakemake.utils.validate`` on the same schema), so
both doors accept and refuse the same files. It also makes numbers of what YAML 1.1
reads otherwise where the schema asks for a number (``3.25e7`` is text to PyYAML and
Snakemake; ``31.0`` for an integer is 31) and refuses non-finite numbers anywhere.
"""

from __future__ import annotations

import copy
import math
import re
from collections.abc import Iterable, Iterator, Mapping
from functools import cache
from importlib.resources import files
from pathlib import Path
from typing import Any

import jsonschema
import yaml

__all__ = ["ConfigError", "config_files", "load_config", "merge_config_files",
           "validate_config", "schema", "default_config_path"]


class ConfigError(ValueError):
    """An invalid configuration; the message names the key and what is allowed."""


@cache
def _schema_text() -> str:
    return files("ttbpdem").joinpath("schema/config.schema.yaml").read_text()


def schema() -> dict[str, Any]:
    """The configuration JSON schema (a fresh copy)."""
    return yaml.safe_load(_schema_text())


def default_config_path() -> Path:
    """Path of the embedded default ``config/config.yaml`` in a source checkout."""
    return Path(__file__).resolve().parents[2] / "config" / "config.yaml"


#: A number as YAML 1.2 and JSON write it (PyYAML, YAML 1.1, reads ``3.25e7`` as text).
_NUMBER = re.compile(r"[-+]?(\.[0-9]+|[0-9]+(\.[0-9]*)?)([eE][-+]?[0-9]+)?")


def _is_integer(checker: Any, instance: Any) -> bool:
    return isinstance(instance, int) and not isinstance(instance, bool)


def _validator_class(cls: type[jsonschema.protocols.Validator]) -> type:
    """A validator class that fills ``default`` values into the instance as it goes and
    counts only ``int`` as an integer (the draft's ``31.0`` breaks ``range`` later)."""
    validate_properties = cls.VALIDATORS["properties"]

    def set_defaults(validator: Any, properties: Mapping[str, Any], instance: Any,
                     schema_: Mapping[str, Any]) -> Iterator[jsonschema.ValidationError]:
        if isinstance(instance, dict):
            for name, sub in properties.items():
                if "default" in sub and name not in instance:
                    instance[name] = copy.deepcopy(sub["default"])
        yield from validate_properties(validator, properties, instance, schema_)

    checker = cls.TYPE_CHECKER.redefine("integer", _is_integer)
    return jsonschema.validators.extend(cls, {"properties": set_defaults}, type_checker=checker)


def _as_number(instance: Any, expected: str | list[str]) -> int | float | None:
    """``instance`` as the number of type ``expected`` it means (an integral float or a
    number written as text), or None where it means none."""
    types = {expected} if isinstance(expected, str) else set(expected)
    if isinstance(instance, str) and _NUMBER.fullmatch(instance):
        value = float(instance)
    elif isinstance(instance, float):
        value = instance
    else:
        return None
    if "integer" in types and value.is_integer():
        return int(value)
    return value if "number" in types and isinstance(instance, str) else None


def _type_errors(errors: Iterable[jsonschema.ValidationError]
                 ) -> Iterator[jsonschema.ValidationError]:
    """The ``type`` errors among ``errors`` and their sub-errors (of ``oneOf`` branches)."""
    for error in errors:
        if error.validator == "type":
            yield error
        yield from _type_errors(error.context or ())


def _coerce_numbers(config: dict[str, Any], validator: Any) -> None:
    """Replace, in place, every value the schema refuses for its type but that means a
    number of that type (see :func:`_as_number`)."""
    while fixes := [(list(e.absolute_path), value)
                    for e in _type_errors(list(validator.iter_errors(config)))
                    if (value := _as_number(e.instance, e.validator_value)) is not None]:
        for path, value in fixes:
            node: Any = config
            for key in path[:-1]:
                node = node[key]
            node[path[-1]] = value


def _clear_nulls(config: dict[str, Any], validator: Any) -> None:
    """Remove, in place, every key of a mapping whose value is null where the schema
    takes no null: the key is then unset, as if no file had set it (its schema default
    applies), which clears a value inherited from a base file. Snakemake deep-merges
    its ``--configfile`` files as :func:`load_config` does, and keeps the null, so both
    doors clear the same keys here."""
    while paths := [list(e.absolute_path) for e in _type_errors(list(validator.iter_errors(config)))
                    if e.instance is None and e.absolute_path]:
        cleared = 0
        for path in paths:
            node: Any = config
            for key in path[:-1]:
                node = node[key]
            if isinstance(node, dict) and node.get(path[-1], 0) is None:
                del node[path[-1]]
                cleared += 1
        if not cleared:  # nulls in lists: left to the validation's messages
            return


def _non_finite(node: Any, key: str = "") -> list[str]:
    """Messages naming every NaN or infinite number in ``node`` (a schema's comparisons
    with NaN are all false, so ``minimum`` and ``maximum`` would let it through)."""
    if isinstance(node, float):
        return [] if math.isfinite(node) else [
            f"config key '{key or '<top level>'}': {node} is not allowed; "
            "allowed: a finite number"]
    if isinstance(node, Mapping):
        items: Iterable[tuple[Any, Any]] = node.items()
    elif isinstance(node, list):
        items = enumerate(node)
    else:
        return []
    return [m for k, v in items for m in _non_finite(v, f"{key}.{k}" if key else str(k))]


def _describe(error: jsonschema.ValidationError) -> str:
    key = ".".join(str(p) for p in error.absolute_path) or "<top level>"
    if error.validator == "additionalProperties":
        allowed = sorted(error.schema.get("properties", {}))
        extra = sorted(set(error.instance) - set(allowed))
        if allowed:
            return (f"config key '{key}': unknown key(s) {extra}; allowed keys: {allowed}")
        return f"config key '{key}': {error.message}"
    if error.validator == "enum":
        return (f"config key '{key}': {error.instance!r} is not allowed; "
                f"allowed values: {error.validator_value}")
    if error.validator == "type":
        return (f"config key '{key}': {error.instance!r} has the wrong type; "
                f"expected {error.validator_value}")
    if error.validator in ("minimum", "exclusiveMinimum", "maximum", "exclusiveMaximum"):
        word = {"minimum": ">=", "exclusiveMinimum": ">", "maximum": "<=",
                "exclusiveMaximum": "<"}[str(error.validator)]
        return f"config key '{key}': {error.instance!r} must be {word} {error.validator_value}"
    return f"config key '{key}': {error.message}"


def _semantic_checks(config: Mapping[str, Any]) -> list[str]:
    """Checks a JSON schema cannot express (relations between keys)."""
    problems = []
    low, high = config["irregularity"]["band"]
    if not low < high:
        problems.append(f"config key 'irregularity.band': low ({low}) must be below high ({high})")
    shift = config["contact"]["lateral_shift"]
    if not shift["min"] < shift["max"]:
        problems.append("config key 'contact.lateral_shift': min must be below max")
    train = config["train"]
    unknown = sorted(set(train["composition"]) - set(train["vehicle_types"]))
    if unknown:
        problems.append(f"config key 'train.composition': unknown vehicle type(s) {unknown}; "
                        f"allowed: {sorted(train['vehicle_types'])}")
    problems += _vehicle_type_checks(train["vehicle_types"])
    if problems:
        return problems
    problems += _point_checks(config)
    problems += _response_checks(config)
    problems += _summary_checks(config)
    problems += _efficiency_checks(config)
    problems += _irregularity_checks(config)
    problems += _model_checks(config)
    return problems


def _vehicle_type_checks(types: Mapping[str, Mapping[str, Any]]) -> list[str]:
    """Each vehicle type's axles inside it (:func:`ttbpdem.layout.body_centre`)."""
    from .layout import body_centre

    problems = []
    for name, v in types.items():
        if not v["Lt"] < v["Lc"] or 2 * (v["Lc"] + v["Lt"]) > v["L"]:
            problems.append(f"config key 'train.vehicle_types.{name}': need Lt < Lc and the "
                            f"wheelbase 2 (Lc + Lt) within the vehicle length L")
            continue
        try:
            body_centre(v)
        except ValueError as err:
            problems.append(f"config key 'train.vehicle_types.{name}': {err}")
    return problems


def _irregularity_checks(config: Mapping[str, Any]) -> list[str]:
    """The modulated zone (:func:`ttbpdem.irregularity.modulation_envelope`) and the
    components against the rail irregularities the model reads."""
    import numpy as np

    from . import irregularity, layout
    from .models import get

    section, problems = config["irregularity"], []
    try:
        irregularity.modulation_envelope(np.zeros(1), section,
                                         (0.0, layout.bridge_length(config)))
    except ValueError as err:
        problems.append(f"config key 'irregularity.modulation': {err}")
    model = get(config["simulation"]["model"])
    usable = [c for c in irregularity.COMPONENTS
              if set(irregularity.rail_variables([c])) & set(model.irregularities)]
    unused = [c for c in section["components"] if c not in usable]
    if unused:
        problems.append(f"config key 'irregularity.components': {unused} have no effect on "
                        f"simulation.model {model.name!r}, which reads "
                        f"{list(model.irregularities)}; allowed: {usable}")
    return problems


def _point_checks(config: Mapping[str, Any]) -> list[str]:
    from . import irregularity, points

    sec = config["points"]
    n = int(sec["n_points"])
    s = irregularity.dimension(config["irregularity"])
    n_units = len(points.units(n))
    if s > n_units:
        return [f"config key 'points.n_points': {n} has {n_units} units, fewer than the {s} "
                f"distinct lattice columns needed (2 * n_harmonics * components)"]
    # Korobov sets are needed only by these two settings (their order scan is O(n^2)).
    if sec["lattice"] == "korobov" or (sec["lattice"] == "adapted" and sec["n_candidates"] == 0):
        try:
            points.admissible_generators(n, s)
        except ValueError:
            if sec["lattice"] == "korobov":
                return [f"config key 'points.lattice': n_points = {n} admits no Korobov lattice "
                        f"in {s} dimensions (at most {points.max_distinct_dimension(n)}); "
                        f"allowed: {list(points.CONSTRUCTIONS)} ('adapted' and 'cbc' work for "
                        f"any n), or a prime n_points"]
            return [f"config key 'points.n_candidates': must be > 0 with lattice 'adapted' "
                    f"when n_points = {n} admits no Korobov lattice in {s} dimensions"]
    return []


def _response_checks(config: Mapping[str, Any]) -> list[str]:
    from .models import INDEX_DIMS, responses

    model = config["simulation"]["model"]
    available = responses(model)
    sizes = {"span": config["bridge"]["n_spans"], "vehicle": len(config["train"]["composition"])}
    problems = []
    for name, spec in config["responses"].items():
        if spec["variable"] not in available:
            problems.append(f"config key 'responses.{name}.variable': {spec['variable']!r} is "
                            f"not a response of simulation.model {model!r}; allowed: "
                            f"{sorted(available)}")
            continue
        needed = available[spec["variable"]].dims
        given = {k for k in INDEX_DIMS if k in spec}
        if given != set(needed):
            problems.append(f"config key 'responses.{name}': {spec['variable']} is selected by "
                            f"{list(needed)}, got {sorted(given)}")
        for key, size in sizes.items():
            if key in spec and spec[key] > size:
                problems.append(f"config key 'responses.{name}.{key}': {spec[key]} exceeds the "
                                f"{size} {key}(s) of the configuration")
    return problems


#: The variable of each response the ``summary`` section names.
SUMMARY_VARIABLES = {"vehicle_displacement": "carbody_vertical_displacement",
                     "bridge_deflection": "bridge_midspan_deflection",
                     "vertical_acceleration": "carbody_vertical_acceleration",
                     "lateral_acceleration": "carbody_lateral_acceleration"}


def _efficiency_checks(config: Mapping[str, Any]) -> list[str]:
    section, n = config["efficiency"], config["points"]["mcm"]["n_samples"]
    if not section["enabled"]:
        return []
    beyond = [m for m in section["mcm_counts"] if m >= n]
    return ([f"config key 'efficiency.mcm_counts': {beyond} must be below "
             f"points.mcm.n_samples = {n} (the reference the subsets are drawn from)"]
            if beyond else [])


def _summary_checks(config: Mapping[str, Any]) -> list[str]:
    section = config["summary"]
    if not section["enabled"]:
        return []
    problems = []
    for key, variable in SUMMARY_VARIABLES.items():
        name = section[key]
        if name is None and key == "lateral_acceleration":
            continue
        spec = config["responses"].get(name)
        if spec is None or spec["variable"] != variable:
            have = sorted(n for n, r in config["responses"].items() if r["variable"] == variable)
            problems.append(f"config key 'summary.{key}': {name!r} must name a response of "
                            f"variable {variable}; the config's: {have}")
    against = section["against"]
    if against and against["spectrum"] == config["irregularity"]["spectrum"]:
        problems.append(f"config key 'summary.against.spectrum': {against['spectrum']!r} must "
                        f"be the other spectrum than irregularity.spectrum")
    if against and Path(against["results"]) == Path(config["study"]["results"]):
        problems.append(f"config key 'summary.against.results': {against['results']!r} must "
                        f"be another study's folder than study.results")
    return problems


def _model_checks(config: Mapping[str, Any]) -> list[str]:
    """The selected model's own parameter constraints (:mod:`ttbpdem.models`)."""
    from .models import get

    return list(get(config["simulation"]["model"]).check_config(config))


def validate_config(config: dict[str, Any]) -> dict[str, Any]:
    """Validate ``config`` in place, filling in schema defaults, and return it.

    A null where the schema takes none unsets its key (:func:`_clear_nulls`): its
    schema default applies, so ``limits: null`` clears the limits a base file gave and
    ``vehicle_types: {trailer: null}`` drops an inherited vehicle type (a mapping such
    as ``limits: {}`` merges into the base file's and changes nothing). Where the
    schema asks for a number, a number written as text (``3.25e7``, which
    YAML 1.1 does not read as one) becomes that number, and an integral float (``31.0``)
    the integer where the schema asks for an integer; NaN and infinities are refused
    everywhere.

    Raises
    ------
    ConfigError
        Listing every problem, each naming the offending key and what is allowed.
    """
    validator = _validator_class(jsonschema.validators.validator_for(schema()))(schema())
    _clear_nulls(config, validator)
    _coerce_numbers(config, validator)
    errors = sorted(validator.iter_errors(config), key=lambda e: list(e.absolute_path))
    messages = _non_finite(config) + [_describe(e) for e in errors]
    if not messages:
        _resolve_profile_geometry(config)
        messages = _semantic_checks(config)
    if messages:
        raise ConfigError("invalid configuration:\n  " + "\n  ".join(messages))
    return config


def _resolve_profile_geometry(config: dict[str, Any]) -> None:
    """Fill ``contact.back_to_back``, ``gauge`` and ``rail_cant`` left null with the profile
    pair's nominal geometry (:func:`ttbpdem.contact.profiles.resolved_geometry`), in
    place: every stage, and every stage's params and hashes, see the numbers used."""
    from .contact.profiles import resolved_geometry

    config["contact"].update(resolved_geometry(config["contact"]))


def _merge(base: dict[str, Any], override: Mapping[str, Any]) -> dict[str, Any]:
    out = copy.deepcopy(base)
    for key, value in override.items():
        if isinstance(value, Mapping) and isinstance(out.get(key), dict):
            out[key] = _merge(out[key], value)
        else:
            out[key] = copy.deepcopy(value)
    return out


class _UniqueKeyLoader(yaml.SafeLoader):
    """A safe YAML loader that refuses a mapping with a key twice (PyYAML and Snakemake
    keep the last silently, dropping the first block without a word)."""

    def construct_mapping(self, node: yaml.MappingNode, deep: bool = False) -> dict:
        first: dict[Any, int] = {}
        for key_node, _ in node.value:
            if key_node.tag == "tag:yaml.org,2002:merge":   # '<<: *base' merges, keys may repeat
                continue
            key = self.construct_object(key_node, deep=True)
            if isinstance(key, (str, int, float, bool)) and key in first:
                raise yaml.constructor.ConstructorError(
                    None, None, f"key {key!r} appears twice (lines {first[key] + 1} and "
                    f"{key_node.start_mark.line + 1}): merge the two blocks",
                    key_node.start_mark)
            first.setdefault(key, key_node.start_mark.line)
        return super().construct_mapping(node, deep=deep)


def _read_config_file(path: str | Path) -> dict[str, Any]:
    """The mapping of config sections in the YAML file ``path``.

    Raises
    ------
    ConfigError
        One line naming the file: it cannot be read, is not YAML (a key twice in a
        mapping included), is empty or is not a mapping.
    """
    try:
        with open(path) as fh:
            data = yaml.load(fh, Loader=_UniqueKeyLoader)  # noqa: S506 (a SafeLoader)
    except OSError as err:
        raise ConfigError(f"config file {str(path)!r}: {err.strerror}") from None
    except yaml.YAMLError as err:
        mark = getattr(err, "problem_mark", None)
        where = f" at line {mark.line + 1}" if mark is not None else ""
        raise ConfigError(f"config file {str(path)!r}: not valid YAML{where} "
                          f"({getattr(err, 'problem', None) or err})") from None
    if data is None:
        raise ConfigError(f"config file {str(path)!r}: empty; a config file sets at least one "
                          f"section (study:, points:, ...)")
    if not isinstance(data, dict):
        raise ConfigError(f"config file {str(path)!r}: must be a mapping of config sections "
                          f"(study:, points:, ...) at its top level, got a {type(data).__name__}")
    return data


#: the file-level key naming the files a config file goes over (not a config section)
EXTENDS = "extends"


def _extended(path: Path, data: dict[str, Any]) -> list[Path]:
    """The files ``path``'s ``extends:`` names, relative to its folder, in order."""
    bases = data.pop(EXTENDS, [])
    if isinstance(bases, str):
        bases = [bases]
    if not isinstance(bases, list) or not all(isinstance(b, str) and b for b in bases):
        raise ConfigError(f"config file {str(path)!r}: {EXTENDS} = {bases!r} must be a file "
                          f"name or a list of them, relative to the file's folder "
                          f"(e.g. '{EXTENDS}: planar.yaml')")
    out = [(path.parent / base) for base in bases]
    for base, name in zip(out, bases, strict=True):
        if not base.is_file():
            raise ConfigError(f"config file {str(path)!r}: {EXTENDS}: {name!r} names no file "
                              f"({str(base)!r}); names are relative to the file's folder")
    return out


def config_files(paths: Iterable[str | Path]) -> list[tuple[Path, dict[str, Any]]]:
    """Each config file of ``paths`` with the files it ``extends:`` before it, read.

    A file may name, at its top level, ``extends: base.yaml`` (or a list): the files it
    goes over, relative to its own folder, resolved recursively, so a study file brings
    its base with it (``config/ci.yaml`` extends ``planar.yaml``, which extends
    ``config.yaml``). A file is applied once, where it first appears: giving a base
    before its study as well (``config/planar.yaml config/ci.yaml``) changes nothing.

    Returns
    -------
    list of (path, mapping)
        The files in the order they are merged (later ones override), each with its
        sections, ``extends`` removed.

    Raises
    ------
    ConfigError
        The first file that cannot be read, is not YAML, has a key twice, is empty, is
        not a mapping, names a base that is no file, or extends itself (a cycle),
        naming it.
    """
    out: dict[Path, dict[str, Any]] = {}

    def visit(path: Path, chain: tuple[Path, ...]) -> None:
        key = path.resolve()
        if key in chain:
            names = " -> ".join(str(p) for p in (*chain, key))
            raise ConfigError(f"config file {str(path)!r}: {EXTENDS} makes a cycle ({names})")
        if key in out:
            return
        data = _read_config_file(path)
        for base in _extended(path, data):
            visit(base, (*chain, key))
        out[key] = data

    for path in paths:
        visit(Path(path), ())
    return list(out.items())


def merge_config_files(paths: Iterable[str | Path],
                       overrides: Mapping[str, Any] | None = None) -> dict[str, Any]:
    """The sections of ``paths`` and the files they extend (:func:`config_files`),
    merged in order, then ``overrides``, not yet validated: what :func:`load_config`
    validates, and what the Snakefile puts in place of Snakemake's own merge of its
    config files (which knows no ``extends:``), with ``--config`` as ``overrides``."""
    config: dict[str, Any] = {}
    for _, data in config_files(paths):
        config = _merge(config, data)
    return _merge(config, overrides or {})


def load_config(*paths: str | Path, overrides: Mapping[str, Any] | None = None
                ) -> dict[str, Any]:
    """Read YAML config files (later ones override earlier ones, as Snakemake's
    ``--configfile`` does) with the files they ``extends:`` (:func:`config_files`), apply
    ``overrides``, fill defaults and validate.

    With no path, the embedded default ``config/config.yaml`` is read.
    """
    return validate_config(merge_config_files(paths or (default_config_path(),), overrides))

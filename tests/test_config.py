"""Configuration validation: every class of bad input fails early, naming the key."""

import copy
from pathlib import Path

import pytest
import yaml
from snakemake.utils import validate as snakemake_validate

from ttbpdem.config import (
    ConfigError,
    config_files,
    default_config_path,
    load_config,
    validate_config,
)

from configs import planar_config

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def raw():
    with open(default_config_path()) as fh:
        return yaml.safe_load(fh)


def _check(raw, mutate, *fragments):
    cfg = copy.deepcopy(raw)
    mutate(cfg)
    with pytest.raises(ConfigError) as err:
        validate_config(cfg)
    for frag in fragments:
        assert frag in str(err.value)


def test_default_config_is_valid_and_gets_defaults(raw):
    cfg = load_config()
    assert cfg["irregularity"]["modulation"]["start"] is None  # filled from the schema
    assert cfg["points"]["n_points"] == raw["points"]["n_points"]


def test_unknown_key(raw):
    _check(raw, lambda c: c["points"].update(n_pionts=5), "points", "n_pionts", "allowed keys",
           "n_points")


def test_unknown_top_level_key(raw):
    _check(raw, lambda c: c.update(simulaton={}), "simulaton", "allowed keys")


def test_wrong_type(raw):
    _check(raw, lambda c: c["points"].update(n_points="many"), "points.n_points", "integer")


def test_number_read_as_text_is_the_number_where_the_schema_asks_for_one(raw):
    # PyYAML reads 6.0e7 (YAML 1.1: no sign in the exponent) as text
    cfg = copy.deepcopy(raw)
    cfg["track"]["fastener"]["stiffness"] = "6.0e7"
    cfg["points"]["voronoi_samples"] = "2e4"
    cfg["mcm"] = {"kde_bandwidth": "1e-2"}          # a oneOf branch
    validate_config(cfg)
    assert cfg["track"]["fastener"]["stiffness"] == 6.0e7
    assert cfg["points"]["voronoi_samples"] == 20000
    assert type(cfg["points"]["voronoi_samples"]) is int
    assert cfg["mcm"]["kde_bandwidth"] == 0.01
    _check(raw, lambda c: c["study"].update(name=3.0), "study.name", "string")
    _check(raw, lambda c: c["points"].update(n_points="3.15e1"), "points.n_points", "integer")


def test_integral_float_is_the_integer(raw):
    cfg = copy.deepcopy(raw)
    cfg["points"]["n_points"] = 31.0
    validate_config(cfg)
    assert cfg["points"]["n_points"] == 31 and type(cfg["points"]["n_points"]) is int
    _check(raw, lambda c: c["points"].update(n_points=31.5), "points.n_points", "integer")


def test_non_finite_numbers_are_refused_everywhere(raw):
    _check(raw, lambda c: c["simulation"].update(gravity=float("nan")), "simulation.gravity",
           "finite")
    _check(raw, lambda c: c["contact"].update(yaw=[0.0, float("inf")]), "contact.yaw.1",
           "finite")
    _check(raw, lambda c: c["contact"].update(yaw=["1e999"]), "contact.yaw.0", "finite")


def test_negative_count(raw):
    _check(raw, lambda c: c["points"]["mcm"].update(n_samples=-10), "points.mcm.n_samples", ">= 2")


def test_unknown_spectrum(raw):
    _check(raw, lambda c: c["irregularity"].update(spectrum="swiss"), "irregularity.spectrum",
           "german_low_interference", "chinese_high_speed")


def test_band_low_not_below_high(raw):
    _check(raw, lambda c: c["irregularity"].update(band=[3.14, 0.04]), "irregularity.band",
           "low")
    _check(raw, lambda c: c["irregularity"].update(band=[1.0, 1.0]), "irregularity.band")


def test_unknown_vehicle_in_composition(raw):
    _check(raw, lambda c: c["train"]["composition"].append("locomotive"), "train.composition",
           "locomotive", "tractor")


def test_snakemake_validates_the_same_schema(raw):
    cfg = copy.deepcopy(raw)
    cfg["irregularity"]["spectrum"] = "swiss"
    with pytest.raises(Exception, match="swiss"):
        snakemake_validate(cfg, "workflow/schemas/config.schema.yaml")
    snakemake_validate(copy.deepcopy(raw), "workflow/schemas/config.schema.yaml")


def test_null_response_removes_an_inherited_one():
    cfg = planar_config(overrides={"train": {"composition": ["tractor"]},
                                   "responses": {"carbody3_displacement": None,
                                                 "carbody4_acceleration": None}})
    assert "carbody3_displacement" not in cfg["responses"]
    assert "span1_deflection" in cfg["responses"]


def test_point_set_that_cannot_have_distinct_columns(raw):
    # lambda(400) = 20: a Korobov set cannot have 22 distinct columns; other lattices can
    def korobov_22(c):
        c["points"].update(n_points=400, lattice="korobov")
        c["irregularity"].update(n_harmonics=11)

    _check(raw, korobov_22, "points.lattice", "at most 20", "adapted", "cbc")
    cfg = copy.deepcopy(raw)
    cfg["points"].update(n_points=400, lattice="cbc")
    cfg["irregularity"].update(n_harmonics=11)
    validate_config(cfg)
    _check(raw, lambda c: (c["points"].update(n_points=7), c["irregularity"].update(n_harmonics=4)),
           "points.n_points", "6 units")
    _check(raw, lambda c: c["points"].update(lattice="sobol"), "points.lattice", "adapted")


def test_schema_response_variables_are_the_models_lists():
    # one list of responses per model (ttbpdem.models.<model>.RESPONSES): the schema's
    # enum is their union, so a new response cannot be added in one place only
    from ttbpdem.config import schema
    from ttbpdem.models import all_response_variables

    enum = schema()["properties"]["responses"]["additionalProperties"]["properties"][
        "variable"]["enum"]
    assert sorted(enum) == all_response_variables()


def test_model_parameter_ranges_are_checked_at_validation(raw):
    # the model's own checks run in validate_config: before any job, by both doors
    _check(raw, lambda c: c["simulation"].update(dt=0.02), "simulation.dt", "<= 0.001")
    _check(raw, lambda c: c["bridge"].update(elements_per_span=15), "bridge.elements_per_span",
           "even")
    _check(raw, lambda c: c["bridge"].update(mass_per_length=100.0), "bridge.mass_per_length",
           "track mass")


def test_response_of_another_model_is_refused():
    _check(planar_config(), lambda c: c["responses"].update(
        lat={"variable": "carbody_lateral_acceleration", "vehicle": 1}),
        "responses.lat.variable", "carbody_vertical_displacement")


def test_schema_time_step_bound_is_the_models():
    # the schema refuses what simulation_settings refuses, so both say the same
    from ttbpdem.config import schema
    from ttbpdem.models import DT_MAX

    assert schema()["properties"]["simulation"]["properties"]["dt"]["maximum"] == DT_MAX


def test_output_every_within_the_run(raw):
    from ttbpdem.models import simulation_settings

    n_steps = simulation_settings(load_config())["n_steps"]
    cfg = copy.deepcopy(raw)
    cfg["simulation"]["output_every"] = n_steps
    validate_config(cfg)
    _check(raw, lambda c: c["simulation"].update(output_every=n_steps + 1),
           "simulation.output_every", f"[1, {n_steps}]")


def test_null_clears_inherited_keys_after_snakemakes_merge_as_after_load_config(tmp_path):
    # Snakemake deep-merges --configfile files and keeps a null; validate_config resolves
    # it, so the Snakefile's config is the CLI's (load_config)
    from snakemake.utils import update_config

    over = {"responses": {"span1_acceleration": {"limits": None}},
            "train": {"vehicle_types": {"spare": None}}, "mcm": {"kde_bandwidth": None},
            "bridge": None}
    path = tmp_path / "over.yaml"
    path.write_text(yaml.safe_dump(over))
    with open(default_config_path()) as fh:
        snakemake_config = yaml.safe_load(fh)
    snakemake_config["train"]["vehicle_types"]["spare"] = snakemake_config["train"][
        "vehicle_types"]["trailer"]
    base = tmp_path / "base.yaml"
    base.write_text(yaml.safe_dump(snakemake_config))
    update_config(snakemake_config, over)
    cfg = validate_config(snakemake_config)
    assert cfg == load_config(base, path)
    assert cfg["responses"]["span1_acceleration"]["limits"] == {}
    assert "spare" not in cfg["train"]["vehicle_types"]
    assert cfg["mcm"]["kde_bandwidth"] == "scott"
    assert cfg["bridge"] == load_config(overrides={"bridge": None})["bridge"] != {}
    assert cfg["irregularity"]["modulation"]["start"] is None  # null is its value here


SHIPPED = sorted([*(ROOT / "config").glob("*.yaml"), *(ROOT / "config/examples").glob("*.yaml")])
#: each study file's base files, by name (config/planar.yaml and config/config.yaml)
PLANAR_STUDIES = {"ci.yaml", "paper-planar.yaml", "paper-planar-chinese.yaml",
                  "planar-mcm-reference.yaml",
                  "speed-sweep.yaml", "ave-s103-50m-girder.yaml", "manchester-benchmark.yaml",
                  "yu-mao-2017.yaml"}
#: the study files that go over another study, with its base (relative to config/)
STUDY_BASES = {"manchester-benchmark.yaml": ["examples/ave-s103-50m-girder.yaml"],
               "paper-german.yaml": ["paper.yaml"],
               "paper-planar-chinese.yaml": ["paper-planar.yaml"],
               "speed-sweep.yaml": ["paper-planar.yaml"]}


@pytest.mark.parametrize("path", SHIPPED, ids=[p.name for p in SHIPPED])
def test_each_shipped_file_brings_its_base(path):
    # given alone (as a newcomer gives it to either door), a study file is its base
    # chain, config/config.yaml first, and giving the chain as well changes nothing
    alone = load_config(path)
    default = ROOT / "config/config.yaml"
    chain = [default] if path != default else []
    chain += [ROOT / "config/planar.yaml"] if path.name in PLANAR_STUDIES else []
    chain += [ROOT / "config" / f for f in STUDY_BASES.get(path.name, ())]
    assert [p for p, _ in config_files([path])] == [p.resolve() for p in (*chain, path)]
    assert alone == load_config(*chain, path) == load_config(default, path)
    planar = path.name in PLANAR_STUDIES or path.name == "planar.yaml"
    assert alone["simulation"]["model"] == ("planar" if planar else "spatial")


def test_a_base_is_applied_once_where_it_first_appears(tmp_path):
    base, study = tmp_path / "base.yaml", tmp_path / "study.yaml"
    base.write_text("points: {n_points: 31}\nstudy: {name: base}\n")
    study.write_text("extends: base.yaml\nstudy: {name: study}\n")
    cfg = load_config(default_config_path(), study)
    assert (cfg["points"]["n_points"], cfg["study"]["name"]) == (31, "study")
    # the base given again, before or after, is not applied again over the study
    assert load_config(default_config_path(), study, base) == cfg
    assert load_config(default_config_path(), base, study) == cfg
    assert "extends" not in cfg
    # a list, applied in order; a deeper chain resolved relative to each file's folder
    (tmp_path / "sub").mkdir()
    other = tmp_path / "sub" / "other.yaml"
    other.write_text("extends: ../base.yaml\npoints: {n_points: 37}\n")
    both = tmp_path / "both.yaml"
    both.write_text("extends: [sub/other.yaml, study.yaml]\n")
    assert [p.name for p, _ in config_files([both])] == [
        "base.yaml", "other.yaml", "study.yaml", "both.yaml"]
    cfg = load_config(default_config_path(), both)
    assert (cfg["points"]["n_points"], cfg["study"]["name"]) == (37, "study")


@pytest.mark.slow
def test_snakemake_merges_extends_and_config_as_the_cli(tmp_path):
    # the Snakefile's config (its merge of --configfile files and --config) is the CLI's
    import json
    import subprocess
    import sys

    dump = tmp_path / "dump.smk"
    dump.write_text(f"include: {str(ROOT / 'Snakefile')!r}\n"
                    f"import json\njson.dump(config, open({str(tmp_path / 'c.json')!r}, 'w'))\n")
    res = subprocess.run([sys.executable, "-m", "snakemake", "-n", "--cores", "1", "-s",
                          str(dump), "--directory", str(ROOT), "--configfile",
                          str(ROOT / "config/ci.yaml"), "--config", "points={n_points: 37}"],
                         cwd=ROOT, capture_output=True, text=True)
    assert res.returncode == 0, res.stderr
    got = json.loads((tmp_path / "c.json").read_text())
    want = load_config(ROOT / "config/ci.yaml", overrides={"points": {"n_points": 37}})
    assert got == json.loads(json.dumps(want))
    assert got["simulation"]["model"] == "planar" and got["points"]["n_points"] == 37

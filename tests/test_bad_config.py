"""Bad configurations are refused before any job by both doors, naming the key and what
is allowed: ``ttbpdem validate FILE`` and ``snakemake -n --configfile FILE`` (each over
config/config.yaml) accept and refuse the same files."""

import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from ttbpdem.cli import main
from ttbpdem.config import ConfigError, config_files, load_config
from ttbpdem.models import simulation_settings

ROOT = Path(__file__).resolve().parents[1]
SNAKEMAKE = [sys.executable, "-m", "snakemake", "--dry-run", "--cores", "1",
             "--directory", str(ROOT)]
N_STEPS = simulation_settings(load_config())["n_steps"]  # of the default run

# id: (YAML over config/config.yaml, fragments both doors' messages hold)
BAD = {
    "dt_above_bound": ("simulation: {dt: 0.02}", ["simulation.dt", "<= 0.001"]),
    "dt_at_old_bound": ("simulation: {dt: 0.01}", ["simulation.dt", "<= 0.001"]),
    "nan": ("bridge: {span_length: .nan}", ["bridge.span_length", "nan", "finite number"]),
    "inf_in_a_list": ("irregularity: {band: [0.04, .inf]}", ["irregularity.band.1", "inf",
                                                             "finite number"]),
    "inf_limit": ("responses: {span1_acceleration: {limits: {en1990_ballasted: -.inf}}}",
                  ["responses.span1_acceleration.limits.en1990_ballasted", "finite number"]),
    "fractional_count": ("points: {n_points: 31.5}", ["points.n_points", "31.5", "integer"]),
    "empty_results": ("study: {results: ''}", ["study.results", "non-empty"]),
    "output_every_beyond_run": ("simulation: {output_every: 100000}",
                                ["simulation.output_every", f"[1, {N_STEPS}]"]),
    "speed": ("train: {speed_kmh: 5000}", ["train.speed_kmh", "<= 600"]),
    "sweep_speed": ("speed_sweep: {speeds_kmh: [100, 5000]}",
                    ["speed_sweep.speeds_kmh.1", "<= 600"]),
    "sweep_speed_twice": ("speed_sweep: {speeds_kmh: [100, 200, 100]}",
                          ["speed_sweep.speeds_kmh", "non-unique"]),
    "random_sweep_quantile": ("random_sweep: {quantile: 1.0}", ["random_sweep.quantile", "< 1"]),
    "critical_damping": ("bridge: {damping_ratio: 1.0}", ["bridge.damping_ratio", "< 1"]),
    "exponent_out_of_range": ("track: {fastener: {stiffness: -3.25e7}}",
                              ["track.fastener.stiffness", "-32500000.0", "> 0"]),
    "modulation_reversed": ("irregularity: {modulation: {start: 50.0, end: 10.0}}",
                            ["irregularity.modulation", "50.0", "10.0"]),
    "summary_response_of_another_variable": (
        "summary: {enabled: true, vehicle_displacement: span1_deflection}",
        ["summary.vehicle_displacement", "'span1_deflection'", "carbody_vertical_displacement",
         "['carbody2_displacement']"]),
    "summary_against_its_own_spectrum": (
        "summary: {against: {spectrum: chinese_high_speed, results: results/x}}",
        ["summary.against.spectrum", "chinese_high_speed", "other spectrum"]),
    "overhangs_inconsistent": ("train: {vehicle_types: {trailer: {front_overhang: 1.0, "
                               "rear_overhang: 1.0}}}",
                               ["train.vehicle_types.trailer", "front_overhang", "must equal L"]),
}

SPATIAL_CI, SPATIAL = ROOT / "config/spatial-ci.yaml", ROOT / "config/config.yaml"
PLANAR = ROOT / "config/planar.yaml"
# id: (the base file over config/config.yaml, YAML over it, fragments both doors' messages
# hold): each model's constraints, each of which once passed both doors and failed in a job
BAD_MODEL = {
    "component_the_model_ignores": (PLANAR, "irregularity: {components: [alignment]}",
                                    ["irregularity.components", "alignment", "'planar'",
                                     "allowed: ['vertical_profile', 'cross_level']"]),
    "planar_on_the_3d_bridge": (PLANAR, "bridge: {spatial: {enabled: true}}",
                                ["bridge.spatial.enabled", "planar"]),
    "taper_beyond_half_span": (SPATIAL, "bridge: {spatial: {taper_length: 25.0}}",
                               ["bridge.spatial.taper_length", "25.0", "16.0"]),
    "rayleigh_modes_repeated": (SPATIAL, "bridge: {spatial: {rayleigh_modes: [1, 1]}}",
                                ["bridge.spatial.rayleigh_modes", "[1, 1]", "1 <= i < j"]),
    "rayleigh_mode_beyond_the_bridge": (SPATIAL,
                                        "bridge: {spatial: {rayleigh_modes: [1, 100000]}}",
                                        ["bridge.spatial.rayleigh_modes", "100000", "DOFs"]),
    "girder_heavier_than_the_deck": (SPATIAL, "bridge: {spatial: {density: 10000.0}}",
                                     ["bridge.spatial.density", "10000.0",
                                      "bridge.mass_per_length"]),
    "track_off_the_deck": (SPATIAL, "bridge: {spatial: {track_eccentricity: 100.0}}",
                           ["bridge.spatial.track_eccentricity", "100", "<= 10"]),
    "shift_step_not_dividing": (SPATIAL_CI, "contact: {lateral_shift: {step: 0.02}}",
                                ["contact.lateral_shift.step", "0.02", "divide"]),
    "shift_step_coarser_than_amplitudes": (SPATIAL_CI, "contact: {lateral_shift: {step: 5.0e-4}}",
                                           ["contact.lateral_shift.step", "0.0005", "quarter"]),
    "gauge_below_back_to_back": (SPATIAL_CI, "contact: {gauge: 1.0}",
                                 ["contact.gauge", "1.0", "contact.back_to_back"]),
    "rail_cant": (SPATIAL_CI, "contact: {rail_cant: 0.5}", ["contact.rail_cant", "0.5", "<= 0.1"]),
    "amplitude_beyond_the_shifts": (SPATIAL_CI, "contact: {conicity_amplitudes: [0.02]}",
                                    ["contact.conicity_amplitudes", "0.02", "0.012"]),
    "shifts_short_of_the_flange": (SPATIAL_CI, "contact: {lateral_shift: {min: -0.001, max: 0.001},"
                                   " conicity_amplitudes: [0.001]}",
                                   ["contact.lateral_shift.max", "0.001", "flange contact",
                                    "9.75 mm"]),
    "gauge_widened_beyond_the_shifts": (SPATIAL_CI, "contact: {gauge: 1.450}",
                                        ["contact.lateral_shift.max", "flange contact"]),
    "ramp_onto_the_bridge": (SPATIAL_CI, "simulation: {lateral_ramp: 40.0}",
                             ["simulation.lateral_ramp", "40.0",
                              "simulation.start_before_bridge = 30.0"]),
    "wheel_radius_unused": (SPATIAL_CI, "train: {vehicle_types: {tractor: {Rw0: 0.43}}}",
                            ["Rw0", "'tractor': 0.43", "contact.nominal_rolling_radius"]),
    "vehicle_type_named": (SPATIAL_CI, "train: {vehicle_types: {tractor: {k1y: 0.0}}}",
                           ["train.vehicle_types.tractor", "k1y"]),
}

# id: (file text or None for no file, the CLI's message, Snakemake's)
BAD_FILES = {
    "missing": (None, "No such file or directory", "No such file or directory"),
    "list": ("- simulation\n- bridge\n", "must be a mapping of config sections",
             "keys at top level"),
    "empty": ("", "empty", "keys at top level"),
    "key_twice": ("simulation: {dt: 0.001}\npoints: {n_points: 31}\nsimulation: {model: planar}\n",
                  "key 'simulation' appears twice (lines 1 and 3)",
                  "key 'simulation' appears twice (lines 1 and 3)"),
    "extends_no_file": ("extends: planer.yaml\nstudy: {name: x}\n",
                        "extends: 'planer.yaml' names no file",
                        "extends: 'planer.yaml' names no file"),
    "extends_no_name": ("extends: {planar: true}\nstudy: {name: x}\n",
                        "must be a file name or a list of them",
                        "must be a file name or a list of them"),
    "extends_itself": ("extends: [study.yaml]\nstudy: {name: x}\n", "extends makes a cycle",
                       "extends makes a cycle"),
}


@pytest.fixture
def results(tmp_path):
    """A config file that sends the outputs to a temporary folder."""
    path = tmp_path / "results.yaml"
    path.write_text(yaml.safe_dump({"study": {"results": str(tmp_path / "results")}}))
    return str(path)


def _cli(capsys, *files):
    code = main(["validate", *files])
    out = capsys.readouterr()
    return code, out.out + out.err


def _snakemake(*files):
    res = subprocess.run([*SNAKEMAKE, "--configfile", *files], cwd=ROOT, capture_output=True,
                         text=True)
    return res.returncode, res.stdout + res.stderr


#: each refusal through both doors; a Snakemake dry run takes seconds, so the quick loop
#: (``-m "not slow"``) takes the CLI's door only and ``make test`` both
DOORS = ["ttbpdem validate", pytest.param("snakemake -n", marks=pytest.mark.slow)]


def _refused(door: str, capsys, files: tuple[str, ...], text: str, fragments) -> None:
    code, message = _cli(capsys, *files) if door == "ttbpdem validate" else _snakemake(*files)
    assert code != 0, f"{door} accepted {text!r}"
    assert "invalid configuration" in message, f"{door}: {message}"
    for fragment in fragments:
        assert fragment in message, f"{door}: {fragment!r} not in {message}"


@pytest.mark.parametrize("door", DOORS)
@pytest.mark.parametrize("text, fragments", BAD.values(), ids=BAD.keys())
def test_both_doors_refuse_naming_the_key(tmp_path, results, capsys, text, fragments, door):
    bad = tmp_path / "bad.yaml"
    bad.write_text(text + "\n")
    _refused(door, capsys, (results, str(bad)), text, fragments)


@pytest.mark.parametrize("door", DOORS)
@pytest.mark.parametrize("base, text, fragments", BAD_MODEL.values(), ids=BAD_MODEL.keys())
def test_both_doors_refuse_each_models_constraints(tmp_path, results, capsys, base, text,
                                                  fragments, door):
    bad = tmp_path / "bad.yaml"
    bad.write_text(text + "\n")
    _refused(door, capsys, (str(base), results, str(bad)), text, fragments)


@pytest.mark.parametrize("text, cli_says, snakemake_says", BAD_FILES.values(),
                         ids=BAD_FILES.keys())
def test_both_doors_refuse_a_file_that_is_no_config(tmp_path, capsys, text, cli_says,
                                                    snakemake_says):
    path = tmp_path / "study.yaml"
    if text is not None:
        path.write_text(text)
    code, message = _cli(capsys, str(path))
    assert code == 2 and message.startswith(f"config file {str(path)!r}: ")
    assert cli_says in message and len(message.strip().splitlines()) == 1  # no traceback
    code, message = _snakemake(str(path))
    assert code != 0 and snakemake_says in message


@pytest.mark.slow
def test_both_doors_accept_numbers_yaml_reads_as_text(tmp_path, results, capsys):
    # PyYAML (YAML 1.1) reads 3.25e7 as text; an integral float counts an integer
    good = tmp_path / "good.yaml"
    good.write_text("track: {fastener: {stiffness: 3.25e7}}\n"
                    "points: {n_points: 31.0, voronoi_samples: 2e4}\n"
                    "responses: {span1_deflection: {limits: {low: 1.5e-3}}}\n")
    code, message = _cli(capsys, results, str(good))
    assert code == 0, message
    cfg = load_config(ROOT / "config/config.yaml", good)
    assert cfg["track"]["fastener"]["stiffness"] == 3.25e7
    assert cfg["points"]["n_points"] == 31 and type(cfg["points"]["n_points"]) is int
    assert type(cfg["points"]["voronoi_samples"]) is int
    assert cfg["responses"]["span1_deflection"]["limits"]["low"] == 1.5e-3
    code, message = _snakemake(results, str(good))
    assert code == 0, message


def test_the_cli_reads_the_default_config_first_as_snakemake_does(capsys):
    # config/spatial-ci.yaml overrides config/config.yaml; Snakemake runs it as the only
    # --configfile
    code, message = _cli(capsys, str(SPATIAL_CI))
    assert code == 0, message


@pytest.mark.slow
def test_both_doors_clear_inherited_settings_with_null(tmp_path, results, capsys):
    # a base study with an unused vehicle type, and an override that clears it and the
    # base file's limits (an empty mapping would merge into them and keep them)
    base, over = tmp_path / "base.yaml", tmp_path / "override.yaml"
    trailer = load_config()["train"]["vehicle_types"]["trailer"]
    base.write_text(yaml.safe_dump({"train": {"vehicle_types": {"spare": trailer}},
                                    "responses": {"span1_deflection": {"limits": {"a": 1e-3}}}}))
    over.write_text("train: {vehicle_types: {spare: null}}\n"
                    "responses: {span1_deflection: {limits: null}, "
                    "span1_acceleration: {limits: {}}}\n")
    assert main(["show-config", results, str(base)]) == 0
    kept = yaml.safe_load(capsys.readouterr().out)
    assert "spare" in kept["train"]["vehicle_types"]
    assert main(["show-config", results, str(base), str(over)]) == 0
    merged = yaml.safe_load(capsys.readouterr().out)
    assert sorted(merged["train"]["vehicle_types"]) == ["tractor", "trailer"]
    assert merged["responses"]["span1_deflection"]["limits"] == {}
    assert merged["responses"]["span1_acceleration"]["limits"] == kept["responses"][
        "span1_acceleration"]["limits"] != {}
    code, message = _snakemake(results, str(base), str(over))
    assert code == 0, message
    # clearing a vehicle type the train runs is refused by both, naming it
    used = tmp_path / "used.yaml"
    used.write_text("train: {vehicle_types: {trailer: null}}\n")
    for door, (code, message) in (("ttbpdem validate", _cli(capsys, results, str(used))),
                                  ("snakemake -n", _snakemake(results, str(used)))):
        assert code != 0 and "train.composition" in message and "['trailer']" in message, door


def test_a_merge_key_and_its_overrides_are_no_key_twice(tmp_path):
    # '<<: *base' and the keys that override it are one mapping, not a key given twice
    path = tmp_path / "anchors.yaml"
    path.write_text("train:\n  vehicle_types:\n    trailer: &car {Mc: 40000.0, L: 25.0}\n"
                    "    spare:\n      <<: *car\n      L: 24.0\n")
    config_files([path])
    assert yaml.safe_load(path.read_text())["train"]["vehicle_types"]["spare"] == {
        "Mc": 40000.0, "L": 24.0}
    path.write_text("train:\n  vehicle_types:\n    spare:\n      L: 25.0\n      L: 24.0\n")
    with pytest.raises(ConfigError, match="key 'L' appears twice"):
        config_files([path])

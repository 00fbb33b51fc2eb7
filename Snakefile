# Random train-track-bridge dynamics by PDEM, checked against Monte Carlo.
# Stages and data contract: see README.md; science in config/, runtime knobs in profiles/.
from snakemake.utils import min_version, validate

from ttbpdem.config import merge_config_files, validate_config

min_version("9.0")


configfile: "config/config.yaml"


# The package's own checks first, the ones `ttbpdem validate` runs. The config files are
# merged as it merges them, in place of Snakemake's merge: this file, then the
# --configfile ones, each after the files its `extends:` names, each read as the package
# reads it (a key given twice, which Snakemake would merge silently, or an empty file is
# refused), then --config. The merged config is checked (messages name the key and what
# is allowed; numbers YAML 1.1 reads as text, such as 3.25e7, and integral floats for
# integers become numbers in place); then Snakemake's check, against the same schema;
# both fill in the schema's defaults.
_settings = workflow.config_settings
_merged = merge_config_files(
    [*([] if _settings.replace_workflow_config else ["config/config.yaml"]),
     *_settings.configfiles],
    overrides=dict(_settings.config))
config.clear()
config.update(_merged)
validate_config(config)
validate(config, "workflow/schemas/config.schema.yaml")


include: "workflow/rules/common.smk"
include: "workflow/rules/points.smk"
include: "workflow/rules/irregularities.smk"
include: "workflow/rules/simulate.smk"
include: "workflow/rules/density.smk"
include: "workflow/rules/contact.smk"
include: "workflow/rules/figures.smk"
include: "workflow/rules/summary.smk"
include: "workflow/rules/efficiency.smk"
include: "workflow/rules/random_sweep.smk"


rule all:
    input:
        rules.figures.output,
        rules.compare.output,
        rules.reliability.output,
        expand(rules.response_figures.output, response=RESPONSES),
        expand(rules.contact_position_figure.output, response=CONTACT_POSITIONS),
        rules.deterministic.output,
        rules.speed_sweep.output,
        rules.contact_figures.output,
        rules.summary.output if SUMMARY["enabled"] else [],
        rules.efficiency.output if EFFICIENCY["enabled"] else [],
        rules.random_sweep.output if RANDOM_SWEEP["enabled"] else [],
    default_target: True

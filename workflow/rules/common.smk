# Helpers shared by the rules: output paths, batches, and each stage's params.
from ttbpdem.batch import batch_slices
from ttbpdem.models import get as get_model
from ttbpdem.stages import stage_code, stage_params
from ttbpdem.stages.statistics import summary_responses

RESULTS = config["study"]["results"]
USES_CONTACT_TABLE = get_model(config["simulation"]["model"]).uses_contact_table
SAMPLE_COUNT = {"pdem": config["points"]["n_points"], "mcm": config["points"]["mcm"]["n_samples"]}
IRREGULARITY_FILE = {"pdem": "irregularities.nc", "mcm": "mcm_irregularities.nc"}


def results(path):
    """A path under the study's results folder."""
    return f"{RESULTS}/{path}"


def sample_files(sampleset):
    """Every batch file of a sample set ('pdem' or 'mcm')."""
    n = len(batch_slices(SAMPLE_COUNT[sampleset], config["dask"]["batch_size"]))
    return [results(f"samples/{sampleset}/batch-{b:04d}.nc") for b in range(n)]


def contact_input(wildcards):
    """The contact table, for a model that reads it (the spatial one)."""
    return [results("contact_table.nc")] if USES_CONTACT_TABLE else []


def irregularities_of(wildcards):
    """The irregularity file of the batch's sample set."""
    return results(IRREGULARITY_FILE[wildcards.sampleset])


RESPONSES = list(config["responses"])
# Responses drawn on the rail head as well (contact_position_figure).
CONTACT_POSITIONS = [name for name, spec in config["responses"].items()
                     if spec["variable"] == "contact_position_on_rail"]


def reads(stage):
    """The config keys a stage reads (``ttbpdem.stages.READS``), as its rule's param:
    a change re-runs just the stages that read it, and the stage is given only these."""

    def params(wildcards):
        return stage_params(stage, config, wildcards)

    return params


# The paper's Section 4 numbers beside the run's (config summary: section; ttbpdem.summary).
SUMMARY = config["summary"]
SUMMARY_RESPONSES = summary_responses(SUMMARY)
# The efficiency study (config efficiency: section; ttbpdem.efficiency).
EFFICIENCY = config["efficiency"]
# The random speed sweep (config random_sweep: section; ttbpdem.sweep), at the smooth
# sweep's speeds, each a job named by its speed in km/h.
RANDOM_SWEEP = config["random_sweep"]
SWEEP_SPEEDS = [f"{v:g}" for v in config["speed_sweep"]["speeds_kmh"]]


def against_densities(wildcards):
    """The PDEM files of the same study on the other spectrum (summary.against), made by
    its own run (e.g. make paper runs it first)."""
    against = SUMMARY["against"]
    return [f"{against['results']}/pdem/{name}.nc" for name in SUMMARY_RESPONSES] if against else []

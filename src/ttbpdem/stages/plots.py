"""Stages that draw the figures: the irregularity spectra and samples (``figures``),
each response's PDEM and MCM densities (``response_figures``) and the contact
position on the rail head (``contact_position_figure``), with their adapters (the
contact table's and the speed sweep's figures come with their stages,
:mod:`ttbpdem.stages.simulation`).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

from .. import layout
from ..storage import read_dataset
from .jobs import Job, sample_batches, select_response


def wheel_on_bridge(config: Mapping[str, Any], spec: Mapping[str, Any]) -> tuple[float, float]:
    """Times, s, at which the wheel of response ``spec`` (its ``vehicle`` and
    ``wheelset``) reaches the bridge (``x = 0``) and leaves it (``x`` the bridge length)."""
    vehicle, wheelset = int(spec["vehicle"]), int(spec["wheelset"])
    return (layout.wheelset_time(config, vehicle, wheelset, 0.0),
            layout.wheelset_time(config, vehicle, wheelset, layout.bridge_length(config)))


def _run_figures(job: Job) -> None:
    from ..figures import irregularity as fig_irr

    sec = job.config["irregularity"]
    outdir = Path(job.outputs["spectra"]).parent
    fig_irr.plot_spectra(outdir, tuple(sec["band"]), sec["half_gauge"])
    irr = read_dataset(job.inputs["irregularities"])
    fig_irr.plot_samples(irr, outdir)
    fig_irr.plot_ensemble_psd(irr, outdir, sec["half_gauge"])


def _run_response_figures(job: Job) -> None:
    from ..figures.pdem import plot_response

    name = job.wildcards["response"]
    samples = select_response(sample_batches(job.config, "mcm", job.paths("samples"), [name]),
                              job.config["responses"][name])
    plot_response(read_dataset(job.inputs["pdem"]), read_dataset(job.inputs["mcm"]),
                  Path(job.outputs["surface"]).parent, name, mcm_samples=samples.values)


def _run_contact_position_figure(job: Job) -> None:
    from ..figures.contact_position import plot_contact_position

    name = job.wildcards["response"]
    spec = job.config["responses"][name]
    if spec["variable"] != "contact_position_on_rail":
        raise ValueError(f"response {name!r} is a {spec['variable']}, not a "
                         "contact_position_on_rail")
    samples = select_response(sample_batches(job.config, "mcm", job.paths("samples"), [name]),
                              spec)
    plot_contact_position(read_dataset(job.inputs["pdem"]), read_dataset(job.inputs["mcm"]),
                          samples.values, job.outputs["figure"],
                          on_bridge=wheel_on_bridge(job.config, spec),
                          title=f"Contact position on the rail head: wheelset {spec['wheelset']} "
                                f"of vehicle {spec['vehicle']}, {spec['side']} rail ({name})")


#: The adapters of this family's stages, by stage name.
STAGES: dict[str, Callable[[Job], None]] = {
    "figures": _run_figures,
    "response_figures": _run_response_figures,
    "contact_position_figure": _run_contact_position_figure,
}

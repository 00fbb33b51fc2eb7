"""The planar model's data contract and its built model (:class:`Model`).

:data:`RESPONSES` are the time histories a run writes into ``samples/*.nc``, in their
order; the time loop's outputs are allocated from them
(:func:`~ttbpdem.models.planar.structures.allocate_outputs`). :class:`Model` holds
everything of a run that does not depend on the sample (:func:`~ttbpdem.models.planar.
assembly.build_model`).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

from ttbpdem.bridge import girder_model
from ttbpdem.models import Response, RunModel, collect, simulation_settings
from ttbpdem.track import bridge_track_mass, section_stack
from ttbpdem.vehicle import train_vehicles

#: Response variables of the planar model (the data contract of ``samples/*.nc``).
RESPONSES: dict[str, Response] = {
    "bridge_midspan_deflection":
        Response(("span",), "m", "bridge mid-span deflection, positive down"),
    "bridge_midspan_acceleration":
        Response(("span",), "m s-2", "bridge mid-span vertical acceleration"),
    "carbody_vertical_displacement":
        Response(("vehicle",), "m", "car-body vertical displacement, positive down"),
    "carbody_vertical_acceleration":
        Response(("vehicle",), "m s-2", "car-body vertical acceleration"),
    "wheel_rail_normal_force":
        Response(("vehicle", "wheelset", "side"), "N", "wheel/rail normal contact force"),
}

#: Rail irregularities a run reads (the planar model rides on their mean).
IRREGULARITIES: tuple[str, ...] = ("vertical_left", "vertical_right")

#: The planar model's Hertz constant comes from the nominal wheel radius, not the table.
USES_CONTACT_TABLE = False

#: ``simulation.contact``: Hertz springs (Eq. 2) or wheels that follow the rail.
CONTACT_LAWS: tuple[str, ...] = ("hertz", "rigid")


@dataclass(frozen=True)
class Model(RunModel):
    """Everything of a run that does not depend on the sample (picklable).

    Track-bridge arrays use the position-sorted DOF order. Attributes are arrays and
    scalars only; see :func:`~ttbpdem.models.planar.assembly.build_model` for their
    meaning.
    """

    model_name: ClassVar[str] = "planar"

    mass: tuple                  # CSR (indptr, indices, data) of M
    damping: tuple               # CSR of C
    stiffness: tuple             # CSR of K
    newmark: tuple               # (indptr, indices, M values, C values) on the union pattern
    effective: tuple             # envelope Cholesky (envelope_factor) of K + 4/dt2 M + 2/dt C
    static: tuple                # envelope Cholesky of K
    rail_x0: float
    rail_element_length: float
    element_dofs: np.ndarray     # (n_rail_elements, 4)
    element_compliance: np.ndarray  # (n_rail_elements, reach + 1, 4, 4) effective inverse blocks
    midspan_dofs: np.ndarray     # (n_spans,)
    vehicle_mass: np.ndarray     # (n_vehicles, n_v, n_v)
    vehicle_damping: np.ndarray
    vehicle_stiffness: np.ndarray
    vehicle_effective_inverse: np.ndarray
    vehicle_gravity: np.ndarray  # (n_vehicles, n_v) N
    wheelset_dofs: np.ndarray    # (n_vehicles, 4)
    hertz_G: np.ndarray          # (n_wheelsets,) m N^-2/3
    static_loads: np.ndarray     # (n_wheelsets,) N per wheelset, wheelsets held level
    n_dofs: int
    rigid_contact: bool          # simulation.contact == "rigid": the wheels follow the rail
    dof_position: np.ndarray     # (n_dofs,) track position of each DOF, m
    active_start: np.ndarray     # (n_steps + 1,) leading DOFs held at rest in each step
    active_end: np.ndarray       # (n_steps + 1,) leading DOFs solved for in each step
    solver: str                  # simulation.solver (ttbpdem.models.SOLVERS)

    @property
    def n_spans(self) -> int:
        return int(self.midspan_dofs.size)

    @property
    def rail_end(self) -> float:
        """Track position of the rail's far end, m (it starts at ``rail_x0``)."""
        return self.rail_x0 + self.rail_element_length * self.element_dofs.shape[0]


def check_config(config: Mapping[str, Any]) -> list[str]:
    """Every parameter constraint of the model, as messages naming the key (empty: ok):
    the simulation settings, the girders, the track on the bridge (two rails lumped),
    the vehicles, and no 3D bridge (``bridge.spatial`` is the spatial model's)."""
    track = config["track"]
    return collect([lambda: simulation_settings(config),
                    lambda: girder_model(config["bridge"], bridge_track_mass(track)),
                    lambda: section_stack(track, "bridge", n_rails=2),
                    lambda: train_vehicles(config),
                    lambda: _no_spatial_bridge(config["bridge"])])


def _no_spatial_bridge(bridge: Mapping[str, Any]) -> None:
    if bridge["spatial"]["enabled"]:
        raise ValueError("bridge.spatial.enabled: the planar model has no 3D bridge (its "
                         "girders are Euler-Bernoulli beams); set simulation.model: spatial, "
                         "or bridge.spatial.enabled: false")

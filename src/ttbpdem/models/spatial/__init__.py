"""Spatial train-track model: 38-DOF vehicles on two rails with the random wheel/rail contact.

Model ``simulation.model: spatial`` (interface: :mod:`ttbpdem.models`), Yu & Mao (2017),
Sec. 2. Frame: right-handed, ``x`` forward, ``y`` to the left, ``z`` up (outputs follow
the data contract: vertical displacements positive down). The model's concepts, one
module each:

* :mod:`~ttbpdem.models.spatial.assembly`: the vehicles (:func:`ttbpdem.vehicle.
  spatial_vehicle`), the two rails as separate beams on their own supports and layers,
  on the ground, the girders or the 3D bridge; :func:`build_model` and its
  :class:`Model`.
* :mod:`~ttbpdem.models.spatial.table`: the contact table as the kernels read it
  (:func:`table_arrays`), each wheel alone on its rail, tread and flange regions, and
  the wheel state vector's fields (:class:`~ttbpdem.models.spatial.table.WheelState`).
* :mod:`~ttbpdem.models.spatial.contact`: each wheel's contact geometry, normal
  compression and creepages (Eqs. 19-22 in the track frame, with the geometric spin),
  Hertz's law (Eq. 2) and Kalker's with Shen-Hedrick-Elkins' saturation (Eqs. 17-18,
  :mod:`ttbpdem.contact.creep`), the force directions and the wheelset's contact Newton.
* :mod:`~ttbpdem.models.spatial.rails`: a wheel's place on its rail element, the rail's
  motion there and the wheel's loads on the element.
* :mod:`~ttbpdem.models.spatial.structures`: the typed structures the kernels take.
* :mod:`~ttbpdem.models.spatial.loop`: the average-acceleration Newmark time loop with
  the contact iteration (Aitken-relaxed wheelset Newtons, local rail updates, one exact
  solve a step), for up to :data:`~ttbpdem.linalg.LANES` samples in lockstep that share
  the structure's solves (each sample's results the same bits as alone).
* :mod:`~ttbpdem.models.spatial.responses`: :data:`RESPONSES`, their arrays and their
  recording.
* :mod:`~ttbpdem.models.spatial.static`: the static equilibrium a run starts from and
  the static deflection of a speed sweep.
* :mod:`~ttbpdem.models.spatial.simulation`: the runs over the samples' irregularities
  (:func:`simulate`, :func:`simulate_samples`: groups of ``LANES`` in one loop).

References
----------
Yu Z., Mao J. (2017), Eng. Struct. 144, 120-138, Sec. 2 and Eqs. (2), (9)-(22); the
contact laws' references in :mod:`~ttbpdem.models.spatial.contact`.
Irons B.M., Tuck R.C. (1969), A version of the Aitken accelerator for computer
iteration, Int. J. Numer. Meth. Eng. 1, 275-277; Kuettler U., Wall W.A. (2008), Fixed-point
fluid-structure interaction solvers with dynamic relaxation, Comput. Mech. 43, 61-72.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
import xarray as xr

from ttbpdem.bridge import girder_model
from ttbpdem.bridge3d import check_parameters, deck_named_modes
from ttbpdem.contact.table import check_section
from ttbpdem.linalg import LANES
from ttbpdem.models import TrainTrackModel, collect, simulation_settings
from ttbpdem.track import bridge_track_mass, section_stack
from ttbpdem.vehicle import train_vehicles

from .assembly import Model, build_model
from .responses import RESPONSES
from .simulation import IRREGULARITIES, run, run_lanes, simulate, simulate_samples
from .static import static_equilibrium, static_response
from .table import TABLE_FIELDS, table_arrays

if TYPE_CHECKING:
    from ttbpdem.modes import Modes

__all__ = ["IRREGULARITIES", "MODEL", "RESPONSES", "TABLE_FIELDS", "USES_CONTACT_TABLE",
           "Model", "SpatialModel", "build_model", "check_config", "run", "run_lanes", "simulate",
           "simulate_samples", "static_equilibrium", "static_response", "table_arrays"]

#: The contact geometry comes from the contact table (``build_model``'s second argument).
USES_CONTACT_TABLE = True


def check_config(config: Mapping[str, Any]) -> list[str]:
    """Every parameter constraint of the model, as messages naming the key (empty: ok):
    the simulation settings, the girders or the 3D bridge, the track on the bridge (each
    rail its own), the vehicles, the contact section (the contact table's settings, the
    pair's placement, the shift range against the amplitudes and the flange), the
    lateral ramp within the approach and the wheels' radius that of the contact table."""
    track_mass = bridge_track_mass(config["track"])
    checks = [lambda: simulation_settings(config),
              lambda: girder_model(config["bridge"], track_mass),
              lambda: section_stack(config["track"], "bridge", n_rails=1),
              lambda: train_vehicles(config),
              lambda: check_section(config["contact"]),
              lambda: _check_ramp(config["simulation"]),
              lambda: _check_wheel_radius(config)]
    if config["bridge"]["spatial"]["enabled"]:
        checks.append(lambda: check_parameters(config["bridge"], track_mass))
    return collect(checks)


def _check_ramp(sim: Mapping[str, Any]) -> None:
    ramp, approach = float(sim["lateral_ramp"]), float(sim["start_before_bridge"])
    if ramp > approach:
        raise ValueError(f"simulation.lateral_ramp = {ramp} m must be at most "
                         f"simulation.start_before_bridge = {approach} m: the lateral "
                         f"irregularities would still fade in on the bridge")


def _check_wheel_radius(config: Mapping[str, Any]) -> None:
    radius = float(config["contact"]["nominal_rolling_radius"])
    types = config["train"]["vehicle_types"]
    wrong = {name: types[name]["Rw0"] for name in sorted(set(config["train"]["composition"]))
             if abs(float(types[name]["Rw0"]) - radius) > 1e-9}
    if wrong:
        raise ValueError(f"train.vehicle_types.<type>.Rw0 {wrong} must equal "
                         f"contact.nominal_rolling_radius = {radius} m: the spatial model's "
                         f"wheels all roll on the contact table's radius")


class SpatialModel(TrainTrackModel):
    """The spatial model (``simulation.model: spatial``): 38-DOF vehicles on two rails."""

    name = "spatial"
    responses = RESPONSES
    irregularities = IRREGULARITIES
    uses_contact_table = USES_CONTACT_TABLE
    group_size = LANES

    def check_config(self, config: Mapping[str, Any]) -> list[str]:
        return check_config(config)

    def build(self, config: Mapping[str, Any], contact_table: xr.Dataset | None = None
              ) -> Model:
        return build_model(config, contact_table)

    def simulate(self, model: Model, x: np.ndarray | None,
                 rails: Mapping[str, np.ndarray] | None) -> dict[str, np.ndarray]:
        return simulate(model, x, rails)

    def simulate_samples(self, model: Model, x: np.ndarray | None,
                         rails: Sequence[Mapping[str, np.ndarray] | None]
                         ) -> list[dict[str, np.ndarray] | Exception]:
        return simulate_samples(model, x, rails)

    def static_response(self, model: Model, front_positions: np.ndarray
                        ) -> dict[str, np.ndarray]:
        return static_response(model, front_positions)

    def modes(self, model: Model, n_modes: int) -> Modes:
        """The track's and bridge's lowest modes; on the 3D bridge its modes named as the
        bridge's own (:func:`ttbpdem.bridge3d.deck_named_modes`)."""
        if model.deck is None:
            return super().modes(model, n_modes)
        return deck_named_modes(model, n_modes)


#: The spatial model behind the interface of :mod:`ttbpdem.models`.
MODEL = SpatialModel()

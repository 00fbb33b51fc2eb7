"""Planar (vertical) train-track-bridge model: assembly, static equilibrium, Newmark loop.

Model ``simulation.model: planar`` (interface: :mod:`ttbpdem.models`): the vehicles of
:mod:`ttbpdem.vehicle` run on the rail beam of :mod:`ttbpdem.track`, whose supports
rest on the ground or on the girders of :mod:`ttbpdem.bridge`. The two wheels of a
wheelset each have their own Hertz spring ``F = (dz / G)^1.5`` (Yu & Mao 2017, Eq. 2)
acting on the common wheelset DOF and the common (lumped) rail beam; a lifted wheel
carries no force. The planar model has no roll DOF, so a rigid wheelset could not
follow a height difference of the two rails (a cross-level of a few millimetres would
lift one wheel off for good): both wheels ride on the mean of the two rails' vertical
irregularities, ``(r_ZL + r_ZR) / 2 = c_z`` of Eq. (33), and carry equal halves of the
axle load. The cross-level enters the spatial model, whose wheelsets roll.

With ``simulation.contact: rigid`` the wheels follow the rail instead, as in most
vehicle-bridge codes (e.g. Yang & Yau 1997): no Hertz spring, each wheelset's force is
what keeps its approach at zero, and it may become a pull (the wheel does not lift; the
output steps with a force <= 0 are counted in ``wheel_lift`` all the same). With Hertz
contact, :func:`build_model` warns (:class:`ContactChatterWarning`) when the time step
cannot follow the contact oscillation (:func:`contact_step`).

Coupling. The track-bridge matrices are constant. Their DOFs are ordered by track
position, so the Newmark effective stiffness ``K + 4/dt^2 M + 2/dt C`` has a narrow
envelope; it is Cholesky-factorised once (:func:`build_model`). Each vehicle's effective
stiffness is inverted once. In a step, the structure and the vehicles are solved with the
previous step's contact forces; the contact forces are then iterated: a scalar Newton
solve per wheelset, with the exact effective point compliance of the wheelset (from the
vehicle's inverse) and of the rail at the contact point (from precomputed 4 x 4 blocks of
the inverse effective track stiffness, interpolated with the Hermite shape functions),
followed by one solve of the structure with the force increments (it starts at the
lowest rail row under the train; the rows behind the train are back-substituted once per
step, for the sum of the increments, as the contact check does not need them). The
iteration stops when every wheel's Hertz residual ``|F - H(dz)|`` is below
``contact_tolerance`` times the largest static wheel load; it converges because the
neglected cross-compliances between wheelsets are small (measured in the tests).

Samples in lockstep. The train is at the same place in every sample, so the rows a step
solves and the contact points' compliances are the same in all of them: up to
:data:`~ttbpdem.linalg.LANES` samples run in one time loop (:func:`simulate_samples`,
which the batch calls with its groups), their track-bridge vectors the columns of one
array, every solve one pass over the factor for all of them. Each sample's operations
are those of a run alone, in the same order, so its results do not depend on the
samples beside it (to the bit, tested), and a failed sample stops alone.

Datum. Track and bridge displacements are measured from their equilibrium under their
own weight (self-weight is static and linear, so it is left out); vehicle displacements
from the unloaded vehicle standing on the undeformed smooth rail, wheels just touching.
Both are positive downward, and the run starts from the static equilibrium under the
train's weight with the irregularity at the initial wheel positions.

Modules: :mod:`.model` (the data contract, :class:`Model`), :mod:`.assembly`
(:func:`build_model`), :mod:`.contact` (contact laws and their solvers), :mod:`.rail`
(the wheels on the rail), :mod:`.static` (static solutions), :mod:`.structures` (the
time loop's typed numba structures), :mod:`.loop` (the time loop's kernels),
:mod:`.run` (:func:`simulate`, :func:`simulate_samples`, :func:`simulate_moving_loads`);
what the planar and the spatial model share is :mod:`ttbpdem.models.common`.

References
----------
Yu Z., Mao J. (2017), Eng. Struct. 144, 120-138, Eqs. (2), (39) and the Newmark-beta
integration of section 3.
Newmark N.M. (1959), J. Eng. Mech. Div. ASCE 85(EM3), 67-94 (average acceleration,
beta = 1/4, gamma = 1/2).
Yang Y.B., Yau J.D. (1997), Vertical bridge-track interaction element for dynamic
analysis, J. Struct. Eng. 123(11), 1512-1518 (wheels that follow the rail).
Bayo E., Ledesma R. (1996), Augmented Lagrangian and mass-orthogonal projection methods
for constrained multibody dynamics, Nonlinear Dyn. 9, 113-130 (velocity and
acceleration projections of an index-3 constraint).
George A., Liu J.W.H. (1981), Computer Solution of Large Sparse Positive Definite
Systems, Prentice-Hall, ch. 4 (envelope Cholesky).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import xarray as xr

from ttbpdem.linalg import LANES
from ttbpdem.models import TrainTrackModel

from .assembly import build_model
from .contact import CONTACT_STEP_MAX, ContactChatterWarning, contact_step, warn_contact_chatter
from .model import CONTACT_LAWS, IRREGULARITIES, RESPONSES, USES_CONTACT_TABLE, Model, check_config
from .run import simulate, simulate_moving_loads, simulate_samples
from .static import rail_operator, static_equilibrium, static_response, static_track

__all__ = ["RESPONSES", "IRREGULARITIES", "CONTACT_LAWS", "USES_CONTACT_TABLE",
           "CONTACT_STEP_MAX", "Model", "check_config", "build_model", "simulate",
           "simulate_samples", "simulate_moving_loads", "static_response",
           "static_equilibrium", "rail_operator", "static_track", "contact_step",
           "warn_contact_chatter", "ContactChatterWarning", "PlanarModel", "MODEL"]


class PlanarModel(TrainTrackModel):
    """The planar model (``simulation.model: planar``): 10-DOF vehicles on one lumped rail.

    Its life cycle is this package's functions (the contact table is not read).
    """

    name = "planar"
    responses = RESPONSES
    irregularities = IRREGULARITIES
    contact_laws = CONTACT_LAWS
    uses_contact_table = USES_CONTACT_TABLE
    check_config = staticmethod(check_config)
    group_size = LANES
    simulate = staticmethod(simulate)
    simulate_samples = staticmethod(simulate_samples)
    static_response = staticmethod(static_response)

    def build(self, config: Mapping[str, Any], contact_table: xr.Dataset | None = None
              ) -> Model:
        """:func:`build_model` (the contact table is not read)."""
        return build_model(config)


#: The planar model behind the interface of :mod:`ttbpdem.models`.
MODEL = PlanarModel()

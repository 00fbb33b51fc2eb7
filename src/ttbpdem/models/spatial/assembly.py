"""Assembly of the spatial model: the built :class:`Model` of a configuration.

* **Rails**: left and right rail as separate beams (:func:`ttbpdem.track.
  rail_element_matrices_3d`: lateral and vertical bending, torsion), each on its own
  discrete fasteners (vertical, lateral and roll spring-dampers) over the configured
  layers (per rail and support: a mass with a vertical, and optionally a lateral,
  spring-damper below; its own stack on the bridge, :func:`ttbpdem.track.support_stacks`),
  on the ground or on the bridge: by default vertically on the simply supported girders
  of :mod:`ttbpdem.bridge` as in the planar model (laterally on the ground), with
  ``bridge.spatial.enabled`` on the 3D bridge of :mod:`ttbpdem.bridge3d` (girders with
  vertical and lateral bending and torsion on bearings and piers, Sec. 2.4): the bottom
  springs under each rail, vertical and lateral, end at the deck point on the rigid arm
  at the track's eccentricity ``e`` plus the rail's offset and the rail level ``h``
  above the girder axis (Fig. 7), so an eccentric train twists the deck and the deck's
  lateral motion moves the track. The 3D bridge's damping is its own (Rayleigh at its
  reference modes plus the bearings' and foundations' dampers).
* **Vehicles**: :func:`ttbpdem.vehicle.spatial_vehicle` (car body and two bogies with 6
  DOF, four wheelsets with ``x, y, z, roll, yaw``), any composition.

The structure's DOFs are numbered by track position (rails, layers, bridge), so the
Newmark effective stiffness ``K + 4/dt^2 M + 2/dt C`` has a narrow envelope; it is
factorised once, with the static stiffness for the static states, and the blocks of
its inverse between the rails' elements within :data:`~ttbpdem.models.spatial.rails.
LOCAL_REACH` are kept for the contact iteration's local rail updates.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any, ClassVar

import numpy as np
import scipy.sparse as sp
import xarray as xr

from ttbpdem import layout
from ttbpdem.bridge import GirderModel, girder_model, girder_point, simply_supported_beam
from ttbpdem.bridge3d import SpatialBridge, deck_attachment, spatial_bridge
from ttbpdem.contact.creep import shear_modulus
from ttbpdem.damping import coupled_rayleigh
from ttbpdem.linalg import Assembler, element_compliance, union_csr
from ttbpdem.models import RunModel, simulation_settings, solve_rows
from ttbpdem.track import (
    SpatialTrack,
    SupportStack,
    bridge_track_mass,
    rail_element_matrices_3d,
    spatial_track_model,
    support_positions,
    support_stacks,
)
from ttbpdem.vehicle import train_vehicles

from .. import common
from .rails import HEAD_HALF_WIDTH, LOCAL_REACH
from .table import WheelState, table_arrays

__all__ = ["Model", "build_model"]

#: Rail DOF offsets within a spatial rail node (:data:`ttbpdem.track.RAIL_NODE_DOFS`).
_RY, _RZ, _RROLL = 0, 2, 4


@dataclass(frozen=True)
class Model(RunModel):
    """Everything of a spatial run that does not depend on the sample (picklable)."""

    model_name: ClassVar[str] = "spatial"

    newmark: tuple                 # (indptr, indices, M values, C values)
    effective: tuple               # envelope factor of K + 4/dt2 M + 2/dt C
    static: tuple                  # envelope factor of K
    stiffness: tuple               # (indptr, indices, K values)
    rail_x0: float
    rail_element_length: float
    rail_dofs: np.ndarray          # (2, n_rail_elements, 10) per side (left, right)
    rail_compliance: np.ndarray    # (n_rail_elements, reach + 1, 20, 20) blocks of the
                                   # effective inverse between the two rails' elements e
                                   # and e + d (rails.pair_index)
    midspan_dofs: np.ndarray       # (n_spans,) girder vertical DOF at mid-span
    bridge_dofs: np.ndarray        # model DOF of each bridge DOF (3D deck: its DOF order)
    vehicle_mass: np.ndarray       # (n_vehicles, 38, 38)
    vehicle_damping: np.ndarray
    vehicle_stiffness: np.ndarray
    vehicle_effective_inverse: np.ndarray
    vehicle_gravity: np.ndarray    # (n_vehicles, 38) N
    wheelset_dofs: np.ndarray      # (n_vehicles, 4, 5)
    nominal_radius: np.ndarray     # (n_wheelsets,) m
    static_loads: np.ndarray       # (n_wheelsets,) N per wheelset
    table: np.ndarray              # (n_regions, n_fields, n_shift, 2 sides)
    table_y0: float
    table_dy: float
    head_height: float
    shear_modulus: float
    friction: float                # <= 0: linear Kalker, else the saturation's mu
    lateral_ramp: float            # m over which lateral irregularities fade in
    n_dofs: int
    dof_position: np.ndarray       # (n_dofs,) track position of each DOF, m
    active_start: np.ndarray       # (n_steps + 1,) leading DOFs held at rest in each step
    active_end: np.ndarray         # (n_steps + 1,) leading DOFs solved for in each step
    solver: str                    # simulation.solver (ttbpdem.models.SOLVERS)
    deck: Any = None               # the 3D bridge (bridge3d.SpatialBridge), None: girders

    @property
    def n_spans(self) -> int:
        return int(self.midspan_dofs.size)


@dataclass(frozen=True)
class _Mesh:
    """The rails' supports and elements."""

    supports: np.ndarray           # (n_supports,) m
    stacks: list[SupportStack]     # each support's stack
    per_bay: int                   # rail elements between two supports
    element_length: float          # m
    nodes: np.ndarray              # (n_elements + 1,) rail node positions, m


@dataclass(frozen=True)
class _Girders:
    """The simply supported girders of :mod:`ttbpdem.bridge` (``bridge.spatial`` off)."""

    model: GirderModel
    stiffness: np.ndarray          # one span's, on its free DOFs
    mass: np.ndarray
    node_x: np.ndarray
    index: np.ndarray              # free-DOF index of each node's (w, theta), -1 fixed


@dataclass(frozen=True)
class _Dofs:
    """The model's DOFs, numbered by track position."""

    n: int
    position: np.ndarray           # (n,) m
    nodes: np.ndarray              # (2, n_rail_nodes, 5) per side
    rail: np.ndarray               # (2, n_elements, 10) per side
    layers: list[np.ndarray]       # per support: its layers' DOFs
    layer_index: dict[str, dict[tuple[int, int, int], int]]  # per section: (side, layer,
                                   # 0 vertical / 1 lateral) -> index into layers
    bridge: np.ndarray             # model DOF of each bridge DOF
    girder: np.ndarray | None      # (n_spans, n_free) girders' DOFs


@dataclass
class _Assembly:
    """COO accumulation of the structure's stiffness, mass and damping."""

    k: Assembler = field(default_factory=Assembler)
    m: Assembler = field(default_factory=Assembler)
    c: Assembler = field(default_factory=Assembler)

    def spring(self, dofs: np.ndarray, b: np.ndarray, k: float, c: float) -> None:
        """A spring-damper (N/m, N s/m) on the elongation ``b . u[dofs]``."""
        self.k.add(dofs, k * np.outer(b, b))
        self.c.add(dofs, c * np.outer(b, b))

    def chain(self, dofs: list[int], bottom: tuple[np.ndarray, np.ndarray],
              k: np.ndarray, c: np.ndarray) -> None:
        """Spring-dampers ``k[i]``, ``c[i]`` between the consecutive ``dofs``, the last
        one from ``dofs[-1]`` to the point ``bottom = (dofs, weights)`` (none: ground)."""
        for level in range(len(dofs)):
            if level < len(dofs) - 1:
                self.spring(np.array(dofs[level:level + 2]), np.array([1.0, -1.0]), k[level],
                            c[level])
            else:
                self.spring(np.concatenate([[dofs[level]], bottom[0]]),
                            np.concatenate([[1.0], -bottom[1]]), k[level], c[level])


def _mesh(config: Mapping[str, Any], track: SpatialTrack) -> _Mesh:
    """Supports, their stacks and the rail elements over the track's extent."""
    tv = track.vertical
    x_lo, x_hi = layout.track_extent(config)
    supports = support_positions(x_lo, x_hi, tv.support_spacing)
    epb = tv.elements_per_bay
    n_el = (supports.size - 1) * epb
    rail_le = tv.support_spacing / epb
    stacks = support_stacks(config["track"], supports, layout.bridge_length(config), n_rails=1)
    return _Mesh(supports, stacks, epb, rail_le, supports[0] + rail_le * np.arange(n_el + 1))


def _bridge_keys(girders: _Girders | None, deck: SpatialBridge | None
                 ) -> tuple[np.ndarray, np.ndarray]:
    """Position (m) and kind (from 1000) of each bridge DOF, in the bridge's order."""
    if deck is not None:
        return np.repeat(deck.node_xyz[:, 0], 6), 1000 + np.arange(deck.n_dofs)
    g = girders.model
    free_node, free_kind = np.nonzero(girders.index >= 0)
    return (np.concatenate([span * g.span_length + girders.node_x[free_node]
                            for span in range(g.n_spans)]),
            np.concatenate([1000 + 2 * span + free_kind for span in range(g.n_spans)]))


def _number_dofs(mesh: _Mesh, girders: _Girders | None, deck: SpatialBridge | None) -> _Dofs:
    """The DOFs with their position and kind, numbered in position order: both rails'
    nodes, each support's layer DOFs (side, layer, 0 vertical / 1 lateral) after the
    rail nodes at its position, as many as its section's stack has, then the bridge's."""
    nodes = mesh.nodes
    key_x = [np.repeat(nodes, 5) for _ in range(2)]
    key_kind = [np.tile(5 * side + np.arange(5), nodes.size) for side in range(2)]
    sections = {stack.section: stack for stack in mesh.stacks}
    kinds = {name: [(side, layer, comp) for side in range(2) for layer in range(stack.n_layers)
                    for comp in range(2 if layer < stack.n_lateral else 1)]
             for name, stack in sections.items()}
    n_kinds = np.array([len(kinds[stack.section]) for stack in mesh.stacks])
    key_x.append(np.repeat(mesh.supports, n_kinds))
    key_kind.append(np.concatenate([10 + np.arange(n) for n in n_kinds]))
    bridge_x, bridge_kind = _bridge_keys(girders, deck)
    key_x_all = np.concatenate([*key_x, bridge_x])
    key_kind_all = np.concatenate([*key_kind, bridge_kind])
    n = key_x_all.size
    rank = np.empty(n, dtype=np.int64)
    rank[np.lexsort((key_kind_all, key_x_all))] = np.arange(n)
    position = np.empty(n)
    position[rank] = key_x_all
    n_rail = 5 * nodes.size
    node_dofs = rank[:2 * n_rail].reshape(2, nodes.size, 5)
    bridge = rank[n - bridge_x.size:]
    return _Dofs(
        n=n, position=position, nodes=node_dofs,
        rail=np.concatenate([node_dofs[:, :-1], node_dofs[:, 1:]], axis=2),
        layers=np.split(rank[2 * n_rail:2 * n_rail + n_kinds.sum()], np.cumsum(n_kinds)[:-1]),
        layer_index={key: {kind: i for i, kind in enumerate(value)}
                     for key, value in kinds.items()},
        bridge=bridge,
        girder=None if deck is not None else bridge.reshape(girders.model.n_spans, -1))


def _support_side(asm: _Assembly, stack: SupportStack, rail: np.ndarray,
                  layers: np.ndarray, index: dict[tuple[int, int, int], int], side: int,
                  bottom: tuple[tuple[np.ndarray, np.ndarray], tuple[np.ndarray, np.ndarray]]
                  ) -> None:
    """One rail's support: its layer masses, the vertical and lateral chains of
    spring-dampers from the rail node's DOFs ``rail`` down to ``bottom`` (the vertical
    and the lateral point below: ground, girder or deck) and the roll spring-damper."""
    n_layers, n_lat = stack.n_layers, stack.n_lateral
    vertical = [rail[_RZ]] + [layers[index[(side, lay, 0)]] for lay in range(n_layers)]
    lateral = [rail[_RY]] + [layers[index[(side, lay, 1)]] for lay in range(n_lat)]
    for lay in range(n_layers):
        asm.m.add(np.array(vertical[lay + 1:lay + 2]), stack.layer_mass[lay:lay + 1, None])
        if lay < n_lat:
            asm.m.add(np.array(lateral[lay + 1:lay + 2]), stack.layer_mass[lay:lay + 1, None])
    asm.chain(vertical, bottom[0], stack.stiffness, stack.damping)
    asm.chain(lateral, bottom[1], stack.lateral_stiffness, stack.lateral_damping)
    asm.spring(np.array([rail[_RROLL]]), np.array([1.0]), stack.roll_stiffness,
               stack.roll_damping)


def _supports(asm: _Assembly, mesh: _Mesh, dofs: _Dofs, girders: _Girders | None,
              deck: SpatialBridge | None, gauge: float) -> None:
    """Every support of both rails (:func:`_support_side`), on the ground, the girders
    (vertically; laterally on the ground) or the deck points under the rails, on their
    rigid arms (Fig. 7), the rails' centre lines ``gauge / 2`` (m) plus
    :data:`~ttbpdem.models.spatial.rails.HEAD_HALF_WIDTH` from the track centre."""
    rail_offset = 0.5 * gauge + HEAD_HALF_WIDTH
    ground = np.zeros(0, dtype=np.int64), np.zeros(0)
    for i, (xs, stack) in enumerate(zip(mesh.supports, mesh.stacks, strict=True)):
        if deck is None:
            girder = girder_point(xs, girders.model, girders.index, dofs.girder)
        for side, sigma in enumerate((1.0, -1.0)):
            if deck is None:
                bottom = girder, ground
            else:
                local, arm = deck_attachment(deck, xs, deck.track_eccentricity
                                             + sigma * rail_offset, deck.rail_height)
                bottom = (dofs.bridge[local], arm[2]), (dofs.bridge[local], arm[1])
            _support_side(asm, stack, dofs.nodes[side, i * mesh.per_bay], dofs.layers[i],
                          dofs.layer_index[stack.section], side, bottom)


def _placed(matrix: Any, dofs: np.ndarray, n: int) -> Any:
    """A sparse matrix on the model's DOFs ``dofs`` of its rows and columns, n x n."""
    coo = matrix.tocoo()
    return sp.coo_matrix((coo.data, (dofs[coo.row], dofs[coo.col])), shape=(n, n)).tocsr()


def _structure(config: Mapping[str, Any], track: SpatialTrack, mesh: _Mesh, dofs: _Dofs,
               girders: _Girders | None, deck: SpatialBridge | None
               ) -> tuple[Any, Any, Any, np.ndarray]:
    """Stiffness, mass and damping (sparse, n x n) of the track and bridge, and the
    bridge's mid-span DOFs: the girders with their Rayleigh damping fitted to the coupled
    modes (:func:`ttbpdem.damping.coupled_rayleigh`), or the 3D deck with its own."""
    tv = track.vertical
    asm = _Assembly()
    ke, me = rail_element_matrices_3d(tv.rail_bending_stiffness, track.lateral_bending,
                                      track.torsional, tv.rail_mass_per_length,
                                      track.rotary_inertia, mesh.element_length)
    for side in range(2):
        for element in dofs.rail[side]:
            asm.k.add(element, ke)
            asm.m.add(element, me)
    if deck is None:
        for span in range(girders.model.n_spans):
            asm.k.add(dofs.girder[span], girders.stiffness)
            asm.m.add(dofs.girder[span], girders.mass)
    _supports(asm, mesh, dofs, girders, deck, float(config["contact"]["gauge"]))
    n = dofs.n
    k_mat, m_mat = asm.k.matrix(n), asm.m.matrix(n)
    if deck is None:
        g = girders.model
        midspan = dofs.girder[:, girders.index[g.n_elements // 2, 0]]
        alpha, beta = coupled_rayleigh(k_mat, m_mat, midspan, dofs.girder, girders.stiffness,
                                       girders.mass, g.damping_ratio)
        for span in range(g.n_spans):
            asm.c.add(dofs.girder[span], alpha * girders.mass + beta * girders.stiffness)
        return k_mat, m_mat, asm.c.matrix(n), midspan
    k_mat = k_mat + _placed(deck.stiffness, dofs.bridge, n)
    m_mat = m_mat + _placed(deck.mass, dofs.bridge, n)
    # the deck's Rayleigh coefficients from the coupled modes that match its reference
    # modes alone (bridge.spatial.rayleigh_modes), which carry the track
    alpha, beta = deck.coupled_rayleigh(k_mat, m_mat, dofs.bridge)
    c_mat = asm.c.matrix(n) + _placed(deck.rayleigh_damping(alpha, beta), dofs.bridge, n)
    return k_mat, m_mat, c_mat, dofs.bridge[deck.midspan_dofs]


def _bridge(config: Mapping[str, Any]) -> tuple[_Girders | None, SpatialBridge | None]:
    """The girders, or the 3D bridge with ``bridge.spatial.enabled``."""
    track_mass = bridge_track_mass(config["track"])
    g = girder_model(config["bridge"], track_mass)          # checked in either case
    if config["bridge"]["spatial"]["enabled"]:
        return None, spatial_bridge(config["bridge"], track_mass)
    kg, mg, node_x, index = simply_supported_beam(g.bending_stiffness, g.mass_per_length,
                                                  g.span_length, g.n_elements)
    return _Girders(g, kg, mg, node_x, index), None


def _contact(config: Mapping[str, Any], table: xr.Dataset, n_wheelsets: int
             ) -> dict[str, Any]:
    """The contact table's arrays, the wheelsets' nominal radius (the tread's rolling
    radius centred) and the contact laws' constants."""
    tab, tab_y0, tab_dy = table_arrays(table)
    r_centre = float(np.interp(0.0, tab_y0 + tab_dy * np.arange(tab.shape[2]),
                               tab[0, WheelState.R, :, 0]))
    contact = config["contact"]
    saturation = contact["saturation"]
    return {"table": tab, "table_y0": tab_y0, "table_dy": tab_dy,
            "nominal_radius": np.full(n_wheelsets, r_centre),
            "shear_modulus": shear_modulus(float(contact["young_modulus"]),
                                           float(contact["poisson_ratio"])),
            "friction": float(saturation["friction"]) if saturation["enabled"] else 0.0}


def build_model(config: Mapping[str, Any], contact_table: xr.Dataset | None = None) -> Model:
    """Assemble and factorise everything that does not depend on the sample.

    Parameters
    ----------
    config : mapping
        The whole configuration (``simulation.model: spatial``); reads ``train``,
        ``track``, ``bridge``, ``simulation`` and ``contact``.
    contact_table : xarray.Dataset, optional
        The contact table (the ``contact_table`` stage's output,
        :func:`ttbpdem.contact.table.contact_table`); computed from ``config["contact"]``
        when not given.

    Returns
    -------
    Model
        Picklable; pass it to :func:`ttbpdem.models.spatial.simulate`.
    """
    from ttbpdem.contact.table import contact_table as make_table

    sim = simulation_settings(config)
    track = spatial_track_model(config["track"])
    girders, deck = _bridge(config)
    vehicles = train_vehicles(config)
    if vehicles[0].wheelset_dofs.ndim != 2:
        raise ValueError("the spatial model needs simulation.model: spatial vehicles")
    table = make_table(config["contact"]) if contact_table is None else contact_table
    mesh = _mesh(config, track)
    dofs = _number_dofs(mesh, girders, deck)
    k_mat, m_mat, c_mat, midspan = _structure(config, track, mesh, dofs, girders, deck)
    dt = sim["dt"]
    effective, static = common.newmark_factors(k_mat, m_mat, c_mat, dt)
    reach = int(np.ceil(LOCAL_REACH / mesh.element_length - 1e-9))
    # both rails' element DOFs as one chain: (left, right) of the first node, then of
    # the second (the order of rails.pair_index)
    rail = dofs.rail
    pair_dofs = np.concatenate([rail[0, :, :5], rail[1, :, :5], rail[0, :, 5:], rail[1, :, 5:]],
                               axis=1)
    run = common.run_settings(config, sim, len(vehicles))
    start, end = solve_rows(dofs.position, run, layout.bridge_length(config), sim,
                            hold_ahead=True)
    return Model(
        **run, newmark=union_csr(m_mat, c_mat), effective=effective, static=static,
        stiffness=(k_mat.indptr, k_mat.indices, k_mat.data),
        rail_x0=float(mesh.nodes[0]), rail_element_length=mesh.element_length,
        rail_dofs=rail.astype(np.int64),
        rail_compliance=element_compliance(effective, pair_dofs, dofs.n, reach),
        midspan_dofs=midspan.astype(np.int64), bridge_dofs=dofs.bridge.astype(np.int64),
        **common.vehicle_arrays(vehicles, dt, sim["gravity"]),
        **_contact(config, table, 4 * len(vehicles)),
        head_height=track.head_height,
        lateral_ramp=float(config["simulation"]["lateral_ramp"]), n_dofs=dofs.n,
        dof_position=dofs.position, deck=deck, active_start=start, active_end=end,
        solver=sim["solver"])

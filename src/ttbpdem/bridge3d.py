"""Spatial bridge: 3D box girders on bearings, on piers standing on foundation springs.

The paper's bridge (Yu & Mao 2017, Sec. 2.4, Figs. 7 and 9): ``n_spans`` simply supported
prestressed concrete box girders of ``span_length``, each its own chain of 3D beam
elements along its centroid axis (axial, St Venant torsion, Euler-Bernoulli bending in
the vertical and the lateral plane; six DOFs per node, :data:`NODE_DOFS`), on two
bearings at each end, which stand on piers (3D beam elements of their own, vertical)
whose base node sits on foundation springs (``kbpy``, ``kbpz`` of Fig. 7, with rocking
and torsion springs: a base on translational springs alone is a mechanism).

Axes: ``x`` along the bridge (``x = 0`` at the first support, as in :mod:`ttbpdem.layout`),
``y`` lateral, ``z`` up, right-handed; rotations ``rx, ry, rz`` about them (right-hand
rule), so the vertical slope is ``dz/dx = -ry`` and the lateral slope ``dy/dx = rz``.
Span ``j`` occupies ``j L <= x <= (j + 1) L``; pier ``p`` stands at ``x = p L``, under
the end of span ``p - 1`` and the start of span ``p``, its top node at the bearings'
level.

Girder section (Fig. 9): the end section 1-1 at each support, varying linearly to the mid
section 2-2 at ``taper_length`` from the support and constant beyond (``taper_length =
L/2``: linear over each half-span; ``0``: prismatic mid section); each element takes the
section at its centre. Fig. 9 gives the torsion as "It = 289.8 G.Pa.m4": read as the
rigidity ``G It`` in GPa m4 (2.898e11 N m2), since ``It`` in m4 would exceed the polar
moment ``Iy + Iz`` (96.85 m4), which no St Venant torsion constant can.

Damping: Rayleigh ``alpha M + beta K`` of the whole bridge (girders, bearings, piers,
foundations) plus the bearings' and foundations' discrete dampers. ``damping_ratio`` is
what two reference modes get from the Rayleigh part (``bridge.spatial.rayleigh_modes``,
numbered as the bridge alone's modes, Table 1): the bridge alone's modes in
:func:`spatial_bridge`, their counterparts in the track-bridge model, which carry the
track's mass, in the spatial model (:meth:`SpatialBridge.coupled_rayleigh`).

Mass: the concrete ``density * A(x)`` plus the rest of the deck's mass per metre (track
and secondary dead load), ``bridge.mass_per_length - density * A_mid`` less whatever
track mass a coupled model carries on its own masses, spread evenly along the girder
axis with a radius of gyration about it for the roll inertia. That track mass stays on
the deck's axial DOFs: the coupled model's rails and slabs move vertically and laterally
only, and along the axis they go with the deck.

References
----------
Yu Z., Mao J. (2017), Eng. Struct. 144, 120-138, Sec. 2.4, Figs. 7 and 9, Table 1.
Przemieniecki J.S. (1968), Theory of Matrix Structural Analysis, McGraw-Hill, sec. 5.6
(space frame element stiffness) and 11.4 (consistent mass).
Clough R.W., Penzien J. (1993), Dynamics of Structures, 2nd ed., Eq. (12-39) (Rayleigh).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.sparse as sp

from ttbpdem.bridge import rayleigh_coefficients
from ttbpdem.damping import deck_rayleigh
from ttbpdem.linalg import Assembler
from ttbpdem.modes import (
    GIRDER_SHARE,
    RITZ_MARGIN,
    Modes,
    lowest_modes,
    sparse_matrix,
    track_bridge_modes,
)
from ttbpdem.track import (
    beam_element_matrices,
    hermite_shape,
    non_negative_value,
    positive_value,
)

__all__ = ["NODE_DOFS", "Section", "SpatialBridge", "BridgeModes", "check_parameters",
           "frame_element_matrices", "n_dofs", "rigid_arm", "spatial_bridge",
           "deck_attachment", "bridge_modes", "describe_mode", "deck_named_modes"]

#: DOFs of a node, in order: translations along and rotations about x, y, z.
NODE_DOFS: tuple[str, ...] = ("ux", "uy", "uz", "rx", "ry", "rz")

#: Directions a mode is named by, in the order of :attr:`BridgeModes.energy`.
DIRECTIONS: tuple[str, ...] = ("longitudinal", "lateral", "vertical", "torsion")

#: Direction of each node DOF of a girder (along x) and of a pier (along z): the plane
#: of bending a rotation belongs to goes with its translation.
_GIRDER_DIRECTION = np.array([0, 1, 2, 3, 2, 1])
_PIER_DIRECTION = np.array([0, 1, 2, 1, 0, 3])

#: Share of a mode's strain energy in the piers and their foundations above which its
#: name says ``pier/`` (the piers bend in it; their mass is small beside the girders').
PIER_SHARE = 0.25

#: Local axes of a pier element in global coordinates (rows): its axis up, its local
#: ``y`` the bridge's lateral axis, so its "vertical-plane" bending is the pier's
#: longitudinal sway (about global ``y``) and its "lateral-plane" bending the lateral
#: sway (about global ``x``).
_PIER_AXES = np.array([[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]])


@dataclass(frozen=True)
class Section:
    """A beam cross-section.

    Attributes
    ----------
    area : float
        m2.
    vertical_inertia : float
        Second moment for bending in the member's vertical (girder) or longitudinal
        (pier) plane, m4 (Fig. 9's ``Iy``).
    lateral_inertia : float
        Second moment for lateral bending, m4 (girder ``Iz``, pier ``Ix`` of Fig. 9).
    torsional_rigidity : float
        ``G It``, N m2.
    """

    area: float
    vertical_inertia: float
    lateral_inertia: float
    torsional_rigidity: float


@dataclass(frozen=True)
class SpatialBridge:
    """The assembled spatial bridge.

    Attributes
    ----------
    stiffness, mass : scipy.sparse.csr_matrix, shape (n_dofs, n_dofs)
        N/m and kg, on DOF ``6 node + NODE_DOFS.index(name)``.
    pier_stiffness : scipy.sparse.csr_matrix, shape (n_dofs, n_dofs)
        The piers' and foundations' part of ``stiffness``, N/m.
    discrete_damping : scipy.sparse.csr_matrix, shape (n_dofs, n_dofs)
        The bearings' and foundations' dampers, N s/m.
    rayleigh : tuple of float
        ``(alpha, beta)``, 1/s and s, that give the bridge alone's reference modes
        ``damping_ratio`` (its Rayleigh part).
    damping_ratio : float
        ``bridge.damping_ratio``.
    reference_shapes : ndarray, shape (2, n_dofs)
        The bridge alone's reference modes (``bridge.spatial.rayleigh_modes``, numbered
        from 1 by frequency as Table 1), mass-normalised.
    reference_frequency : ndarray, shape (2,)
        Their frequencies, Hz.
    node_xyz : ndarray, shape (n_nodes, 3)
        Node positions, m.
    girder_nodes : ndarray of int, shape (n_spans, elements_per_span + 1)
        Node numbers of each span's girder, from its start.
    pier_nodes : ndarray of int, shape (n_piers, pier_elements + 1)
        Node numbers of each pier from its base; shape (0, 0) with rigid piers.
    span_length : float
        m.
    track_eccentricity, rail_height : float
        ``e`` and ``h`` of the paper (Fig. 7): the track centre's lateral offset from
        the girder axis and the rail level above it, m.
    """

    stiffness: sp.csr_matrix
    mass: sp.csr_matrix
    pier_stiffness: sp.csr_matrix
    discrete_damping: sp.csr_matrix
    rayleigh: tuple[float, float]
    damping_ratio: float
    reference_shapes: np.ndarray
    reference_frequency: np.ndarray
    node_xyz: np.ndarray
    girder_nodes: np.ndarray
    pier_nodes: np.ndarray
    span_length: float
    track_eccentricity: float
    rail_height: float

    @property
    def n_dofs(self) -> int:
        return 6 * self.node_xyz.shape[0]

    @property
    def n_spans(self) -> int:
        return self.girder_nodes.shape[0]

    def dof(self, node: int | np.ndarray, name: str) -> np.ndarray:
        """Model DOF of ``node``'s ``name`` (one of :data:`NODE_DOFS`)."""
        return 6 * np.asarray(node) + NODE_DOFS.index(name)

    @property
    def girder_dofs(self) -> np.ndarray:
        """Every DOF of each span's girder nodes, node by node, shape (n_spans,
        6 (elements_per_span + 1))."""
        nodes = self.girder_nodes
        return (6 * nodes[:, :, None] + np.arange(6)).reshape(nodes.shape[0], -1)

    @property
    def midspan_dofs(self) -> np.ndarray:
        """The vertical DOF at each span's mid-span, shape (n_spans,)."""
        mid = self.girder_nodes.shape[1] // 2
        return self.dof(self.girder_nodes[:, mid], "uz")

    @property
    def damping(self) -> sp.csr_matrix:
        """The bridge alone's damping, N s/m: :meth:`rayleigh_damping` of
        :attr:`rayleigh` (a coupled model fits its own coefficients,
        :meth:`coupled_rayleigh`)."""
        return self.rayleigh_damping(*self.rayleigh)

    def rayleigh_damping(self, alpha: float, beta: float) -> sp.csr_matrix:
        """The bridge's damping with Rayleigh coefficients ``alpha`` (1/s) and ``beta``
        (s): ``alpha M + beta K`` plus the bearings' and foundations' dampers, N s/m."""
        return (alpha * self.mass + beta * self.stiffness + self.discrete_damping).tocsr()

    def coupled_rayleigh(self, stiffness: sp.spmatrix, mass: sp.spmatrix, dofs: np.ndarray
                         ) -> tuple[float, float]:
        """Rayleigh coefficients that give the modes of a coupled model that match the
        bridge's reference modes (:attr:`reference_shapes`) ``damping_ratio`` from the
        bridge's Rayleigh damping (:func:`ttbpdem.damping.deck_rayleigh`; the bearings'
        and foundations' dampers and the coupled model's own add theirs on top).

        Parameters
        ----------
        stiffness, mass : scipy.sparse matrix, shape (n_model, n_model)
            The coupled model's ``K`` (N/m) and ``M`` (kg), the bridge's included.
        dofs : ndarray of int, shape (n_dofs,)
            Model DOF of each of the bridge's DOFs.

        Returns
        -------
        alpha, beta : float
            1/s and s, for :meth:`rayleigh_damping`.
        """
        return deck_rayleigh(stiffness, mass, dofs, self.stiffness, self.mass,
                             self.reference_shapes, self.reference_frequency,
                             self.damping_ratio)


@dataclass(frozen=True)
class BridgeModes:
    """The lowest modes of a :class:`SpatialBridge`.

    Attributes
    ----------
    frequency : ndarray, shape (n_modes,)
        Hz, ascending.
    shape : ndarray, shape (n_modes, n_dofs)
        Mass-normalised mode shapes.
    description : tuple of str
        E.g. ``beam lateral symmetric``, ``pier/beam longitudinal`` (:func:`describe_mode`).
    energy : ndarray, shape (n_modes, 4)
        Share of each mode's kinetic energy per direction of :data:`DIRECTIONS`.
    pier_share : ndarray, shape (n_modes,)
        Share of each mode's strain energy in the piers and their foundations.
    """

    frequency: np.ndarray
    shape: np.ndarray
    description: tuple[str, ...]
    energy: np.ndarray
    pier_share: np.ndarray


def frame_element_matrices(section: Section, young_modulus: float, mass_per_length: float,
                           rotary_inertia: float, length: float
                           ) -> tuple[np.ndarray, np.ndarray]:
    """Stiffness and consistent mass of a 3D beam element in its local axes.

    Axial and torsion linear, bending in both planes cubic Hermite
    (:func:`ttbpdem.track.beam_element_matrices`; Przemieniecki 1968, sec. 5.6, 11.4),
    rotary inertia of bending neglected.

    Parameters
    ----------
    section : Section
    young_modulus : float
        Pa (> 0).
    mass_per_length : float
        kg/m (> 0).
    rotary_inertia : float
        Mass moment of inertia per length about the axis, kg m (> 0).
    length : float
        m (> 0).

    Returns
    -------
    stiffness, mass : ndarray, shape (12, 12)
        On :data:`NODE_DOFS` of the first node then the second, local axes.
    """
    for name, value in (("young_modulus", young_modulus), ("rotary_inertia", rotary_inertia),
                        ("area", section.area),
                        ("torsional_rigidity", section.torsional_rigidity)):
        if not value > 0:
            raise ValueError(f"{name} must be > 0, got {value}")
    k = np.zeros((12, 12))
    m = np.zeros((12, 12))
    bar_k = np.array([[1.0, -1.0], [-1.0, 1.0]]) / length
    bar_m = np.array([[2.0, 1.0], [1.0, 2.0]]) * length / 6.0
    axial, torsion = np.array([0, 6]), np.array([3, 9])
    k[np.ix_(axial, axial)] = young_modulus * section.area * bar_k
    m[np.ix_(axial, axial)] = mass_per_length * bar_m
    k[np.ix_(torsion, torsion)] = section.torsional_rigidity * bar_k
    m[np.ix_(torsion, torsion)] = rotary_inertia * bar_m
    lateral = np.array([1, 5, 7, 11])          # (uy, rz): rz = dy/dx
    kl, ml = beam_element_matrices(young_modulus * section.lateral_inertia,
                                   mass_per_length, length)
    k[np.ix_(lateral, lateral)] = kl
    m[np.ix_(lateral, lateral)] = ml
    vertical = np.array([2, 4, 8, 10])         # (uz, ry): ry = -dz/dx
    sign = np.array([1.0, -1.0, 1.0, -1.0])
    kv, mv = beam_element_matrices(young_modulus * section.vertical_inertia,
                                   mass_per_length, length)
    k[np.ix_(vertical, vertical)] = sign[:, None] * kv * sign[None, :]
    m[np.ix_(vertical, vertical)] = sign[:, None] * mv * sign[None, :]
    return k, m


def rigid_arm(offset: np.ndarray) -> np.ndarray:
    """Translation of a point rigidly attached to a node at ``offset`` (m), shape (3, 6):
    ``u_point = u + theta x offset`` for the node's :data:`NODE_DOFS` (small rotations)."""
    rx, ry, rz = np.asarray(offset, dtype=float)
    skew = np.array([[0.0, -rz, ry], [rz, 0.0, -rx], [-ry, rx, 0.0]])
    return np.hstack([np.eye(3), -skew])


def _section_interpolation(xi: float, length: float) -> np.ndarray:
    """The six generalised displacements (:data:`NODE_DOFS`) of the axis at ``xi`` in
    [0, 1] of a girder element from its 12 DOFs, shape (6, 12): axial and torsion
    linear, deflections cubic Hermite, rotations their slopes (``ry = -dz/dx``,
    ``rz = dy/dx``)."""
    h = hermite_shape(xi, length)
    dh = np.array([6.0 * (xi**2 - xi), length * (1.0 - 4.0 * xi + 3.0 * xi**2),
                   6.0 * (xi - xi**2), length * (3.0 * xi**2 - 2.0 * xi)]) / length
    sign = np.array([1.0, -1.0, 1.0, -1.0])
    lateral, vertical = [1, 5, 7, 11], [2, 4, 8, 10]
    s = np.zeros((6, 12))
    s[0, [0, 6]] = s[3, [3, 9]] = (1.0 - xi, xi)
    s[1, lateral] = h
    s[5, lateral] = dh
    s[2, vertical] = h * sign
    s[4, vertical] = -dh * sign
    return s


def deck_attachment(bridge: SpatialBridge, x: float, lateral: float, height: float
                    ) -> tuple[np.ndarray, np.ndarray]:
    """Girder DOFs and weights of a point on a rigid arm from the girder axis (Fig. 7).

    Parameters
    ----------
    bridge : SpatialBridge
    x : float
        Position along the bridge, m.
    lateral, height : float
        The point's offset from the girder's centroid axis, m: e.g. a rail at ``s`` from
        the track centre is at ``lateral = bridge.track_eccentricity + s``,
        ``height = bridge.rail_height``.

    Returns
    -------
    dofs : ndarray of int, shape (12,)
        The DOFs of the girder element under ``x``.
    weights : ndarray, shape (3, 12)
        The point's translation along x, y, z is ``weights @ u[dofs]``. Both empty off
        the bridge. A point at a joint of two spans belongs to the span it starts (the
        last span keeps its far end).
    """
    length, n_spans = bridge.span_length, bridge.n_spans
    tol = 1e-9 * length
    if not -tol <= x <= n_spans * length + tol:
        return np.zeros(0, dtype=np.int64), np.zeros((3, 0))
    span = min(int(np.floor(x / length + 1e-12)), n_spans - 1)
    n_el = bridge.girder_nodes.shape[1] - 1
    le = length / n_el
    local = float(np.clip(x - span * length, 0.0, length))
    el = min(int(local / le), n_el - 1)
    xi = float(np.clip(local / le - el, 0.0, 1.0))
    nodes = bridge.girder_nodes[span, el:el + 2]
    dofs = (6 * nodes[:, None] + np.arange(6)).ravel()
    weights = rigid_arm(np.array([0.0, lateral, height])) @ _section_interpolation(xi, le)
    return dofs, weights


def _section(data: Mapping[str, Any], where: str, lateral_key: str = "Iz") -> Section:
    return Section(area=positive_value(data, "A", where),
                   vertical_inertia=positive_value(data, "Iy", where),
                   lateral_inertia=positive_value(data, lateral_key, where),
                   torsional_rigidity=positive_value(data, "GIt", where))


def girder_section(end: Section, mid: Section, distance: float, taper_length: float
                   ) -> Section:
    """The girder section at ``distance`` (m) from the nearer support: linear from
    ``end`` at the support to ``mid`` at ``taper_length``, ``mid`` beyond (Fig. 9)."""
    w = 1.0 if taper_length <= 0 else min(distance / taper_length, 1.0)
    return Section(*((1.0 - w) * np.array([end.area, end.vertical_inertia,
                                           end.lateral_inertia, end.torsional_rigidity])
                     + w * np.array([mid.area, mid.vertical_inertia, mid.lateral_inertia,
                                     mid.torsional_rigidity])))


def _spring(assembler: Assembler, points: list[tuple[np.ndarray, np.ndarray]],
            direction: int, value: float) -> None:
    """A spring (or damper) ``value`` along ``direction`` between the first point and
    the second (the ground if only one), each ``(dofs, weights (3, n))``."""
    if value == 0:
        return
    dofs = np.concatenate([p[0] for p in points])
    g = np.concatenate([(1.0 if i == 0 else -1.0) * p[1][direction]
                        for i, p in enumerate(points)])
    assembler.add(dofs, value * np.outer(g, g))


def _pier_supports(n_spans: int, pier: Mapping[str, Any], where: str) -> np.ndarray:
    """The supports (0 to ``n_spans``) that stand on piers: none where ``pier.rigid``,
    the intermediate ones where ``pier.abutments`` (the two end supports on the
    ground), else all."""
    if pier["rigid"]:
        return np.zeros(0, dtype=np.int64)
    if pier["abutments"]:
        if n_spans < 2:
            raise ValueError(f"{where}.abutments needs n_spans >= 2 (no pier otherwise), "
                             f"got {n_spans}; set {where}.rigid instead")
        return np.arange(1, n_spans)
    return np.arange(n_spans + 1)


def _node(node: int) -> np.ndarray:
    return 6 * node + np.arange(6)


def n_dofs(bridge: Mapping[str, Any]) -> int:
    """Number of DOFs of the spatial bridge of the config's ``bridge`` section: six per
    node of the girders (``elements_per_span + 1`` per span) and of the piers."""
    pier = bridge["spatial"]["pier"]
    n_piers = _pier_supports(int(bridge["n_spans"]), pier, "bridge.spatial.pier").size
    return 6 * (int(bridge["n_spans"]) * (int(bridge["elements_per_span"]) + 1)
                + n_piers * (int(pier["elements"]) + 1))


def check_parameters(bridge: Mapping[str, Any], track_mass_per_length: float = 0.0) -> None:
    """Check the relations between the keys of the config's ``bridge`` section that the
    spatial bridge needs (the schema checks each key alone); :func:`spatial_bridge` and
    the spatial model's ``check_config`` call it.

    Raises
    ------
    ValueError
        Naming the key, its value and what is allowed: ``elements_per_span`` even,
        ``taper_length`` within half the span, the girder's concrete and the modelled
        track within ``mass_per_length``, ``damping_ratio`` in [0, 1), ``rayleigh_modes``
        two modes ``1 <= i < j`` of the bridge (at most its DOFs less two), a pier of at
        least one element, ``pier.abutments`` with at least two spans.
    """
    sp_cfg, where = bridge["spatial"], "bridge.spatial"
    n_spans, n_el = int(bridge["n_spans"]), int(bridge["elements_per_span"])
    if n_spans < 1 or n_el < 2 or n_el % 2:
        raise ValueError("bridge.n_spans must be >= 1 and bridge.elements_per_span an even "
                         f"integer >= 2, got {n_spans}, {n_el}")
    length = positive_value(bridge, "span_length", "bridge")
    taper = non_negative_value(sp_cfg, "taper_length", where)
    if taper > length / 2:
        raise ValueError(f"{where}.taper_length = {taper} m must be at most half of "
                         f"bridge.span_length ({length / 2} m): the section tapers from each "
                         f"support towards mid-span")
    if track_mass_per_length < 0:
        raise ValueError(f"track_mass_per_length must be >= 0, got {track_mass_per_length}")
    density = positive_value(sp_cfg, "density", where)
    concrete = density * positive_value(sp_cfg["mid_section"], "A", f"{where}.mid_section")
    mass = positive_value(bridge, "mass_per_length", "bridge")
    if concrete + track_mass_per_length > mass:
        raise ValueError(f"bridge.mass_per_length = {mass:.0f} kg/m must cover the girder's "
                         f"concrete ({where}.density {density} kg/m3 * mid_section.A = "
                         f"{concrete:.0f} kg/m) and the modelled track "
                         f"({track_mass_per_length:.0f} kg/m): lower the density or raise "
                         f"mass_per_length")
    zeta = float(bridge["damping_ratio"])
    if not 0.0 <= zeta < 1.0:
        raise ValueError(f"bridge.damping_ratio must lie in [0, 1), got {zeta}")
    if int(sp_cfg["pier"]["elements"]) < 1:
        raise ValueError(f"{where}.pier.elements must be >= 1, got {sp_cfg['pier']['elements']}")
    n = n_dofs(bridge)
    modes = [int(i) for i in sp_cfg["rayleigh_modes"]]
    if len(modes) != 2 or not 1 <= modes[0] < modes[1] <= n - 2:
        raise ValueError(f"{where}.rayleigh_modes = {modes} must be two mode numbers "
                         f"1 <= i < j <= {n - 2} of the bridge ({n} DOFs), numbered from 1 "
                         f"by frequency")


def spatial_bridge(bridge: Mapping[str, Any], track_mass_per_length: float = 0.0
                   ) -> SpatialBridge:
    """Assemble the spatial bridge of the config's ``bridge`` section.

    Parameters
    ----------
    bridge : mapping
        ``n_spans``, ``span_length`` (m), ``E`` (girder, Pa), ``mass_per_length`` (kg/m,
        whole deck at the mid section), ``damping_ratio``, ``elements_per_span`` (even)
        and ``spatial`` (the schema's ``bridge.spatial``: sections, bearings, piers).
    track_mass_per_length : float
        Track mass per metre that a coupled model carries on its own masses, kg/m
        (>= 0), taken off the deck mass the girder carries in bending, torsion and
        roll, kept on its axial DOFs (the track has none).

    Returns
    -------
    SpatialBridge
        Its Rayleigh damping gives the bridge alone's modes ``bridge.spatial.
        rayleigh_modes`` (numbered from 1 by frequency, Table 1: 1 and 5 by default, the
        pier/beam longitudinal and the first vertical bending mode) ``damping_ratio``;
        the spatial model refits the coefficients so that its coupled modes matching
        those get it (:meth:`SpatialBridge.coupled_rayleigh`).
    """
    check_parameters(bridge, track_mass_per_length)
    sp_cfg = bridge["spatial"]
    n_spans, n_el = int(bridge["n_spans"]), int(bridge["elements_per_span"])
    length = positive_value(bridge, "span_length", "bridge")
    young = positive_value(bridge, "E", "bridge")
    where = "bridge.spatial"
    mid = _section(sp_cfg["mid_section"], f"{where}.mid_section")
    end = _section(sp_cfg["end_section"], f"{where}.end_section")
    taper = float(sp_cfg["taper_length"])
    density = float(sp_cfg["density"])
    rest = float(bridge["mass_per_length"]) - density * mid.area - track_mass_per_length
    gyration = non_negative_value(sp_cfg, "radius_of_gyration", where)
    bearing = sp_cfg["bearing"]
    b_where = f"{where}.bearing"
    depth = non_negative_value(bearing, "depth", b_where)
    half = positive_value(bearing, "half_spacing", b_where)
    pier = sp_cfg["pier"]
    p_where = f"{where}.pier"

    le = length / n_el
    xyz = [np.column_stack([j * length + le * np.arange(n_el + 1), np.zeros(n_el + 1),
                            np.zeros(n_el + 1)]) for j in range(n_spans)]
    girder_nodes = np.arange(n_spans * (n_el + 1)).reshape(n_spans, n_el + 1)
    k_asm, m_asm, c_asm, pier_asm = Assembler(), Assembler(), Assembler(), Assembler()
    for j in range(n_spans):
        for e in range(n_el):
            centre = (e + 0.5) * le
            sec = girder_section(end, mid, min(centre, length - centre), taper)
            mass = density * sec.area + rest
            rotary = density * (sec.vertical_inertia + sec.lateral_inertia) + rest * gyration**2
            ke, me = frame_element_matrices(sec, young, mass, rotary, le)
            dofs = np.concatenate([_node(girder_nodes[j, e]), _node(girder_nodes[j, e + 1])])
            k_asm.add(dofs, ke)
            m_asm.add(dofs, me)
            # the coupled model's track has no longitudinal DOF: held to the deck by its
            # fasteners and mortar, it moves with it along the axis (a bar's consistent
            # mass on the axial DOFs)
            m_asm.add(dofs[[0, 6]], track_mass_per_length * le / 6.0 * np.array([[2.0, 1.0],
                                                                              [1.0, 2.0]]))

    top_nodes, pier_nodes = _add_piers(pier, p_where, n_spans, length, depth, xyz, m_asm,
                                       pier_asm, c_asm, first=girder_nodes.size)
    _add_bearings(bearing, b_where, girder_nodes, top_nodes, half, depth, k_asm, c_asm)

    node_xyz = np.vstack(xyz)
    n = 6 * node_xyz.shape[0]
    piers = pier_asm.matrix(n) if pier_asm.vals else sp.csr_matrix((n, n))
    stiffness, mass = (k_asm.matrix(n) + piers).tocsr(), m_asm.matrix(n)
    zeta = float(bridge["damping_ratio"])
    modes = [int(i) for i in sp_cfg["rayleigh_modes"]]
    frequency, shapes = _eigen(stiffness, mass, modes[1])
    reference = [modes[0] - 1, modes[1] - 1]
    omega = 2.0 * np.pi * frequency[reference]
    # the whole model: each mode's m_i = 1 and k_i = omega_i^2
    alpha, beta = rayleigh_coefficients(zeta, omega, (1.0, 1.0), omega**2)
    discrete = (c_asm.matrix(n) if c_asm.vals else sp.csr_matrix((n, n))).tocsr()
    return SpatialBridge(stiffness=stiffness, mass=mass,
                         pier_stiffness=piers, discrete_damping=discrete,
                         rayleigh=(alpha, beta), damping_ratio=zeta,
                         reference_shapes=np.ascontiguousarray(shapes[:, reference].T),
                         reference_frequency=frequency[reference], node_xyz=node_xyz,
                         girder_nodes=girder_nodes, pier_nodes=pier_nodes,
                         span_length=length,
                         track_eccentricity=float(sp_cfg["track_eccentricity"]),
                         rail_height=float(sp_cfg["rail_height"]))


def _add_piers(pier: Mapping[str, Any], p_where: str, n_spans: int, length: float,
               depth: float, xyz: list[np.ndarray], m_asm: Assembler, pier_asm: Assembler,
               c_asm: Assembler, first: int) -> tuple[list[int | None], np.ndarray]:
    """Assemble the piers (frame elements on foundation springs and dampers at their
    base) into the assemblers, numbering their nodes from ``first`` and appending their
    coordinates to ``xyz``; returns the top node of the pier under each support (None:
    an abutment) and the piers' nodes."""
    top_nodes: list[int | None] = [None] * (n_spans + 1)
    supports = _pier_supports(n_spans, pier, p_where)
    pier_nodes = np.zeros((0, 0), dtype=np.int64)
    if supports.size:
        n_piers = supports.size
        height = positive_value(pier, "height", p_where)
        n_pel = int(pier["elements"])
        psec = _section(pier, p_where, lateral_key="Ix")
        p_young = positive_value(pier, "E", p_where)
        p_mass = positive_value(pier, "density", p_where) * psec.area
        p_rotary = p_mass / psec.area * (psec.vertical_inertia + psec.lateral_inertia)
        kp, mp = frame_element_matrices(psec, p_young, p_mass, p_rotary, height / n_pel)
        rot = np.kron(np.eye(4), _PIER_AXES)
        kp, mp = rot.T @ kp @ rot, rot.T @ mp @ rot
        pier_nodes = first + np.arange(n_piers * (n_pel + 1)).reshape(n_piers, n_pel + 1)
        z = -depth - height + height / n_pel * np.arange(n_pel + 1)
        found = pier["foundation"]
        f_where = f"{p_where}.foundation"
        springs = [("horizontal_stiffness", (0, 1)), ("vertical_stiffness", (2,)),
                   ("lateral_rocking_stiffness", (3,)), ("longitudinal_rocking_stiffness", (4,)),
                   ("torsional_stiffness", (5,))]
        dampers = [("horizontal_damping", (0, 1)), ("vertical_damping", (2,))]
        for p, support in enumerate(supports):
            xyz.append(np.column_stack([np.full(n_pel + 1, support * length),
                                        np.zeros(n_pel + 1), z]))
            for e in range(n_pel):
                dofs = np.concatenate([_node(pier_nodes[p, e]), _node(pier_nodes[p, e + 1])])
                pier_asm.add(dofs, kp)
                m_asm.add(dofs, mp)
            base = _node(pier_nodes[p, 0])
            for asm, table, check in ((pier_asm, springs, positive_value),
                                      (c_asm, dampers, non_negative_value)):
                for key, comps in table:
                    value = check(found, key, f_where)
                    for c in comps:
                        asm.add(base[[c]], np.array([[value]]))
            top_nodes[support] = int(pier_nodes[p, -1])

    return top_nodes, pier_nodes


def _add_bearings(bearing: Mapping[str, Any], b_where: str, girder_nodes: np.ndarray,
                  top_nodes: list[int | None], half: float, depth: float,
                  k_asm: Assembler, c_asm: Assembler) -> None:
    """Assemble the bearings: at each span end two, ``half`` either side of the axis and
    ``depth`` below it, between the girder and the pier top (or the ground), in all
    three directions but along the axis at the sliding end."""
    n_spans = girder_nodes.shape[0]
    sliding = bearing["sliding_end"]
    k_b = [positive_value(bearing, "longitudinal_stiffness", b_where),
           positive_value(bearing, "lateral_stiffness", b_where),
           positive_value(bearing, "vertical_stiffness", b_where)]
    c_b = [non_negative_value(bearing, key, b_where)
           for key in ("longitudinal_damping", "lateral_damping", "vertical_damping")]
    for j in range(n_spans):
        for side, node, p in (("left", girder_nodes[j, 0], j),
                              ("right", girder_nodes[j, -1], j + 1)):
            for y in (-half, half):
                upper = (_node(node), rigid_arm(np.array([0.0, y, -depth])))
                top = top_nodes[p]
                points = [upper] if top is None else [
                    upper, (_node(top), rigid_arm(np.array([0.0, y, 0.0])))]
                for d in range(3):
                    free = d == 0 and sliding == side
                    _spring(k_asm, points, d, 0.0 if free else k_b[d])
                    _spring(c_asm, points, d, 0.0 if free else c_b[d])


def _eigen(stiffness: sp.csr_matrix, mass: sp.csr_matrix, n_modes: int
           ) -> tuple[np.ndarray, np.ndarray]:
    """Lowest ``n_modes`` frequencies (Hz) and mass-normalised shapes (columns), by
    :func:`ttbpdem.modes.lowest_modes`."""
    n = stiffness.shape[0]
    if not 1 <= n_modes < n - 1:
        raise ValueError(f"n_modes must lie in [1, {n - 2}], got {n_modes}")
    values, vectors = lowest_modes(stiffness.tocsc(), mass.tocsc(), n_modes, RITZ_MARGIN)
    return np.sqrt(np.maximum(values, 0.0)) / (2.0 * np.pi), vectors


def _dof_directions(bridge: SpatialBridge) -> np.ndarray:
    """Direction index (:data:`DIRECTIONS`) of every DOF."""
    direction = np.tile(_GIRDER_DIRECTION, bridge.node_xyz.shape[0])
    if bridge.pier_nodes.size:
        pier = (6 * bridge.pier_nodes.ravel()[:, None] + np.arange(6)).ravel()
        direction[pier] = np.tile(_PIER_DIRECTION, bridge.pier_nodes.size)
    return direction


def describe_mode(bridge: SpatialBridge, shape: np.ndarray
                  ) -> tuple[str, np.ndarray, float]:
    """Name a mode from its kinetic energy and shape.

    The direction is the one of :data:`DIRECTIONS` that holds most of the kinetic
    energy ``phi_i (M phi)_i`` (a rotation counts with the translation of its bending
    plane, a girder's roll as torsion); ``pier/`` is added where the piers and their
    foundations hold at least :data:`PIER_SHARE` of the strain energy (``phi^T K_p phi /
    phi^T K phi``). A lateral, vertical or torsion mode is ``symmetric`` or
    ``asymmetric`` by the sign of the correlation of the girders' motion in that
    direction with its mirror image about the bridge's middle (Table 1's naming).

    Returns
    -------
    description : str
    energy : ndarray, shape (4,)
        Share per direction.
    pier_share : float
        Share of the strain energy in the piers and foundations.
    """
    direction = _dof_directions(bridge)
    kinetic = shape * (bridge.mass @ shape)
    total = kinetic.sum()
    energy = np.array([kinetic[direction == d].sum() for d in range(4)]) / total
    pier_share = float(shape @ (bridge.pier_stiffness @ shape)
                       / (shape @ (bridge.stiffness @ shape)))
    main = int(np.argmax(energy))
    parts = "pier/beam" if pier_share >= PIER_SHARE else "beam"
    name = f"{parts} {DIRECTIONS[main]}"
    if main > 0:
        component = ("ux", "uy", "uz", "rx")[main]
        along = shape[bridge.dof(bridge.girder_nodes, component)]
        mirror = along[::-1, ::-1]
        name += " symmetric" if np.sum(along * mirror) >= 0 else " asymmetric"
    return name, energy, pier_share


def bridge_modes(bridge: SpatialBridge, n_modes: int) -> BridgeModes:
    """The ``n_modes`` lowest undamped modes of the bridge, each named
    (:func:`describe_mode`).

    Parameters
    ----------
    bridge : SpatialBridge
    n_modes : int
        At least 1, at most ``n_dofs - 3``.
    """
    frequency, vectors = _eigen(bridge.stiffness, bridge.mass, n_modes)
    named = [describe_mode(bridge, vectors[:, i]) for i in range(n_modes)]
    return BridgeModes(frequency=frequency, shape=vectors.T,
                       description=tuple(d for d, _, _ in named),
                       energy=np.array([e for _, e, _ in named]),
                       pier_share=np.array([p for _, _, p in named]))


def deck_named_modes(model: Any, n_modes: int) -> Modes:
    """The lowest modes of a coupled model's track and this 3D bridge, each bridge mode
    named as the bridge's own.

    The modes are :func:`ttbpdem.modes.track_bridge_modes` with each span's girder its
    girder nodes with all six DOFs (:attr:`SpatialBridge.girder_dofs`); a mode with at
    least :data:`ttbpdem.modes.GIRDER_SHARE` of its kinetic energy in the bridge (piers
    included) is named by :func:`describe_mode` (pier/beam longitudinal, lateral,
    vertical, torsion; symmetric or asymmetric), any other keeps its track-bridge name.

    Parameters
    ----------
    model
        A built model on the 3D bridge: it reads ``deck`` (the :class:`SpatialBridge`),
        ``bridge_dofs`` (the model DOF of each of the deck's DOFs), ``stiffness``, the
        mass values of ``newmark`` (indptr, indices, M, C), ``midspan_dofs`` and
        ``n_dofs``.
    n_modes : int

    Returns
    -------
    ttbpdem.modes.Modes
    """
    indptr, indices, mass, _ = model.newmark
    bridge = np.asarray(model.bridge_dofs)
    modes = track_bridge_modes(model.stiffness, (indptr, indices, mass), model.midspan_dofs,
                               n_modes, girders=list(bridge[model.deck.girder_dofs]))
    m = sparse_matrix((indptr, indices, mass), model.n_dofs)
    phi = modes.shape.T
    in_bridge = np.einsum("ik,ik->k", phi[bridge], (m @ phi)[bridge])
    names = tuple(describe_mode(model.deck, phi[bridge, i])[0]
                  if in_bridge[i] >= GIRDER_SHARE else name
                  for i, name in enumerate(modes.description))
    return dataclasses.replace(modes, description=names)

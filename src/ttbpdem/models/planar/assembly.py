"""Assembly of the planar model: the track-bridge matrices, their factors and the
vehicles' arrays (:func:`build_model`).

The rail beam (both rails lumped, :func:`ttbpdem.track.track_model`) rests on discrete
supports, each a stack of spring-damper layers with lumped masses, on the ground or on
the girders (simply supported Euler-Bernoulli beams, :mod:`ttbpdem.bridge`). The DOFs
are numbered by track position, so the Newmark effective stiffness
``K + 4/dt^2 M + 2/dt C`` has a narrow envelope: it is Cholesky-factorised once, and
the blocks of its inverse between nearby rail elements, the rail's point compliances
of the contact iteration, are computed once.

References
----------
George A., Liu J.W.H. (1981), Computer Solution of Large Sparse Positive Definite
Systems, Prentice-Hall, ch. 4 (envelope Cholesky).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any, NamedTuple

import numpy as np
import scipy.sparse as sp

from ttbpdem import layout
from ttbpdem.bridge import GirderModel, girder_model, girder_point, simply_supported_beam
from ttbpdem.contact.hertz import hertz_coefficient
from ttbpdem.damping import coupled_rayleigh
from ttbpdem.linalg import Assembler, csr, element_compliance, union_csr
from ttbpdem.models import simulation_settings, solve_rows
from ttbpdem.track import (
    SupportStack,
    TrackModel,
    beam_element_matrices,
    bridge_track_mass,
    support_positions,
    support_stacks,
    track_model,
)
from ttbpdem.vehicle import train_vehicles

from .. import common
from .contact import contact_step, warn_contact_chatter
from .model import Model


class _Dofs(NamedTuple):
    """The track-bridge DOFs numbered in position order (:func:`_number_dofs`): ``n`` of
    them at ``position`` (m); ``rail`` (n_nodes, 2) each rail node's deflection and
    rotation; ``layers`` each support's layer DOFs; ``girder`` (n_spans, n_girder_dofs)
    the girders' free DOFs; the girder's matrices ``kg``, ``mg`` and DOF ``index`` (node,
    kind) of :func:`ttbpdem.bridge.simply_supported_beam`."""

    n: int
    position: np.ndarray
    rail: np.ndarray
    layers: list[np.ndarray]
    girder: np.ndarray
    kg: np.ndarray
    mg: np.ndarray
    index: np.ndarray


def _number_dofs(rail_x: np.ndarray, supports: np.ndarray, n_layers: np.ndarray,
                 girder: GirderModel) -> _Dofs:
    """Number the DOFs by track position (then kind): each rail node's deflection and
    rotation, each support's layers after the rail node at its position (as many as its
    section's stack has, ``n_layers``), and the girders' free DOFs at theirs."""
    key_x, key_kind = [np.repeat(rail_x, 2)], [np.tile([0, 1], rail_x.size)]
    key_x.append(np.repeat(supports, n_layers))
    key_kind.append(np.concatenate([2 + np.arange(n) for n in n_layers]))
    kg, mg, node_x, index = simply_supported_beam(
        girder.bending_stiffness, girder.mass_per_length, girder.span_length, girder.n_elements)
    free_node, free_kind = np.nonzero(index >= 0)
    for span in range(girder.n_spans):
        key_x.append(span * girder.span_length + node_x[free_node])
        key_kind.append(100 + 2 * span + free_kind)
    x, kind = np.concatenate(key_x), np.concatenate(key_kind)
    n = x.size
    rank = np.empty(n, dtype=np.int64)
    rank[np.lexsort((kind, x))] = np.arange(n)
    position = np.empty(n)
    position[rank] = x
    layers = np.split(rank[2 * rail_x.size:2 * rail_x.size + n_layers.sum()],
                      np.cumsum(n_layers)[:-1])
    girder_dofs = rank[n - girder.n_spans * kg.shape[0]:].reshape(girder.n_spans, kg.shape[0])
    return _Dofs(n, position, rank[:2 * rail_x.size].reshape(-1, 2), layers, girder_dofs, kg,
                 mg, index)


def _supports(k_asm: Assembler, m_asm: Assembler, c_asm: Assembler, dofs: _Dofs,
              supports: np.ndarray, stacks: Sequence[SupportStack], girder: GirderModel,
              elements_per_bay: int) -> None:
    """Add each support's layer masses and its springs and dampers, from the rail node
    at its position down through its layers to the ground or the girder point under it
    (:func:`ttbpdem.bridge.girder_point`)."""
    for i, (xs, stack) in enumerate(zip(supports, stacks, strict=True)):
        chain = np.concatenate([[dofs.rail[i * elements_per_bay, 0]], dofs.layers[i]])
        for layer in range(stack.n_layers):
            m_asm.add(dofs.layers[i][layer:layer + 1], stack.layer_mass[layer:layer + 1, None])
        for level in range(stack.n_layers + 1):
            top = chain[level]
            if level < stack.n_layers:
                pair, b = np.array([top, chain[level + 1]]), np.array([1.0, -1.0])
            else:
                g_dofs, g_weights = girder_point(xs, girder, dofs.index, dofs.girder)
                pair = np.concatenate([[top], g_dofs])
                b = np.concatenate([[1.0], -g_weights])
            k_asm.add(pair, stack.stiffness[level] * np.outer(b, b))
            c_asm.add(pair, stack.damping[level] * np.outer(b, b))


def _matrices(track: TrackModel, girder: GirderModel, dofs: _Dofs, supports: np.ndarray,
              stacks: Sequence[SupportStack], rail_le: float, element_dofs: np.ndarray
              ) -> tuple[sp.csr_matrix, sp.csr_matrix, sp.csr_matrix, np.ndarray]:
    """``K``, ``M``, ``C`` of the track and the bridge and the girders' mid-span DOFs.

    The girders' Rayleigh damping is fitted to the coupled modes of track and bridge
    (:func:`ttbpdem.damping.coupled_rayleigh`).
    """
    k_asm, m_asm, c_asm = Assembler(), Assembler(), Assembler()
    ke, me = beam_element_matrices(track.rail_bending_stiffness, track.rail_mass_per_length,
                                   rail_le)
    for element in element_dofs:
        k_asm.add(element, ke)
        m_asm.add(element, me)
    for span in range(girder.n_spans):
        k_asm.add(dofs.girder[span], dofs.kg)
        m_asm.add(dofs.girder[span], dofs.mg)
    _supports(k_asm, m_asm, c_asm, dofs, supports, stacks, girder, track.elements_per_bay)
    k_mat, m_mat = k_asm.matrix(dofs.n), m_asm.matrix(dofs.n)
    mid_node = girder.n_elements // 2
    midspan = dofs.girder[:, dofs.index[mid_node, 0]]
    alpha, beta = coupled_rayleigh(k_mat, m_mat, midspan, dofs.girder, dofs.kg, dofs.mg,
                                   girder.damping_ratio)
    for span in range(girder.n_spans):
        c_asm.add(dofs.girder[span], alpha * dofs.mg + beta * dofs.kg)
    return k_mat, m_mat, c_asm.matrix(dofs.n), midspan


def build_model(config: Mapping[str, Any]) -> Model:
    """Assemble and factorise everything that does not depend on the sample.

    Parameters
    ----------
    config : mapping
        The whole configuration; reads ``train``, ``track``, ``bridge``, ``simulation``
        (``model``, ``dt``, ``output_every``, ``start_before_bridge``, ``exit_margin``,
        ``contact_tolerance``, ``max_iterations``, ``gravity``, ``contact``) and
        ``contact.hertz_formula``.

    Returns
    -------
    Model
        Picklable; pass it to :func:`~ttbpdem.models.planar.simulate`. With Hertz
        contact it warns (:class:`~ttbpdem.models.planar.ContactChatterWarning`) when
        the time step cannot follow the contact oscillation.
    """
    sim = simulation_settings(config)
    track = track_model(config["track"], n_rails=2)
    girder = girder_model(config["bridge"], bridge_track_mass(config["track"]))
    vehicles = train_vehicles(config)
    x_lo, x_hi = layout.track_extent(config)
    supports = support_positions(x_lo, x_hi, track.support_spacing)
    stacks = support_stacks(config["track"], supports, layout.bridge_length(config), n_rails=2)
    n_el_rail = (supports.size - 1) * track.elements_per_bay
    rail_le = track.support_spacing / track.elements_per_bay
    rail_x = supports[0] + rail_le * np.arange(n_el_rail + 1)
    dofs = _number_dofs(rail_x, supports, np.array([stack.n_layers for stack in stacks]),
                        girder)
    element_dofs = np.hstack([dofs.rail[:-1], dofs.rail[1:]])
    k_mat, m_mat, c_mat, midspan = _matrices(track, girder, dofs, supports, stacks, rail_le,
                                             element_dofs)
    dt = sim["dt"]
    effective, static = common.newmark_factors(k_mat, m_mat, c_mat, dt)
    # compliance blocks from an element to those within a bogie's wheelbase (and one
    # more): the rail's coupling of neighbouring wheelsets in the contact iteration
    wheelbase = max(2.0 * float(config["train"]["vehicle_types"][name]["Lt"])
                    for name in config["train"]["composition"])
    reach = int(np.ceil(wheelbase / rail_le)) + 1
    train = common.vehicle_arrays(vehicles, dt, sim["gravity"])
    radius = np.repeat([v.wheel_radius for v in vehicles], 4)
    hertz_g = hertz_coefficient(radius, config["contact"]["hertz_formula"])
    if sim["contact"] == "hertz":
        unsprung = np.concatenate([np.diag(v.mass)[v.wheelset_dofs] for v in vehicles])
        warn_contact_chatter(contact_step(hertz_g, train["static_loads"], unsprung, dt), dt)
    run = common.run_settings(config, sim, len(vehicles))
    start, end = solve_rows(dofs.position, run, layout.bridge_length(config), sim,
                            hold_ahead=False)
    return Model(
        **run, **train, dof_position=dofs.position, active_start=start, active_end=end,
        solver=sim["solver"],
        mass=csr(m_mat), damping=csr(c_mat), stiffness=csr(k_mat),
        newmark=union_csr(m_mat, c_mat), effective=effective, static=static,
        rail_x0=float(rail_x[0]), rail_element_length=rail_le, element_dofs=element_dofs,
        element_compliance=element_compliance(effective, element_dofs, dofs.n, reach),
        midspan_dofs=midspan.astype(np.int64), hertz_G=hertz_g, n_dofs=dofs.n,
        rigid_contact=sim["contact"] == "rigid")

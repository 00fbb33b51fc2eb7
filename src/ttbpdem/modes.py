"""Natural frequencies and mode shapes of the track-bridge model, each named by what moves.

The undamped modes of ``K phi = omega^2 M phi`` of a model's track and bridge (the
vehicles left out), found by shift-invert Lanczos (ARPACK through
:func:`scipy.sparse.linalg.eigsh` with a shift ``sigma`` below the lowest frequency):
the eigenvalues nearest the shift converge first however dense the cluster of track
modes above them (a rail on fasteners and layers has about one mode per support within
a fraction of a hertz, 188 Hz on the default slab track, which a direct ARPACK call for
the smallest eigenvalues did not resolve in 500 s), and a margin of further modes
(:data:`RITZ_MARGIN`) keeps the last wanted one converging inside such a cluster.

Each mode is named from where its kinetic energy ``phi_i (M phi)_i`` lies. The girder
of span ``j`` is the set of DOFs its mid-span DOF reaches through the consistent mass
matrix (a connected component of its graph: the girder's beam elements couple their
nodes, the girder is coupled to the track by springs only); the rest is the track. A
mode with most of its energy in the girders is ``span j vertical bending n``, ``n`` the
mode of the girder alone (its own mass and stiffness blocks) that it projects on most,
which for a simply supported span is the number of half-waves; any other is ``track``.

The girders' Rayleigh damping is fitted to these modes (:func:`coupled_rayleigh`): the
configured ratio is the one the coupled model's lowest bridge modes of bending orders
1 and 2 get from it, not the one the girder alone would have. The 3D deck's
(:func:`deck_rayleigh`) is fitted to the coupled modes that match, by the deck's share
of their kinetic energy and the MAC of their deck part, its reference modes alone
(``bridge.spatial.rayleigh_modes``); both fits are :func:`reference_rayleigh`.

References
----------
Lehoucq R.B., Sorensen D.C., Yang C. (1998), ARPACK Users' Guide, SIAM, sec. 3.2
(shift-invert spectral transformation).
Chopra A.K. (2012), Dynamics of Structures, 4th ed., Prentice Hall, Sec. 11.4.1
(Rayleigh damping).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.linalg
import scipy.sparse as sp
import xarray as xr
from scipy.sparse.csgraph import connected_components
from scipy.sparse.linalg import eigsh

from .bridge import rayleigh_coefficients

__all__ = ["Modes", "track_bridge_modes", "model_modes", "config_modes", "modes_dataset",
           "bridge_modes", "coupled_rayleigh", "deck_rayleigh", "matched_modes",
           "reference_rayleigh", "lowest_modes", "VehicleModes", "vehicle_modes", "SHIFT_HZ"]

#: Shift of the spectral transformation, Hz, as ``sigma = -(2 pi SHIFT_HZ)^2``: below
#: every mode, so ``K - sigma M`` is positive definite even with a rigid-body mode.
SHIFT_HZ = 0.1

#: Modes computed beyond the wanted ones (at least as many again as wanted).
RITZ_MARGIN = 32

#: ARPACK's relative tolerance of the eigenvalues of the transformed problem.
TOLERANCE = 1e-10

#: Share of the kinetic energy in the girders above which a mode is a girder mode.
GIRDER_SHARE = 0.5

#: Share of the girders' energy in one span above which a mode is that span's alone.
ONE_SPAN_SHARE = 0.9


@dataclass(frozen=True)
class Modes:
    """The lowest modes of a track-bridge model.

    Attributes
    ----------
    frequency : ndarray, shape (n_modes,)
        Natural frequencies, Hz, ascending.
    shape : ndarray, shape (n_modes, n_dofs)
        Mode shapes in the model's DOF order, mass-normalised (``phi^T M phi = 1``, m
        kg^-1/2 for a displacement).
    description : tuple of str
        What moves in each mode (``span 1 vertical bending 1``, ``track``).
    energy : ndarray, shape (n_modes, n_spans + 1)
        Share of each mode's kinetic energy in the girder of each span and (last) in
        the track; rows sum to 1.
    midspan : ndarray, shape (n_modes, n_spans)
        Mid-span deflection of each span in the mass-normalised shape, m kg^-1/2.
    order : ndarray of int, shape (n_modes,)
        Bending order of the girder-alone mode that the girder part of the span with most
        energy projects on most (for a track mode too, where it means little).
    """

    frequency: np.ndarray
    shape: np.ndarray
    description: tuple[str, ...]
    energy: np.ndarray
    midspan: np.ndarray
    order: np.ndarray


def _matrix(csr: Sequence[np.ndarray], n: int) -> sp.csr_matrix:
    """The matrix of CSR arrays (copied: the model's stay as they are) without its stored
    zeros (a model's mass values may sit on the union pattern of mass and damping)."""
    indptr, indices, data = csr
    out = sp.csr_matrix((data, indices, indptr), shape=(n, n), copy=True)
    out.eliminate_zeros()
    return out


def _girders(mass: sp.csr_matrix, midspan_dofs: np.ndarray) -> list[np.ndarray]:
    """The DOFs of each span's girder: the connected component of the mass matrix's
    graph that holds its mid-span DOF."""
    _, label = connected_components(mass, directed=False)
    return [np.flatnonzero(label == label[d]) for d in midspan_dofs]


def _girder_modes(stiffness: sp.csr_matrix, mass: sp.csr_matrix, dofs: np.ndarray
                  ) -> np.ndarray:
    """``M_g psi``, shape (n_dofs_g, n_dofs_g), of the modes ``psi`` of the girder alone
    on ``dofs`` (its blocks of ``K`` and ``M``), by frequency: the projection of a mode's
    girder part ``phi_g`` on them is ``(M_g psi)^T phi_g``."""
    m = mass[dofs][:, dofs].toarray()
    _, psi = scipy.linalg.eigh(stiffness[dofs][:, dofs].toarray(), m)
    return m @ psi


def _describe(energy: np.ndarray, midspan: np.ndarray, order: int) -> str:
    """Name of a mode from its energy shares (spans, then track), the sign of each span's
    girder part and its bending order."""
    girders = energy[:-1]
    if girders.sum() < GIRDER_SHARE:
        return "track"
    share = girders / girders.sum()
    if share.max() >= ONE_SPAN_SHARE:
        return f"span {int(np.argmax(share)) + 1} vertical bending {order}"
    spans = np.flatnonzero(share >= 1.0 - ONE_SPAN_SHARE)
    phases = " ".join("+" if midspan[j] >= 0 else "-" for j in spans)
    names = ", ".join(str(j + 1) for j in spans)
    return f"spans {names} vertical bending {order}" + (f" ({phases})" if order % 2 else "")


def lowest_modes(k: sp.spmatrix, m: sp.spmatrix, n_modes: int, ritz_margin: int
                 ) -> tuple[np.ndarray, np.ndarray]:
    """Eigenvalues (rad2/s2, ascending) and mass-normalised shapes (columns) of the
    ``n_modes`` lowest modes of ``K phi = omega^2 M phi``, shift-invert Lanczos on
    ``n_modes`` and ``ritz_margin`` more Ritz pairs (:func:`track_bridge_modes`)."""
    n = k.shape[0]
    # Lanczos on the n_modes wanted and a margin: where the last wanted mode lies in the
    # track's cluster, its neighbours would stall ARPACK's convergence test on it
    n_ritz = min(n - 2, max(2 * n_modes, n_modes + ritz_margin))
    # a seeded starting vector (ARPACK's own is random): the same modes to the bit in
    # every build, so the damping fitted to them (coupled_rayleigh) is too
    eigenvalues, vectors = eigsh(k, k=n_ritz, M=m, sigma=-(2.0 * np.pi * SHIFT_HZ) ** 2,
                                 which="LM", ncv=min(n - 1, 2 * n_ritz + 1), tol=TOLERANCE,
                                 v0=np.random.default_rng(0).standard_normal(n))
    order = np.argsort(eigenvalues)[:n_modes]
    eigenvalues, vectors = eigenvalues[order], vectors[:, order]
    vectors /= np.sqrt(np.einsum("ik,ik->k", vectors, m @ vectors))
    return eigenvalues, vectors


def track_bridge_modes(stiffness: Sequence[np.ndarray], mass: Sequence[np.ndarray],
                       midspan_dofs: np.ndarray, n_modes: int,
                       ritz_margin: int = RITZ_MARGIN,
                       girders: Sequence[np.ndarray] | None = None) -> Modes:
    """The ``n_modes`` lowest modes of ``K phi = omega^2 M phi``.

    Parameters
    ----------
    stiffness, mass : (indptr, indices, data)
        CSR arrays of ``K`` (N/m) and ``M`` (kg), symmetric, of one size.
    midspan_dofs : ndarray of int, shape (n_spans,)
        The vertical DOF at each span's mid-span.
    n_modes : int
        At least 1, fewer than the DOFs.
    ritz_margin : int
        Ritz pairs beyond the wanted ones (at least as many again as wanted); the default
        converges a last wanted mode inside the track's cluster, the lowest bridge modes
        need none.
    girders : sequence of ndarray of int, optional
        The DOFs of each span's girder; by default the connected component of the mass
        matrix's graph that holds the span's mid-span DOF (a beam with consistent mass).

    Returns
    -------
    Modes
    """
    n = int(np.asarray(stiffness[0]).size - 1)
    if not 1 <= n_modes < n:
        raise ValueError(f"n_modes must lie in [1, {n - 1}], got {n_modes}")
    k, m = _matrix(stiffness, n), _matrix(mass, n)
    eigenvalues, vectors = lowest_modes(k, m, n_modes, ritz_margin)
    vectors *= np.where(vectors[midspan_dofs].sum(axis=0) < 0, -1.0, 1.0)  # deck down
    kinetic = vectors * (m @ vectors)
    if girders is None:
        girders = _girders(m, np.asarray(midspan_dofs))
    in_girders = np.array([kinetic[g].sum(axis=0) for g in girders])
    energy = np.vstack([in_girders, 1.0 - in_girders.sum(axis=0)]).T
    midspan = vectors[midspan_dofs].T
    projectors = [_girder_modes(k, m, g) for g in girders]
    bending = np.empty(n_modes, dtype=np.int64)
    for i in range(n_modes):
        span = int(np.argmax(energy[i, :-1]))
        # the girder-alone mode it projects on most: for a simply supported span, the
        # number of half-waves
        bending[i] = np.argmax(np.abs(projectors[span].T @ vectors[girders[span], i])) + 1
    descriptions = tuple(_describe(energy[i], midspan[i], int(bending[i]))
                         for i in range(n_modes))
    return Modes(frequency=np.sqrt(np.maximum(eigenvalues, 0.0)) / (2.0 * np.pi),
                 shape=vectors.T, description=descriptions, energy=energy,
                 midspan=midspan, order=bending)


def model_modes(model: Any, n_modes: int) -> Modes:
    """The lowest modes of a built model's track and bridge (:func:`track_bridge_modes`).

    Parameters
    ----------
    model
        From ``ttbpdem.models.build`` (any model: it reads ``stiffness``, the mass
        values of ``newmark`` (indptr, indices, M, C) and ``midspan_dofs``).
    n_modes : int
    """
    indptr, indices, mass, _ = model.newmark
    deck = getattr(model, "deck", None)
    if deck is None:
        return track_bridge_modes(model.stiffness, (indptr, indices, mass),
                                  model.midspan_dofs, n_modes)
    from .bridge3d import describe_mode

    # the 3D bridge: each span's girder nodes with all six DOFs; a bridge mode (most of
    # its kinetic energy in the bridge, piers included) is named as the bridge's own
    # (pier/beam longitudinal, lateral, vertical, torsion, symmetric or asymmetric)
    bridge = np.asarray(model.bridge_dofs)
    girders = [bridge[(6 * nodes[:, None] + np.arange(6)).ravel()]
               for nodes in deck.girder_nodes]
    modes = track_bridge_modes(model.stiffness, (indptr, indices, mass),
                               model.midspan_dofs, n_modes, girders=girders)
    m = _matrix((indptr, indices, mass), model.n_dofs)
    phi = modes.shape.T
    in_bridge = np.einsum("ik,ik->k", phi[bridge], (m @ phi)[bridge])
    names = tuple(describe_mode(deck, phi[bridge, i])[0] if in_bridge[i] >= GIRDER_SHARE
                  else name for i, name in enumerate(modes.description))
    return dataclasses.replace(modes, description=names)


def bridge_modes(modes: Modes, orders: Sequence[int]) -> list[int]:
    """Index of the lowest bridge mode (most of its kinetic energy in the girders) of each
    bending order in ``orders``; -1 where ``modes`` holds none."""
    bridge = modes.energy[:, :-1].sum(axis=1) >= GIRDER_SHARE
    found = [np.flatnonzero(bridge & (modes.order == order)) for order in orders]
    return [int(f[0]) if f.size else -1 for f in found]


def reference_rayleigh(shapes: np.ndarray, frequency: np.ndarray, part_dofs: np.ndarray,
                       part_stiffness: np.ndarray | sp.spmatrix,
                       part_mass: np.ndarray | sp.spmatrix, damping_ratio: float
                       ) -> tuple[float, float]:
    """Rayleigh coefficients of a part of a coupled model that give two of its modes the
    damping ratio from the part's damping alone.

    The part (the girders, the 3D deck) is damped by ``alpha M_p + beta K_p``, its own
    mass and stiffness. The coefficients solve ``(alpha m_i + beta k_i) / (2 omega_i) =
    damping_ratio`` (:func:`ttbpdem.bridge.rayleigh_coefficients`), ``m_i`` and ``k_i``
    the part's share of the mass-normalised ``phi_i^T M phi_i`` and ``phi_i^T K phi_i``
    of the coupled model: the modes' motion of the rest (the track), which that damping
    does not reach, is left out (Chopra 2012, Sec. 11.4.1).

    Parameters
    ----------
    shapes : ndarray, shape (2, n_dofs)
        The two reference modes of the coupled model, mass-normalised (m kg^-1/2).
    frequency : ndarray, shape (2,)
        Their natural frequencies, Hz.
    part_dofs : ndarray of int, shape (n_blocks, n_part)
        Model DOFs of each block of the part (a span's girder; the one deck), in the
        order of ``part_stiffness`` and ``part_mass``.
    part_stiffness, part_mass : ndarray or scipy.sparse matrix, shape (n_part, n_part)
        One block's stiffness (N/m) and mass (kg), the same for every block.
    damping_ratio : float
        In [0, 1).

    Returns
    -------
    alpha, beta : float
        s-1 and s, of ``C_p = alpha M_p + beta K_p`` for every block.
    """
    phi = shapes[:, part_dofs]  # (2, n_blocks, n_part)
    m, k = _block_quadratic(phi, part_mass), _block_quadratic(phi, part_stiffness)
    return rayleigh_coefficients(damping_ratio, 2.0 * np.pi * frequency, m, k)


def _block_quadratic(phi: np.ndarray, matrix: np.ndarray | sp.spmatrix) -> np.ndarray:
    """``sum_s phi[i, s] @ matrix @ phi[i, s]`` of ``phi`` (n_modes, n_blocks, n_part)."""
    if sp.issparse(matrix):
        flat = phi.reshape(-1, phi.shape[-1])
        quad = np.einsum("bj,bj->b", flat, (matrix @ flat.T).T)
        return quad.reshape(phi.shape[:2]).sum(axis=1)
    return np.einsum("isj,jk,isk->i", phi, matrix, phi)


def coupled_rayleigh(stiffness: sp.csr_matrix, mass: sp.csr_matrix, midspan_dofs: np.ndarray,
                     girder_dofs: np.ndarray, girder_stiffness: np.ndarray,
                     girder_mass: np.ndarray, damping_ratio: float,
                     orders: tuple[int, int] = (1, 2)) -> tuple[float, float]:
    """Rayleigh coefficients of the girders that give the coupled model's bridge modes
    the damping ratio.

    Each span's girder is damped by ``alpha M_g + beta K_g`` (its own beam matrices). Its
    modes in the track-bridge model carry the track's masses with them, which that
    damping does not reach (the track's own dampers barely work in them: the track
    moves with the girder), so coefficients fitted to the girder alone, or to the
    whole-deck frequencies, give the coupled modes less than the configured ratio (the
    planar 32 m span's first mode had 4.85 % of 5 %, the girder carrying 96 % of its
    kinetic energy). Here the coefficients are fitted (:func:`reference_rayleigh`) to the
    coupled model's lowest bridge mode of each bending order in ``orders``: those modes
    get exactly ``damping_ratio`` from the girders, the track's physical dampers add
    their own small share on top (1e-4 percentage points in the first mode on the
    default slab track), and the other modes follow the Rayleigh curve through the two
    (Chopra 2012, Sec. 11.4.1). With several equal spans the other modes of a reference
    mode's cluster get the ratio to within the cluster's frequency spread. The 3D deck's
    counterpart is :func:`deck_rayleigh`.

    Parameters
    ----------
    stiffness, mass : scipy.sparse.csr_matrix, shape (n_dofs, n_dofs)
        ``K`` (N/m) and ``M`` (kg) of the track-bridge model.
    midspan_dofs : ndarray of int, shape (n_spans,)
        Vertical DOF at each span's mid-span.
    girder_dofs : ndarray of int, shape (n_spans, n_girder)
        Model DOF of each span's girder DOFs, in the order of ``girder_stiffness``.
    girder_stiffness, girder_mass : ndarray, shape (n_girder, n_girder)
        One span's beam matrices, N/m and kg.
    damping_ratio : float
        In [0, 1).
    orders : tuple of 2 int
        Bending orders of the two reference modes (number of half-waves of a span).

    Returns
    -------
    alpha, beta : float
        s-1 and s, of ``C_g = alpha M_g + beta K_g`` for every span.

    Raises
    ------
    ValueError
        Where the model has no bridge mode of one of ``orders``.
    """
    n = stiffness.shape[0]
    csr_k = (stiffness.indptr, stiffness.indices, stiffness.data)
    csr_m = (mass.indptr, mass.indices, mass.data)
    n_modes = len(orders) * int(np.size(midspan_dofs))
    while True:
        modes = track_bridge_modes(csr_k, csr_m, midspan_dofs, n_modes, ritz_margin=0)
        found = bridge_modes(modes, orders)
        if min(found) >= 0:
            break
        if 4 * n_modes > n - 2:  # the next try's Ritz pairs would not fit
            raise ValueError(f"the girders' Rayleigh damping needs a bridge mode (more "
                             f"than {GIRDER_SHARE:.0%} of its kinetic energy in the "
                             f"girders) of bending order {orders[found.index(-1)]}; the "
                             f"lowest {n_modes} modes have none")
        n_modes *= 2  # track modes lie below a reference mode
    return reference_rayleigh(modes.shape[found], modes.frequency[found], girder_dofs,
                              girder_stiffness, girder_mass, damping_ratio)


#: Mass-weighted MAC of a coupled mode's deck part with a bridge-alone mode above which
#: the coupled mode is that bridge mode (:func:`matched_modes`).
MAC_SHARE = 0.5

#: The coupled modes searched for a bridge-alone mode reach at least this factor times
#: its frequency (the track's mass and stiffness shift it by a few per cent).
FREQUENCY_REACH = 1.5


def matched_modes(stiffness: sp.spmatrix, mass: sp.spmatrix, part_dofs: np.ndarray,
                  part_mass: sp.spmatrix, reference: np.ndarray, reference_frequency: np.ndarray
                  ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The coupled model's modes that are the given modes of a part alone.

    The coupled model's lowest modes (:func:`track_bridge_modes`' solver) are computed
    until they reach :data:`FREQUENCY_REACH` times the highest ``reference_frequency``
    (the coupled modes come in another order than the part's alone: on the default 3D
    bridge, the track's mass takes the first vertical bending mode, the part's mode 5,
    below the lateral mode 4). Of those with at least :data:`GIRDER_SHARE` of their
    kinetic energy in the part, each reference mode ``psi`` is the one of highest
    mass-weighted modal assurance criterion ``MAC = (psi^T M_p phi_p)^2 / ((psi^T M_p
    psi) (phi_p^T M_p phi_p))`` of its part ``phi_p`` (0.99 and above on the 3D bridge,
    below 0.01 for every other mode).

    Parameters
    ----------
    stiffness, mass : scipy.sparse matrix, shape (n_dofs, n_dofs)
        ``K`` (N/m) and ``M`` (kg) of the coupled model.
    part_dofs : ndarray of int, shape (n_part,)
        Model DOF of each of the part's DOFs.
    part_mass : scipy.sparse matrix, shape (n_part, n_part)
        The part's mass, kg.
    reference : ndarray, shape (n_ref, n_part)
        Mode shapes of the part alone.
    reference_frequency : ndarray, shape (n_ref,)
        Their frequencies, Hz.

    Returns
    -------
    shapes : ndarray, shape (n_ref, n_dofs)
        The matching coupled modes, mass-normalised (m kg^-1/2).
    frequency : ndarray, shape (n_ref,)
        Hz.
    mac : ndarray, shape (n_ref,)
        Their MAC with the reference modes.
    share : ndarray, shape (n_ref,)
        Share of their kinetic energy in the part.

    Raises
    ------
    ValueError
        Where no coupled mode up to the reach has a MAC of :data:`MAC_SHARE` with a
        reference mode, or two reference modes match the same coupled mode.
    """
    k, m = sp.csr_matrix(stiffness), sp.csr_matrix(mass)
    n, n_ref = k.shape[0], reference.shape[0]
    reach = FREQUENCY_REACH * 2.0 * np.pi * float(np.max(reference_frequency))
    n_modes = min(n - 3, 4 * n_ref)
    while True:
        eigenvalues, vectors = lowest_modes(k, m, n_modes, ritz_margin=0)
        if eigenvalues[-1] > reach**2 or 2 * n_modes > n - 3:
            break
        n_modes *= 2
    part = vectors[part_dofs]                               # (n_part, n_modes)
    m_part = part_mass @ part
    share = np.einsum("jk,jk->k", part, m_part)             # of phi^T M phi = 1
    projection = reference @ m_part                         # (n_ref, n_modes)
    norm = np.einsum("rj,rj->r", reference, (part_mass @ reference.T).T)
    in_part = share >= GIRDER_SHARE
    mac = np.zeros_like(projection)
    mac[:, in_part] = projection[:, in_part]**2 / (norm[:, None] * share[None, in_part])
    best = np.argmax(mac, axis=1)
    best_mac = mac[np.arange(n_ref), best]
    if best_mac.min() < MAC_SHARE or np.unique(best).size < n_ref:
        frequency = np.sqrt(np.maximum(eigenvalues, 0.0)) / (2.0 * np.pi)
        raise ValueError(f"the reference modes ({np.round(reference_frequency, 3)} Hz "
                         f"alone) are not each one mode of the coupled model: best MAC "
                         f"{np.round(best_mac, 3)} with its modes at "
                         f"{np.round(frequency[best], 3)} Hz")
    frequency = np.sqrt(np.maximum(eigenvalues[best], 0.0)) / (2.0 * np.pi)
    return vectors[:, best].T, frequency, best_mac, share[best]


def deck_rayleigh(stiffness: sp.spmatrix, mass: sp.spmatrix, deck_dofs: np.ndarray,
                  deck_stiffness: sp.spmatrix, deck_mass: sp.spmatrix, reference: np.ndarray,
                  reference_frequency: np.ndarray, damping_ratio: float
                  ) -> tuple[float, float]:
    """Rayleigh coefficients of the 3D deck that give the coupled model's modes matching
    the deck's reference modes the damping ratio.

    The 3D deck (:mod:`ttbpdem.bridge3d`: girders, bearings, piers) is damped by
    ``alpha M_d + beta K_d``; its reference modes are modes of the deck alone
    (``bridge.spatial.rayleigh_modes``, Table 1's numbering), whose track-bridge
    counterparts carry the track's mass (3.6 % of the first vertical bending mode's kinetic
    energy on the default slab track). The coupled modes matching them
    (:func:`matched_modes`) get exactly ``damping_ratio`` from the deck's Rayleigh
    damping (:func:`reference_rayleigh`), the track's dampers and the bearings' and
    foundations' discrete dampers add their share on top; fitted to the deck alone, the
    default 3D bridge's first vertical mode had 4.91 % of 5 % in the coupled model. The
    girders' counterpart is :func:`coupled_rayleigh`.

    Parameters
    ----------
    stiffness, mass : scipy.sparse matrix, shape (n_dofs, n_dofs)
        ``K`` (N/m) and ``M`` (kg) of the track-bridge model.
    deck_dofs : ndarray of int, shape (n_deck,)
        Model DOF of each of the deck's DOFs.
    deck_stiffness, deck_mass : scipy.sparse matrix, shape (n_deck, n_deck)
        The deck's own, N/m and kg (its Rayleigh damping's ``K_d`` and ``M_d``).
    reference : ndarray, shape (2, n_deck)
        The reference modes of the deck alone.
    reference_frequency : ndarray, shape (2,)
        Their frequencies, Hz.
    damping_ratio : float
        In [0, 1).

    Returns
    -------
    alpha, beta : float
        s-1 and s, of ``C_d = alpha M_d + beta K_d``.

    Raises
    ------
    ValueError
        Where a reference mode has no counterpart in the coupled model
        (:func:`matched_modes`).
    """
    shapes, frequency, _, _ = matched_modes(stiffness, mass, deck_dofs, deck_mass,
                                            reference, reference_frequency)
    return reference_rayleigh(shapes, frequency, np.asarray(deck_dofs)[None, :],
                              deck_stiffness, deck_mass, damping_ratio)


def modes_dataset(modes: Modes, shapes: bool = True) -> xr.Dataset:
    """:class:`Modes` as a Dataset with CF attributes (``shape`` left out unless
    ``shapes``)."""
    n_modes, n_spans = modes.midspan.shape
    data: dict[str, Any] = {
        "frequency": ("mode", modes.frequency, {"units": "Hz", "long_name": "natural frequency"}),
        "mode_description": ("mode", np.array(modes.description, dtype=str),
                             {"units": "1", "long_name": "what moves in the mode"}),
        "kinetic_energy_share": (("mode", "part"), modes.energy,
                                 {"units": "1", "long_name": "share of the mode's kinetic "
                                  "energy in each span's girder and in the track"}),
        "midspan_amplitude": (("mode", "span"), modes.midspan,
                              {"units": "m kg-1/2", "long_name": "mid-span deflection of "
                               "the mass-normalised mode, positive down"}),
    }
    if shapes:
        data["shape"] = (("mode", "dof"), modes.shape,
                         {"units": "1", "long_name": "mass-normalised mode shape in the "
                          "model's DOF order (m kg-1/2 for displacements, rad kg-1/2 for "
                          "rotations)"})
    parts = [f"span {j + 1}" for j in range(n_spans)] + ["track"]
    coords = {"mode": ("mode", np.arange(1, n_modes + 1), {"units": "1",
                                                           "long_name": "mode number"}),
              "span": ("span", np.arange(1, n_spans + 1), {"units": "1",
                                                           "long_name": "span number"}),
              "part": ("part", np.array(parts, dtype=str), {"units": "1",
                                                            "long_name": "part of the model"})}
    return xr.Dataset(data, coords=coords)


def config_modes(config: Mapping[str, Any], n_modes: int, contact_table: Any = None) -> Modes:
    """The lowest modes of the track and bridge of ``config``'s model
    (``simulation.model``; the contact table for a model that uses one, computed from
    the config if None)."""
    from .models import build

    return model_modes(build(config, contact_table), n_modes)


#: Share of a vehicle mode's kinetic energy above which a second DOF is named with the first.
COUPLED_SHARE = 0.2


@dataclass(frozen=True)
class VehicleModes:
    """The modes of a vehicle on its suspensions, wheelsets held.

    Attributes
    ----------
    frequency : ndarray, shape (n_modes,)
        Hz, lowest first.
    shape : ndarray, shape (n_modes, n_free)
        Mass-normalised, over ``dof_names``.
    description : tuple of str
        The DOFs holding most of each mode's kinetic energy, with their shares.
    dof_names : tuple of str
        The free DOFs (car body and bogies).
    """

    frequency: np.ndarray
    shape: np.ndarray
    description: tuple[str, ...]
    dof_names: tuple[str, ...]


def vehicle_modes(vehicle: Any) -> VehicleModes:
    """Modes of a vehicle's car body and bogies on their suspensions, the wheelsets held
    (rigid track, no creep forces): the dense generalized eigenproblem of the free DOFs'
    stiffness and mass (``scipy.linalg.eigh``).

    Parameters
    ----------
    vehicle : ttbpdem.vehicle.VehicleMatrices
        Planar or spatial (:func:`ttbpdem.vehicle.train_vehicles`).

    Returns
    -------
    VehicleModes
        Each mode named by the DOF with most of its kinetic energy, and a second one
        holding more than :data:`COUPLED_SHARE` (e.g. the sway modes: lateral and roll).
    """
    fixed = np.asarray(vehicle.wheelset_dofs).ravel()
    free = np.setdiff1d(np.arange(vehicle.mass.shape[0]), fixed)
    k = vehicle.stiffness[np.ix_(free, free)]
    m = vehicle.mass[np.ix_(free, free)]
    eigenvalues, phi = scipy.linalg.eigh(k, m)
    names = tuple(vehicle.dof_names[i] for i in free)
    energy = phi.T * (m @ phi).T                       # (mode, dof), rows sum to 1
    text = []
    for row in energy:
        top = np.argsort(row)[::-1]
        parts = [f"{names[top[0]]} {row[top[0]]:.0%}"]
        if row[top[1]] > COUPLED_SHARE:
            parts.append(f"{names[top[1]]} {row[top[1]]:.0%}")
        text.append(" + ".join(parts))
    frequency = np.sqrt(np.clip(eigenvalues, 0.0, None)) / (2.0 * np.pi)
    return VehicleModes(frequency=frequency, shape=phi.T, description=tuple(text),
                        dof_names=names)

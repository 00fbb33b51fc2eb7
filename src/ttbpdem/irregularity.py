"""Random track irregularities by stochastic harmonic functions (SHF).

Each component ``c_I`` (vertical profile, cross-level angle, alignment, gauge) of
a sample is the sum of ``N`` cosines (Yu & Mao 2017, Eqs. 34 and 38),

    c_I(x) = sum_i sqrt(2 S_I(Omega_i) dOmega_i) cos(Omega_i x + phi_i),

with the random frequency ``Omega_i`` uniform in the ``i``-th sub-interval of the
band and the random phase ``phi_i`` uniform in (0, 2 pi), both mapped from a point
``theta`` of the unit hypercube (Eqs. 36-37). For any ``N`` the ensemble mean is
zero and the ensemble variance is the integral of ``S_I`` over the band (Chen, Sun,
Li & Xu 2013, J. Appl. Mech. 80, 011001). The four rail irregularities follow from
Eq. (33); a non-stationary envelope lowers them on the bridge.

Sign convention: vertical irregularities are positive downwards (the rail surface
lower than its design position), lateral ones positive towards the left rail.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from functools import cache
from typing import Any

import numpy as np
import xarray as xr
from numpy.typing import NDArray
from scipy import integrate

from .spectra import COMPONENT_UNITS, COMPONENTS, Spectrum, get_spectrum

PARTITIONS: tuple[str, ...] = ("uniform", "logarithmic")

_LONG_NAMES = {
    "vertical_profile": "vertical profile irregularity (mean of the two rails)",
    "cross_level": "cross-level irregularity angle",
    "alignment": "alignment irregularity (mean of the two rails)",
    "gauge": "gauge irregularity",
    "vertical_left": "vertical irregularity of the left rail, positive down",
    "vertical_right": "vertical irregularity of the right rail, positive down",
    "lateral_left": "lateral irregularity of the left rail",
    "lateral_right": "lateral irregularity of the right rail",
}


def band_edges(band: Sequence[float], n: int, partition: str = "uniform") -> NDArray[np.float64]:
    """Edges of the ``n`` sub-intervals of the frequency band, rad/m.

    ``"uniform"`` cuts the band into equal parts; ``"logarithmic"`` into parts of
    equal ratio, which puts more harmonics at the long wavelengths where the
    spectra carry most of their power.
    """
    low, high = (float(b) for b in band)
    if not 0 < low < high:
        raise ValueError(f"band must satisfy 0 < low < high (rad/m), got {list(band)}")
    if n < 1:
        raise ValueError(f"n_harmonics must be >= 1, got {n}")
    if partition == "uniform":
        return np.linspace(low, high, n + 1)
    if partition == "logarithmic":
        return np.geomspace(low, high, n + 1)
    raise ValueError(f"partition must be one of {PARTITIONS}, got {partition!r}")


def map_harmonics(theta: NDArray[np.float64], edges: NDArray[np.float64]
                  ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Map hypercube coordinates to random frequencies and phases (Eqs. 36-37).

    Parameters
    ----------
    theta : ndarray, shape (n_points, 2 N)
        Columns ``0..N-1`` give the frequencies, ``N..2N-1`` the phases.
    edges : ndarray, shape (N + 1,)
        Sub-interval edges, rad/m.

    Returns
    -------
    frequency : ndarray, shape (n_points, N)
        ``Omega_i = edges[i] + (edges[i+1] - edges[i]) theta_i``, rad/m.
    phase : ndarray, shape (n_points, N)
        ``phi_i = 2 pi theta_{N+i}``, rad.
    """
    n = edges.size - 1
    if theta.ndim != 2 or theta.shape[1] != 2 * n:
        raise ValueError(f"theta must have shape (n_points, {2 * n}), got {theta.shape}")
    frequency = edges[:-1] + np.diff(edges) * theta[:, :n]
    return frequency, 2.0 * np.pi * theta[:, n:]


def shf_amplitudes(spectrum: Spectrum, component: str, frequency: NDArray[np.float64],
                   edges: NDArray[np.float64]) -> NDArray[np.float64]:
    """Amplitudes ``sqrt(2 S(Omega_i) dOmega_i)`` of Eq. (38), in the component's unit."""
    return np.sqrt(2.0 * spectrum.density(frequency, component) * np.diff(edges))


def synthesize(x: NDArray[np.float64], frequency: NDArray[np.float64],
               phase: NDArray[np.float64], amplitude: NDArray[np.float64],
               chunk: int = 64) -> NDArray[np.float64]:
    """Sum of cosines ``sum_i A_i cos(Omega_i x + phi_i)`` (Eq. 38) for every sample.

    Parameters
    ----------
    x : ndarray, shape (nx,)
        Track positions, m.
    frequency, phase, amplitude : ndarray, shape (n_points, N)

    Returns
    -------
    ndarray, shape (n_points, nx)
    """
    out = np.empty((frequency.shape[0], x.size))
    for start in range(0, frequency.shape[0], chunk):
        sl = slice(start, start + chunk)
        arg = frequency[sl, :, None] * x[None, None, :] + phase[sl, :, None]
        out[sl] = np.einsum("pn,pnx->px", amplitude[sl], np.cos(arg))
    return out


def envelope(x: NDArray[np.float64], rate: float, start: float, end: float,
             transition: float) -> NDArray[np.float64]:
    """Non-stationary amplitude modulation: 1 off the bridge, ``rate`` on it.

    The amplitude changes over ``transition`` metres centred on each end of
    ``[start, end]`` along a half cosine, so the modulation varies slowly and
    smoothly (a slowly varying sinusoidal transition, Yu & Mao 2017 section 4).
    """
    if not 0 < rate <= 1:
        raise ValueError(f"rate must be in (0, 1], got {rate}")
    if not start < end:
        raise ValueError(f"start ({start} m) must be before end ({end} m; null: the "
                         f"bridge's start and end)")
    if not 0 <= transition <= end - start:
        raise ValueError(f"transition_length = {transition} m must be in [0, end - start = "
                         f"{end - start}] m")

    def ramp(s: NDArray[np.float64]) -> NDArray[np.float64]:
        if transition == 0:
            return (s >= 0).astype(float)
        u = np.clip(s / transition + 0.5, 0.0, 1.0)
        return 0.5 * (1.0 - np.cos(np.pi * u))

    on_bridge = ramp(x - start) * ramp(end - x)
    return 1.0 - (1.0 - rate) * on_bridge


def rail_irregularities(components: Mapping[str, NDArray[np.float64]], half_gauge: float
                        ) -> dict[str, NDArray[np.float64]]:
    """Left/right rail irregularities from the components, Eq. (33).

    ``r_ZL = c_z + c_h b0``, ``r_ZR = c_z - c_h b0``, ``r_YL = c_y + c_t / 2``,
    ``r_YR = c_y - c_t / 2``; an absent component counts as zero, and the lateral
    pair is returned only if alignment or gauge is present.
    """
    def get(name: str) -> NDArray[np.float64] | float:
        return components.get(name, 0.0)

    out = {}
    if "vertical_profile" in components or "cross_level" in components:
        out["vertical_left"] = get("vertical_profile") + get("cross_level") * half_gauge
        out["vertical_right"] = get("vertical_profile") - get("cross_level") * half_gauge
    if "alignment" in components or "gauge" in components:
        out["lateral_left"] = get("alignment") + get("gauge") / 2.0
        out["lateral_right"] = get("alignment") - get("gauge") / 2.0
    return out


def dimension(section: Mapping[str, Any]) -> int:
    """Dimension of the random-variable space: ``2 N`` per component."""
    return 2 * int(section["n_harmonics"]) * len(section["components"])


def harmonics_dataset(theta: NDArray[np.float64], section: Mapping[str, Any]) -> xr.Dataset:
    """Frequencies, phases and amplitudes of every sample's harmonics.

    Parameters
    ----------
    theta : ndarray, shape (n_points, dimension(section))
        Points of the unit hypercube; component ``c`` uses columns
        ``2 N c .. 2 N (c + 1) - 1``.
    section : mapping
        The ``irregularity`` config section.
    """
    comps = list(section["components"])
    n = int(section["n_harmonics"])
    if theta.shape[1] != dimension(section):
        raise ValueError(f"theta has {theta.shape[1]} columns, the irregularity section needs "
                         f"{dimension(section)} (2 * n_harmonics * components)")
    spectrum = get_spectrum(section["spectrum"], section["half_gauge"])
    missing = [c for c in comps if c not in spectrum.components]
    if missing:
        raise ValueError(f"spectrum {spectrum.name!r} defines no {missing}; allowed components: "
                         f"{list(spectrum.components)}")
    edges = band_edges(section["band"], n, section["partition"])
    freq, phase, amp = [], [], []
    for c, name in enumerate(comps):
        f, p = map_harmonics(theta[:, 2 * n * c: 2 * n * (c + 1)], edges)
        freq.append(f)
        phase.append(p)
        amp.append(shf_amplitudes(spectrum, name, f, edges))
    dims = ("point", "component", "harmonic")
    ds = xr.Dataset(
        {
            "frequency": (dims, np.stack(freq, axis=1),
                          {"units": "rad m-1", "long_name": "random spatial angular frequency"}),
            "phase": (dims, np.stack(phase, axis=1), {"units": "rad", "long_name": "random phase"}),
            "amplitude": (dims, np.stack(amp, axis=1),
                          {"units": "1", "long_name": "harmonic amplitude sqrt(2 S dOmega)",
                           "comment": "in the unit of the component (m, or rad for cross_level)"}),
            "band_edges": (("edge",), edges,
                           {"units": "rad m-1",
                            "long_name": "edges of the frequency sub-intervals"}),
        },
        coords={"point": np.arange(theta.shape[0]), "component": comps,
                "harmonic": np.arange(1, n + 1)},
    )
    ds["point"].attrs = {"units": "1", "long_name": "sample index"}
    ds["harmonic"].attrs = {"units": "1", "long_name": "harmonic index"}
    ds.attrs.update({"spectrum": spectrum.name, "spectrum_description": spectrum.description})
    return ds


def rail_variables(components: Iterable[str]) -> tuple[str, ...]:
    """The rail irregularities (:func:`rail_irregularities`) that ``components`` make:
    ``vertical_left/right`` from the vertical profile and cross level,
    ``lateral_left/right`` from the alignment and gauge."""
    return tuple(rail_irregularities({c: np.zeros(1) for c in components}, 1.0))


def modulation_envelope(x: NDArray[np.float64], section: Mapping[str, Any],
                        bridge: tuple[float, float]) -> NDArray[np.float64]:
    """The configured envelope (:func:`envelope`) on ``x``; ones if modulation is off.

    ``bridge`` (start, end in m) is the modulated zone unless the config sets one.
    """
    mod = section["modulation"]
    if not mod["enabled"]:
        return np.ones_like(x)
    start = bridge[0] if mod.get("start") is None else mod["start"]
    end = bridge[1] if mod.get("end") is None else mod["end"]
    return envelope(x, mod["rate"], start, end, mod["transition_length"])


def fields(harmonics: xr.Dataset, x: NDArray[np.float64], section: Mapping[str, Any],
           bridge: tuple[float, float]) -> dict[str, NDArray[np.float64]]:
    """Component and rail irregularities (n_points, nx) of the harmonic set, modulated.

    Parameters
    ----------
    harmonics : Dataset
        From :func:`harmonics_dataset` (any subset of points).
    x : ndarray, shape (nx,)
        Track positions, m.
    section : mapping
        The ``irregularity`` config section.
    bridge : (float, float)
        Start and end of the bridge, m: the default modulation interval.
    """
    env = modulation_envelope(x, section, bridge)
    comps = {}
    for name in harmonics["component"].values:
        h = harmonics.sel(component=name)
        comps[str(name)] = env * synthesize(x, h["frequency"].values, h["phase"].values,
                                            h["amplitude"].values)
    return {**comps, **rail_irregularities(comps, section["half_gauge"])}


def irregularity_dataset(theta: NDArray[np.float64], x: NDArray[np.float64],
                         section: Mapping[str, Any], bridge: tuple[float, float]) -> xr.Dataset:
    """The ``irregularities.nc`` content: harmonics, components and rail irregularities."""
    ds = harmonics_dataset(theta, section)
    values = fields(ds, x, section, bridge)
    for name, arr in values.items():
        unit = COMPONENT_UNITS.get(name, "m")
        ds[name] = (("point", "x"), arr, {"units": unit, "long_name": _LONG_NAMES[name]})
    ds["envelope"] = (("x",), modulation_envelope(x, section, bridge),
                      {"units": "1", "long_name": "non-stationary amplitude modulation"})
    ds = ds.assign_coords(x=("x", x, {"units": "m", "long_name": "track position",
                                      "comment": "0 at the first support of span 1"}))
    return ds


def filtered_variance(spectrum: Spectrum, component: str, band: Sequence[float],
                      window: float = 0.0, derivative: int = 0) -> float:
    """Exact ensemble variance of a component after a moving average and a derivative.

    A moving average over ``window`` m multiplies the harmonic ``Omega`` by
    ``sinc(Omega L / 2)``, the ``d``-th derivative by ``Omega^d``, so the variance
    is ``int S(Omega) sinc^2(Omega L / 2) Omega^(2 d) dOmega`` over the band
    (``window = 0, derivative = 0``: the SHF variance itself; ``derivative = 2``: the
    curvature that drives the wheel/rail force).
    """
    def integrand(w: float) -> float:
        return float(spectrum.density(np.array([w]), component)[0]
                     * _filter_gain(np.array(w), window, derivative) ** 2)

    breaks = np.geomspace(band[0], band[1], 32)[1:-1]
    return integrate.quad(integrand, band[0], band[1], points=breaks, limit=500)[0]


@cache
def _exact_variance(spectrum: str, half_gauge: float, component: str,
                    band: tuple[float, float], window: float, derivative: int) -> float:
    """:func:`filtered_variance` by spectrum name, cached: the score of every lattice
    candidate needs the same few values."""
    return filtered_variance(get_spectrum(spectrum, half_gauge), component, band, window,
                             derivative)


def _filter_gain(frequency: NDArray[np.float64], window: float, derivative: int
                 ) -> NDArray[np.float64]:
    return np.sinc(frequency * window / (2 * np.pi)) * frequency**derivative


def quadrature_error(theta: NDArray[np.float64], probability: NDArray[np.float64],
                     section: Mapping[str, Any], x: NDArray[np.float64],
                     filters: Sequence[Mapping[str, float]] = ({"window": 0.0, "derivative": 0},)
                     ) -> float:
    """How well a weighted point set integrates the SHF irregularity along a track.

    The worst, over track positions ``x``, components and ``filters``, of the
    point set's error in the ensemble mean (relative to the std) and variance
    (relative to the exact variance, :func:`filtered_variance`) of the stationary,
    filtered irregularity. Useful filters: the raw profile, a 20 m moving average
    (the wavelengths a car body follows) and the curvature (``derivative: 2``, what
    the wheel/rail force follows). A lattice that aliases with the harmonics'
    phases ``Omega_i x`` at some ``x`` shows it here, long before a simulation.

    Parameters
    ----------
    theta : ndarray, shape (n_points, dimension(section))
    probability : ndarray, shape (n_points,)
    section : mapping
        The ``irregularity`` config section.
    x : ndarray
        Track positions, m.
    filters : sequence of mappings
        Each with ``window`` (moving-average length, m) and ``derivative``
        (order of the derivative along the track).

    Returns
    -------
    float
        Largest relative error (dimensionless).
    """
    h = harmonics_dataset(theta, section)
    p = np.asarray(probability, dtype=float)
    worst = 0.0
    for name in h["component"].values:
        c = h.sel(component=name)
        freq = c["frequency"].values
        for f in filters:
            window, derivative = float(f["window"]), int(f["derivative"])
            amp = c["amplitude"].values * _filter_gain(freq, window, derivative)
            # each derivative shifts the phase by pi/2
            z = synthesize(x, freq, c["phase"].values + derivative * np.pi / 2, amp)
            var = _exact_variance(section["spectrum"], float(section["half_gauge"]), str(name),
                                  tuple(section["band"]), window, derivative)
            mean = p @ z
            worst = max(worst, float(np.max(np.abs(mean)) / np.sqrt(var)),
                        float(np.max(np.abs(p @ z**2 / var - 1.0))))
    return worst


def track_grid(extent: tuple[float, float], dx: float) -> NDArray[np.float64]:
    """Uniform track positions covering ``extent`` with step ``dx`` (m)."""
    if dx <= 0:
        raise ValueError(f"irregularity.dx must be positive (m), got {dx}")
    n = int(np.ceil((extent[1] - extent[0]) / dx)) + 1
    return extent[0] + dx * np.arange(n)


__all__ = [
    "COMPONENTS", "PARTITIONS", "band_edges", "dimension", "envelope", "fields",
    "filtered_variance", "harmonics_dataset", "irregularity_dataset", "map_harmonics",
    "modulation_envelope", "quadrature_error", "rail_irregularities", "rail_variables",
    "shf_amplitudes",
    "synthesize", "track_grid",
]

"""Wheel and rail profiles: shipped data, spline representation, cant and placement.

Frames
------
*Profile frame* (as stored, SI units after loading): lateral ``y`` positive towards
the field side. For a **wheel**, ``y = 0`` at the tape (nominal rolling) circle,
70 mm from the flange back, and the profile value ``w(y)`` is the increase of the
wheel radius over the nominal rolling radius (positive towards the flange), so the
radius is ``r(y) = R0 + w(y)``. For a **rail**, ``y = 0`` on the rail-head centre
line of the *uncanted* rail and the value ``h(y)`` is the head height, positive up,
zero at the top of the head.

*Side frame* (used by the contact search, one per rail): lateral ``q`` measured from
the track centre line, positive outwards (towards that rail's field side), ``z`` up,
``z = 0`` at the highest point of the canted rail head. The left and right sides are
mirror images of each other in this frame, which is how a single profile pair serves
both wheels (the wheelset's shift and roll change sign on the right side).

Placement follows the usual track geometry: the rail is inclined towards the track
centre by the cant ``tan(beta)`` (1:40), and the gauge is measured between the gauge
faces at the gauge depth below the running surface, which depends on the rail's
standard (:data:`GAUGE_DEPTHS`: 16 mm for CHN60, 14 mm for UIC60). The wheel's tape
circle lies 70 mm outside the back of its flange, so ``q_tape = back_to_back/2 +
0.070`` (EN 13715:2020, 4.2, for S1002; the LMA file has the same datum).

Representation
--------------
Each profile has two cubic splines of its points. The contact *location* (trace line,
rolling radius, contact angle, equivalent conicity) needs value and slope and uses a
spline that by default interpolates (:data:`PROFILE_SMOOTHING`, config
``contact.profile_smoothing``): a smoothing spline moves the profile by micrometres,
which is a few per cent of the rolling radius difference at 1-2 mm shift (1 um rms moves
tread contacts by up to 0.5 mm and the equivalent conicity at 1-3 mm amplitude by 3-11 %
for LMA/CHN60 and 7-8 % for S1002/UIC60). The contact *curvatures* (second derivatives:
Hertz ellipse, Kalker's coefficients) come from a spline smoothed to the noise of the
file (:data:`CURVATURE_SMOOTHING`, config ``contact.curvature_smoothing``), evaluated
at the contact points of the first: the second derivative of an interpolating spline
amplifies the 0.1 um rounding of the LMA file to +-2 1/m on a 2.2 1/m tread arc.
"""

from __future__ import annotations

import functools
from collections.abc import Mapping
from dataclasses import dataclass, field
from importlib import resources
from typing import Any

import numpy as np
import yaml
from numpy.typing import ArrayLike
from scipy.interpolate import BSpline, make_splrep

#: Standard depth below the rail top at which the gauge is measured (m), per rail
#: profile (config ``contact.gauge_depth: null``). Both standards define the gauge as
#: the smallest distance between the gauge faces within this depth; for these heads,
#: which widen downwards, that is the distance at the depth itself.
GAUGE_DEPTHS: dict[str, float] = {
    # Chinese convention: gauge measured 16 mm below the rail top (TB/T 2341; GB 50090;
    # the Railway Technical Management Regulations), used with the Chinese 60 kg/m rail.
    "chn60": 0.016,
    # EN 13848-1:2019, 4.2.2 (and UIC): 14 mm below the running surface.
    "uic60": 0.014,
}
#: Allowed range of ``contact.gauge_depth`` (m).
GAUGE_DEPTH_RANGE = (0.005, 0.030)
#: Lateral distance from the flange back to the tape circle (m), EN 13715.
TAPE_CIRCLE_OFFSET = 0.070
#: Default spline smoothing of each shipped profile: RMS residual against its points
#: (m), 0 = interpolating (config ``contact.profile_smoothing: null``).
PROFILE_SMOOTHING: dict[str, float] = {
    # Written to 0.1 um (4 decimals in mm). Interpolating: smoothing to the rounding
    # noise (3e-8) would change gamma_e by +1.1 % and +1.3 % at 1 and 2 mm amplitude,
    # about as much as the rounding itself leaves gamma_e there undetermined (+-1 %, by
    # dithering the points). The curvatures, which the rounding spoils on interpolation,
    # come from the smoothed spline of :data:`CURVATURE_SMOOTHING`.
    "lma": 0.0,
    # 8 significant digits, curvature smooth on interpolation: interpolating.
    "s1002": 0.0,
    # 4000 points of arcs written in double precision: interpolating. (The fade at the
    # crown centre, see CURVATURE_SMOOTHING, is a 0.66 mrad slope change that smoothing
    # would move: 3e-8 changes gamma_e by -1.0 % and +1.7 % at 1 and 2 mm amplitude.)
    "chn60": 0.0,
    # 8 significant digits, curvature smooth on interpolation: interpolating (a
    # 0.1 um smoothing already adds curvature sign changes on the head, at 9.6 and
    # 25.7 mm from its centre).
    "uic60": 0.0,
}
#: Allowed range of ``contact.profile_smoothing`` (m).
PROFILE_SMOOTHING_RANGE = (0.0, 1.0e-5)
#: Default smoothing of the second representation of each shipped profile, the one
#: whose second derivative gives the contact curvatures (Hertz ellipse, Kalker's
#: coefficients): RMS residual against its points (m), 0 = interpolating (config
#: ``contact.curvature_smoothing: null``). Chosen at the noise ``sigma`` of each file,
#: the ``s = n sigma**2`` of FITPACK's ``curfit`` guidance (Dierckx 1993).
CURVATURE_SMOOTHING: dict[str, float] = {
    # Written to 0.1 um: sigma = 0.1 um / sqrt(12) = 2.9e-8 m. Interpolating, the tread
    # arc (R 449.7 mm by a circle fit, 2.224 1/m) carries +-2 1/m of curvature noise and
    # the 1:40 cone beside it +-2 1/m around 0; at 3e-8 the arc reads 2.227 +- 0.018 1/m
    # and the cone 0.006 +- 0.026 1/m (1e-8 and 2e-8 still ripple, ky < 0 at places).
    "lma": 3.0e-8,
    # 7-8 decimals in mm (sigma ~ 3e-11 m): the interpolated curvature is already smooth.
    "s1002": 0.0,
    # Double precision, but the crown is two R300 arcs with centres 0.099 mm either side
    # of the centre line whose 0.66 mrad kink the file fades within |y| < 1 mm: the
    # interpolated curvature peaks at 5.83 1/m there (3.33 on the arcs), where the LMA
    # tread touches for shifts -8.8 ... +1.8 mm. 3e-8 is the smallest of 1e-9, 3e-9,
    # 1e-8, 2e-8, 3e-8 that flattens the peak (3.72 1/m, +12 % on R300) and keeps the
    # R300/R80 and R80/R13 fades of the file (10-90 % width 0.69 mm, 0.71 interpolated).
    "chn60": 3.0e-8,
    # 6-7 decimals in mm (sigma ~ 3e-10 m): smooth on interpolation; smoothing only
    # adds ringing at the R300/R80 junctions (near +-10 mm).
    "uic60": 0.0,
}
#: Allowed range of ``contact.curvature_smoothing`` (m).
CURVATURE_SMOOTHING_RANGE = (0.0, 1.0e-5)


def _per_profile(key: str, profile: str, value: float | None,
                 defaults: Mapping[str, float], allowed: tuple[float, float]) -> float:
    """A per-profile setting: ``value`` in the ``allowed`` range, or, if ``None``, the
    profile's entry of ``defaults``; a ValueError naming config ``key`` otherwise."""
    lo, hi = allowed
    if value is None:
        if profile not in defaults:
            raise ValueError(
                f"config key '{key}': profile {profile!r} has no default (known: "
                f"{sorted(defaults)}); give it in m, within [{lo}, {hi}]")
        return defaults[profile]
    number = _number(value, key)
    if not lo <= number <= hi:
        raise ValueError(f"config key '{key}': {value!r} must be within [{lo}, {hi}] m or "
                         f"null (the profiles' defaults: {dict(defaults)})")
    return number


def gauge_depth_for(rail_profile: str, gauge_depth: float | None = None) -> float:
    """Depth below the rail top at which the gauge is measured (m).

    Parameters
    ----------
    rail_profile : str
        Rail profile name; its standard value (:data:`GAUGE_DEPTHS`) is used when
        ``gauge_depth`` is ``None``.
    gauge_depth : float or None
        Config ``contact.gauge_depth`` (m), in :data:`GAUGE_DEPTH_RANGE`; ``None``: the
        profile's standard value.

    Raises
    ------
    ValueError
        If the value is out of range, or ``None`` for a profile without a standard value.
    """
    return _per_profile("contact.gauge_depth", rail_profile, gauge_depth, GAUGE_DEPTHS,
                        GAUGE_DEPTH_RANGE)


def profile_smoothing_for(profile: str, smoothing: float | None = None) -> float:
    """Spline smoothing of a shipped profile: RMS residual against its points (m).

    ``smoothing``: config ``contact.profile_smoothing`` (m), in
    :data:`PROFILE_SMOOTHING_RANGE`, 0 = interpolating; ``None``: the profile's default
    (:data:`PROFILE_SMOOTHING`). Raises ValueError if out of range, or ``None`` for a
    profile without a default.
    """
    return _per_profile("contact.profile_smoothing", profile, smoothing, PROFILE_SMOOTHING,
                        PROFILE_SMOOTHING_RANGE)


def curvature_smoothing_for(profile: str, smoothing: float | None = None) -> float:
    """Smoothing of a shipped profile's curvature representation: RMS residual (m).

    ``smoothing``: config ``contact.curvature_smoothing`` (m), in
    :data:`CURVATURE_SMOOTHING_RANGE`, 0 = interpolating; ``None``: the profile's default
    (:data:`CURVATURE_SMOOTHING`). Raises ValueError if out of range, or ``None`` for a
    profile without a default.
    """
    return _per_profile("contact.curvature_smoothing", profile, smoothing,
                        CURVATURE_SMOOTHING, CURVATURE_SMOOTHING_RANGE)


#: Contact keys whose null takes the profiles' nominal geometry, by the profile that
#: owns them (:func:`nominal_geometry`).
NOMINAL_KEYS: dict[str, str] = {"back_to_back": "wheel", "gauge": "rail", "rail_cant": "rail"}


@functools.cache
def _nominal_table() -> dict[str, dict[str, dict[str, Any]]]:
    text = resources.files("ttbpdem").joinpath("data", "profiles", "nominal_geometry.yaml")
    return yaml.safe_load(text.read_text())


def nominal_geometry(wheel_profile: str, rail_profile: str) -> dict[str, float]:
    """The nominal geometry of a shipped profile pair (``data/profiles/
    nominal_geometry.yaml``, each value with its source there).

    Parameters
    ----------
    wheel_profile, rail_profile : str
        Names of :data:`WHEEL_PROFILES` and :data:`RAIL_PROFILES`.

    Returns
    -------
    dict
        ``back_to_back`` (m, the wheel profile's wheelset), ``gauge`` (m) and
        ``rail_cant`` (tan of the inclination; both the rail profile's track): the
        defaults of the ``contact`` keys of :data:`NOMINAL_KEYS`.
    """
    table = _nominal_table()
    for kind, name in (("wheel", wheel_profile), ("rail", rail_profile)):
        if name not in table[kind]:
            raise ValueError(f"{kind} profile {name!r} has no nominal geometry (known: "
                             f"{sorted(table[kind])}); give contact."
                             f"{'back_to_back' if kind == 'wheel' else 'gauge and rail_cant'}")
    profile = {"wheel": wheel_profile, "rail": rail_profile}
    return {key: float(table[kind][profile[kind]][key]) for key, kind in NOMINAL_KEYS.items()}


def resolved_geometry(section: Mapping[str, Any]) -> dict[str, float]:
    """``back_to_back``, ``gauge`` (m) and ``rail_cant`` of a ``contact`` section: each as
    given, or, absent or ``None``, the nominal value of its profile
    (:func:`nominal_geometry` of ``wheel_profile`` and ``rail_profile``, defaults
    ``lma`` and ``chn60``)."""
    given = {key: section.get(key) for key in NOMINAL_KEYS}
    if all(value is not None for value in given.values()):
        return {key: float(value) for key, value in given.items()}
    nominal = nominal_geometry(section.get("wheel_profile", "lma"),
                               section.get("rail_profile", "chn60"))
    return {key: nominal[key] if value is None else float(value)
            for key, value in given.items()}


def nominal_sources(wheel_profile: str, rail_profile: str) -> dict[str, str]:
    """Where :func:`nominal_geometry`'s values come from, by ``wheel`` and ``rail``."""
    table = _nominal_table()
    return {"wheel": table["wheel"][wheel_profile]["source"],
            "rail": table["rail"][rail_profile]["source"]}


def _number(value: Any, key: str) -> float:
    """``value`` as a finite float; a ValueError naming config ``key`` otherwise."""
    if isinstance(value, bool):
        raise ValueError(f"config key '{key}': {value!r} is not a number (m) or null")
    try:
        out = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"config key '{key}': {value!r} is not a number (m) or null") from None
    if not np.isfinite(out):
        raise ValueError(f"config key '{key}': {value!r} must be finite (m)")
    return out


@dataclass(frozen=True)
class ProfileSource:
    """Where a shipped profile comes from and how its file is laid out.

    Attributes
    ----------
    file : str
        CSV file in ``ttbpdem/data/profiles`` (columns ``y_mm,z_mm``).
    kind : {"wheel", "rail"}
    z_up : bool
        Whether the file's ``z`` is positive upwards.
    cant : float
        Cant ``tan(beta)`` already contained in the file's data (rail only).
    pivot : tuple of float
        Point (m, file frame with z up) about which the built-in cant is removed;
        for a canted rail, the centre of the crown arc.
    identity : str
        What is known of the profile's identity (carried into dataset attributes).
    """

    file: str
    kind: str
    z_up: bool
    cant: float = 0.0
    pivot: tuple[float, float] = (0.0, 0.0)
    identity: str = ""


#: Shipped wheel profiles, by configuration name.
WHEEL_PROFILES: dict[str, ProfileSource] = {
    "lma": ProfileSource(
        file="jbg_sditt_lma_wheel.csv",
        kind="wheel",
        z_up=False,
        identity=(
            "LMA worn-type tread (Chinese high-speed wheel, LM family); file LMA_UnitMM.txt of "
            "zzh158shallow-tech/JBG_SDITT (commit 6d7a166), named LMA there; the seed paper "
            "names LM, of the same family; no standard drawing was available to confirm it "
            "(certainty medium-high)"
        ),
    ),
    "s1002": ProfileSource(
        file="mbench_s1002_wheel.csv",
        kind="wheel",
        z_up=False,
        identity=(
            "S1002 wheel of the Manchester contact benchmark, eve70a/CONTACT "
            "examples/MBench_S1002_v3.prw (commit d431cdb), certainty high"
        ),
    ),
}

#: Shipped rail profiles, by configuration name.
RAIL_PROFILES: dict[str, ProfileSource] = {
    "chn60": ProfileSource(
        file="vtcm_rail_fade.csv",
        kind="rail",
        z_up=True,
        identity=(
            "rail head of 2099193635/VTCM_simulation Profile_file/rail_fade.txt (commit "
            "34faf69), used there as CHN60 (Chinese 60 kg/m); arcs R300/R80/R13 but 70.8 mm "
            "head width against 72.0 mm for 60E1; not confirmed against a GB/TB drawing "
            "(certainty medium)"
        ),
    ),
    "uic60": ProfileSource(
        file="mbench_uic60_rail.csv",
        kind="rail",
        z_up=False,
        cant=1.0 / 40.0,
        # The R300 crown centre lies 300 mm directly below the file origin (reference README).
        pivot=(0.0, -0.300),
        identity=(
            "UIC60 rail of the Manchester contact benchmark, eve70a/CONTACT "
            "examples/MBench_UIC60_v3.prr (commit d431cdb), canted 1:40 in the file; the cant "
            "is removed about the crown centre and the configured cant applied (certainty high)"
        ),
    ),
}


@dataclass(frozen=True)
class Profile:
    """A smooth profile ``value(y)`` with its measured points.

    Two cubic splines of the same points serve two uses: ``spline`` (smoothing
    ``rms``) places the contact (value and slope: trace line, rolling radius, contact
    angle, conicity), ``curvature_spline`` (smoothing ``curvature_rms``) gives the
    profile curvature at the contact (second derivative: Hertz ellipse, Kalker's
    coefficients), see :meth:`lateral_curvature`.

    Attributes
    ----------
    name : str
        Configuration name (``lma``, ``s1002``, ``chn60``, ``uic60`` or a test name).
    kind : {"wheel", "rail"}
    y, value : ndarray
        Measured points in the profile frame (m), ``y`` strictly increasing.
    spline : scipy.interpolate.BSpline
        Cubic spline of ``value(y)`` for the contact location.
    rms : float
        Smoothing tolerance used for ``spline`` (m), 0 = interpolating.
    attrs : dict
        Source and identity notes.
    curvature_spline : scipy.interpolate.BSpline or None
        Cubic spline of ``value(y)`` for the curvature; ``None``: ``spline``.
    curvature_rms : float or None
        Smoothing tolerance used for ``curvature_spline`` (m); ``None``: ``rms``.
    """

    name: str
    kind: str
    y: np.ndarray
    value: np.ndarray
    spline: BSpline = field(repr=False)
    rms: float = 0.0
    attrs: dict[str, Any] = field(default_factory=dict)
    curvature_spline: BSpline | None = field(default=None, repr=False)
    curvature_rms: float | None = None

    @property
    def domain(self) -> tuple[float, float]:
        """Lateral extent ``(y_min, y_max)`` of the profile (m)."""
        return float(self.y[0]), float(self.y[-1])

    def __call__(self, y: ArrayLike, derivative: int = 0) -> np.ndarray:
        """Evaluate the profile value (m) or its ``derivative``-th derivative at ``y`` (m)."""
        return self.spline(np.asarray(y, dtype=float), nu=derivative)

    @property
    def curvature_smoothing(self) -> float:
        """Smoothing tolerance of the curvature representation (m), 0 = interpolating."""
        return self.rms if self.curvature_rms is None else self.curvature_rms

    def lateral_curvature(self, y: ArrayLike) -> np.ndarray:
        """Curvature ``-v''/(1 + v'**2)**1.5`` of the profile curve (1/m) at ``y`` (m).

        From the curvature representation (``curvature_spline``). For a wheel
        (``v = w``, the radius increase) and a rail (``v = h``, the head height) it is
        positive where the profile is convex towards the other body, the sign of the
        principal curvatures in Hertz's theory (Johnson 1985, *Contact Mechanics*, 4.1).
        """
        spline = self.spline if self.curvature_spline is None else self.curvature_spline
        y = np.asarray(y, dtype=float)
        d1, d2 = spline(y, nu=1), spline(y, nu=2)
        return -d2 / (1.0 + d1**2) ** 1.5


def smoothing_spline(y: ArrayLike, value: ArrayLike, rms: float = 0.0) -> BSpline:
    """Cubic smoothing (``rms > 0``) or interpolating (``rms = 0``) spline of profile points.

    The FITPACK smoothing condition ``sum(residual**2) <= n * rms**2`` (Dierckx 1993,
    *Curve and Surface Fitting with Splines*, ch. 5) keeps the spline within about
    ``rms`` of the points while removing digitisation noise from its curvature.

    Parameters
    ----------
    y : array_like
        Strictly increasing lateral coordinates (m), at least 4 points.
    value : array_like
        Profile values (m).
    rms : float
        RMS tolerance (m), >= 0; 0 (default) interpolates.
    """
    y = np.asarray(y, dtype=float)
    v = np.asarray(value, dtype=float)
    if y.ndim != 1 or y.shape != v.shape or y.size < 4:
        raise ValueError("y and value must be 1-D arrays of equal length >= 4")
    if np.any(np.diff(y) <= 0):
        raise ValueError("y must be strictly increasing")
    if rms < 0:
        raise ValueError(f"rms must be >= 0 m, got {rms}")
    return make_splrep(y, v, k=3, s=y.size * rms**2)


def profile_from_points(
    name: str,
    kind: str,
    y: ArrayLike,
    value: ArrayLike,
    *,
    rms: float = 0.0,
    curvature_rms: float | None = None,
    attrs: Mapping[str, Any] | None = None,
) -> Profile:
    """Build a :class:`Profile` from points already in the profile frame (m).

    Parameters
    ----------
    name : str
        Name of the profile.
    kind : {"wheel", "rail"}
        Wheel: ``value`` is the radius increase ``w(y)``; rail: the head height ``h(y)``.
    y, value : array_like
        Points (m); they are sorted by ``y`` and duplicates in ``y`` removed.
    rms : float
        Smoothing tolerance (m) of the contact-location spline, see
        :func:`smoothing_spline`; 0 (default) interpolates.
    curvature_rms : float or None
        Smoothing tolerance (m) of the curvature spline; ``None`` (default): the same
        spline as the location.
    attrs : mapping, optional
        Notes carried with the profile.
    """
    if kind not in ("wheel", "rail"):
        raise ValueError(f"kind must be 'wheel' or 'rail', got {kind!r}")
    y = np.asarray(y, dtype=float)
    v = np.asarray(value, dtype=float)
    order = np.argsort(y, kind="stable")
    y, v = y[order], v[order]
    keep = np.concatenate(([True], np.diff(y) > 1e-9))
    y, v = y[keep], v[keep]
    spline = smoothing_spline(y, v, rms)
    if curvature_rms is None or curvature_rms == rms:
        curvature_spline = None
    else:
        curvature_spline = smoothing_spline(y, v, curvature_rms)
    return Profile(name, kind, y, v, spline, rms, dict(attrs or {}), curvature_spline,
                   curvature_rms)


def _read_csv(file: str) -> tuple[np.ndarray, np.ndarray, str]:
    """Read a shipped profile CSV; return ``y``, ``z`` in m and its ``# source:`` line."""
    ref = resources.files("ttbpdem").joinpath("data", "profiles", file)
    text = ref.read_text(encoding="utf-8")
    source = text.splitlines()[0].removeprefix("# source:").strip()
    data = np.loadtxt(ref.open("r", encoding="utf-8"), delimiter=",", comments="#", skiprows=2)
    return data[:, 0] * 1e-3, data[:, 1] * 1e-3, source


def _rotate(y: np.ndarray, z: np.ndarray, angle: float, pivot: tuple[float, float]):
    """Rotate points counter-clockwise in the (y, z-up) plane by ``angle`` (rad) about ``pivot``."""
    c, s = np.cos(angle), np.sin(angle)
    dy, dz = y - pivot[0], z - pivot[1]
    return pivot[0] + c * dy - s * dz, pivot[1] + s * dy + c * dz


def load_wheel(
    name: str, smoothing: float | None = None, curvature_smoothing: float | None = None
) -> Profile:
    """Load a shipped wheel profile.

    Only the part from the flange tip to the field-side end is kept (the flange back
    never touches the rail head and is not a function of ``y``).

    Parameters
    ----------
    name : {"lma", "s1002"}
    smoothing : float or None
        Smoothing of the contact-location spline (m), see
        :func:`profile_smoothing_for`; ``None``: the profile's default.
    curvature_smoothing : float or None
        Smoothing of the curvature spline (m), see :func:`curvature_smoothing_for`;
        ``None``: the profile's default.
    """
    if name not in WHEEL_PROFILES:
        raise ValueError(f"wheel_profile must be one of {sorted(WHEEL_PROFILES)}, got {name!r}")
    src = WHEEL_PROFILES[name]
    y, z, source = _read_csv(src.file)
    w = z if not src.z_up else -z  # radius increase is positive downwards
    tip = np.argmax(w)
    keep = y >= y[tip]
    rms = profile_smoothing_for(name, smoothing)
    rms_k = curvature_smoothing_for(name, curvature_smoothing)
    attrs = {"source": source, "identity": src.identity}
    return profile_from_points(name, "wheel", y[keep], w[keep], rms=rms, curvature_rms=rms_k,
                               attrs=attrs)


def load_rail(
    name: str, smoothing: float | None = None, curvature_smoothing: float | None = None
) -> Profile:
    """Load a shipped rail profile in the uncanted rail frame.

    A cant contained in the file (the benchmark UIC60) is removed by rotating about the
    crown centre, so the head centre line becomes ``y = 0`` and the top ``h = 0``.

    Parameters
    ----------
    name : {"chn60", "uic60"}
    smoothing : float or None
        Smoothing of the contact-location spline (m), see
        :func:`profile_smoothing_for`; ``None``: the profile's default.
    curvature_smoothing : float or None
        Smoothing of the curvature spline (m), see :func:`curvature_smoothing_for`;
        ``None``: the profile's default.
    """
    if name not in RAIL_PROFILES:
        raise ValueError(f"rail_profile must be one of {sorted(RAIL_PROFILES)}, got {name!r}")
    src = RAIL_PROFILES[name]
    y, z, source = _read_csv(src.file)
    h = z if src.z_up else -z
    if src.cant:
        y, h = _rotate(y, h, -np.arctan(src.cant), src.pivot)
    h = h - h.max()
    rms = profile_smoothing_for(name, smoothing)
    rms_k = curvature_smoothing_for(name, curvature_smoothing)
    attrs = {"source": source, "identity": src.identity, "cant_in_file": src.cant}
    return profile_from_points(name, "rail", y, h, rms=rms, curvature_rms=rms_k, attrs=attrs)


@dataclass(frozen=True)
class PlacedPair:
    """A wheel and a rail profile placed in the side frame (see module docstring).

    Attributes
    ----------
    wheel, rail : Profile
        Wheel profile (profile frame) and rail profile fitted in the side frame.
    tape_offset : float
        Side-frame lateral position ``q`` of the wheel's tape circle for a centred
        wheelset (m).
    nominal_radius : float
        Nominal rolling radius ``R0`` (m).
    rail_pivot : tuple of float
        Side-frame position (m) of the rail-frame origin (top of the uncanted head).
    cant_angle : float
        Rail inclination ``beta`` (rad).
    gauge, back_to_back : float
        Track gauge and wheelset back-to-back distance (m).
    gauge_depth : float
        Depth below the rail top at which the gauge is measured (m).
    """

    wheel: Profile
    rail: Profile
    tape_offset: float
    nominal_radius: float
    rail_pivot: tuple[float, float]
    cant_angle: float
    gauge: float
    back_to_back: float
    gauge_depth: float

    def radius(self, q_wheel: ArrayLike, derivative: int = 0) -> np.ndarray:
        """Wheel radius ``r`` (m), or its derivatives, at wheelset-frame lateral ``q_wheel`` (m)."""
        r = self.wheel(np.asarray(q_wheel) - self.tape_offset, derivative)
        return r + self.nominal_radius if derivative == 0 else r

    def rail_frame_lateral(self, q: ArrayLike, z: ArrayLike) -> np.ndarray:
        """Lateral position (m) in the uncanted rail frame, from the head centre line.

        Positive towards the field side, of a side-frame point ``(q, z)`` (m).
        """
        y, _ = _rotate(
            np.asarray(q, float) - self.rail_pivot[0],
            np.asarray(z, float) - self.rail_pivot[1],
            -self.cant_angle,
            (0.0, 0.0),
        )
        return y

    @property
    def wheel_domain(self) -> tuple[float, float]:
        """Wheelset-frame lateral extent of the wheel profile (m)."""
        lo, hi = self.wheel.domain
        return lo + self.tape_offset, hi + self.tape_offset


def place_pair(
    wheel: Profile,
    rail: Profile,
    *,
    rail_cant: float = 1.0 / 40.0,
    gauge: float = 1.435,
    back_to_back: float = 1.353,
    nominal_radius: float = 0.46,
    gauge_depth: float | None = None,
) -> PlacedPair:
    """Place a wheel and a rail profile on a track, in the side frame.

    Parameters
    ----------
    wheel, rail : Profile
        Profiles in their profile frames (``rail`` uncanted).
    rail_cant : float
        Rail inclination ``tan(beta)``, in [0, 0.1] (1:40 = 0.025).
    gauge : float
        Track gauge between the gauge faces ``gauge_depth`` below the running surface
        (m), in [1.0, 1.7].
    back_to_back : float
        Distance between the wheels' flange backs (m), in (0.9, gauge).
    nominal_radius : float
        Nominal rolling radius at the tape circle (m), in [0.2, 0.7].
    gauge_depth : float or None
        Depth below the rail top at which the gauge is measured (m), see
        :func:`gauge_depth_for`; ``None``: the rail profile's standard value.

    Returns
    -------
    PlacedPair
    """
    if wheel.kind != "wheel" or rail.kind != "rail":
        raise ValueError("wheel must be a wheel profile and rail a rail profile")
    if not 0.0 <= rail_cant <= 0.1:
        raise ValueError(f"contact.rail_cant must be in [0, 0.1], got {rail_cant}")
    if not 1.0 <= gauge <= 1.7:
        raise ValueError(f"contact.gauge must be in [1.0, 1.7] m, got {gauge}")
    if not 0.9 < back_to_back < gauge:
        raise ValueError(f"contact.back_to_back = {back_to_back} m must lie in (0.9 m, "
                         f"contact.gauge = {gauge} m)")
    if not 0.2 <= nominal_radius <= 0.7:
        raise ValueError(f"contact.nominal_rolling_radius must be in [0.2, 0.7] m, got "
                         f"{nominal_radius}")
    depth = gauge_depth_for(rail.name, gauge_depth)
    beta = float(np.arctan(rail_cant))
    # Cant: rotate counter-clockwise in (q, z), so the head faces the track centre.
    yf = np.linspace(*rail.domain, 20001)
    qc, zc = _rotate(yf, rail(yf), beta, (0.0, 0.0))
    z_top = zc.max()
    # Gauge point: first crossing of z_top - depth from the gauge side (small q).
    below = zc - (z_top - depth)
    i = np.flatnonzero((below[:-1] < 0) & (below[1:] >= 0))
    if i.size == 0:
        raise ValueError(f"rail profile does not reach the gauge depth {depth} m below its top "
                         f"on the gauge side (config key 'contact.gauge_depth')")
    j = i[0]
    q_gauge = qc[j] - below[j] * (qc[j + 1] - qc[j]) / (below[j + 1] - below[j])
    shift_q = gauge / 2.0 - q_gauge
    yr, hr = _rotate(rail.y, rail.value, beta, (0.0, 0.0))
    placed_rail = profile_from_points(
        rail.name, "rail", yr + shift_q, hr - z_top, rms=rail.rms,
        curvature_rms=rail.curvature_rms, attrs=dict(rail.attrs)
    )
    return PlacedPair(
        wheel=wheel,
        rail=placed_rail,
        tape_offset=back_to_back / 2.0 + TAPE_CIRCLE_OFFSET,
        nominal_radius=nominal_radius,
        rail_pivot=(shift_q, -z_top),
        cant_angle=beta,
        gauge=gauge,
        back_to_back=back_to_back,
        gauge_depth=depth,
    )


def pair_from_config(section: Mapping[str, Any]) -> PlacedPair:
    """Load and place the configured profile pair (the ``contact`` config section).

    ``back_to_back``, ``gauge`` and ``rail_cant`` absent or ``None`` take the pair's
    nominal geometry (:func:`resolved_geometry`); ``gauge_depth``, ``profile_smoothing``
    and ``curvature_smoothing`` (m) absent or ``None`` take the profiles' standard
    values (:data:`GAUGE_DEPTHS`, :data:`PROFILE_SMOOTHING`, :data:`CURVATURE_SMOOTHING`);
    a given smoothing applies to the wheel and the rail.
    """
    smoothing = section.get("profile_smoothing")
    curvature = section.get("curvature_smoothing")
    wheel, rail = section.get("wheel_profile", "lma"), section.get("rail_profile", "chn60")
    geometry = resolved_geometry(section)
    return place_pair(
        load_wheel(wheel, smoothing, curvature),
        load_rail(rail, smoothing, curvature),
        rail_cant=geometry["rail_cant"],
        gauge=geometry["gauge"],
        back_to_back=geometry["back_to_back"],
        nominal_radius=float(section.get("nominal_radius", 0.46)),
        gauge_depth=section.get("gauge_depth"),
    )

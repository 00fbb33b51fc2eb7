"""Contact table stage: contact geometry, Hertz and Kalker constants against wheelset shift.

The stage tabulates, for a rigid wheelset on the configured wheel/rail pair, the
trace-line contact (:mod:`ttbpdem.contact.geometry`) against lateral shift and yaw,
per side, together with the load-independent contact constants a vehicle model needs
at each step: rolling radius, contact angle, principal curvatures, the Hertz constant
of Eq. (2), the Hertz ellipse per unit load, and Kalker's coefficients; and the
equivalent conicity against amplitude. The contact points, radius, angle and conicity
come from the profiles' location splines (``contact.profile_smoothing``), the
curvatures and everything built on them from their curvature splines
(``contact.curvature_smoothing``), see :mod:`ttbpdem.contact.profiles`.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
import xarray as xr

from ..storage import annotate
from .conicity import centre_shift, harmonic_conicity
from .creep import kalker_coefficients
from .geometry import (
    FLANGE_ANGLE_DEG,
    REGIONS,
    SIDES,
    ContactGeometry,
    flange_contact_shifts,
    flange_zone,
    trace_line_contact,
    wheel_contact,
)
from .hertz import HERTZ_FORMULAS, hertz_coefficient, hertz_ellipse
from .profiles import PlacedPair, pair_from_config

#: Default normal gap below which the second region's point counts as touching (m):
#: about the static Hertz compression of a 70 kN wheel load with Eq. (2).
TWO_POINT_GAP = 1.0e-4


#: Contact fields tabulated per wheel region too (``region_<name>``), for the two-point
#: contact of the spatial model.
REGION_FIELDS = ("rolling_radius", "contact_angle", "contact_position_on_rail",
                 "contact_position_on_wheel", "contact_position_on_wheelset", "hertz_constant",
                 "semi_axis_a", "semi_axis_b", "kalker_c11", "kalker_c22", "kalker_c23",
                 "kalker_c33")


def _shift_grid(spec: Mapping[str, Any]) -> np.ndarray:
    lo, hi, step = float(spec["min"]), float(spec["max"]), float(spec["step"])
    if not (-0.03 <= lo < 0.0 < hi <= 0.03):
        raise ValueError(f"contact.lateral_shift: min ({lo}) and max ({hi}) must satisfy "
                         f"-0.03 <= min < 0 < max <= 0.03 m (the centred wheelset is tabulated)")
    n = (hi - lo) / step if step > 0 else 0.0
    if not (n >= 2 and abs(n - round(n)) <= 1e-6 * n):
        raise ValueError(f"contact.lateral_shift.step = {step} m must divide max - min = "
                         f"{hi - lo:.6g} m into at least 2 equal steps (the table's uniform "
                         f"grid)")
    return np.round(np.linspace(lo, hi, int(round(n)) + 1), 12)


def _check_amplitudes(shifts: np.ndarray, amplitudes: np.ndarray) -> None:
    """The conicity amplitudes within the tabulated shifts, each resolved by 4 steps."""
    reach, step = min(-shifts[0], shifts[-1]), shifts[1] - shifts[0]
    if amplitudes.size == 0 or np.any(amplitudes > reach + 1e-12):
        raise ValueError(f"contact.conicity_amplitudes {amplitudes.tolist()} m must lie within "
                         f"the tabulated shift, min(-contact.lateral_shift.min, max) = "
                         f"{reach:.6g} m: widen lateral_shift or drop the larger amplitudes")
    if np.any(amplitudes < 4 * step - 1e-12):
        raise ValueError(f"contact.lateral_shift.step = {step:.6g} m must be at most a quarter "
                         f"of the smallest contact.conicity_amplitudes "
                         f"({amplitudes.min():.6g} m), so that it is resolved")


def _check_flange_reach(pair: PlacedPair, shifts: np.ndarray) -> None:
    """The tabulated shifts reach each wheel's flange contact, so a run's wheelset stays
    within the table up to the flange (:func:`~ttbpdem.contact.geometry.flange_contact_shifts`)."""
    for side, key, sign, flange in zip(("left", "right"), ("max", "min"), (1.0, -1.0),
                                       flange_contact_shifts(pair), strict=True):
        if flange is None:
            raise ValueError(f"contact: the {side} wheel does not reach its flange within "
                             f"0.03 m of wheelset shift (contact.gauge against "
                             f"contact.back_to_back: the wheelset would drop between the rails)")
        edge = shifts[-1] if sign > 0 else shifts[0]
        if sign * edge < flange:
            raise ValueError(f"contact.lateral_shift.{key} = {edge:.6g} m must reach the "
                             f"{side} wheel's flange contact at {sign * flange * 1e3:+.2f} mm "
                             f"shift (contact angle {FLANGE_ANGLE_DEG:.0f} degrees) for this "
                             f"profile pair and geometry")


def check_section(section: Mapping[str, Any]) -> None:
    """Check the ``contact`` config section as :func:`contact_table` would use it, without
    tabulating: the table settings, the profile pair's placement (gauge, back-to-back,
    cant) and the shift range against the conicity amplitudes and the flange.

    Raises
    ------
    ValueError
        Naming the key, its value and what is allowed.
    """
    _checked(section)


def _checked(section: Mapping[str, Any]) -> tuple[dict[str, Any], PlacedPair]:
    settings = _settings(section)
    _check_amplitudes(settings["shifts"], settings["amplitudes"])
    pair = pair_from_config(
        {**section, "nominal_radius": section.get("nominal_rolling_radius", 0.46)}
    )
    _check_flange_reach(pair, settings["shifts"])
    return settings, pair


def side_quantities(pair: PlacedPair, geo: ContactGeometry) -> dict[str, np.ndarray]:
    """Rolling radius, angles, positions and curvatures of a solved contact, per side.

    Positions, radius and angles come from the profiles' contact-location splines; the
    lateral curvatures from their curvature splines
    (:meth:`ttbpdem.contact.profiles.Profile.lateral_curvature`, config
    ``contact.curvature_smoothing``), evaluated at the same contact points.

    Returns arrays ``(n_shift, 2)`` (lengths m, angles rad, curvatures 1/m): see
    :func:`contact_table` for their meaning.
    """
    qw = geo.wheel_lateral
    r = pair.radius(qw)
    dr = pair.radius(qw, 1)
    q = np.clip(geo.rail_q, *pair.rail.domain)
    roll_side = SIDES[None, :] * geo.roll[:, None]
    return {
        "rolling_radius": r,
        "contact_angle": np.arctan(geo.slope) - roll_side,
        "contact_position_on_rail": pair.rail_frame_lateral(geo.rail_q, geo.rail_z),
        "contact_position_on_wheel": qw - pair.tape_offset,
        "contact_position_on_wheelset": qw,
        "wheel_longitudinal_curvature": np.cos(np.arctan(dr)) / r,
        "wheel_lateral_curvature": pair.wheel.lateral_curvature(qw - pair.tape_offset),
        "rail_lateral_curvature": pair.rail.lateral_curvature(q),
    }


def contact_constants(q: Mapping[str, np.ndarray], formula: str, young: float, poisson: float,
                      kalker_nu: float) -> dict[str, np.ndarray]:
    """Load-independent Hertz and Kalker constants of contacts (:func:`side_quantities`).

    Returns the Hertz constant of Eq. (2) (m N-2/3), the ellipse semi-axes per cube root
    of the load (m N-1/3; NaN where non-Hertzian) and Kalker's coefficients (NaN outside
    0.1 <= a/b <= 10).
    """
    kx = q["wheel_longitudinal_curvature"]  # the rail is straight along the track
    ky = q["wheel_lateral_curvature"] + q["rail_lateral_curvature"]
    hertzian = ky > 0
    a, b = hertz_ellipse(kx, np.where(hertzian, ky, kx), 1.0, young, poisson)
    a, b = np.where(hertzian, a, np.nan), np.where(hertzian, b, np.nan)
    ratio = a / b
    in_table = hertzian & (ratio >= 0.1) & (ratio <= 10.0)
    cs = kalker_coefficients(np.where(in_table, ratio, 1.0), kalker_nu)
    out = {"hertz_constant": hertz_coefficient(q["rolling_radius"], formula),
           "semi_axis_a": a, "semi_axis_b": b}
    for name, c in zip(("kalker_c11", "kalker_c22", "kalker_c23", "kalker_c33"), cs,
                       strict=True):
        out[name] = np.where(in_table, c, np.nan)
    return out


def wheel_regions(pair: PlacedPair, shifts: np.ndarray, formula: str, young: float,
                  poisson: float, kalker_nu: float) -> dict[str, Any]:
    """Each wheel alone on its rail, per region (tread, flange), without roll or yaw.

    The spatial model's contact (:func:`ttbpdem.contact.geometry.wheel_contact` over the
    regions of :func:`ttbpdem.contact.geometry.flange_zone`): per region the fields of
    :data:`REGION_FIELDS` and ``height``, the wheelset centre's height above the rail
    tops less the nominal radius at which the region touches (``-inf``: no such region).
    Arrays ``(n_shift, 2, 2)``: shift, side, region. Also ``zone``.
    """
    zone = flange_zone(pair, shifts)
    regions = [(None, None)] if zone is None else [(zone[0], None), (None, zone[1])]
    per_region = []
    for region in regions:
        geo, height = wheel_contact(pair, shifts, region)
        q = side_quantities(pair, geo)
        q.update(contact_constants(q, formula, young, poisson, kalker_nu))
        q["height"] = height - pair.nominal_radius
        per_region.append(q)
    if zone is None:
        per_region.append({**per_region[0],
                           "height": np.full_like(per_region[0]["height"], -np.inf)})
    out: dict[str, Any] = {name: np.stack([p[name] for p in per_region], axis=-1)
                           for name in (*REGION_FIELDS, "height")}
    out["zone"] = zone
    return out


def contact_jumps(
    pair: PlacedPair, geo: ContactGeometry, threshold: float = 1.0e-3, iterations: int = 16
) -> list[dict[str, float]]:
    """Locate the shifts where a contact point jumps (momentary two-point contact).

    Between neighbouring shifts whose contact positions on the wheel differ by more than
    ``threshold`` (m), the shift at which the contact passes from one region of the
    profiles to the other is found by bisection (all brackets at once); a bracket whose
    positions still differ by more than ``threshold / 2`` at the end is a jump, the
    others were a fast but continuous motion of the contact.

    Returns
    -------
    list of dict
        ``shift`` (m), ``side`` (0 left, 1 right), the rail and wheel positions (m) at
        the lower (``before``) and upper (``after``) end of the final bracket.
    """
    y = geo.lateral_shift
    steps = np.abs(np.diff(geo.wheel_lateral, axis=0))
    i, k = np.nonzero(steps > threshold)
    if i.size == 0:
        return []
    lo, hi = y[i].astype(float), y[i + 1].astype(float)
    w_lo = geo.wheel_lateral[i, k]
    for _ in range(iterations):
        mid = 0.5 * (lo + hi)
        w_mid = trace_line_contact(pair, mid, geo.yaw).wheel_lateral[np.arange(i.size), k]
        same = np.abs(w_mid - w_lo) < 0.5 * steps[i, k]
        lo, hi = np.where(same, mid, lo), np.where(same, hi, mid)
    ql = side_quantities(pair, trace_line_contact(pair, lo, geo.yaw))
    qh = side_quantities(pair, trace_line_contact(pair, hi, geo.yaw))
    n = np.arange(i.size)
    out = []
    for j in n:
        wb = ql["contact_position_on_wheel"][j, k[j]]
        wa = qh["contact_position_on_wheel"][j, k[j]]
        if abs(wa - wb) > 0.5 * threshold:
            out.append({
                "shift": float(0.5 * (lo[j] + hi[j])),
                "side": float(k[j]),
                "rail_before": float(ql["contact_position_on_rail"][j, k[j]]),
                "rail_after": float(qh["contact_position_on_rail"][j, k[j]]),
                "wheel_before": float(wb),
                "wheel_after": float(wa),
            })
    return out


def _attrs(units: str, long_name: str, **extra: Any) -> dict[str, Any]:
    return {"units": units, "long_name": long_name, **extra}


#: The table's variables over ``(lateral_shift, yaw, side)``: units, long name.
_VARIABLES: dict[str, tuple[str, str]] = {
    "rolling_radius": ("m", "instantaneous rolling radius of the wheel at the contact"),
    "contact_angle": ("rad", "contact angle between the contact tangent and the wheelset "
                             "axle, positive towards the flange (alpha of Eq. 3)"),
    "contact_position_on_rail": ("m", "lateral position of the contact on the rail head "
                                      "from the head centre line, positive to the field "
                                      "side, uncanted rail frame"),
    "contact_position_on_wheel": ("m", "lateral position of the contact on the wheel from "
                                       "the tape circle, positive to the field side"),
    "contact_position_on_wheelset": ("m", "lateral distance of the contact from the "
                                          "wheelset centre (axle midpoint) along the "
                                          "axle, positive outwards"),
    "wheelset_roll": ("rad", "wheelset roll angle, positive lifting the left wheel"),
    "wheelset_vertical": ("m", "height of the wheelset centre above the rail tops minus "
                               "the nominal rolling radius"),
    "wheel_longitudinal_curvature": ("m-1", "principal curvature of the wheel in the "
                                            "rolling direction, cos(profile angle)/r"),
    "wheel_lateral_curvature": ("m-1", "principal curvature of the wheel profile at the "
                                       "contact, positive convex, from the curvature "
                                       "spline (contact.curvature_smoothing)"),
    "rail_lateral_curvature": ("m-1", "principal curvature of the rail profile at the "
                                      "contact, positive convex (longitudinal: 0), from "
                                      "the curvature spline (contact.curvature_smoothing)"),
    "hertz_constant": ("m N-2/3", "Hertz contact constant G of Eq. 2"),
    "semi_axis_a": ("m N-1/3", "Hertz ellipse semi-axis in the rolling direction per "
                               "cube root of the normal load (NaN: non-Hertzian)"),
    "semi_axis_b": ("m N-1/3", "Hertz ellipse lateral semi-axis per cube root of the "
                               "normal load (NaN: non-Hertzian)"),
    "kalker_c11": ("1", "Kalker coefficient C11 (NaN outside 0.1 <= a/b <= 10)"),
    "kalker_c22": ("1", "Kalker coefficient C22 (NaN outside 0.1 <= a/b <= 10)"),
    "kalker_c23": ("1", "Kalker coefficient C23 (NaN outside 0.1 <= a/b <= 10)"),
    "kalker_c33": ("1", "Kalker coefficient C33 (NaN outside 0.1 <= a/b <= 10)"),
}


#: The contact jumps' variables (``jump_<name>`` over ``jump``): units, long name.
_JUMP_VARIABLES: dict[str, tuple[str, str]] = {
    "shift": ("m", "lateral shift at which a contact point jumps (momentary two-point "
                   "contact), by bisection to 1e-9 m of the table's step"),
    "yaw": ("rad", "wheelset yaw of the contact jump"),
    "side": ("1", "side of the contact jump (0 left, 1 right)"),
    "rail_before": ("m", "contact position on the rail head on the side of the jump "
                         "with smaller shift"),
    "rail_after": ("m", "contact position on the rail head on the side of the jump "
                        "with larger shift"),
    "wheel_before": ("m", "contact position on the wheel on the side of the jump "
                          "with smaller shift"),
    "wheel_after": ("m", "contact position on the wheel on the side of the jump "
                         "with larger shift"),
}


def contact_table(section: Mapping[str, Any]) -> xr.Dataset:
    """Tabulate the wheel/rail contact of the configured profile pair (stage ``contact``).

    Parameters
    ----------
    section : mapping
        The ``contact`` config section: ``wheel_profile`` (lma | s1002), ``rail_profile``
        (chn60 | uic60), ``rail_cant`` (-), ``gauge``, ``back_to_back``,
        ``nominal_rolling_radius`` (m), ``lateral_shift`` {min, max, step} (m), ``yaw``
        (list, rad), ``hertz_formula`` (paper_lm | conical | worn), ``young_modulus``
        (Pa), ``poisson_ratio``, ``kalker_poisson``, ``saturation`` {enabled, friction},
        ``conicity_amplitudes`` (m), and optionally ``two_point_gap`` (m, default 1e-4),
        ``gauge_depth``, ``profile_smoothing`` (contact location) and
        ``curvature_smoothing`` (curvatures, Hertz and Kalker) (m, default ``None``: the
        profiles' standard values, see :func:`ttbpdem.contact.profiles.pair_from_config`).

    Returns
    -------
    xarray.Dataset
        Dimensions ``lateral_shift``, ``yaw``, ``side`` (left, right) and
        ``amplitude``; see the variables' ``long_name`` attributes.
    """
    settings, pair = _checked(section)
    shifts, yaws = settings["shifts"], settings["yaws"]
    per_yaw, jumps = _per_yaw(pair, shifts, yaws, settings)
    wheels = wheel_regions(pair, shifts, settings["formula"], settings["young"],
                           settings["poisson"], settings["kalker_nu"])
    data_vars = _table_variables(per_yaw, wheels, settings)
    data_vars.update(_jump_variables(jumps))
    ds = xr.Dataset(data_vars, coords=_coords(shifts, yaws, settings["amplitudes"], wheels,
                                              pair))
    ds.attrs.update(_pair_attrs(pair, settings))
    return annotate(ds, title="Wheel/rail contact table", config=dict(section))


def _settings(section: Mapping[str, Any]) -> dict[str, Any]:
    """The ``contact`` section's table settings, checked (ValueError naming the key)."""
    shifts = _shift_grid(section.get("lateral_shift", {"min": -0.012, "max": 0.012,
                                                        "step": 5e-5}))
    yaws = np.asarray(section.get("yaw", [0.0]), dtype=float).ravel()
    if yaws.size == 0 or np.any(np.abs(yaws) > 0.05):
        raise ValueError("contact.yaw must be a non-empty list of angles within "
                         "[-0.05, 0.05] rad")
    formula = section.get("hertz_formula", "paper_lm")
    if formula not in HERTZ_FORMULAS:
        raise ValueError(f"contact.hertz_formula must be one of {sorted(HERTZ_FORMULAS)}, "
                         f"got {formula!r}")
    two_point_gap = float(section.get("two_point_gap", TWO_POINT_GAP))
    if not 0 <= two_point_gap <= 1e-3:
        raise ValueError(f"contact.two_point_gap must be in [0, 1e-3] m, got {two_point_gap}")
    saturation = section.get("saturation", {"enabled": False, "friction": 0.3})
    friction = float(saturation.get("friction", 0.3))
    if not 0 < friction <= 1:
        raise ValueError(f"contact.saturation.friction must be in (0, 1], got {friction}")
    return {"shifts": shifts, "yaws": yaws, "formula": formula,
            "young": float(section.get("young_modulus", 2.06e11)),
            "poisson": float(section.get("poisson_ratio", 0.3)),
            "kalker_nu": float(section.get("kalker_poisson", 0.25)),
            "two_point_gap": two_point_gap, "friction": friction,
            "saturation": bool(saturation.get("enabled", False)),
            "amplitudes": np.asarray(section.get("conicity_amplitudes", [0.003]), dtype=float)}


def _per_yaw(pair: PlacedPair, shifts: np.ndarray, yaws: np.ndarray,
             settings: Mapping[str, Any]) -> tuple[list[dict[str, np.ndarray]],
                                                   list[dict[str, float]]]:
    """The rigid wheelset's contact on both rails at each yaw (trace line), and the
    contact jumps found on the way."""
    per_yaw = []
    jumps: list[dict[str, float]] = []
    for yaw in yaws:
        geo = trace_line_contact(pair, shifts, float(yaw))
        q = side_quantities(pair, geo)
        q.update(contact_constants(q, settings["formula"], settings["young"],
                                   settings["poisson"], settings["kalker_nu"]))
        q.update(
            wheelset_roll=np.broadcast_to(geo.roll[:, None], geo.slope.shape),
            wheelset_vertical=np.broadcast_to(
                (geo.vertical - pair.nominal_radius)[:, None], geo.slope.shape),
        )
        per_yaw.append(q)
        jumps.extend({**j, "yaw": float(yaw)} for j in contact_jumps(pair, geo))
    return per_yaw, jumps


def _table_variables(per_yaw: list[dict[str, np.ndarray]], wheels: Mapping[str, Any],
                     settings: Mapping[str, Any]) -> dict[str, tuple]:
    """Data variables of the rigid-wheelset table, the wheel regions, the two-point
    contact flag, the rolling radius difference and the equivalent conicity."""
    shifts, yaws = settings["shifts"], settings["yaws"]

    def stack(name):
        return np.stack([p[name] for p in per_yaw], axis=1)  # (shift, yaw, side[, region])

    dims = ("lateral_shift", "yaw", "side")
    long_names = {**{k: v[1] for k, v in _VARIABLES.items()},
                  "hertz_constant": f"{_VARIABLES['hertz_constant'][1]} ({settings['formula']})"}
    data_vars = {name: (dims, stack(name), _attrs(units, long_names[name]))
                 for name, (units, _) in _VARIABLES.items()}
    region_dims = ("lateral_shift", "side", "region")
    for name in REGION_FIELDS:
        units, long_name = _VARIABLES[name][0], long_names[name]
        data_vars[f"region_{name}"] = (region_dims, wheels[name], _attrs(
            units, f"{long_name}: each wheel alone on its rail, per wheel region, wheelset "
                   f"without roll and yaw"))
    data_vars["region_height"] = (region_dims, wheels["height"], _attrs(
        "m", "height of the wheelset centre above the rail tops minus the nominal rolling "
             "radius at which the wheel region touches its rail, the wheel alone, without "
             "roll and yaw (-inf: no such region)"))
    gap = wheels["height"][..., 0] - wheels["height"][..., 1]
    data_vars["second_contact_gap"] = (dims, np.repeat(gap[:, None, :], yaws.size, 1), _attrs(
        "m", "vertical gap of the wheel region without the contact (tread or flange), each "
             "wheel alone on its rail, without roll and yaw (inf: one region)"))
    two_point_gap = settings["two_point_gap"]
    two_point = (np.abs(data_vars["second_contact_gap"][1]) <= two_point_gap).astype(np.int8)
    data_vars["two_point_contact"] = (dims, two_point, {
        "long_name": "two-point contact: the wheel's other region within two_point_gap",
        "flag_values": np.array([0, 1], dtype=np.int8),
        "flag_meanings": "single_point two_point",
        "two_point_gap_m": two_point_gap,
    })
    r = stack("rolling_radius")
    drr = r[..., 0] - r[..., 1]
    data_vars["rolling_radius_difference"] = (("lateral_shift", "yaw"), drr, _attrs(
        "m", "rolling radius difference r_left - r_right"))
    i0 = int(np.argmin(np.abs(yaws)))
    data_vars["equivalent_conicity"] = (("amplitude",), harmonic_conicity(
        shifts, drr[:, i0], settings["amplitudes"]), _attrs(
        "1", "equivalent conicity by harmonic linearisation of the rolling radius "
             "difference about the centred running position (EN 15302), at the yaw "
             "closest to 0", yaw=float(yaws[i0]),
        centre_shift_m=centre_shift(shifts, drr[:, i0])))
    return data_vars


def _jump_variables(jumps: list[dict[str, float]]) -> dict[str, tuple]:
    """``jump_<name>`` over ``jump``: where a contact point jumps (:func:`contact_jumps`)."""
    return {f"jump_{key}": (("jump",), np.array([j[key] for j in jumps], dtype=float),
                            _attrs(units, long_name))
            for key, (units, long_name) in _JUMP_VARIABLES.items()}


def _coords(shifts: np.ndarray, yaws: np.ndarray, amplitudes: np.ndarray,
            wheels: Mapping[str, Any], pair: PlacedPair) -> dict[str, tuple]:
    """The table's coordinates, the region's zone limits from the tape circle."""
    return {
        "lateral_shift": ("lateral_shift", shifts, _attrs(
            "m", "wheelset lateral shift, positive towards the left rail")),
        "yaw": ("yaw", yaws, _attrs("rad", "wheelset yaw angle")),
        "side": ("side", np.array(["left", "right"]), {"long_name": "wheel/rail side"}),
        "amplitude": ("amplitude", amplitudes, _attrs(
            "m", "amplitude of the wheelset lateral motion")),
        "region": ("region", np.array(REGIONS), {
            "long_name": "wheel region: the tread and the flange, outside and inside the "
                         "flange-ward contact jump (tread_min_m, flange_max_m from the tape "
                         "circle; none: one region)",
            **({} if wheels["zone"] is None else {
                "tread_min_m": wheels["zone"][0] - pair.tape_offset,
                "flange_max_m": wheels["zone"][1] - pair.tape_offset})}),
    }


def _pair_attrs(pair: PlacedPair, settings: Mapping[str, Any]) -> dict[str, Any]:
    """Global attributes: the profiles with their sources, the pair's geometry and the
    contact laws' settings."""
    return {
        "wheel_profile": pair.wheel.name,
        "wheel_profile_identity": pair.wheel.attrs["identity"],
        "wheel_profile_source": pair.wheel.attrs["source"],
        "rail_profile": pair.rail.name,
        "rail_profile_identity": pair.rail.attrs["identity"],
        "rail_profile_source": pair.rail.attrs["source"],
        "rail_cant": float(np.tan(pair.cant_angle)),
        "gauge_m": pair.gauge,
        "gauge_depth_m": pair.gauge_depth,
        "wheel_profile_smoothing_m": pair.wheel.rms,
        "rail_profile_smoothing_m": pair.rail.rms,
        "wheel_curvature_smoothing_m": pair.wheel.curvature_smoothing,
        "rail_curvature_smoothing_m": pair.rail.curvature_smoothing,
        "back_to_back_m": pair.back_to_back,
        "nominal_rolling_radius_m": pair.nominal_radius,
        "contact_method": "trace line with equal slopes (Yu & Mao 2017 Eq. 3, Fig. 5), rigid "
                          "wheelset, roll and height from contact on both rails",
        "hertz_formula": settings["formula"],
        "young_modulus_pa": settings["young"],
        "poisson_ratio": settings["poisson"],
        "kalker_poisson": settings["kalker_nu"],
        "saturation_enabled": int(settings["saturation"]),
        "saturation_friction": settings["friction"],
    }

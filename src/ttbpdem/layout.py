"""Geometry of a run: where the axles are, how long the run lasts, how much track it needs.

Coordinates (used by every stage): ``x`` is the track position in m, with ``x = 0``
at the first support of the first span; the spans occupy ``0 <= x <= n_spans *
span_length``; the train runs towards ``+x``. At ``t = 0`` the leading wheelset is
``simulation.start_before_bridge`` metres before the bridge, and the run ends when
the trailing wheelset has left the last span by ``simulation.exit_margin`` metres.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np


def body_centre(vtype: Mapping[str, Any]) -> float:
    """Distance from a vehicle's front end to its car-body centre (midway between the
    bogie centres), m.

    ``front_overhang`` is the distance from the front end (coupler face, or nose tip of a
    leading car) to the centre of the front bogie, ``rear_overhang`` from the centre of
    the rear bogie to the rear end, so that ``front_overhang + 2 Lc + rear_overhang = L``.
    Either one fixes the other; with neither (or both null) the vehicle is symmetric,
    ``L / 2`` (computed as such, so a symmetric train's axles are bit-identical to those
    of a vehicle type without the keys).

    Parameters
    ----------
    vtype : mapping
        A vehicle type: ``L``, ``Lc``, ``Lt`` (m) and optionally ``front_overhang``,
        ``rear_overhang`` (m, null: not given).

    Raises
    ------
    ValueError
        If both overhangs are given and ``front_overhang + 2 Lc + rear_overhang`` differs
        from ``L`` by more than 1 mm, or an overhang puts a wheelset outside the vehicle
        (an overhang below ``Lt``).
    """
    length, lc, lt = float(vtype["L"]), float(vtype["Lc"]), float(vtype["Lt"])
    front, rear = vtype.get("front_overhang"), vtype.get("rear_overhang")
    if front is None and rear is None:
        return length / 2.0
    if front is not None and rear is not None:
        if abs(float(front) + 2.0 * lc + float(rear) - length) > 1e-3:
            raise ValueError(f"front_overhang + 2 Lc + rear_overhang = "
                             f"{float(front) + 2.0 * lc + float(rear):.4f} m must equal L = "
                             f"{length} m (or give one overhang only)")
    front = float(front) if front is not None else length - 2.0 * lc - float(rear)
    rear = length - 2.0 * lc - front
    for name, value in (("front_overhang", front), ("rear_overhang", rear)):
        if value < lt:
            raise ValueError(f"{name} = {value:.4f} m must be >= Lt = {lt} m "
                             f"(wheelsets inside the vehicle; L = {length}, Lc = {lc})")
    return front + lc


def axle_offsets(config: Mapping[str, Any]) -> np.ndarray:
    """Distances of every wheelset behind the leading one, in m.

    Vehicles follow each other at their full length ``L`` (coupler to coupler);
    within a vehicle the wheelsets sit at ``+-Lc +- Lt`` from its car-body centre, which
    lies :func:`body_centre` behind the vehicle's front end (``L / 2`` unless the type
    gives ``front_overhang`` or ``rear_overhang``).

    Returns
    -------
    ndarray, shape (n_vehicles, 4)
        ``offsets[i, k]`` for wheelset ``k`` (1-4, front to rear) of vehicle ``i``;
        ``offsets[0, 0] == 0``.
    """
    types = config["train"]["vehicle_types"]
    rows = []
    front_of_vehicle = 0.0
    for name in config["train"]["composition"]:
        v = types[name]
        centre = front_of_vehicle + body_centre(v)
        rows.append(centre + np.array([-v["Lc"] - v["Lt"], -v["Lc"] + v["Lt"],
                                       v["Lc"] - v["Lt"], v["Lc"] + v["Lt"]]))
        front_of_vehicle += v["L"]
    offsets = np.array(rows)
    return offsets - offsets[0, 0]


def wheelset_time(config: Mapping[str, Any], vehicle: int, wheelset: int, x: float) -> float:
    """Time, s, at which wheelset ``wheelset`` (1-4) of vehicle ``vehicle`` (1-based) is at
    track position ``x`` (m): ``(x + start_before_bridge + offset) / speed``, the offset
    of :func:`axle_offsets`."""
    offset = float(axle_offsets(config)[vehicle - 1, wheelset - 1])
    return (x + float(config["simulation"]["start_before_bridge"]) + offset) / speed(config)


def speed(config: Mapping[str, Any]) -> float:
    """Train speed in m/s (config gives km/h)."""
    return float(config["train"]["speed_kmh"]) / 3.6


def bridge_length(config: Mapping[str, Any]) -> float:
    """Total length of the spans, m."""
    return float(config["bridge"]["n_spans"] * config["bridge"]["span_length"])


def travel(config: Mapping[str, Any]) -> float:
    """Distance the train runs, m: until the trailing wheelset is ``exit_margin`` past
    the bridge (independent of the speed)."""
    sim = config["simulation"]
    return (sim["start_before_bridge"] + bridge_length(config)
            + axle_offsets(config).max() + sim["exit_margin"])


def duration(config: Mapping[str, Any]) -> float:
    """Duration of a run, s: until the trailing wheelset is ``exit_margin`` past the bridge."""
    return travel(config) / speed(config)


def track_extent(config: Mapping[str, Any]) -> tuple[float, float]:
    """Track positions (m) that any wheelset visits during a run, widened by ``track.margin``."""
    x_first = -config["simulation"]["start_before_bridge"]
    x_min = x_first - axle_offsets(config).max()
    x_max = x_first + travel(config)
    margin = float(config["track"]["margin"])
    return x_min - margin, x_max + margin

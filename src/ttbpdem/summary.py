"""The paper's Section 4 numbers beside ours: one row per quantity, made from the results.

Yu & Mao (2017), Eng. Struct. 144, 120-138, report in Section 4 a PDEM-MCM deviation, the
two methods' computing times, the car body's std ratio (Fig. 12d), the spreads of the
mid-span deflection and of the car body's accelerations on two spectra (Figs. 16-18), the
resonance speeds of the speed sweep (Fig. 19) and the bridge's frequencies (Table 1); the
values are in ``ttbpdem/data/yu_mao_2017.yaml``. :func:`summary_table` sets each beside
the same quantity of a run, computed from its output files, never typed in.

Two readings are choices, stated in the config's ``summary`` section:

* the time origin: the paper's figures start at an unstated distance before the bridge;
  its Fig. 12 has the train on the bridge "from 1.0 s to 2.0 s", so the paper's time
  ``t`` is ours at ``t - summary.paper_bridge_entry + start_before_bridge / v``;
* a spread: the paper reads the limits off its PDF contours and compares them with the
  mean +- 3 std, so a spread is the width of PDEM's central ``summary.probability``
  interval (0.9973, the +- 3 std of a normal density) at a time or, for the
  accelerations, from the lowest lower limit to the highest upper one over a window.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from functools import cache
from importlib.resources import files
from typing import Any

import numpy as np
import pandas as pd
import xarray as xr
import yaml

from .modes import GIRDER_SHARE
from .pdem import density_quantiles

__all__ = ["COLUMNS", "paper_values", "central_interval", "window_range", "peak_speeds",
           "bridge_frequencies", "paper_time", "summary_table", "markdown_table"]

#: The columns of the summary table.
COLUMNS = ("quantity", "paper", "ours", "ratio", "units", "note")

#: The spectra of the paper's Section 4.4, by the config's names.
SPECTRA = {"german_low_interference": "german_low", "chinese_high_speed": "chinese"}


@cache
def paper_values() -> dict[str, Any]:
    """The paper's reported numbers (``ttbpdem/data/yu_mao_2017.yaml``)."""
    return yaml.safe_load(files("ttbpdem").joinpath("data/yu_mao_2017.yaml").read_text())


def central_interval(density: xr.Dataset, time: float, probability: float
                     ) -> tuple[float, float]:
    """The central ``probability`` interval of a PDEM density at the stored time nearest
    ``time``.

    Parameters
    ----------
    density : Dataset
        :func:`ttbpdem.pdem.pdem_response`'s: ``pdf(time, u)`` on the grid ``u``.
    time : float
        s, the run's time.
    probability : float
        In (0, 1): the interval leaves ``(1 - probability) / 2`` on each side.

    Returns
    -------
    (lower, upper) : float
        In the response's units, linearly interpolated in the cumulative distribution
        (trapezoidal rule on the grid).
    """
    tail = 0.5 * (1.0 - probability)
    lower, upper = density_quantiles(density["pdf"].sel(time=time, method="nearest").values,
                                     density["u"].values, [tail, 1.0 - tail])
    return float(lower), float(upper)


def window_range(density: xr.Dataset, window: Sequence[float], probability: float) -> float:
    """The highest upper limit less the lowest lower limit of the central
    ``probability`` intervals (:func:`central_interval`) over the stored times in
    ``window`` (s, the run's times; the nearest one if none lies in it)."""
    times = density["time"].values
    inside = times[(times >= window[0]) & (times <= window[1])]
    if inside.size == 0:
        inside = times[[np.argmin(np.abs(times - 0.5 * (window[0] + window[1])))]]
    limits = np.array([central_interval(density, t, probability) for t in inside])
    return float(limits[:, 1].max() - limits[:, 0].min())


def peak_speeds(sweep: xr.Dataset, n: int = 2, span: int = 1) -> np.ndarray:
    """The speeds (km/h, ascending) of the ``n`` highest local maxima of the dynamic
    coefficient of ``span`` in a speed sweep (:func:`ttbpdem.sweep.speed_sweep`); an end
    of the sweep counts where it is higher than its neighbour. NaN where there are fewer."""
    coefficient = sweep["dynamic_coefficient"].sel(span=span).values
    speeds = sweep["speed"].values
    padded = np.concatenate([[-np.inf], coefficient, [-np.inf]])
    peaks = np.flatnonzero((padded[1:-1] > padded[:-2]) & (padded[1:-1] >= padded[2:]))
    highest = np.sort(peaks[np.argsort(coefficient[peaks])[::-1][:n]])
    return np.concatenate([speeds[highest], np.full(n - highest.size, np.nan)])


#: The words of a mode's description that name its kind (its direction and symmetry).
MODE_WORDS = frozenset({"longitudinal", "lateral", "vertical", "torsion", "symmetric",
                        "asymmetric"})


def _mode_words(description: str) -> frozenset[str]:
    return frozenset(description.replace("/", " ").split()) & MODE_WORDS


def bridge_frequencies(modes: xr.Dataset, descriptions: Sequence[str]
                       ) -> tuple[np.ndarray, list[str]]:
    """For each of ``descriptions`` (the paper's Table 1, in order), the lowest bridge mode
    not matched before whose description has the same kind (:data:`MODE_WORDS`: e.g.
    ``lateral symmetric``), of the modes with most of their kinetic energy in the girders
    (``kinetic_energy_share`` of the deterministic stage's modes at least
    :data:`ttbpdem.modes.GIRDER_SHARE`).

    Returns
    -------
    frequency : ndarray
        Hz; NaN where none of the modes matches.
    names : list of str
        Our descriptions of the matched modes ("" where none).
    """
    share = modes["kinetic_energy_share"].values
    bridge = np.flatnonzero(share[:, :-1].sum(axis=1) >= GIRDER_SHARE)
    ours = [str(modes["mode_description"].values[k]) for k in bridge]
    used: set[int] = set()
    frequency, names = [], []
    for description in descriptions:
        want = _mode_words(description)
        match = next((k for k, name in zip(bridge, ours, strict=True)
                      if k not in used and want <= _mode_words(name)), None)
        if match is None:
            frequency.append(np.nan)
            names.append("")
            continue
        used.add(match)
        frequency.append(float(modes["frequency"].values[match]))
        names.append(str(modes["mode_description"].values[match]))
    return np.array(frequency), names


def paper_time(t: float | Sequence[float], section: Mapping[str, Any],
               bridge_entry: float) -> np.ndarray:
    """The run's time of the paper's time ``t`` (s): shifted so that the paper's
    ``section["paper_bridge_entry"]`` is the run's ``bridge_entry`` (s, the leading
    wheelset on the first span)."""
    return np.asarray(t, dtype=float) - section["paper_bridge_entry"] + bridge_entry


def _row(quantity: str, paper: float, ours: float, units: str, note: str) -> dict[str, Any]:
    ratio = ours / paper if np.isfinite(ours) and paper else np.nan
    return {"quantity": quantity, "paper": paper, "ours": ours, "ratio": ratio,
            "units": units, "note": note}


def _spread_rows(name: str, units: str, scale: float, paper: Mapping[str, float],
                 paper_ratio: float, ours: Mapping[str, float], what: str) -> list[dict]:
    rows = [_row(f"{name}, {spectrum}", value, ours.get(spectrum, np.nan) * scale, units,
                 what if spectrum in ours else "not run: summary.against names no result "
                 "of this spectrum" if ours else "not computed: no such response (summary)")
            for spectrum, value in paper.items()]
    german, chinese = (ours.get(s, np.nan) for s in ("german_low", "chinese"))
    rows.append(_row(f"{name}, German over Chinese", paper_ratio, german / chinese, "1",
                     "the ratio of the two rows above"))
    return rows


def summary_table(section: Mapping[str, Any], *, spectrum: str, bridge_entry: float,
                  comparison: xr.Dataset, densities: Mapping[str, Mapping[str, xr.Dataset]],
                  sweep: xr.Dataset, modes: xr.Dataset,
                  resonance_speeds: Sequence[float], girder_frequency: float) -> pd.DataFrame:
    """The paper's numbers beside the run's, a row each (:data:`COLUMNS`).

    Parameters
    ----------
    section : mapping
        The config's ``summary`` section: the response names (``vehicle_displacement``,
        ``bridge_deflection``, ``vertical_acceleration``, ``lateral_acceleration``),
        ``probability`` and ``paper_bridge_entry`` (module docstring).
    spectrum : str
        The run's ``irregularity.spectrum``.
    bridge_entry : float
        s, the run's time of the leading wheelset at the first span.
    comparison : Dataset
        The ``compare`` stage's summary (on ``response``).
    densities : mapping
        PDEM densities by spectrum (:data:`SPECTRA`'s values; the run's own and, if
        run, the other's), each by response name.
    sweep, modes : Dataset
        The ``speed_sweep`` stage's output; the ``deterministic`` stage's (its modes).
    resonance_speeds : sequence of float
        km/h, ``f1 L / i`` for i = 1, 2, ... (:func:`ttbpdem.sweep.resonance_speeds`).
    girder_frequency : float
        Hz, the first bending frequency of a span in closed form.
    """
    paper = paper_values()
    own = SPECTRA.get(spectrum, spectrum)
    p = section["probability"]
    rows = []

    vehicle = section["vehicle_displacement"]
    c = comparison.sel(response=vehicle)
    n_points, n_samples = int(c["n_points"]), int(c["n_samples"])
    deviation = 100.0 * max(float(c["mean_max_rel_deviation"]),
                            float(c["std_max_rel_deviation"]))
    bound = 100.0 * max(float(c["mcm_mean_sampling_error"]), float(c["mcm_std_sampling_error"]))
    rows.append(_row(f"PDEM-MCM max deviation, {vehicle}", paper["pdem_mcm_max_deviation_pct"],
                     deviation, "%", f"largest of mean and std over the run, of MCM's peak; "
                     f"{n_points} points against {n_samples} samples (the paper's "
                     f"{paper['n_points']} against {paper['n_samples']}); MCM's own 95 % "
                     f"bound {bound:.2f} %"))
    pdem_h = float(c["wall_time_pdem"]) * paper["n_points"] / n_points / 3600.0
    mcm_h = float(c["wall_time_mcm"]) * paper["n_samples"] / n_samples / 3600.0
    for name, value, ours, count, n in (("PDEM", paper["pdem_hours"], pdem_h, n_points,
                                         paper["n_points"]),
                                        ("MCM", paper["mcm_hours"], mcm_h, n_samples,
                                         paper["n_samples"])):
        rows.append(_row(f"{name} wall time for {n} samples", value, ours, "h",
                         f"the batches' wall times of our {count} samples scaled to {n} "
                         f"(MATLAB in the paper, its model on one computer)"))
    rows.append(_row("MCM over PDEM wall time", paper["mcm_hours"] / paper["pdem_hours"],
                     mcm_h / pdem_h, "1", "the ratio of the two rows above"))

    std = densities[own][vehicle]["std"].values
    rows.append(_row(f"std min over max, {vehicle}", paper["std_min_over_max"],
                     float(std.min() / std.max()), "1", "over the whole run (Fig. 12d); the "
                     "irregularities' modulation rate on the bridge is the paper's 0.7"))

    shift = {"section": section, "bridge_entry": bridge_entry}
    t = float(paper_time(paper["deflection_time"], **shift))
    spread = {s: np.subtract(*central_interval(d[section["bridge_deflection"]], t, p)[::-1])
              for s, d in densities.items()}
    rows += _spread_rows(f"{section['bridge_deflection']} spread at the paper's "
                         f"{paper['deflection_time']} s", "mm", 1e3,
                         paper["deflection_spread_mm"], paper["deflection_spread_ratio"],
                         spread, f"central {p} interval of the PDEM density at our {t:.3f} s "
                         "(Fig. 16)")
    for key, fig in (("vertical", 17), ("lateral", 18)):
        window = paper_time(paper[f"{key}_acceleration_window"], **shift)
        name = section[f"{key}_acceleration"]
        ranges = ({s: window_range(d[name], window, p) for s, d in densities.items()}
                  if name is not None else {})
        rows += _spread_rows(f"{name or f'car body {key} acceleration'} range over the paper's "
                             f"{paper[f'{key}_acceleration_window']} s", "m s-2", 1.0,
                             paper[f"{key}_acceleration_range"],
                             paper[f"{key}_acceleration_ratio"], ranges,
                             f"highest upper less lowest lower limit of the central {p} "
                             f"interval over our {window[0]:.3f}-{window[1]:.3f} s (Fig. {fig})")

    speeds = peak_speeds(sweep, len(paper["resonance_speeds_kmh"]))
    closed = ", ".join(f"{v:.0f}" for v in resonance_speeds[:3])
    for k, (value, ours) in enumerate(zip(paper["resonance_speeds_kmh"], speeds,
                                          strict=True), start=1):
        rows.append(_row(f"resonance speed {k} (dynamic coefficient peak, span 1)", value,
                         float(ours), "km h-1", f"peak {k} of the {len(speeds)} highest of "
                         f"the smooth-track sweep's dynamic coefficient, by speed; "
                         f"f1 L / i = {closed} km/h (Fig. 19)"))
    rows.append(_row("first bending frequency of a span", paper["girder_frequency"],
                     girder_frequency, "Hz", "closed form of the girder's EI, mass and span "
                     "(Fig. 19's f0)"))
    frequency, names = bridge_frequencies(modes, paper["table1_modes"])
    for k, (value, mode, ours, name) in enumerate(zip(
            paper["table1_frequencies"], paper["table1_modes"], frequency, names,
            strict=True), start=1):
        rows.append(_row(f"Table 1 frequency {k} ({mode})", value, float(ours), "Hz",
                         f"our lowest bridge mode of its kind not matched above: {name}"
                         if name else "none of its kind among the deterministic stage's "
                         "modes (deterministic.n_modes)"))
    return pd.DataFrame(rows, columns=list(COLUMNS))


def _cell(value: Any, digits: int) -> str:
    """A table cell: a number to ``digits`` significant digits, blank where missing."""
    if isinstance(value, str):
        return value.replace("|", "\\|")
    if value is None or not np.isfinite(value):
        return ""
    return f"{float(value):.{digits}g}"


def markdown_table(frame: pd.DataFrame, digits: int = 3) -> str:
    """A table (e.g. :func:`summary_table`'s) as Markdown, its numbers to ``digits``
    significant digits and a missing value a blank cell (GitHub's pipe-table syntax).

    Parameters
    ----------
    frame : DataFrame
        Any columns; strings are written as they are, ``|`` escaped.
    digits : int
        Significant digits of the numbers.
    """
    lines = ["| " + " | ".join(str(c) for c in frame.columns) + " |",
             "| " + " | ".join("---" for _ in frame.columns) + " |"]
    lines += ["| " + " | ".join(_cell(v, digits) for v in row) + " |"
              for row in frame.itertuples(index=False)]
    return "\n".join(lines) + "\n"

"""The random contact position on the rail head, PDEM against MCM (Yu & Mao 2017, Figs. 14-15).

One figure per response of variable ``contact_position_on_rail``: (a) the time-varying
density ``p(e, t)`` of the contact's lateral position ``e`` on the rail head (mm from the
head's centre line, positive to the field side) as filled contours, zoomed to where the
density is (:func:`zoom_range`), beside the whole rail head as context with the zoomed
band marked on it, with the centre line and five marked times A-E; (b) the PDEM density at
A-E against the histogram of the MCM samples at the same times.

On the default pair (LMA wheel, CHN60 rail at 1:40) the contact stays within about 0.1 mm
of the head's centre line while the wheelset moves by millimetres: the rail is touched at
its crown and the contact moves on the wheel instead (studies/2026-12-25-contact-position/).
Drawn over the whole 72 mm head the band is a line one pixel wide, hence the zoom.

The contours are drawn on a logarithmic scale over three decades below the peak: the
contact runs in a narrow band while the rare excursions towards the flange (where wear
and flange contact start) are two or three decades less likely, and a linear scale shows
only the band.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import xarray as xr  # noqa: E402
from matplotlib.colors import LogNorm  # noqa: E402
from matplotlib.figure import SubFigure  # noqa: E402
from matplotlib.patches import ConnectionPatch  # noqa: E402
from numpy.typing import ArrayLike  # noqa: E402

from ..pdem import density_quantiles  # noqa: E402
from .style import save, style  # noqa: E402

#: Width of the rail head, mm (60 kg/m rail; Yu & Mao 2017, Fig. 14b).
RAIL_HEAD_WIDTH = 72.0
#: Labels of the marked times.
MARKS = ("A", "B", "C", "D", "E")
#: Decades of density below the peak that the contours show.
DECADES = 3.0
#: Panel (a) is zoomed to where the density's central ZOOM_PROBABILITY interval lies for
#: ZOOM_TIME_SHARE of the record (:func:`zoom_range`).
ZOOM_PROBABILITY = 0.99
ZOOM_TIME_SHARE = 0.96

_MM = 1e3                                           # mm per m
_PDEM = {"color": "#1f4e9c", "lw": 1.6, "label": "PDEM"}
_MCM_COLOUR = "#c8453a"


def marked_times(time: ArrayLike, on_bridge: tuple[float, float]) -> np.ndarray:
    """The times A-E: where the contact's distribution is characteristic of the track
    under the wheel.

    A halfway between the record's start and the wheel reaching the bridge (subgrade);
    B, C, D at 1/6, 1/2 and 5/6 of the wheel's time on the bridge (the mid-spans of three
    equal spans, the paper's case); E halfway between the wheel leaving the bridge and
    the record's end (subgrade after the bridge).

    Parameters
    ----------
    time : array_like, shape (n_time,)
        The record's times, s, increasing.
    on_bridge : (float, float)
        Times, s, at which the wheel reaches and leaves the bridge.

    Returns
    -------
    ndarray, shape (5,)
        Times of A-E, s.

    Raises
    ------
    ValueError
        If the wheel is not on the bridge within the record
        (``time[0] <= on_bridge[0] < on_bridge[1] <= time[-1]`` fails).
    """
    t = np.asarray(time, dtype=float)
    enter, leave = (float(v) for v in on_bridge)
    if not t[0] <= enter < leave <= t[-1]:
        raise ValueError(f"on_bridge must satisfy {t[0]} <= enter < leave <= {t[-1]} s "
                         f"(the wheel on the bridge within the record), got ({enter}, {leave})")
    on = enter + (leave - enter) * np.array([1.0, 3.0, 5.0]) / 6.0
    return np.r_[0.5 * (t[0] + enter), on, 0.5 * (leave + t[-1])]


def pdf_sections(pdem_ds: xr.Dataset, times: ArrayLike) -> xr.DataArray:
    """The PDEM density of the contact position at the output times nearest ``times``,
    in mm.

    Parameters
    ----------
    pdem_ds : xarray.Dataset
        Output of :func:`ttbpdem.pdem.pdem_response` for a response in m.
    times : array_like, shape (n,)
        Times, s.

    Returns
    -------
    xarray.DataArray, dims (time, e)
        ``p(e, t)`` in mm-1 over ``e`` in mm (the ``u`` grid), at the nearest output times.

    Raises
    ------
    ValueError
        If the response is not in m.
    """
    units = pdem_ds["u"].attrs.get("units")
    if units != "m":
        raise ValueError(f"the contact position must be in m, got units {units!r}")
    pdf = pdem_ds["pdf"].sel(time=np.asarray(times, dtype=float), method="nearest")
    out = (pdf / _MM).rename(u="e").assign_coords(e=pdf["u"].values * _MM)
    out["e"].attrs.update(units="mm", long_name="contact position from the rail-head centre "
                                                "line, positive to the field side")
    return out.assign_attrs(units="mm-1", long_name="probability density")


def _nearest(time: np.ndarray, t: float) -> int:
    return int(np.argmin(np.abs(time - t)))


def _section_range(e: np.ndarray, p: np.ndarray, samples: np.ndarray) -> tuple[float, float]:
    """Abscissa range of a section, mm: where the PDEM density is within :data:`DECADES`
    of its peak and every MCM sample, widened by 10 % (at least four grid cells)."""
    inside = e[p >= p.max() * 10.0 ** -DECADES] if p.max() > 0 else e
    lo, hi = min(inside.min(), samples.min()), max(inside.max(), samples.max())
    pad = max(0.1 * (hi - lo), 2.0 * (e[1] - e[0]))
    return lo - pad, hi + pad


def _bin_edges(samples: np.ndarray, lo: float, hi: float) -> np.ndarray:
    """Histogram bins over ``[lo, hi]``: the Freedman-Diaconis width ``2 IQR n^(-1/3)``
    of the samples' core (a few far samples do not widen the bins), 8 to 60 bins."""
    q75, q25 = np.percentile(samples, [75.0, 25.0])
    width = 2.0 * (q75 - q25) * samples.size ** (-1.0 / 3.0)
    n = 60 if width <= 0 else int(np.clip(np.ceil((hi - lo) / width), 8, 60))
    return np.linspace(lo, hi, n + 1)


def zoom_range(e: ArrayLike, pdf: ArrayLike, half_width: float = RAIL_HEAD_WIDTH / 2.0,
               probability: float = ZOOM_PROBABILITY, share: float = ZOOM_TIME_SHARE
               ) -> tuple[float, float]:
    """The range of ``e`` that panel (a) draws, mm: where the density's central
    ``probability`` interval lies for ``share`` of the record (the lower end's
    ``(1 - share) / 2`` quantile over time, the upper end's ``(1 + share) / 2``), widened by
    25 % on each side (at least two grid cells), within the rail head and the 6 mm beyond
    its edges that the whole-head view shows. A brief excursion (on the default case, 1 % of
    the points running 1-2 mm towards the gauge side in the last 0.1 s) runs off the panel's
    edge and shows in the sections (b).

    Parameters
    ----------
    e : array_like, shape (n_e,)
        The density's grid, mm.
    pdf : array_like, shape (n_time, n_e)
        ``p(e, t)``, mm-1.
    half_width : float
        Half the rail head's width, mm.
    probability, share : float
        In (0, 1].
    """
    g = np.asarray(e, dtype=float)
    tail = 0.5 * (1.0 - probability)
    limits = np.array([density_quantiles(p, g, [tail, 1.0 - tail])
                       for p in np.asarray(pdf, dtype=float) if p.sum() > 0])
    lo = float(np.quantile(limits[:, 0], 0.5 * (1.0 - share)))
    hi = float(np.quantile(limits[:, 1], 0.5 * (1.0 + share)))
    pad = max(0.25 * (hi - lo), 2.0 * (g[1] - g[0]))
    edge = half_width + 6.0
    return max(lo - pad, -edge), min(hi + pad, edge)


def _rail_head(ax: plt.Axes, zoom: tuple[float, float]) -> None:
    """The whole rail head beside panel (a): its width, centre line and the zoomed band."""
    half = RAIL_HEAD_WIDTH / 2.0
    ax.axhspan(-half, half, color="0.8", lw=0)
    ax.axhline(0.0, color="k", lw=0.9, ls="-.")
    ax.axhspan(*zoom, color="#c8453a", lw=0)
    ax.plot([0.5, 0.5], zoom, color="#c8453a", lw=3.0, solid_capstyle="butt")
    ax.set_ylim(-half - 6.0, half + 6.0)
    ax.set_xlim(0.0, 1.0)
    ax.set_xticks([])
    ax.set_ylabel("rail head, whole width [mm]\n(+ field side, $-$ gauge side)", fontsize=8)
    ax.set_title("rail head", fontsize=8)
    ax.tick_params(labelsize=8)
    ax.grid(False)


def _contours(ax: plt.Axes, fig: plt.Figure | SubFigure, pdem_ds: xr.Dataset, times: np.ndarray,
              on_bridge: tuple[float, float], zoom: tuple[float, float]) -> None:
    half = RAIL_HEAD_WIDTH / 2.0
    e = pdem_ds["u"].values * _MM
    pdf = pdem_ds["pdf"].values.T / _MM
    top = float(pdf.max())
    levels = np.geomspace(top * 10.0 ** -DECADES, top, 13)
    cs = ax.contourf(pdem_ds["time"].values, e, np.ma.masked_less(pdf, levels[0]),
                     levels=levels, norm=LogNorm(levels[0], top), cmap="viridis")
    fig.colorbar(cs, ax=ax, pad=0.01, label="probability density [mm$^{-1}$]",
                 ticks=10.0 ** np.arange(np.ceil(np.log10(levels[0])), np.log10(top) + 1e-9))
    ax.axhline(0.0, color="k", lw=0.9, ls="-.")
    on_top = ax.get_xaxis_transform()                # x in data, y in axes fractions
    ax.text(pdem_ds["time"].values[0], 0.0, " rail-head centre line", fontsize=8,
            va="bottom")
    for sign, side in ((1.0, "field side"), (-1.0, "gauge side")):
        if zoom[0] < sign * half < zoom[1]:
            ax.axhline(sign * half, color="0.35", lw=1.0)
            ax.axhspan(sign * half, sign * (half + 6.0), color="0.88", lw=0)
            ax.text(pdem_ds["time"].values[-1], sign * (half + 3.0), f"beyond the rail head "
                    f"({side}) ", fontsize=8, ha="right", va="center", color="0.3")
    for mark, t in zip(MARKS, times, strict=True):
        ax.axvline(t, color="k", lw=0.8, ls="--")
        ax.text(t, 0.97, f" {mark}", fontsize=10, fontweight="bold", va="top",
                transform=on_top)
    enter, leave = on_bridge
    ax.annotate("", xy=(enter, 0.06), xytext=(leave, 0.06), xycoords=on_top,
                arrowprops={"arrowstyle": "<->", "color": "0.2", "lw": 0.9})
    ax.text(0.5 * (enter + leave), 0.08, "wheel on the bridge", fontsize=8,
            ha="center", va="bottom", transform=on_top)
    ax.set_ylim(*zoom)
    ax.set_xlim(pdem_ds["time"].values[0], pdem_ds["time"].values[-1])
    ax.set_xlabel("time [s]")
    ax.set_ylabel("contact position e [mm], zoomed\n(+ field side, $-$ gauge side)")
    ax.grid(False)


def _sections(axes: Sequence[plt.Axes], pdem_ds: xr.Dataset, mcm_ds: xr.Dataset,
              samples: np.ndarray, times: np.ndarray, where: Sequence[str]) -> None:
    sections = pdf_sections(pdem_ds, times)
    e = sections["e"].values
    mcm_time = mcm_ds["time"].values
    for ax, mark, t, p, note in zip(axes, MARKS, sections["time"].values, sections.values,
                                    where, strict=True):
        s = samples[:, _nearest(mcm_time, t)] * _MM
        lo, hi = _section_range(e, p, s)
        ax.hist(s, bins=_bin_edges(s, lo, hi), density=True,
                color=_MCM_COLOUR, alpha=0.3, label=f"MCM histogram ({s.size} samples)")
        ax.plot(e, p, **{**_PDEM, "label": f"PDEM ({pdem_ds.sizes['point']} points)"})
        if lo < 0.0 < hi:
            ax.axvline(0.0, color="k", lw=0.8, ls="-.", label="rail-head centre line")
        ax.set_xlim(lo, hi)
        ax.set_title(f"{mark}: t = {t:.3f} s\n{note}", fontsize=9)
        ax.set_xlabel("e [mm]", fontsize=9)
        ax.tick_params(labelsize=8)
    axes[0].set_ylabel("probability density [mm$^{-1}$]", fontsize=9)


def plot_contact_position(pdem_ds: xr.Dataset, mcm_ds: xr.Dataset, mcm_samples: ArrayLike,
                          path: str | Path, *, on_bridge: tuple[float, float],
                          title: str = "") -> Path:
    """Draw the contact position's density evolution and its sections at A-E.

    Parameters
    ----------
    pdem_ds : xarray.Dataset
        Output of :func:`ttbpdem.pdem.pdem_response` for a ``contact_position_on_rail``
        response (in m).
    mcm_ds : xarray.Dataset
        Output of :func:`ttbpdem.mcm.mcm_response` of the same response.
    mcm_samples : array_like, shape (n_samples, n_time)
        The MCM histories, m, on ``mcm_ds``'s times.
    path : path
        PNG file to write.
    on_bridge : (float, float)
        Times, s, at which the wheel reaches and leaves the bridge (:func:`marked_times`).
    title : str
        Figure title.

    Returns
    -------
    pathlib.Path
        ``path``.

    Raises
    ------
    ValueError
        If ``mcm_samples`` does not match ``mcm_ds``, or as :func:`marked_times` and
        :func:`pdf_sections`.
    """
    samples = np.asarray(mcm_samples, dtype=float)
    if samples.shape != (mcm_ds.sizes["point"], mcm_ds.sizes["time"]):
        raise ValueError(f"mcm_samples must have shape ({mcm_ds.sizes['point']}, "
                         f"{mcm_ds.sizes['time']}), got {samples.shape}")
    times = marked_times(pdem_ds["time"].values, on_bridge)
    where = ["subgrade, before the bridge", *["on the bridge"] * 3, "subgrade, after the bridge"]
    style()
    fig = plt.figure(figsize=(13.5, 8.5), layout="constrained")
    upper, lower = fig.subfigures(2, 1, height_ratios=(1.25, 1.0), hspace=0.04)
    head, top = upper.subplots(1, 2, width_ratios=(1, 14))
    zoom = zoom_range(pdem_ds["u"].values * _MM, pdem_ds["pdf"].values / _MM)
    _rail_head(head, zoom)
    _contours(top, upper, pdem_ds, times, on_bridge, zoom)
    for y_head, y_top in ((zoom[1], 1.0), (zoom[0], 0.0)):    # the band, opened up
        upper.add_artist(ConnectionPatch(xyA=(1.0, y_head), coordsA=head.transData,
                                         xyB=(0.0, y_top), coordsB=top.transAxes,
                                         color="#c8453a", lw=0.8))
    upper.suptitle(f"(a) PDF of the contact position on the rail head (PDEM), zoomed to "
                   f"{zoom[0]:.2g} to {zoom[1]:.2g} mm of the {RAIL_HEAD_WIDTH:g} mm head",
                   fontsize=11)
    axes = lower.subplots(1, len(MARKS))
    _sections(axes, pdem_ds, mcm_ds, samples, times, where)
    handles = {label: h for ax in axes for h, label in zip(*ax.get_legend_handles_labels(),
                                                            strict=True)}
    lower.legend(handles.values(), handles.keys(), loc="outside lower center",
                 ncols=len(handles), fontsize=8)
    lower.suptitle("(b) PDF at the times A-E: PDEM against the MCM histogram", fontsize=11)
    if title:
        fig.suptitle(title)
    return save(fig, path)

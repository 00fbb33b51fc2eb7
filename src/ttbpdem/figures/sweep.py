"""Figure of the speed sweep: dynamic coefficient of the mid-span deflection against speed."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import xarray as xr  # noqa: E402

from .style import save, style  # noqa: E402


def plot_speed_sweep(ds: xr.Dataset, path: str | Path) -> Path:
    """Dynamic coefficient and maximum deflection of each span against the train speed,
    with the resonance speeds ``f1 d / i`` marked (like Yu & Mao 2017, Fig. 19)."""
    style()
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(9, 7), sharex=True)
    for span in ds["span"].values:
        sel = ds.sel(span=span)
        ax1.plot(ds["speed"], sel["dynamic_coefficient"], marker="o", ms=3, label=f"span {span}")
        ax2.plot(ds["speed"], 1e3 * sel["max_deflection"], marker="o", ms=3,
                 label=f"span {span}")
        ax2.axhline(1e3 * float(sel["static_deflection"]), color="0.5", ls=":", lw=1)
    for i, v in enumerate(ds.attrs["resonance_speeds_kmh"], start=1):
        if ds["speed"].min() <= v <= ds["speed"].max():
            for ax in (ax1, ax2):
                ax.axvline(v, color="0.6", ls="--", lw=0.8)
            ax1.annotate(f"f1 d/{i}", (v, 1.0), rotation=90, fontsize=8, color="0.4",
                         xytext=(2, 2), textcoords="offset points")
    ax1.set(ylabel="dynamic coefficient (-)", title="Mid-span deflection against train speed "
            "(smooth track)")
    ax2.set(xlabel="train speed (km/h)", ylabel="maximum deflection (mm)")
    ax1.legend(fontsize=8)
    ax2.legend(fontsize=8, title="dotted: static", title_fontsize=8)
    return save(fig, path)


def plot_random_sweep(ds: xr.Dataset, path: str | Path) -> Path:
    """The dynamic coefficient of each span's mid-span deflection on the random track
    against speed (Yu & Mao 2017, Fig. 19): the PDEM mean and upper quantile, the points'
    range shaded, beside the smooth-track curve (wide and grey, under the mean, which it
    nearly equals), with the resonance speeds ``f1 d / i``."""
    style()
    spans = ds["span"].values
    fig, axes = plt.subplots(len(spans), 1, figsize=(9, 2.2 + 2.6 * len(spans)), sharex=True,
                             squeeze=False)
    level = f"{100 * ds.attrs['quantile']:g} %"
    for ax, span in zip(axes[:, 0], spans, strict=True):
        sel = ds.sel(span=span)
        ax.fill_between(ds["speed"], sel["point_min"], sel["point_max"], color="C0", alpha=0.15,
                        lw=0, label="range of the points")
        ax.plot(ds["speed"], sel["smooth"], color="k", lw=2.8, alpha=0.35, label="smooth track")
        ax.plot(ds["speed"], sel["mean"], color="C0", marker="o", ms=3, label="PDEM mean")
        ax.plot(ds["speed"], sel["quantile"], color="C0", ls="--", label=f"PDEM {level} quantile")
        for i, v in enumerate(ds.attrs["resonance_speeds_kmh"], start=1):
            if ds["speed"].min() <= v <= ds["speed"].max():
                ax.axvline(v, color="0.6", ls=":", lw=0.8)
                ax.annotate(f"f1 d/{i}", (v, 0.02), xycoords=ax.get_xaxis_transform(),
                            rotation=90, fontsize=8, color="0.4", xytext=(2, 0),
                            textcoords="offset points")
        ax.set(ylabel=f"span {span}\ndynamic coefficient (-)")
    axes[0, 0].set_title(f"Mid-span deflection against train speed on the random track (Fig. 19; "
                         f"{ds.attrs['n_points']} PDEM points)", fontsize=10)
    axes[0, 0].legend(fontsize=8, ncols=2)
    axes[-1, 0].set(xlabel="train speed (km/h)")
    return save(fig, path)

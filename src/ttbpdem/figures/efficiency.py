"""The efficiency study's figure: PDEM's error against its points beside MCM's against its
samples, on one measure and one reference (:mod:`ttbpdem.efficiency`)."""

from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import xarray as xr

from .style import save, style


def plot_efficiency(ds: xr.Dataset, path: str | Path) -> Path:
    """One panel per response (rows) and moment (columns): MCM's median error with its
    5-95 % band over the subsets drawn and the fitted ``c sqrt(1/m - 1/N)``, and PDEM's
    error at each point count, in % of the reference's peak, on log axes."""
    style()
    names = list(ds["response"].values)
    fig, axes = plt.subplots(len(names), 2, figsize=(10, 2.6 * len(names)), squeeze=False,
                             sharex=True)
    m = ds["mcm_count"].values
    n_ref = int(ds.attrs["n_reference"])
    fine = np.geomspace(min(m.min(), ds["n_points"].values.min()), 0.5 * n_ref, 100)
    for row, name in zip(axes, names, strict=True):
        for ax, moment in zip(row, ("mean", "std"), strict=True):
            err = 100 * ds["mcm_error"].sel(response=name, moment=moment).values
            ax.fill_between(m, *np.percentile(err, [5, 95], axis=1), alpha=0.25, color="C0",
                            label="MCM, 5-95 % of subsets")
            ax.plot(m, np.median(err, axis=1), "o-", color="C0", label="MCM, median")
            c = float(ds["mcm_law"].sel(response=name, moment=moment))
            ax.plot(fine, 100 * c * np.sqrt(1 / fine - 1 / n_ref), "--", color="C0", lw=1,
                    label=r"$c\,\sqrt{1/m - 1/N}$")
            ax.axhline(100 * c / np.sqrt(n_ref), color="0.5", ls=":", lw=1,
                       label=r"reference's own error $c/\sqrt{N}$")
            ax.plot(ds["n_points"].values,
                    100 * ds["pdem_error"].sel(response=name, moment=moment).values, "s-",
                    color="C3", label="PDEM")
            ax.set(xscale="log", yscale="log", title=f"{name}: {moment}",
                   ylabel="largest deviation, % of peak")
    for ax in axes[-1]:
        ax.set_xlabel(f"points (PDEM) or samples (MCM); reference: {n_ref} MCM samples")
    axes[0, 0].legend(fontsize=7)
    return save(fig, path)

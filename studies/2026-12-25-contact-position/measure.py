"""Why the contact position on the rail head hardly moves (issue 21, Figs. 14-15): the
contact tables and 60 Monte Carlo samples of the default case on four profile pairs.

Run from the repository root after the default run (it reads results/mcm_irregularities.nc):
    python studies/2026-12-25-contact-position/measure.py
Writes geometry.csv (the tables: where the contact sits on the rail, on the wheel, against
the wheelset's lateral shift) and samples.csv (the samples' spreads over the samples that
ran, and how many failed and why) beside this file.
"""

from __future__ import annotations

import copy
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd
import xarray as xr

from ttbpdem import layout
from ttbpdem.batch import (
    attempt_samples,
    map_samples,
    sample_args,
    sample_groups,
    samples_dataset,
)
from ttbpdem.config import load_config
from ttbpdem.contact.table import contact_table
from ttbpdem.models import build

HERE = Path(__file__).resolve().parent
PAIRS = {"lma/chn60 1:40 (default)": ("lma", "chn60", None),
         "lma/chn60 1:20": ("lma", "chn60", 0.05),
         "s1002/uic60 1:40": ("s1002", "uic60", None),
         "s1002/uic60 1:20": ("s1002", "uic60", 0.05)}
SHIFTS_MM = (1.0, 2.0, 3.0, 4.0, 6.0)


def geometry_rows(name: str, table: xr.Dataset) -> list[dict]:
    """Contact position on the rail and on the wheel (left wheel, yaw 0) against the shift."""
    t = table.isel(yaw=0).sel(side="left")
    y = t["lateral_shift"].values
    rail = t["contact_position_on_rail"].values
    i0 = int(np.argmin(np.abs(y)))
    rows = [{"pair": name, "shift_mm": 0.0, "rail_min_mm": 1e3 * rail[i0],
             "rail_max_mm": 1e3 * rail[i0],
             "wheel_min_mm": 1e3 * float(t["contact_position_on_wheel"][i0]),
             "wheel_max_mm": 1e3 * float(t["contact_position_on_wheel"][i0]),
             "contact_angle_rad": float(t["contact_angle"][i0])}]
    for s in SHIFTS_MM:
        inside = np.abs(y) <= s * 1e-3 + 1e-12
        rail = 1e3 * t["contact_position_on_rail"].values[inside]
        wheel = 1e3 * t["contact_position_on_wheel"].values[inside]
        rows.append({"pair": name, "shift_mm": s,
                     "rail_min_mm": rail.min(), "rail_max_mm": rail.max(),
                     "wheel_min_mm": wheel.min(), "wheel_max_mm": wheel.max()})
    return rows


def sample_row(name: str, config: dict, ds: xr.Dataset) -> dict:
    """The 1-99 % range over the samples and the bridge crossing of the first wheel's
    contact position on the rail, its wheelset's lateral shift and the position on the
    wheel (the table at that shift)."""
    t0 = layout.wheelset_time(config, 1, 1, 0.0)
    t1 = layout.wheelset_time(config, 1, 1, layout.bridge_length(config))
    on = ds.sel(time=slice(t0, t1))
    rail = 1e3 * on["contact_position_on_rail"].sel(vehicle=1, wheelset=1, side="left").values
    shift = 1e3 * on["wheelset_lateral_displacement"].sel(vehicle=1, wheelset=1).values
    table = ds.attrs["table"]
    wheel = np.interp(shift * 1e-3, table["lateral_shift"].values,
                      1e3 * table.isel(yaw=0).sel(side="left")["contact_position_on_wheel"].values)
    row = {"pair": name, "samples": ds.sizes["point"]}
    for label, v in (("rail", rail), ("shift", shift), ("wheel", wheel)):
        lo, hi = np.percentile(v, [1, 99])
        row.update({f"{label}_p01_mm": lo, f"{label}_p99_mm": hi, f"{label}_std_mm": v.std()})
    return row


def main(n_samples: int = 60) -> None:
    base = load_config(Path("config/config.yaml"))
    irr = xr.open_dataset("results/mcm_irregularities.nc").isel(point=slice(0, n_samples)).load()
    geometry, samples = [], []
    for name, (wheel, rail, cant) in PAIRS.items():
        cfg = copy.deepcopy(base)
        cfg["contact"].update({"wheel_profile": wheel, "rail_profile": rail, "rail_cant": cant})
        cfg = load_config(Path("config/config.yaml"), overrides={"contact": cfg["contact"]})
        start = time.perf_counter()
        table = contact_table(cfg["contact"])
        geometry += geometry_rows(name, table)
        try:
            model = build(cfg, table)
        except ValueError as err:           # reported, not hidden: its row says so
            samples.append({"pair": name, "samples": 0, "failed": n_samples, "why": str(err)})
        else:
            point, args = sample_args(cfg, irr)
            out = [r for group in map_samples(attempt_samples, model,
                                              sample_groups(args, 1), threads=2)
                   for r in group]
            failed = [p for p, r in zip(point, out, strict=True) if isinstance(r, str)]
            good = [r for r in out if not isinstance(r, str)]
            why = "; ".join(sorted({out[p].split(" at step")[0] for p in failed}))
            row = {"pair": name, "samples": 0}
            if good:
                ds = samples_dataset(good, np.arange(len(good)), "spatial")
                ds.attrs["table"] = table
                row = sample_row(name, cfg, ds)
            samples.append({**row, "failed": len(failed), "why": why})
        print(f"{name}: {time.perf_counter() - start:.0f} s", file=sys.stderr)
    pd.DataFrame(geometry).round(4).to_csv(HERE / "geometry.csv", index=False)
    pd.DataFrame(samples).round(4).to_csv(HERE / "samples.csv", index=False)
    print(pd.DataFrame(geometry).round(3).to_string(), pd.DataFrame(samples).round(3).to_string(),
          sep="\n\n")


if __name__ == "__main__":
    main()

"""PDEM point sets in the spatial model's dimension count, against Monte Carlo.

What it measures
----------------
Four irregularity components (vertical profile, cross level, alignment, gauge) with
``N`` harmonics each make ``8 N`` dimensions: 40 for ``N = 5`` (the paper's spatial
case, ``config/paper.yaml``) and 80 for ``N = 10``. For each dimension count and each
PDEM point set -- a lattice the package offers (``points.lattice``: ``cbc``,
``korobov``, ``adapted``) at the paper's ``n = 400`` and at the next primes -- the
script runs the spatial model at every point and compares PDEM's statistics with an
MCM reference of plain random samples (``points.mcm.method: random``) of the same
case, in the measure :func:`ttbpdem.compare.compare` uses:

* mean: ``max_t |m_PDEM - m_MCM| / max_t |m_MCM|``; std: ``max_t |s_PDEM - s_MCM| /
  max_t s_MCM`` (PDEM's moments from its GDEE density, :func:`ttbpdem.pdem.pdem_response`
  with the config's ``pdem`` settings), next to MCM's own 95 % bootstrap bound in the same
  measure (:func:`ttbpdem.mcm.sampling_error`);
* the extreme value over the run (``responses.NAME.peak``): the mean and std of PDEM's
  extreme-value density (:func:`ttbpdem.pdem.extreme_density`) against the MCM peaks'
  sample mean and std, relative to the MCM value, with the bootstrap bound of those;
* the same deviations for the points' own weighted sample moments (``sample_*``), which
  separate the point set's quadrature error from the GDEE's diffusion.

A Korobov set with ``n = 400`` is refused in 40 and 80 dimensions (at most 20 distinct
columns, Carmichael ``lambda(400) = 20``); ``adapted`` at ``n = 400`` with
``points.n_candidates: 0`` has no candidate at all. Refusals are recorded, not fatal.

The case
--------
The default (``config/config.yaml``) cut down to about 0.29 s a sample on
one core: one tractor at 250 km/h over one 32 m span of the vertical girder
(``bridge.spatial.enabled: false``; the lateral responses of interest are the
vehicle's and the wheel/rail contact's, which the 3D bridge changes little and which
cost twice as much on it), 30 m approach (the 20 m lateral ramp inside it),
``chinese_high_speed`` spectrum, ``contact_tolerance`` 1e-6, the exact solver. Responses: car-body
lateral acceleration, wheel/rail lateral force, contact position on the rail, Q/P
(wheelset 1 left) and the lateral displacement of wheelset 1.

How to run
----------
``python benchmarks/point_set_study.py [--harmonics 5 10] [--sets cbc:400 ...]
[--mcm-samples 2000] [--out results/point_set_study]``. Each sample set is simulated
serially on one core (``ttbpdem.batch.SINGLE_THREAD_ENV``) and cached as
``OUT/samples_d{dims}_{lattice}{n}.nc`` (``..._mcm{N}.nc`` for MCM), so an interrupted
run resumes and ``--analyse`` alone rebuilds the tables: ``OUT/point_set_study.csv``
(tidy, one row per dims x set x response x quantity), ``OUT/point_set_study.nc``
(the same on ``(dims, point_set, response)`` axes) and ``OUT/point_sets.csv`` (per set:
the lattice's discrepancy, SHF quadrature error, generating and simulation time, or
why it was refused).

Machine and time
----------------
A 2-core VM shared with another engineer's job, one core used, the package at commit
4514f3a (run with ``PYTHONPATH`` on a ``git archive`` of it: the working tree held
someone else's unfinished model edits). 0.29 s a sample alone, 0.31-0.34 s beside the
other job. Run as ``--harmonics 5 --sets cbc:400 korobov:400 adapted:400 korobov:401
cbc:401 adapted:401 korobov:409``, then ``--harmonics 10 --sets cbc:400 korobov:400
korobov:401 adapted:401 korobov:409``, then the 16-dims run below, then ``--harmonics 2 5
10 --analyse``. 40 dims: MCM 2000 samples 633 s, each PDEM set 117-146 s plus its lattice
(CBC 26 s for ``n = 400``, 92 s for 401; Korobov 2 s; adapted 8 s); 80 dims: MCM 627 s,
CBC 400 85 s, the sets 125-140 s; 16 dims (``--harmonics 2 --sets cbc:101 korobov:101
adapted:101 --mcm-samples 1000``) 307 s + 3 x 32 s. In all 57 min.

Results
-------
Largest deviation over the run of PDEM's std from MCM's, % of MCM's peak std; MCM's own
95 % bound in the last row of each block; ``random n``: the mean over 5 disjoint blocks of
``n`` MCM samples taken as an equal-weight set, against the others::

    dims  point set      car-body lat. acc.  lat. force   Q/P  wheelset lat.  contact pos.
      16  cbc 101                      11.7        51.9  52.4           20.8         157.8
      16  korobov 101                  11.3        40.0  40.1           13.2          90.3
      16  adapted 101                   6.2        10.9  11.0            6.0          88.0
      16  random 101                   14.0        13.8  13.9           14.9          95.7
      16  MCM 1000 bound                6.6         5.4   5.5            5.9          54.0
      40  cbc 400                       5.0         3.9   3.8            3.6          69.4
      40  cbc 401                       4.3         5.6   5.2            3.0          54.9
      40  korobov 401                   7.5        13.1  13.4            3.1          56.1
      40  korobov 409                   5.6        13.0  12.8            5.1          53.5
      40  adapted 401                   3.8         3.4   3.7            3.2          52.2
      40  random 400                    6.2         7.2   7.2            6.6          58.1
      40  MCM 2000 bound                4.1         3.6   3.6            3.9          39.3
      80  cbc 400                       3.6         8.4   8.4            3.8          34.8
      80  korobov 401                   3.1         5.1   4.8            3.5          52.8
      80  korobov 409                   2.8         5.0   5.5            2.7          33.5
      80  adapted 401                   3.6         4.5   5.4            2.3          84.7
      80  random 400                    7.1         8.6   8.7            6.4          59.0
      80  MCM 2000 bound                4.1         4.5   4.5            4.1          39.2

Refused: ``korobov`` and ``adapted`` (``n_candidates: 0``) at ``n = 400`` in 40 and 80
dims. The mean of the lateral force and Q/P: 7.2-8.1 % for every lattice in 40 and 80
dims (MCM's bound 11 %, random 400 points 23 %); the car body's and wheelset's lateral
means are near zero, so that ratio says nothing. The extreme value's mean: within 2.3 %
(1.6 % with 400 points) for every set and response but the contact position (MCM's bound
0.4-2.6 %), its std within 7.5 %. The contact position is not resolved by any set of
this size, random points included: 99 % of the samples keep it within 0.05 mm, 1 % jump
about 1 mm across the rail head, so its std rests on some 20 of 2000 samples. The
points' own weighted std differs from the GDEE's by < 0.5 points (contact position
< 4.5): the error is the point set's. Full tables: ``OUT/point_set_study.csv``,
``OUT/table.txt``.
"""

from __future__ import annotations

import argparse
import os
import time
import traceback
from pathlib import Path

from ttbpdem.batch import SINGLE_THREAD_ENV

os.environ.update(SINGLE_THREAD_ENV)  # before numpy / numba start their thread pools

import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
import xarray as xr  # noqa: E402

from ttbpdem import stages  # noqa: E402
from ttbpdem.batch import samples_dataset  # noqa: E402
from ttbpdem.compare import compare  # noqa: E402
from ttbpdem.config import load_config  # noqa: E402
from ttbpdem.mcm import mcm_response, sampling_error  # noqa: E402
from ttbpdem.models import build, get  # noqa: E402
from ttbpdem.pdem import density_moments, pdem_response  # noqa: E402

BASE = ("config/config.yaml",)
RESPONSES = {
    "carbody1_lateral_acceleration": {"variable": "carbody_lateral_acceleration", "vehicle": 1},
    "wheel1_left_lateral_force": {"variable": "wheel_rail_lateral_force", "vehicle": 1,
                                  "wheelset": 1, "side": "left"},
    "wheel1_left_contact_position": {"variable": "contact_position_on_rail", "vehicle": 1,
                                     "wheelset": 1, "side": "left"},
    "wheel1_left_derailment": {"variable": "derailment_coefficient", "vehicle": 1,
                               "wheelset": 1, "side": "left"},
    "wheelset1_lateral": {"variable": "wheelset_lateral_displacement", "vehicle": 1,
                          "wheelset": 1},
}
DEFAULT_SETS = ("cbc:400", "korobov:400", "adapted:400", "cbc:401", "korobov:401",
                "adapted:401", "korobov:409")
CHUNK = 50  # samples stacked into one Dataset before the responses are picked out


def case_config(n_harmonics: int, lattice: str = "cbc", n_points: int = 401,
                mcm_samples: int = 2000) -> dict:
    """The study's case (module docstring) with ``n_harmonics`` per component and the
    given PDEM point set, validated with the schema's defaults."""
    base = load_config(*BASE)
    responses = {name: None for name in base["responses"]}   # drop the 2-car responses
    responses.update(RESPONSES)
    overrides = {
        "train": {"composition": ["tractor"]},
        "bridge": {"n_spans": 1, "spatial": {"enabled": False}},
        "simulation": {"start_before_bridge": 30.0, "solver": "exact"},  # as measured
        "irregularity": {"n_harmonics": n_harmonics},
        # torus cells: P = 1/n exactly; the auxiliary sample is only a check, keep it small
        "points": {"lattice": lattice, "n_points": n_points, "voronoi_samples": 4000,
                   "mcm": {"n_samples": mcm_samples, "method": "random"}},
        "responses": responses,
    }
    return load_config(*BASE, overrides=overrides)


def simulate_responses(config: dict, point_ds: xr.Dataset, table: xr.Dataset,
                       label: str) -> xr.Dataset:
    """The configured responses at every point of ``point_ds``, on one core."""
    irr = stages.irregularities(config, point_ds)
    module = get(config["simulation"]["model"])
    model = build(config, table)
    x = irr["x"].values
    n = irr.sizes["point"]
    parts, failed = [], []
    start = time.perf_counter()
    for lo in range(0, n, CHUNK):
        idx = np.arange(lo, min(lo + CHUNK, n))
        results, kept = [], []
        for i in idx:
            try:
                results.append(module.simulate(model, x, {name: irr[name].values[i]
                                                          for name in module.irregularities}))
                kept.append(i)
            except Exception as err:  # noqa: BLE001 - reported, the sample left out
                failed.append(int(i))
                print(f"  {label}: sample {i} failed: {type(err).__name__}: {err}",
                      flush=True)
        if not results:
            continue
        ds = samples_dataset(results, np.array(kept), config["simulation"]["model"])
        parts.append(xr.Dataset({name: stages.select_response(ds, spec).drop_vars(
            [c for c in ("vehicle", "wheelset", "side", "span") if c in ds.coords],
            errors="ignore") for name, spec in config["responses"].items()}))
        done = idx[-1] + 1
        elapsed = time.perf_counter() - start
        print(f"  {label}: {done}/{n} samples, {elapsed / done:.3f} s each", flush=True)
    out = xr.concat(parts, dim="point")
    prob = point_ds["probability"].sel(point=out["point"])
    out["probability"] = prob / prob.sum()   # failed samples left out, the rest renormalised
    out.attrs.update({"simulation_wall_time_s": time.perf_counter() - start,
                      "n_samples": n, "n_failed": len(failed),
                      "failed_points": " ".join(map(str, failed))})
    return out


def point_set_record(ds: xr.Dataset) -> dict:
    keys = ("discrepancy", "discrepancy_of_random_set", "shf_quadrature_error",
            "shf_quadrature_error_of_random_set", "selection_merit", "wall_time_s")
    return {k: float(ds.attrs[k]) for k in keys if k in ds.attrs}


def run_set(out: Path, n_harmonics: int, lattice: str, n: int, table: xr.Dataset,
            mcm_samples: int) -> dict:
    """Simulate one PDEM point set (cached); its record for ``point_sets.csv``."""
    dims = 8 * n_harmonics
    path = out / f"samples_d{dims}_{lattice}{n}.nc"
    record = {"dims": dims, "lattice": lattice, "n_points": n, "file": path.name}
    if path.exists():
        with xr.open_dataset(path) as ds:
            record.update({k: v for k, v in ds.attrs.items()
                           if isinstance(v, (int, float, np.number))})
        record["status"] = "ok"
        return record
    try:
        config = case_config(n_harmonics, lattice, n, mcm_samples)
        start = time.perf_counter()
        point_ds = stages.point_set(config)
        gen = time.perf_counter() - start
    except Exception as err:  # noqa: BLE001 - a refused lattice is a result
        record.update({"status": "refused", "reason": str(err).replace("\n", " ")})
        print(f"d{dims} {lattice}:{n} refused: {err}", flush=True)
        return record
    print(f"d{dims} {lattice}:{n}: point set in {gen:.1f} s, "
          f"CD {point_ds.attrs['discrepancy']:.4g}", flush=True)
    ds = simulate_responses(config, point_ds, table, f"d{dims} {lattice}:{n}")
    ds.attrs.update(point_set_record(point_ds))
    ds.attrs["generation_wall_time_s"] = gen
    ds.attrs["generating_vector"] = " ".join(str(int(h)) for h in
                                             point_ds["generating_vector"].values)
    ds.to_netcdf(path)
    record.update({k: v for k, v in ds.attrs.items() if isinstance(v, (int, float))})
    record["status"] = "ok"
    return record


def run_mcm(out: Path, n_harmonics: int, table: xr.Dataset, mcm_samples: int) -> Path:
    dims = 8 * n_harmonics
    path = out / f"samples_d{dims}_mcm{mcm_samples}.nc"
    if not path.exists():
        config = case_config(n_harmonics, mcm_samples=mcm_samples)
        ds = simulate_responses(config, stages.mcm_point_set(config), table,
                                f"d{dims} MCM {mcm_samples}")
        ds.to_netcdf(path)
    return path


def _extreme_stats(peaks: np.ndarray) -> tuple[float, float, float, float]:
    """Mean, std of MCM peaks and the bootstrap bounds of their relative errors."""
    mean_err, std_err = sampling_error(peaks[:, None])
    return float(peaks.mean()), float(peaks.std()), mean_err, std_err


def _statistics(config: dict, name: str, spec: dict, pdem: xr.Dataset, mcm: xr.Dataset
                ) -> tuple[xr.Dataset, xr.Dataset]:
    """PDEM and MCM statistics of one response, called as the ``pdem`` and ``mcm``
    stages call them (:func:`ttbpdem.stages.pdem_stage`, :func:`~ttbpdem.stages.mcm_stage`)."""
    sec = config["pdem"]
    p, m = pdem[name].transpose("point", "time"), mcm[name].transpose("point", "time")
    long_name = p.attrs.get("long_name", name)
    p_ds = pdem_response(p.values, p["time"].values, pdem["probability"].values, name=name,
                         units=p.attrs["units"], long_name=long_name, peak=spec["peak"],
                         **sec)
    m_ds = mcm_response(m.values, m["time"].values, name=name, units=m.attrs["units"],
                        long_name=long_name, n_cells=sec["n_cells"],
                        grid_margin=sec["grid_margin"], extreme_cells=sec["extreme_cells"],
                        bandwidth=config["mcm"]["kde_bandwidth"], peak=spec["peak"])
    return p_ds, m_ds


def _deviations(config: dict, pdem: xr.Dataset, mcm: xr.Dataset) -> dict[str, dict]:
    """Per response: PDEM's (``pdem``: points with ``probability``) deviations from MCM
    (``mcm``) and MCM's own bounds, in :func:`ttbpdem.compare.compare`'s measure."""
    result = {}
    for name in RESPONSES:
        spec = config["responses"][name]
        p_ds, m_ds = _statistics(config, name, spec, pdem, mcm)
        cmp = compare(p_ds, m_ds)
        # the points' own weighted moments, same measure
        m_mean, m_std = m_ds["mean"].values, m_ds["std"].values
        s_mean = np.max(np.abs(p_ds["sample_mean"].values - m_mean)) / np.max(np.abs(m_mean))
        s_std = np.max(np.abs(p_ds["sample_std"].values - m_std)) / np.max(m_std)
        _, e_mean, e_std = density_moments(p_ds["extreme_pdf"].values, p_ds["extreme"].values)
        pk_mean, pk_std, pk_mean_err, pk_std_err = _extreme_stats(m_ds["peak"].values)
        w = p_ds["probability"].values
        pk = p_ds["peak"].values
        pk_smean = float(w @ pk)
        pk_sstd = float(np.sqrt(w @ (pk - pk_smean) ** 2))
        result[name] = {
            "mean_dev": float(cmp["mean_max_rel_deviation"]),
            "std_dev": float(cmp["std_max_rel_deviation"]),
            "mcm_mean_bound": float(cmp["mcm_mean_sampling_error"]),
            "mcm_std_bound": float(cmp["mcm_std_sampling_error"]),
            "sample_mean_dev": float(s_mean),
            "sample_std_dev": float(s_std),
            "pdf_l1_mean": float(cmp["pdf_l1_mean"]),
            "extreme_mean_dev": abs(float(e_mean) - pk_mean) / abs(pk_mean),
            "extreme_std_dev": abs(float(e_std) - pk_std) / pk_std,
            "extreme_sample_mean_dev": abs(pk_smean - pk_mean) / abs(pk_mean),
            "extreme_sample_std_dev": abs(pk_sstd - pk_std) / pk_std,
            "mcm_extreme_mean_bound": pk_mean_err,
            "mcm_extreme_std_bound": pk_std_err,
            "mcm_extreme_mean": pk_mean,
            "mcm_extreme_std": pk_std,
            "mcm_max_abs_mean": float(np.max(np.abs(m_mean))),
            "mcm_max_std": float(np.max(m_std)),
            "n_reference": int(mcm.sizes["point"]),
        }
    return result


def analyse(out: Path, harmonics: list[int], random_blocks: int = 5) -> pd.DataFrame:
    """Compare every cached PDEM set with its dimension's MCM reference (the largest
    ``samples_d{dims}_mcm{N}.nc``).

    Baseline ``random{n}``: ``random_blocks`` disjoint blocks of ``n`` MCM samples (``n``
    the smallest PDEM set of that dimension count), each taken as an equal-weight PDEM
    point set (same GDEE) against the other samples; the mean over the blocks (and
    ``random{n}_max``, the largest) is what plain random points of that count give.
    """
    rows = []

    def add(dims: int, label: str, devs: dict[str, dict], n_mcm: int) -> None:
        for name, values in devs.items():
            for quantity, value in values.items():
                rows.append({"dims": dims, "point_set": label, "response": name,
                             "quantity": quantity, "value": value,
                             "units": "1" if quantity.endswith(("dev", "bound"))
                             or quantity == "n_reference" else "response's",
                             "n_mcm": n_mcm})

    for nh in harmonics:
        dims = 8 * nh
        refs = sorted(out.glob(f"samples_d{dims}_mcm*.nc"),
                      key=lambda p: int(p.stem.rsplit("mcm", 1)[1]))
        if not refs:
            print(f"no MCM reference samples_d{dims}_mcm*.nc: d{dims} skipped")
            continue
        mcm = xr.load_dataset(refs[-1])
        n_mcm = mcm.sizes["point"]
        config = case_config(nh, mcm_samples=n_mcm)
        sizes = []
        for ppath in sorted(out.glob(f"samples_d{dims}_*.nc")):
            if "_mcm" in ppath.name:
                continue
            label = ppath.stem.split("_", 2)[2]
            pdem = xr.load_dataset(ppath)
            sizes.append(pdem.sizes["point"])
            add(dims, label, _deviations(config, pdem, mcm), n_mcm)
        block = min(sizes, default=400)
        n = mcm.sizes["point"]
        blocks = []
        for b in range(min(random_blocks, n // block - 1)):
            inside = np.zeros(n, dtype=bool)
            inside[b * block:(b + 1) * block] = True
            sub = mcm.isel(point=inside)
            sub["probability"] = xr.full_like(sub["probability"], 1.0 / block)
            blocks.append(_deviations(config, sub, mcm.isel(point=~inside)))
        if blocks:
            for how, reduce in (("", np.mean), ("_max", np.max)):
                add(dims, f"random{block}{how}",
                    {name: {q: float(reduce([d[name][q] for d in blocks]))
                            for q in blocks[0][name]} for name in RESPONSES}, n_mcm)
    frame = pd.DataFrame(rows)
    if frame.empty:
        return frame
    frame.to_csv(out / "point_set_study.csv", index=False)
    cube = frame.set_index(["dims", "point_set", "response", "quantity"])["value"].to_xarray()
    ds = cube.to_dataset(dim="quantity")
    ds.attrs.update({"title": "PDEM point sets against MCM (benchmarks/point_set_study.py)",
                     "measure": "max_t |PDEM - MCM| / max_t |MCM| (compare's); extreme: "
                                "|PDEM - MCM| / MCM of the extreme value's mean and std"})
    ds.to_netcdf(out / "point_set_study.nc")
    return frame


def table(frame: pd.DataFrame) -> str:
    """The summary table: deviations in % next to MCM's bounds."""
    short = {"carbody1_lateral_acceleration": "car-body lat. acc.",
             "wheel1_left_lateral_force": "lateral force",
             "wheel1_left_contact_position": "contact position",
             "wheel1_left_derailment": "Q/P", "wheelset1_lateral": "wheelset lat."}
    wide = frame.pivot_table(index=["dims", "point_set", "response"], columns="quantity",
                             values="value")
    lines = ["dims  point set     response            mean %  std %  (sample std %)  "
             "ext.mean %  ext.std %   MCM bound mean/std/ext.std %"]
    for (dims, label, resp), r in wide.iterrows():
        lines.append(
            f"{dims:4d}  {label:12s}  {short.get(resp, resp):18s}  {100 * r.mean_dev:6.1f} "
            f"{100 * r.std_dev:6.1f}  ({100 * r.sample_std_dev:5.1f})        "
            f"{100 * r.extreme_mean_dev:6.1f}     {100 * r.extreme_std_dev:6.1f}     "
            f"{100 * r.mcm_mean_bound:4.1f}/{100 * r.mcm_std_bound:4.1f}/"
            f"{100 * r.mcm_extreme_std_bound:4.1f}")
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--harmonics", type=int, nargs="+", default=[5, 10],
                        help="harmonics per component (dims = 8 x this)")
    parser.add_argument("--sets", nargs="+", default=list(DEFAULT_SETS),
                        help="PDEM point sets as LATTICE:N")
    parser.add_argument("--mcm-samples", type=int, default=2000)
    parser.add_argument("--out", default="results/point_set_study")
    parser.add_argument("--analyse", action="store_true", help="only the tables, from the cache")
    args = parser.parse_args()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    import ttbpdem

    print(f"ttbpdem from {Path(ttbpdem.__file__).parent}", flush=True)
    if not args.analyse:
        from ttbpdem.contact.table import contact_table

        table_ds = contact_table(case_config(args.harmonics[0])["contact"])
        records = []
        sets_path = out / "point_sets.csv"
        old = pd.read_csv(sets_path) if sets_path.exists() else pd.DataFrame()
        for nh in args.harmonics:
            start = time.perf_counter()
            run_mcm(out, nh, table_ds, args.mcm_samples)
            print(f"d{8 * nh} MCM: {time.perf_counter() - start:.0f} s", flush=True)
            for item in args.sets:
                lattice, n = item.split(":")
                try:
                    records.append(run_set(out, nh, lattice, int(n), table_ds,
                                           args.mcm_samples))
                except Exception:  # noqa: BLE001 - keep the other sets going
                    traceback.print_exc()
                    records.append({"dims": 8 * nh, "lattice": lattice, "n_points": int(n),
                                    "status": "failed"})
                new = pd.DataFrame(records)
                keep = old
                if not old.empty:
                    key = old[["dims", "lattice", "n_points"]].apply(tuple, axis=1)
                    done = set(new[["dims", "lattice", "n_points"]].apply(tuple, axis=1))
                    keep = old[~key.isin(done)]
                pd.concat([keep, new], ignore_index=True).to_csv(sets_path, index=False)
    frame = analyse(out, args.harmonics)
    if not frame.empty:
        text = table(frame)
        (out / "table.txt").write_text(text + "\n")
        print(text)


if __name__ == "__main__":
    main()

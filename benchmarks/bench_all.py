"""Side-by-side benchmarks, one process, one run (issue 11: the fair benchmark).

    python benchmarks/bench_all.py [--quick] [--no-workflow] [--out results/benchmarks]

B1 single pluck: v_p = 24, w_d = 3, t in [0, contact + 450] from first contact, 4501 samples,
   gamma = 0 and 0.01. Work-precision sweep over the tolerances TOLS for plectrum rk/taylor,
   heyoka (``pars`` and constant-folded, see heyoka_pluck.py) and scipy DOP853/RK45
   (scipy_pluck.py); single points for plectrum exact and mdtm (gamma = 0). Error =
   max |x - x_ref| on the samples, x_ref = plectrum rk at rtol 1e-14, atol 1e-16 (REF_TOL).
   Summary-only plucks (no samples): plectrum taylor n_samples=2, exact (exact.sweep of one
   cell, single_pluck), heyoka propagate_until with impulse and load-energy quadratures.
   Equal-error table: each contender's time interpolated (log-log) to error 1e-10.
B2 periodic: omega = 0.05, 20 revolutions, both zones, plectrum vs heyoka with events vs scipy;
   and 30 revolutions (rising) with no samples but the two ends (the issue's target case).
B3 sweep: plucks per second, exact.sweep vs per-pluck drivers and heyoka per pluck.
B5 periodic batch: cells x revolutions per second per core, if the library has the batch API.
B4 workflow: cold snakemake run (fresh results and numba cache), warm (fresh results), no-op.

Times (``median_s``) are medians of the CPU time of warm runs, contenders interleaved round
by round (timing.py; ``wall_s`` = the wall-clock medians, inflated on a loaded machine); JIT
compile/build times are separate columns. Ratios (``*_ratio`` = contender time / other time)
are computed from times of the same run. Writes b1.csv, b1_summary.csv, b1_equal_error.csv,
b2.csv, b3.csv, b4.csv, b5.csv, reference.csv and work_precision.png/pdf under --out.
"""

from __future__ import annotations

import argparse
import math
import os
import platform
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

os.environ.setdefault("NUMBA_NUM_THREADS", "1")  # per-pluck figures are single-thread

import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

import plectrum  # noqa: E402
import plectrum.batch  # noqa: E402
from plectrum.kernels import exact  # noqa: E402
from plectrum.kernels.contact import geometric_separation_time, zone_passes  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
import scipy_pluck  # noqa: E402
from heyoka_pluck import HeyokaPeriodic, HeyokaPluck  # noqa: E402
from timing import interleaved, once, rounds_for  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
SPEED, W_D, T_FREE, N_SAMPLES = 24.0, 3.0, 450.0, 4501
TOLS = (1e-6, 1e-8, 1e-10, 1e-12, 1e-14)
HEYOKA_TOLS = (*TOLS, 1e-15)
REF_TOL = 1e-14  # rk at 1e-13 is 1.9e-10 off at gamma = 0.01 (reference.csv)
EQUAL_ERROR = 1e-10
ATOL_RATIO = 1e-2  # atol = rtol * ATOL_RATIO for plectrum and scipy


def b1_params(gamma):
    base = plectrum.baseline(w_d=W_D, gamma=gamma).with_speed(SPEED).replace(phi0=0.0)
    t_end = geometric_separation_time(base) + T_FREE
    return base, t_end, np.linspace(0.0, t_end, N_SAMPLES)


def _plectrum(base, t_end, method, tol, n=N_SAMPLES):
    def run():
        return plectrum.single_pluck(base, t_end=t_end, n_samples=n, method=method, rtol=tol,
                                     atol=tol * ATOL_RATIO)
    return run


def _x(res):
    return res.series["x"].to_numpy()


def _summary_of(res):
    return res.release_state[0], res.release_state[1], float(res.series["x"].iloc[-1])


# --- B1 ----------------------------------------------------------------------------------------


def b1(quick):
    sampled, summary, refs = [], [], []
    for gamma in (0.0, 0.01):
        a, b, r = b1_problem(gamma, quick)
        sampled += a
        summary += b
        refs += r
    return pd.DataFrame(sampled), pd.DataFrame(summary), pd.DataFrame(refs)


def b1_problem(gamma, quick):
    base, t_end, t_eval = b1_params(gamma)
    problem = f"B1 gamma={gamma:g}"
    ref_res = _plectrum(base, t_end, "rk", REF_TOL)()
    ref = _x(ref_res)
    ref_sum = np.array(_summary_of(ref_res))
    rows, srows = [], []
    builds = {}

    def heyoka(tol, variant, quad=False):
        key = (tol, variant, quad)
        if key not in builds:
            builds[key] = HeyokaPluck(base, tol, variant, quadratures=quad)
        return builds[key]

    def err(x):
        return float(np.max(np.abs(np.asarray(x) - ref)))

    def serr(vals):  # release x, v and x(t_end), or the first of them given
        vals = np.asarray(vals, dtype=float)
        return float(np.max(np.abs(vals - ref_sum[:len(vals)])))

    for tol in HEYOKA_TOLS:
        fns, errs, build = {}, {}, {}
        if tol in TOLS:
            for m in ("taylor", "rk"):
                if m == "rk" and tol < 1e-12:
                    continue  # rk at 1e-14 is the reference
                fns[f"plectrum {m}"] = _plectrum(base, t_end, m, tol)
                errs[f"plectrum {m}"] = err(_x(fns[f"plectrum {m}"]()))
        for variant in ("pars", "const"):
            name = f"heyoka {variant}"
            h = heyoka(tol, variant)
            fns[name] = lambda h=h: h.series(base, t_eval)
            errs[name] = err(fns[name]()[0])
            build[name] = h.build_s
        wall = {}
        med = interleaved(fns, 5 if quick else 21, wall)
        for name, t in med.items():
            rows.append({"problem": problem, "method": name, "tolerance": tol,
                         "error": errs[name], "median_s": t, "wall_s": wall[name],
                         "build_s": build.get(name, np.nan),
                         "heyoka_pars_ratio": t / med["heyoka pars"],
                         "heyoka_const_ratio": t / med["heyoka const"]})
        # summary only: no samples but the two ends (plectrum) / propagate_until (heyoka)
        sfns, serrs, sbuild = {}, {}, {}
        if tol in TOLS:
            sfns["plectrum taylor"] = _plectrum(base, t_end, "taylor", tol, n=2)
            serrs["plectrum taylor"] = serr(_summary_of(sfns["plectrum taylor"]()))
        for variant in ("pars", "const"):
            name = f"heyoka {variant}"
            h = heyoka(tol, variant, quad=True)
            sfns[name] = lambda h=h: h.summary(base, t_end)
            _, rel, fin = sfns[name]()
            serrs[name] = serr((rel[0], rel[1], fin[0]))
            sbuild[name] = h.build_s
        wall = {}
        med = interleaved(sfns, 5 if quick else 31, wall)
        for name, t in med.items():
            srows.append({"problem": problem + " summary", "method": name, "tolerance": tol,
                          "error": serrs[name], "median_s": t, "wall_s": wall[name],
                          "build_s": sbuild.get(name, np.nan),
                          "heyoka_pars_ratio": t / med["heyoka pars"],
                          "heyoka_const_ratio": t / med["heyoka const"]})
    rows += _b1_singles(base, t_end, t_eval, problem, err, heyoka, quick)
    srows += _b1_summary_singles(base, t_end, problem, serr, heyoka, quick)
    rows += _b1_scipy(base, t_eval, problem, err, quick)
    check = {"problem": problem, "reference": f"plectrum rk rtol {REF_TOL:g} atol "
             f"{REF_TOL * ATOL_RATIO:g}"}
    h = heyoka(1e-15, "const")
    check["max|ref - heyoka const 1e-15|"] = err(h.series(base, t_eval)[0])
    check["max|ref - plectrum taylor 1e-14|"] = err(_x(_plectrum(base, t_end, "taylor",
                                                                  1e-14)()))
    check["max|ref - plectrum rk 1e-13|"] = err(_x(_plectrum(base, t_end, "rk", 1e-13)()))
    if gamma == 0.0:
        check["max|ref - exact|"] = err(_x(_plectrum(base, t_end, "exact", 1.0)()))
    return rows, srows, [check]


def _b1_singles(base, t_end, t_eval, problem, err, heyoka, quick):
    """Methods without a tolerance (exact, mdtm), timed against heyoka at tol 1e-15."""
    hp, hc = heyoka(1e-15, "pars"), heyoka(1e-15, "const")
    fns = {"heyoka pars": lambda: hp.series(base, t_eval),
           "heyoka const": lambda: hc.series(base, t_eval)}
    xs = {}
    if base.gamma == 0.0:
        ex = exact.ExactPluck(base)
        fns["plectrum exact ExactPluck.series"] = lambda: ex.series(SPEED, W_D, t_eval)
        xs["plectrum exact ExactPluck.series"] = fns["plectrum exact ExactPluck.series"]()[0]
        fns["plectrum exact single_pluck"] = _plectrum(base, t_end, "exact", 1.0)
        fns["plectrum mdtm single_pluck"] = _plectrum(base, t_end, "mdtm", 1.0)
    else:
        return []
    for name in ("plectrum exact single_pluck", "plectrum mdtm single_pluck"):
        xs[name] = _x(fns[name]())
    wall = {}
    med = interleaved(fns, 7 if quick else 41, wall)
    return [{"problem": problem, "method": name, "tolerance": np.nan, "error": err(x),
             "median_s": med[name], "wall_s": wall[name], "build_s": np.nan,
             "heyoka_pars_ratio": med[name] / med["heyoka pars"],
             "heyoka_const_ratio": med[name] / med["heyoka const"]} for name, x in xs.items()]


def _b1_summary_singles(base, t_end, problem, serr, heyoka, quick):
    if base.gamma != 0.0:
        return []
    speeds, overlaps = np.array([SPEED]), np.array([W_D])

    def sweep_one():
        return exact.sweep(base, speeds, overlaps, t_end=t_end)

    hp, hc = heyoka(1e-15, "pars", True), heyoka(1e-15, "const", True)
    cases = {"heyoka pars": lambda: hp.summary(base, t_end),
             "heyoka const": lambda: hc.summary(base, t_end),
             "plectrum exact exact.sweep (1 cell)": sweep_one,
             "plectrum exact single_pluck": _plectrum(base, t_end, "exact", 1.0, n=2),
             "plectrum mdtm single_pluck": _plectrum(base, t_end, "mdtm", 1.0, n=2)}
    row = sweep_one().iloc[0]
    errs = {"plectrum exact exact.sweep (1 cell)": serr(
        (row["release_x"], row["release_v"]))}
    for name in ("plectrum exact single_pluck", "plectrum mdtm single_pluck"):
        errs[name] = serr(_summary_of(cases[name]()))
    wall = {}
    med = interleaved(cases, 7 if quick else 41, wall)
    # the sweep kernel alone, many plucks per call: per-pluck cost without Python overhead
    many = np.full(1000, SPEED)
    t_many = interleaved({"k": lambda: exact.sweep(base, many, overlaps, t_end=t_end)},
                         3 if quick else 11)["k"] / len(many)
    rows = [{"problem": problem + " summary", "method": name, "tolerance": np.nan,
             "error": e, "median_s": med[name], "wall_s": wall[name], "build_s": np.nan,
             "heyoka_pars_ratio": med[name] / med["heyoka pars"],
             "heyoka_const_ratio": med[name] / med["heyoka const"]} for name, e in errs.items()]
    rows.append({"problem": problem + " summary",
                 "method": "plectrum exact exact.sweep (per pluck of 1000)",
                 "tolerance": np.nan, "error": errs["plectrum exact exact.sweep (1 cell)"],
                 "median_s": t_many, "build_s": np.nan,
                 "heyoka_pars_ratio": t_many / med["heyoka pars"],
                 "heyoka_const_ratio": t_many / med["heyoka const"]})
    return rows


def _b1_scipy(base, t_eval, problem, err, quick):
    rows = []
    for method, tols in (("DOP853", (1e-6, 1e-8, 1e-10, 1e-12)), ("RK45", (1e-6, 1e-8))):
        for tol in tols:
            if quick and tol < 1e-8:
                continue

            def run(method=method, tol=tol):
                return scipy_pluck.single(base, t_eval, tol, tol * ATOL_RATIO, method)
            wall = {}
            t = interleaved({"s": run}, 3, wall)["s"]
            rows.append({"problem": problem, "method": f"scipy {method}", "tolerance": tol,
                         "error": err(run()), "median_s": t, "wall_s": wall["s"],
                         "build_s": np.nan})
    return rows


def add_scipy_ratio(df):
    """time / scipy DOP853's time at the same problem and tolerance (NaN where absent)."""
    dop = df[df["method"] == "scipy DOP853"].set_index(["problem", "tolerance"])["median_s"]
    df["dop853_ratio"] = [t / dop.get((p, tol), np.nan) for p, tol, t in
                          zip(df["problem"], df["tolerance"], df["median_s"], strict=True)]
    return df


def time_at_error(g, target=EQUAL_ERROR):
    """log-log interpolation of time at error ``target`` along a work-precision curve; when
    every point is below the target, the fastest such point (an upper bound)."""
    g = g.dropna(subset=["error"]).sort_values("error")
    e, t = g["error"].to_numpy(), g["median_s"].to_numpy()
    if len(e) == 0 or e.min() > target:
        return np.nan, "not reached"
    if e.max() <= target:
        return float(t.min()), "all points below"
    i = int(np.searchsorted(e, target))  # e[i-1] <= target < e[i]
    if i == 0:
        return float(t[0]), "first point"
    le, lt = np.log(e[i - 1:i + 1]), np.log(t[i - 1:i + 1])
    w = (math.log(target) - le[0]) / (le[1] - le[0])
    # never credit a curve with less time than its cheapest point reaching the target
    return float(min(math.exp(lt[0] + w * (lt[1] - lt[0])), t[:i].min())), "interpolated"


def equal_error(df):
    rows = []
    for problem, d in df.groupby("problem", sort=False):
        for method, g in d.groupby("method", sort=False):
            t, how = time_at_error(g)
            rows.append({"problem": problem, "method": method, "error_target": EQUAL_ERROR,
                         "time_s": t, "how": how})
    out = pd.DataFrame(rows)
    for other, col in (("heyoka pars", "heyoka_pars_ratio"),
                       ("heyoka const", "heyoka_const_ratio"),
                       ("scipy DOP853", "dop853_ratio")):
        ref = out[out["method"] == other].set_index("problem")["time_s"]
        out[col] = [t / ref.get(p, np.nan) for p, t in
                    zip(out["problem"], out["time_s"], strict=True)]
    return out


# --- B2 periodic -------------------------------------------------------------------------------


def b2(quick):
    rows = []
    for zone in ("rising", "symmetric"):
        rows += b2_zone(zone, 20, 0.0, quick, sampled=True)
    for gamma in (0.0, 0.01):  # the target case: 30 revolutions, no series
        rows += b2_zone("rising", 30, gamma, quick, sampled=False)
    return pd.DataFrame(rows)


def b2_zone(zone, revs, gamma, quick, sampled):
    base = plectrum.baseline(gamma=gamma)
    p = base.replace(omega=0.05)
    ref = plectrum.periodic_pluck(base, omega=0.05, revolutions=revs, zone=zone, rtol=REF_TOL,
                                  atol=REF_TOL * ATOL_RATIO, dt_sample=1e9)
    t_end = ref.stats["t_end"]
    dt = 0.1 if sampled else t_end  # no samples but t = 0 and t_end
    ref = plectrum.periodic_pluck(base, omega=0.05, revolutions=revs, zone=zone, rtol=REF_TOL,
                                  atol=REF_TOL * ATOL_RATIO, dt_sample=dt)
    t_eval, x_ref = ref.series["t"].to_numpy(), ref.series["x"].to_numpy()
    entries, exits = zone_passes(p, zone, 0.0, revs)
    problem = (f"B2 periodic {zone} {revs} rev gamma={gamma:g}"
               + ("" if sampled else " (2 samples)"))

    def run(method, tol):
        return lambda: plectrum.periodic_pluck(base, omega=0.05, revolutions=revs, zone=zone,
                                               method=method, rtol=tol, atol=tol * ATOL_RATIO,
                                               dt_sample=dt).series["x"].to_numpy()

    fns, tols, build = {}, {}, {}
    methods = [("taylor", (1e-10, 1e-12, 1e-14)), ("rk", (1e-10, 1e-12))]
    if gamma == 0.0:
        methods += [("exact", (np.nan,)), ("mdtm", (np.nan,))]
    for m, ts in methods:
        for tol in ts:
            name = f"plectrum {m}" + ("" if math.isnan(tol) else f" {tol:g}")
            fns[name], tols[name] = run(m, 1.0 if math.isnan(tol) else tol), tol
    for tol in (1e-10, 1e-12, 1e-15):
        for variant in ("pars", "const"):
            h = HeyokaPeriodic(p, tol, variant)
            name = f"heyoka {variant} {tol:g}"
            fns[name] = lambda h=h: h.run(entries, exits, t_end, t_eval)[0]
            tols[name], build[name] = tol, h.build_s
    xs = {name: fn() for name, fn in fns.items()}
    errs = {name: float(np.max(np.abs(x - x_ref))) for name, x in xs.items()}
    x_hy = xs["heyoka const 1e-15"]  # a second opinion on the reference
    diffs = {name: float(np.max(np.abs(x - x_hy))) for name, x in xs.items()}
    if not sampled:  # the batch API (summaries only: no x to compare; tests pin it to
        for m, tol in ((("exact", np.nan),) if gamma == 0.0 else ()) + (("taylor", 1e-10),):
            name = f"plectrum periodic_batch {m} 1 cell" + ("" if math.isnan(tol)
                                                            else f" {tol:g}")
            fns[name] = (lambda m=m: plectrum.batch.periodic_batch(
                base, [0.05], base.w_d, revolutions=revs, zone=zone, method=m))
            tols[name], errs[name] = tol, np.nan  # periodic_pluck bit for bit)
    per_round = sum(once(fn) for fn in fns.values())
    wall = {}
    med = interleaved(fns, rounds_for(per_round, 2.0 if quick else 8.0, hi=41), wall)
    if sampled:
        def run_scipy():
            return scipy_pluck.periodic(p, zone, revs, t_end, t_eval, 1e-10, 1e-12)
        x_sp = run_scipy()
        errs["scipy DOP853 1e-10"] = float(np.max(np.abs(x_sp - x_ref)))
        diffs["scipy DOP853 1e-10"] = float(np.max(np.abs(x_sp - x_hy)))
        w = {}
        med["scipy DOP853 1e-10"] = interleaved({"s": run_scipy}, 1 if quick else 3, w)["s"]
        wall["scipy DOP853 1e-10"] = w["s"]
        tols["scipy DOP853 1e-10"] = 1e-10
    h15 = med["heyoka pars 1e-15"], med["heyoka const 1e-15"]
    return [{"problem": problem, "method": name.rsplit(" ", 1)[0] if name[-1].isdigit()
             else name, "tolerance": tols[name], "error": errs[name],
             "diff_heyoka_const_1e-15": diffs.get(name, np.nan), "median_s": t,
             "wall_s": wall[name], "build_s": build.get(name, np.nan),
             "heyoka_pars_1e-15_ratio": t / h15[0], "heyoka_const_1e-15_ratio": t / h15[1],
             "revolutions": revs, "n_samples": len(t_eval)} for name, t in med.items()]


# --- B3 sweep, B5 batch ------------------------------------------------------------------------


def b3(quick):
    base = plectrum.baseline()
    speeds = np.linspace(5.0, 60.0, 100)
    overlaps = np.linspace(0.1, 6.0, 100)
    rows = []
    w = {}
    t = interleaved({"s": lambda: exact.sweep(base, speeds, overlaps)}, 3 if quick else 7,
                    w)["s"]
    rows.append({"problem": "B3 sweep gamma=0", "method": "plectrum exact exact.sweep",
                 "plucks": 10000, "median_s": t, "wall_s": w["s"], "plucks_per_s": 10000 / t})
    sub_s, sub_w = speeds[::10], overlaps[::20]  # 50 plucks for the per-pluck paths
    cases = [(v, w) for v in sub_s for w in sub_w]
    fns = {}
    for method, tol in (("exact", 1.0), ("mdtm", 1.0), ("taylor", 1e-10), ("rk", 1e-10)):
        def run(method=method, tol=tol):
            for v, w in cases:
                plectrum.single_pluck(base.replace(w_d=w), v, n_samples=2, method=method,
                                      rtol=tol, atol=tol * ATOL_RATIO)
        fns[f"plectrum {method} single_pluck"] = run
    h = HeyokaPluck(base, 1e-10, "pars", quadratures=True)

    def run_heyoka():
        for v, w in cases:
            q = base.replace(w_d=w).with_speed(v).replace(phi0=0.0)
            h.summary(q, 500.0)
    fns["heyoka pars 1e-10 summary"] = run_heyoka
    wall = {}
    med = interleaved(fns, 3 if quick else 7, wall)
    for name, t in med.items():
        rows.append({"problem": "B3 sweep gamma=0", "method": name, "plucks": len(cases),
                     "median_s": t, "wall_s": wall[name], "plucks_per_s": len(cases) / t})
    df = pd.DataFrame(rows)
    df["heyoka_ratio"] = df["plucks_per_s"] / df.loc[df["method"].str.startswith("heyoka"),
                                                     "plucks_per_s"].iloc[0]
    return df


def b5(quick):
    """plectrum.batch.periodic_batch: a grid of (omega, w_d) cells, 30 revolutions each, from
    rest; cells x revolutions per second on one core (NUMBA_NUM_THREADS=1), against heyoka
    running the same cells one by one (HeyokaPeriodic, pars variant: one build for all)."""
    revs = 30
    omega_grid = np.linspace(0.02, 0.2, 10 if quick else 20)
    w_grid = np.linspace(0.5, 5.0, 10 if quick else 20)
    om, wd = (a.ravel() for a in np.meshgrid(omega_grid, w_grid, indexing="ij"))
    sub = np.sort(np.random.default_rng(0).choice(len(om), 20, replace=False))  # heyoka:
    # 20 cells drawn from the grid (a fixed stride of n_w would fix w_d)
    rows = []
    for gamma, method in ((0.0, "exact"), (0.01, "taylor")):
        base = plectrum.baseline(gamma=gamma)
        fns = {f"plectrum periodic_batch {method}": lambda base=base, method=method:
               plectrum.batch.periodic_batch(base, om, wd, revolutions=revs, method=method)}
        cells = {f"plectrum periodic_batch {method}": len(om)}
        hs = {}
        for o, w in zip(om[sub], wd[sub], strict=True):
            q = base.replace(omega=float(o), w_d=float(w))
            hs[(o, w)] = q
        h = HeyokaPeriodic(base.replace(omega=0.05), 1e-10, "pars")

        def run_heyoka(base=base, hs=hs, h=h):
            from heyoka_pluck import _pars
            for q in hs.values():
                h.ta_out.pars[:] = h.ta_in.pars[:] = h.ta_c.pars[:] = _pars(q)
                h.p = q
                en, ex = zone_passes(q, "rising", 0.0, revs)
                t_end = ex[-1] + 0.5 * q.period
                h.run(en, ex, t_end, np.array([0.0, t_end]))
        fns["heyoka pars 1e-10 (cell by cell)"] = run_heyoka
        cells["heyoka pars 1e-10 (cell by cell)"] = len(hs)
        wall = {}
        med = interleaved(fns, 3 if quick else 5, wall)
        for name, t in med.items():
            rows.append({"problem": f"B5 periodic batch gamma={gamma:g}", "method": name,
                         "cells": cells[name], "revolutions": revs, "median_s": t,
                         "wall_s": wall[name],
                         "cell_revs_per_s": cells[name] * revs / t})
    df = pd.DataFrame(rows)
    hy_rate = df[df["method"].str.startswith("heyoka")].set_index("problem")["cell_revs_per_s"]
    df["heyoka_ratio"] = [r / hy_rate[p] for p, r in
                          zip(df["problem"], df["cell_revs_per_s"], strict=True)]
    return df


# --- B4 workflow -------------------------------------------------------------------------------


def b4():
    exe = shutil.which("snakemake") or str(Path(sys.executable).parent / "snakemake")
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        env = dict(os.environ, NUMBA_CACHE_DIR=str(Path(tmp) / "numba"))
        work = Path(tmp) / "work"
        # the target first: --configfile takes several values and would swallow it
        cmd = [exe, "all", "--cores", "2", "--directory", str(work), "--snakefile",
               str(ROOT / "Snakefile"), "--configfile", str(ROOT / "config/config.yaml"),
               "--quiet"]
        for label, prep in (("cold (fresh results + NUMBA cache)", None),
                            ("warm (fresh results)", "results"), ("no-op rerun", "none")):
            if prep == "results":
                shutil.rmtree(work / "results")
            t0 = time.perf_counter()
            out = subprocess.run(cmd, env=env, capture_output=True, text=True)
            dt = time.perf_counter() - t0
            err = "" if out.returncode == 0 else " | ".join(
                ln.strip() for ln in (out.stderr or out.stdout).splitlines()[-4:])
            rows.append({"problem": "B4 workflow", "run": label, "seconds": dt,
                         "ok": out.returncode == 0, "error": err})
    return pd.DataFrame(rows)


# --- figure ------------------------------------------------------------------------------------


def work_precision_figure(df, out):
    from plectrum.presentation import plotting

    plt = plotting.plt
    with plt.rc_context({**plotting.STYLE, "savefig.dpi": 220}):
        fig, axes = plt.subplots(1, 2, figsize=(11, 5.4), sharey=True)
        colors = dict(zip(sorted(df["method"].unique()), plt.cm.tab10.colors * 2, strict=False))
        for ax, problem in zip(axes, ["B1 gamma=0", "B1 gamma=0.01"], strict=True):
            d = df[df["problem"] == problem]
            markers = iter(["*", "D", "s", "P", "X"])
            for m, g in d.groupby("method", sort=False):
                g = g.sort_values("tolerance", ascending=False)
                style = "o-" if len(g) > 1 else next(markers)
                ax.loglog(np.maximum(g["error"], 1e-16), g["median_s"] * 1e3, style, ms=6,
                          color=colors[m], label=m)
            ax.axvline(EQUAL_ERROR, color="0.6", lw=0.8, ls="--",
                       label=f"equal-error target {EQUAL_ERROR:g}")
            ax.set(xlabel=r"error $\max_k |x(t_k) - x_{\mathrm{ref}}(t_k)|$ (4501 samples)",
                   title=problem.replace("gamma", r"$\gamma$"))
            ax.invert_xaxis()
            ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.16), ncol=3)
        axes[0].set_ylabel("median CPU time per pluck (ms)")
        fig.tight_layout()
        plotting.save(fig, out / "work_precision")


# --- main --------------------------------------------------------------------------------------


def machine():
    try:
        lines = subprocess.run(["lscpu"], capture_output=True, text=True).stdout.splitlines()
        model = next((ln.split(":", 1)[1].strip() for ln in lines if ln.startswith("Model name")),
                     platform.processor())
    except OSError:
        model = platform.processor()
    return f"{model}, {os.cpu_count()} logical CPUs, {platform.system()} {platform.release()}"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=str(ROOT / "results/benchmarks"))
    ap.add_argument("--quick", action="store_true", help="few rounds, scipy at 1e-8 and up")
    ap.add_argument("--no-workflow", action="store_true", help="skip B4")
    ap.add_argument("--plot-only", action="store_true", help="redraw the figure from b1.csv")
    args = ap.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    if args.plot_only:
        work_precision_figure(pd.read_csv(out / "b1.csv"), out)
        return
    import heyoka

    print(f"machine: {machine()}")
    print(f"numpy {np.__version__}, numba {__import__('numba').__version__}, heyoka "
          f"{heyoka.__version__}, scipy {__import__('scipy').__version__}, "
          f"NUMBA_NUM_THREADS={os.environ['NUMBA_NUM_THREADS']}")
    base = plectrum.baseline()
    jit = {}
    for method in ("rk", "taylor", "mdtm", "exact"):
        jit[method] = once(lambda m=method: plectrum.single_pluck(base, speed=24.0, t_end=5.0,
                                                                  method=m))
    jit["exact.sweep"] = once(lambda: exact.sweep(base, [24.0], [3.0]))
    print("plectrum first calls (numba compile or cache load), s: "
          + ", ".join(f"{k} {v:.2f}" for k, v in jit.items()))
    pd.set_option("display.width", 250)
    pd.set_option("display.max_columns", 20)
    sampled, summary, refs = b1(args.quick)
    results = {"b1": add_scipy_ratio(sampled), "b1_summary": summary, "reference": refs}
    results["b1_equal_error"] = equal_error(pd.concat([sampled, summary]))
    results["b2"] = b2(args.quick)
    results["b3"] = b3(args.quick)
    results["b5"] = b5(args.quick)
    if not args.no_workflow:
        results["b4"] = b4()
    for name, df in results.items():
        df.to_csv(out / f"{name}.csv", index=False)
        print(f"\n== {name} ==\n{df.to_string(index=False, float_format=lambda v: f'{v:.3g}')}")
    work_precision_figure(results["b1"], out)


if __name__ == "__main__":
    main()

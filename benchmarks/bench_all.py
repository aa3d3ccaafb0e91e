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
B3 sweep: 20 x 20 single plucks (gamma = 0), exact.sweep against heyoka in batch mode
   (taylor_adaptive_batch, one thread) and, on 2 cores, against heyoka's
   ensemble_propagate_until (threads) and its batch mode on a 2-thread pool
   (heyoka_batch.py); each contender's per-cell outputs checked against exact.sweep's. Also
   the per-pluck drivers and scalar heyoka pluck by pluck, for context.
B5 periodic batch: 20 x 20 cells x 30 revolutions, plectrum.batch.periodic_batch (exact at
   gamma = 0, taylor at 0.01) against the same heyoka contenders, per core and on 2 cores.
Targets: the ratios of issue 25 (TARGETS), printed last and written to targets.csv.
B4 workflow: cold snakemake run (fresh results and numba cache), warm (fresh results), no-op.

Times (``median_s``) are medians of the CPU time of warm runs, contenders interleaved round
by round (timing.py; ``wall_s`` = the wall-clock medians, inflated on a loaded machine); JIT
compile/build times are separate columns. Ratios (``*_ratio`` = contender time / other time)
are computed from times of the same run. Writes b1.csv, b1_summary.csv, b1_equal_error.csv,
b2.csv, b3.csv, b4.csv, b5.csv, reference.csv, targets.csv, machine.txt and
work_precision.png/pdf under --out.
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

os.environ.setdefault("NUMBA_NUM_THREADS", "2")  # 2 for the 2-core rows of B3/B5;
# every other figure runs on one (numba.set_num_threads(1) below)

from concurrent.futures import ThreadPoolExecutor  # noqa: E402

import numba  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

import plectrum  # noqa: E402
import plectrum.batch  # noqa: E402
from plectrum import environment  # noqa: E402
from plectrum.kernels import exact  # noqa: E402
from plectrum.kernels.contact import geometric_separation_time, zone_passes  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
import scipy_pluck  # noqa: E402
from heyoka_batch import PhaseChain, SwitchedCells  # noqa: E402
from heyoka_pluck import HeyokaPeriodic, HeyokaPluck  # noqa: E402
from timing import interleaved, once, rounds_for  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
SPEED, W_D, T_FREE, N_SAMPLES = 24.0, 3.0, 450.0, 4501
TOLS = (1e-6, 1e-8, 1e-10, 1e-12, 1e-14)
HEYOKA_TOLS = (*TOLS, 1e-15)
REF_TOL = 1e-14  # rk at 1e-13 is 1.9e-10 off at gamma = 0.01 (reference.csv)
EQUAL_ERROR = 1e-10
ATOL_RATIO = 1e-2  # atol = rtol * ATOL_RATIO for plectrum and scipy
HEYOKA_THROUGHPUT_TOL = 1e-10  # heyoka's tol in B3 and B5 (plectrum taylor: rtol 1e-10)
CELL_TOL = 1e-6  # B3/B5 per-cell check: cells within this relative deviation are counted
WRONG_TOL = 1e-4  # and at gamma = 0 a contender with a cell beyond this, or with other contact
# episodes, stops the benchmark (a pass decided by a small margin amplifies a tolerance-level
# error: a 30-revolution cell of heyoka's switched form at tol 1e-10 is 1.4e-5 off, 5.7e-8
# at 1e-12)
numba.set_num_threads(1)
LOAD_AT_START = (math.nan,) * 3  # set by main()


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


def _cells_error(out, ref, keys):
    """Per-cell relative deviation of a contender's outputs from the reference's: the
    largest over ``keys``; returns (median, max, fraction of cells within CELL_TOL)."""
    dev = np.max([np.abs(np.asarray(out[k]) - np.asarray(ref[k])) / np.abs(np.asarray(ref[k]))
                  for k in keys], axis=0)
    return float(np.median(dev)), float(dev.max()), float(np.mean(dev <= CELL_TOL))


def _throughput(problem, fns, cells, revs, ref, keys, quick, two_core=(), strict=True):
    """Time ``fns`` (name -> callable returning per-cell outputs) interleaved; rows with the
    per-cell check against ``ref`` (``strict``: every cell of every contender within
    WRONG_TOL and with the reference's contact episodes, or the benchmark stops).
    Contenders in ``two_core`` run on 2 threads: their figure is the wall time (a CPU-time
    total would add the two threads up)."""
    outs = {name: fn() for name, fn in fns.items()}
    errs = {name: _cells_error(out, ref, keys) for name, out in outs.items()}
    bad = {name: e[1] for name, e in errs.items() if strict and e[1] > WRONG_TOL}
    bad.update({name: "contact episodes differ" for name, out in outs.items()
                if strict and "n_contacts" in ref
                and not np.array_equal(out["n_contacts"], ref["n_contacts"])})
    if bad:
        raise RuntimeError(f"{problem}: contenders off the reference (relative deviation above "
                           f"{WRONG_TOL:g}, or other contact episodes): {bad}")
    wall = {}
    med = interleaved(fns, 3 if quick else 7, wall)
    rows = []
    for name in fns:
        t = wall[name] if name in two_core else med[name]
        e_med, e_max, frac = errs[name]
        rows.append({"problem": problem, "method": name, "cores": 2 if name in two_core else 1,
                     "cells": cells, "revolutions": revs, "median_s": t, "cpu_s": med[name],
                     "wall_s": wall[name], "cells_per_s": cells / t,
                     "cell_revs_per_s": cells * revs / t, "median_rel_dev": e_med,
                     "max_rel_dev": e_max, f"within_{CELL_TOL:g}": frac})
    return rows


def _two_core(name):
    return "2 threads" in name or "2-thread" in name


def _with_threads(n, fn):
    def run():
        numba.set_num_threads(n)
        try:
            return fn()
        finally:
            numba.set_num_threads(1)
    return run


def b3(quick):
    """Single plucks (gamma = 0, t_end = 500 from first contact) on a speeds x overlaps grid:
    exact.sweep against heyoka in batch mode (the phase chain, one thread) and, on 2 cores,
    exact.sweep on 2 numba threads against heyoka's ensemble_propagate_until (threads) and the
    batch chain on a 2-thread pool (heyoka_batch.py). Every contender's per-cell separation
    time, impulse and harvested energy are checked against exact.sweep's."""
    base = plectrum.baseline()
    speeds, overlaps = np.linspace(5.0, 60.0, 20), np.linspace(0.1, 6.0, 20)
    ref = exact.sweep(base, speeds, overlaps)
    om, wd = ref["speed"].to_numpy() / base.R, ref["w_d"].to_numpy()
    t_exit = np.arcsin(wd / base.R) / om
    chain = PhaseChain(base, HEYOKA_THROUGHPUT_TOL)
    ens = SwitchedCells(base, HEYOKA_THROUGHPUT_TOL, "ensemble", workers=2)
    pool = ThreadPoolExecutor(2)
    args = (om, wd, np.zeros((len(om), 1)), t_exit[:, None], 500.0)
    sweep = lambda: exact.sweep(base, speeds, overlaps)  # noqa: E731
    fns = {"plectrum exact exact.sweep": sweep,
           "heyoka batch (taylor_adaptive_batch)": lambda: chain.run(*args),
           "plectrum exact exact.sweep, 2 threads": _with_threads(2, sweep),
           "heyoka ensemble_propagate_until, 2 threads": lambda: ens.run(om, wd, 500.0),
           "heyoka batch, 2-thread pool": lambda: chain.run(*args, pool=pool)}
    two = [n for n in fns if _two_core(n)]
    keys = ("separation_time", "impulse", "harvested_energy")
    rows = _throughput("B3 sweep gamma=0", fns, len(om), 1, ref, keys, quick, two)
    # the per-pluck drivers and scalar heyoka, 50 plucks of the grid (context, not a target)
    cases = [(v, w) for v in speeds[::4] for w in overlaps[::2]]
    drivers = {}
    for method, tol in (("exact", 1.0), ("taylor", 1e-10), ("rk", 1e-10)):
        def run(method=method, tol=tol):
            for v, w in cases:
                plectrum.single_pluck(base.replace(w_d=w), v, n_samples=2, method=method,
                                      rtol=tol, atol=tol * ATOL_RATIO)
        drivers[f"plectrum {method} single_pluck"] = run
    h = HeyokaPluck(base, HEYOKA_THROUGHPUT_TOL, "pars", quadratures=True)

    def run_scalar():
        for v, w in cases:
            h.summary(base.replace(w_d=w).with_speed(v).replace(phi0=0.0), 500.0)
    drivers["heyoka scalar taylor_adaptive, pluck by pluck"] = run_scalar
    wall = {}
    med = interleaved(drivers, 3 if quick else 7, wall)
    for name, t in med.items():
        rows.append({"problem": "B3 sweep gamma=0", "method": name, "cores": 1,
                     "cells": len(cases), "revolutions": 1, "median_s": t, "cpu_s": t,
                     "wall_s": wall[name], "cells_per_s": len(cases) / t,
                     "cell_revs_per_s": len(cases) / t})
    return _ratios(pd.DataFrame(rows))


def _ratios(df):
    """heyoka_batch_ratio: this contender's throughput / heyoka batch mode's (one core);
    heyoka_ensemble_ratio: / heyoka ensemble_propagate_until's (2 threads);
    heyoka_2core_ratio: / the faster of heyoka's two 2-core contenders (same problem)."""
    out = []
    for _, g in df.groupby("problem", sort=False):
        rate = g.set_index("method")["cell_revs_per_s"]
        batch = rate[[m for m in rate.index if m.startswith("heyoka batch (")]].iloc[0]
        two = rate[[m for m in rate.index if m.startswith("heyoka") and _two_core(m)]].max()
        ens = rate[[m for m in rate.index if m.startswith("heyoka ensemble")]].iloc[0]
        g = g.assign(heyoka_batch_ratio=g["cell_revs_per_s"] / batch,
                     heyoka_2core_ratio=g["cell_revs_per_s"] / two,
                     heyoka_ensemble_ratio=g["cell_revs_per_s"] / ens)
        out.append(g)
    return pd.concat(out, ignore_index=True)


def b5(quick):
    """plectrum.batch.periodic_batch: a grid of (omega, w_d) cells, 30 revolutions each, from
    rest; cells x revolutions per second, on one core against heyoka in batch mode (the phase
    chain of heyoka_batch.py) and on 2 cores against heyoka's ensemble_propagate_until and the
    batch chain on a 2-thread pool. Per-cell check: harvested energy and contact count.
    gamma = 0: against periodic_batch exact; gamma = 0.01 (taylor, rtol 1e-10): against
    periodic_batch taylor at rtol 1e-13 (some cells are sensitive to the tolerance in both
    codes: within_* counts the cells that agree)."""
    revs = 30
    omega_grid = np.linspace(0.02, 0.2, 10 if quick else 20)
    w_grid = np.linspace(0.5, 5.0, 10 if quick else 20)
    om, wd = (a.ravel() for a in np.meshgrid(omega_grid, w_grid, indexing="ij"))
    pool = ThreadPoolExecutor(2)
    rows = []
    for gamma, method in ((0.0, "exact"), (0.01, "taylor")):
        base = plectrum.baseline(gamma=gamma)
        run = lambda base=base, method=method, tol=1e-10: plectrum.batch.periodic_batch(  # noqa: E731
            base, om, wd, revolutions=revs, method=method, rtol=tol, atol=tol * ATOL_RATIO)
        ref = run() if gamma == 0.0 else run(tol=1e-13)
        ref = {"harvested_energy": ref["harvested_energy"], "t_end": ref["t_end"],
               "n_contacts": ref["passes"]["n_contacts"].sum(axis=1)}
        en, ex = np.empty((len(om), revs)), np.empty((len(om), revs))
        for c in range(len(om)):
            en[c], ex[c] = zone_passes(base.replace(omega=float(om[c]), w_d=float(wd[c])),
                                       "rising", 0.0, revs)
        chain = PhaseChain(base, HEYOKA_THROUGHPUT_TOL)
        ens = SwitchedCells(base, HEYOKA_THROUGHPUT_TOL, "ensemble", periodic=True, workers=2)
        t_end = ref["t_end"]

        def ours(run=run):
            r = run()
            return {"harvested_energy": r["harvested_energy"],
                    "n_contacts": r["passes"]["n_contacts"].sum(axis=1)}
        name = f"plectrum periodic_batch {method}"
        fns = {name: ours,
               "heyoka batch (taylor_adaptive_batch)":
                   lambda chain=chain, en=en, ex=ex, t_end=t_end: chain.run(om, wd, en, ex, t_end),
               f"{name}, 2 threads": _with_threads(2, ours),
               "heyoka ensemble_propagate_until, 2 threads":
                   lambda ens=ens, t_end=t_end: ens.run(om, wd, t_end),
               "heyoka batch, 2-thread pool":
                   lambda chain=chain, en=en, ex=ex, t_end=t_end:
                   chain.run(om, wd, en, ex, t_end, pool=pool)}
        two = [n for n in fns if _two_core(n)]
        rows += _throughput(f"B5 periodic batch gamma={gamma:g}", fns, len(om), revs, ref,
                            ("harvested_energy",), quick, two, strict=gamma == 0.0)
    return _ratios(pd.DataFrame(rows))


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


# issue 25's targets: (name, table, problem, method, column, ratio target, "ge"/"le")
TARGETS = (
    ("B1 taylor, 4501 samples, gamma = 0.01, time at error 1e-10 / heyoka const",
     "b1_equal_error", "B1 gamma=0.01", "plectrum taylor", "heyoka_const_ratio", 1.0, "le"),
    ("B1 taylor, summary only, gamma = 0.01, time at error 1e-10 / heyoka const",
     "b1_equal_error", "B1 gamma=0.01 summary", "plectrum taylor", "heyoka_const_ratio", 1.0,
     "le"),
    ("B3 exact.sweep / heyoka batch mode, throughput per core", "b3", "B3 sweep gamma=0",
     "plectrum exact exact.sweep", "heyoka_batch_ratio", None, "ge"),
    ("B3 exact.sweep on 2 threads / heyoka's best on 2 cores", "b3", "B3 sweep gamma=0",
     "plectrum exact exact.sweep, 2 threads", "heyoka_2core_ratio", None, "ge"),
    ("B5 exact batch / heyoka batch mode, throughput per core", "b5",
     "B5 periodic batch gamma=0", "plectrum periodic_batch exact", "heyoka_batch_ratio", 3.0,
     "ge"),
    ("B5 exact batch on 2 threads / heyoka ensemble on 2 cores", "b5",
     "B5 periodic batch gamma=0", "plectrum periodic_batch exact, 2 threads",
     "heyoka_ensemble_ratio", 3.0, "ge"),
    ("B5 exact batch on 2 threads / heyoka's best on 2 cores", "b5",
     "B5 periodic batch gamma=0", "plectrum periodic_batch exact, 2 threads",
     "heyoka_2core_ratio", None, "ge"),
    ("B5 taylor batch / heyoka batch mode, throughput per core", "b5",
     "B5 periodic batch gamma=0.01", "plectrum periodic_batch taylor", "heyoka_batch_ratio",
     1.0, "ge"),
)


def targets(results):
    """One row per ratio of TARGETS, read from this run's tables."""
    rows = []
    for name, table, problem, method, col, goal, sense in TARGETS:
        df = results[table]
        hit = df[(df["problem"] == problem) & (df["method"] == method)]
        value = float(hit[col].iloc[0]) if len(hit) else np.nan
        met = "" if goal is None or np.isnan(value) else \
            ("met" if (value >= goal if sense == "ge" else value <= goal) else "missed")
        rows.append({"ratio": name, "value": value,
                     "target": "" if goal is None else f"{'>=' if sense == 'ge' else '<='} "
                     f"{goal:g}", "verdict": met})
    return pd.DataFrame(rows)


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

    global LOAD_AT_START
    LOAD_AT_START = os.getloadavg()
    print(f"machine: {machine()}, load average {LOAD_AT_START[0]:.2f}")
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
    results["targets"] = targets(results)
    load = os.getloadavg()
    after = " (after B4's workflow runs on both cores)" if "b4" in results else ""
    (out / "machine.txt").write_text(
        f"{machine()}\nload average (1, 5, 15 min) at the start: "
        f"{' '.join(f'{v:.2f}' for v in LOAD_AT_START)}, at the end{after}: "
        f"{load[0]:.2f} {load[1]:.2f} {load[2]:.2f}\n"
        f"versions: {environment.version_line()}\n")
    for name, df in results.items():
        df.to_csv(out / f"{name}.csv", index=False)
        print(f"\n== {name} ==\n{df.to_string(index=False, float_format=lambda v: f'{v:.3g}')}")
    work_precision_figure(results["b1"], out)


if __name__ == "__main__":
    main()

"""B6: the robust design map (issue 22): a 200 x 120 pluck map with a +-5 % speed band of 9
points, against the nominal map (no band) and the convergence check, in one process.

    python benchmarks/robust_map.py [--quick] [--out results/benchmarks]

Every cell is gamma = 0 (the exact batch kernel, numba's threads: NUMBA_NUM_THREADS, default
all cores). Times are wall-clock medians of warm runs (the kernels compiled and cached first,
reported apart); the ratios are of the same run. Writes b6.csv.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd

import plectrum
from plectrum import design

sys.path.insert(0, str(Path(__file__).resolve().parent))
from compile import _cpu_name  # noqa: E402  (the machine's name, as B-compile reports it)


def _time(fn, repeats):
    out = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        out.append(time.perf_counter() - t0)
    return float(np.median(out))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="a 40 x 24 map, one repeat")
    ap.add_argument("--out", default="results/benchmarks")
    args = ap.parse_args(argv)
    n_o, n_w, reps = (40, 24, 1) if args.quick else (200, 120, 3)
    base = plectrum.baseline()
    omega, w_d = np.linspace(0.005, 0.3, n_o), np.linspace(0.1, 8.0, n_w)
    t0 = time.perf_counter()
    design.pluck_map(base, omega[:2], w_d[:2], speed_band=0.05, check=True)  # compile/load
    compile_s = time.perf_counter() - t0
    cases = {
        "nominal": lambda: design.pluck_map(base, omega, w_d),
        "band_9": lambda: design.pluck_map(base, omega, w_d, speed_band=0.05, band_points=9),
        "nominal_check": lambda: design.pluck_map(base, omega, w_d, check=True),
    }
    rows = []
    for name, fn in cases.items():
        rows.append({"case": name, "cells": n_o * n_w, "median_s": _time(fn, reps)})
    df = pd.DataFrame(rows)
    nominal = df.loc[df["case"] == "nominal", "median_s"].iloc[0]
    df["ratio_to_nominal"] = df["median_s"] / nominal
    df["compile_or_load_s"] = compile_s
    df["threads"] = int(os.environ.get("NUMBA_NUM_THREADS", os.cpu_count() or 1))
    df["machine"] = f"{_cpu_name()}, {os.cpu_count()} cores"
    df["load_1min"] = os.getloadavg()[0]
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    df.to_csv(out / "b6.csv", index=False)
    print(df.to_string(index=False))
    band = df.loc[df["case"] == "band_9", "median_s"].iloc[0]
    print(f"B6 robust map {n_o}x{n_w}, +-5 % band of 9: {band:.1f} s "
          f"({band / nominal:.2f}x the nominal map; target < 60 s)")


if __name__ == "__main__":
    main()

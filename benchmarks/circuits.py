"""B7: what an interface circuit costs (issue 23): every circuit against the resistor, the same
method and the same run, in one process.

    python benchmarks/circuits.py [--quick] [--out results/benchmarks]

For rk, taylor and exact (the baseline has gamma = 0, so exact runs every circuit in closed
form): a single pluck from rest (t_end 500, summary only) and a periodic run of 30 passes at
omega 0.05; for the batch kernel (taylor cells, numba's threads): 200 periodic cells of 30
passes. ``events`` is the run's event count (exact's cost grows with it: the resistor's
ringing is one closed form, a circuit's one per conduction or switch). The circuits are the
ones the workflow compares (the bridge and SSHI at y_b 0.3 and 1.0, a storage capacitor c_s 10
with rho_s 0.5, SECE). Times are wall-clock medians of warm
runs (kernels compiled or loaded first, reported apart); ``ratio`` is each circuit's time over
the resistor's of the same case (issue 23's target: <= 2). Writes b7.csv.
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
from plectrum import circuits as C
from plectrum.batch import periodic_batch

sys.path.insert(0, str(Path(__file__).resolve().parent))
from compile import _cpu_name  # noqa: E402  (the machine's name, as B-compile reports it)

CIRCUITS = {"resistor": C.Resistor(4.78), "battery": C.Battery(0.3),
            "storage": C.Storage(10.0, 0.5), "sece": C.SECE(), "sshi": C.SSHI(0.8, 1.0)}


def _time(fn, repeats):
    out = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        out.append(time.perf_counter() - t0)
    return float(np.median(out))


def _cases(base, n_cells):
    omegas = np.linspace(0.03, 0.3, n_cells)
    tol = {"rtol": 1e-10, "atol": 1e-12}
    for method in ("rk", "taylor", "exact"):
        opts = tol if method != "exact" else {}
        yield f"single {method}", lambda c, m=method, o=opts: plectrum.single_pluck(
            base, method=m, circuit=c, n_samples=2, **o)
        yield f"periodic {method}", lambda c, m=method, o=opts: plectrum.periodic_pluck(
            base, omega=0.05, revolutions=30, method=m, circuit=c, dt_sample=1e3, **o)
    yield f"batch taylor ({n_cells} cells)", lambda c: periodic_batch(
        base, omegas, 3.0, revolutions=30, method="taylor", circuit=c, **tol)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="40 batch cells, one repeat")
    ap.add_argument("--out", default="results/benchmarks")
    args = ap.parse_args(argv)
    n_cells, reps = (40, 1) if args.quick else (200, 5)
    base = plectrum.baseline()
    t0 = time.perf_counter()
    for _, fn in _cases(base, 2):  # compile or load every kernel the cases call
        fn(CIRCUITS["sece"])
    compile_s = time.perf_counter() - t0
    rows = []
    for case, fn in _cases(base, n_cells):
        times = {name: _time(lambda c=c, f=fn: f(c), reps) for name, c in CIRCUITS.items()}
        for name, t in times.items():
            run = fn(CIRCUITS[name]) if not case.startswith("batch") else None
            rows.append({"case": case, "circuit": name, "median_s": t,
                         "ratio": t / times["resistor"],
                         "events": len(run.trajectory.events) if run is not None else -1})
    df = pd.DataFrame(rows)
    df["compile_or_load_s"] = compile_s
    df["threads"] = int(os.environ.get("NUMBA_NUM_THREADS", os.cpu_count() or 1))
    df["machine"] = f"{_cpu_name()}, {os.cpu_count()} cores"
    df["load_1min"] = os.getloadavg()[0]
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    df.to_csv(out / "b7.csv", index=False)
    print(df.to_string(index=False))
    for label, which in (("event loop and batch", ~df["case"].str.contains("exact")),
                         ("exact", df["case"].str.contains("exact"))):
        part = df[which & (df["circuit"] != "resistor")]
        worst = part.sort_values("ratio").iloc[-1]
        print(f"B7 circuits, {label}: the costliest circuit run is {worst['ratio']:.2f}x the "
              f"resistor's ({worst['circuit']}, {worst['case']}, {worst['events']} events; "
              "target <= 2)")


if __name__ == "__main__":
    main()

"""B8: what the beam's higher modes cost (issue "More than one mode"): a device pluck with N
modes against the same pluck with one, the same method, in one process.

    python benchmarks/modes.py [--quick] [--out results/benchmarks]

The PZT-5H bimorph at 600 rpm and 0.5 mm (the README's modes finding): one pluck from rest to
tau = 200 (summary only) and a periodic run of 10 passes, with N = 1, 2, 4 and 9 modes (9:
every mode its beam resolves, the device default), by taylor and rk; exact runs one mode
only and is the reference row. ``ratio`` is each run's CPU time over the same method's
one-mode run (the issue's targets for N = 4: taylor <= 4, exact <= 3; exact has no N-mode
closed form yet). ``steps`` is the accepted step count: an explicit stepper's step is bounded
by the fastest mode, Omega_N (34.4 for N = 4, 300 for N = 9). Times are medians of
interleaved warm runs (benchmarks/timing.py); the kernels are compiled or loaded first and
reported apart. Writes b8.csv.
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

import pandas as pd

import plectrum
from plectrum import design, physical

sys.path.insert(0, str(Path(__file__).resolve().parent))
from compile import _cpu_name  # noqa: E402
from timing import interleaved, once  # noqa: E402

COUNTS = (1, 2, 4, 9)


def _runs(params, modes, method):
    tol = {"rtol": 1e-10, "atol": 1e-12} if method != "exact" else {}
    return {
        "single": lambda: plectrum.single_pluck(params, t_end=200.0, n_samples=2,
                                                method=method, modes=modes, **tol),
        "periodic": lambda: plectrum.periodic_pluck(params, revolutions=10, dt_sample=1e3,
                                                    method=method, modes=modes, **tol),
    }


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="3 rounds")
    ap.add_argument("--out", default="results/benchmarks")
    args = ap.parse_args(argv)
    rounds = 3 if args.quick else 9
    dev = design.load_device(physical.HARVESTER_DIR / "pzt5h_bimorph.yaml")
    params, _ = design.device_model(dev, 600.0, 0.5)
    fns, steps, compile_s = {}, {}, 0.0
    cases = [("exact", 1)] + [(m, n) for m in ("taylor", "rk") for n in COUNTS]
    for method, n in cases:
        modes = physical.dimensionless_modes(dev.harvester, n)
        for case, fn in _runs(params, modes, method).items():
            compile_s += once(fn)
            fns[(case, method, n)] = fn
            steps[(case, method, n)] = fn().stats["n_steps"]
    cpu = interleaved({f"{k[0]}|{k[1]}|{k[2]}": f for k, f in fns.items()}, rounds)
    rows = []
    for (case, method, n), _ in fns.items():
        t = cpu[f"{case}|{method}|{n}"]
        ref = cpu[f"{case}|{method}|1"]
        rows.append({"case": case, "method": method, "modes": n, "cpu_s": t,
                     "ratio": t / ref, "steps": steps[(case, method, n)]})
    df = pd.DataFrame(rows)
    df["compile_or_load_s"] = compile_s
    df["machine"] = f"{_cpu_name()}, {os.cpu_count()} cores"
    df["load_1min"] = os.getloadavg()[0]
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    df.to_csv(out / "b8.csv", index=False)
    print(df.to_string(index=False))
    for method in ("taylor", "rk"):
        r = df[(df["method"] == method) & (df["modes"] == 4)]
        print(f"B8 modes, {method}: 4 modes cost {r['ratio'].max():.2f}x one mode "
              f"(single and periodic; issue target <= {4 if method == 'taylor' else '-'})")


if __name__ == "__main__":
    main()

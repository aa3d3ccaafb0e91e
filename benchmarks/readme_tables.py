"""Markdown tables for the README "Benchmarks" section from the CSVs of bench_all.py.

    python benchmarks/readme_tables.py [results/benchmarks]
"""

from __future__ import annotations

import sys
from pathlib import Path

import pandas as pd


def ms(s):
    if pd.isna(s):
        return "–"
    return f"{s * 1e3:.3g} ms" if s >= 1e-3 else f"{s * 1e6:.3g} µs"


def num(v, fmt=".2g"):
    return "–" if pd.isna(v) else format(v, fmt)


def table(rows, header):
    out = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    out += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return "\n".join(out)


def b1(d, problem):
    g = d[d["problem"] == problem]
    rows = [(m, num(t, "g"), num(e), ms(s), num(rp), num(rc), num(r.get("dop853_ratio")))
            for m, t, e, s, rp, rc, r in zip(
                g["method"], g["tolerance"], g["error"], g["median_s"],
                g["heyoka_pars_ratio"], g["heyoka_const_ratio"],
                g.to_dict("records"), strict=True)]
    return table(rows, ["method", "tol", "error", "CPU time", "/ heyoka pars",
                        "/ heyoka const", "/ DOP853"])


def main(argv):
    out = Path(argv[0] if argv else "results/benchmarks")
    b = pd.read_csv(out / "b1.csv")
    s = pd.read_csv(out / "b1_summary.csv")
    for problem in b["problem"].unique():
        print(f"\n#### {problem}\n")
        print(b1(b, problem))
    for problem in s["problem"].unique():
        print(f"\n#### {problem}\n")
        print(b1(s.assign(dop853_ratio=float("nan")), problem))
    eq = pd.read_csv(out / "b1_equal_error.csv")
    print("\n#### equal error 1e-10\n")
    print(table([(p, m, ms(t), h, num(a), num(c), num(d)) for p, m, t, h, a, c, d in zip(
        eq["problem"], eq["method"], eq["time_s"], eq["how"], eq["heyoka_pars_ratio"],
        eq["heyoka_const_ratio"], eq["dop853_ratio"], strict=True)],
        ["problem", "method", "time at 1e-10", "how", "/ heyoka pars", "/ heyoka const",
         "/ DOP853"]))
    b2 = pd.read_csv(out / "b2.csv")
    print("\n#### B2\n")
    print(table([(p, m, num(t, "g"), num(e), num(dh), ms(x), num(r)) for p, m, t, e, dh, x, r in
                 zip(b2["problem"], b2["method"], b2["tolerance"], b2["error"],
                     b2["diff_heyoka_const_1e-15"], b2["median_s"],
                     b2["heyoka_const_1e-15_ratio"], strict=True)],
                ["problem", "method", "tol", "error", "vs heyoka 1e-15", "CPU time",
                 "/ heyoka const 1e-15"]))
    for name in ("b3", "b5", "b4", "reference"):
        f = out / f"{name}.csv"
        if f.exists():
            d = pd.read_csv(f)
            print(f"\n#### {name}\n")
            print(table(d.astype(object).where(d.notna(), "–").map(
                lambda v: f"{v:.3g}" if isinstance(v, float) else v).values.tolist(),
                list(d.columns)))


if __name__ == "__main__":
    main(sys.argv[1:])

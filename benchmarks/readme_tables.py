"""Markdown tables for docs/benchmarks.md from the CSVs of bench_all.py.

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


def compile_tables(out):
    """The compile-cost and start-up tables of benchmarks/compile.py (compile.csv,
    startup.csv), if it ran."""
    parts = []
    if (out / "compile.csv").exists():
        c = pd.read_csv(out / "compile.csv")
        c = c[c["entry_point"] != "import"]
        other = "ratio" in c
        header = ["family", "compile (CPU)", *(["before", "ratio"] if other else []),
                  "warm-cache load (wall)"]
        rows = []
        for _, r in c.iterrows():
            before = [f"{r['other_compile_cpu_s']:.1f} s", f"{r['ratio']:.2f}"] if other else []
            rows.append((r["entry_point"], f"{r['compile_cpu_s']:.1f} s", *before,
                         f"{r['load_wall_s']:.2f} s"))
        parts.append(table(rows, header))
    if (out / "startup.csv").exists():
        st = pd.read_csv(out / "startup.csv")
        parts.append(table([(step, f"{sec:.2f} s") for step, sec in
                            zip(st["step"], st["seconds"], strict=True)], ["step", "wall"]))
    return "\n\n".join(parts)


def main(argv):
    out = Path(argv[0] if argv else "results/benchmarks")
    if (out / "compile.csv").exists():
        print("#### compile cost and start-up\n")
        print(compile_tables(out) + "\n")
    if not (out / "b1.csv").exists():
        return
    print("#### targets\n")
    print(targets(out))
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


def targets(out):
    """The issue-11 targets, measured, from the CSVs."""
    eq = pd.read_csv(out / "b1_equal_error.csv").set_index(["problem", "method"])["time_s"]
    b2 = pd.read_csv(out / "b2.csv")

    def hy(problem):
        return min(eq[(problem, "heyoka pars")], eq[(problem, "heyoka const")])

    def b2t(problem, method):
        return b2[(b2["problem"] == problem) & (b2["method"] == method)]["median_s"].min()

    rows = []
    ex = eq[("B1 gamma=0", "plectrum exact ExactPluck.series")]
    rows.append(("exact B1, 4501 samples <= 0.1 x heyoka", f"{ms(ex)} = "
                 f"{ex / hy('B1 gamma=0'):.2f} x heyoka ({ms(hy('B1 gamma=0'))})",
                 "met" if ex <= 0.1 * hy("B1 gamma=0") else "missed"))
    s1 = eq[("B1 gamma=0 summary", "plectrum exact exact.sweep (per pluck of 1000)")]
    s0 = eq[("B1 gamma=0 summary", "plectrum exact exact.sweep (1 cell)")]
    rows.append(("exact summary only <= 5 µs per pluck", f"{ms(s1)} per pluck in a sweep "
                 f"of 1000, {ms(s0)} for a one-cell exact.sweep",
                 "met" if s1 <= 5e-6 else "missed"))
    for problem, label in (("B1 gamma=0.01", "taylor gamma = 0.01, 4501 samples"),
                           ("B1 gamma=0.01 summary", "taylor gamma = 0.01, summary only")):
        t = eq[(problem, "plectrum taylor")]
        r = t / hy(problem)
        rows.append((f"{label} <= 1.0 x heyoka at error 1e-10 (stretch 0.5)",
                     f"{ms(t)} = {r:.2f} x heyoka ({ms(hy(problem))})",
                     "met" if r <= 1.0 else "missed"))
    p0 = "B2 periodic rising 30 rev gamma=0 (2 samples)"
    p1 = "B2 periodic rising 30 rev gamma=0.01 (2 samples)"
    tb = b2t(p0, "plectrum periodic_batch exact 1 cell")
    rows.append(("periodic 30 rev at omega = 0.05, exact <= 100 µs",
                 f"periodic_batch {ms(tb)}, periodic_pluck {ms(b2t(p0, 'plectrum exact'))}",
                 "met" if tb <= 1e-4 else "missed"))
    hy1 = b2t(p1, "heyoka const")
    tt = min(b2t(p1, "plectrum periodic_batch taylor 1 cell"), b2t(p1, "plectrum taylor"))
    rows.append(("periodic 30 rev, taylor (gamma = 0.01) <= heyoka",
                 f"periodic_batch {ms(b2t(p1, 'plectrum periodic_batch taylor 1 cell'))}, "
                 f"periodic_pluck {ms(b2t(p1, 'plectrum taylor'))} vs heyoka {ms(hy1)} "
                 f"= {tt / hy1:.1f} x", "met" if tt <= hy1 else "missed"))
    return table(rows, ["target (issue 11)", "measured", ""])


if __name__ == "__main__":
    main(sys.argv[1:])

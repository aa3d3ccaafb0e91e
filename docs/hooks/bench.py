"""mkdocs hook: the benchmark page's tables, rendered from the last published ``make bench``
run (docs/bench/*.csv, written by benchmarks/publish.py), so the page cannot drift from what
the run printed. ``{{ bench:NAME }}`` in a page becomes the table NAME of BENCH_TABLES;
``{{ bench:machine }}`` the machine and its load."""

from __future__ import annotations

import math
from pathlib import Path

import pandas as pd

ROOT = Path(__file__).resolve().parents[2]
BENCH = ROOT / "docs/bench"


def _time(s):
    if s is None or (isinstance(s, float) and math.isnan(s)):
        return "–"
    return f"{s:.3g} s" if s >= 1 else f"{s * 1e3:.3g} ms" if s >= 1e-3 else f"{s * 1e6:.3g} µs"


def _s(v):
    """Text cells: an empty CSV cell reads as NaN."""
    return "" if isinstance(v, float) and math.isnan(v) else str(v)


def _g(v, fmt=".3g"):
    return "–" if v is None or (isinstance(v, float) and math.isnan(v)) else format(v, fmt)


# table -> (columns shown, their headers, formatter per column)
BENCH_TABLES = {
    "targets": (["ratio", "value", "target", "verdict"], ["ratio", "value", "target", ""],
                [_s, lambda v: _g(v, ".3g"), _s, _s]),
    "b1_equal_error": (["problem", "method", "time_s", "how", "heyoka_const_ratio"],
                       ["problem", "method", "time at error 1e-10", "how", "/ heyoka const"],
                       [_s, _s, _time, _s, _g]),
    "b2": (["problem", "method", "tolerance", "error", "median_s",
            "heyoka_const_1e-15_ratio"],
           ["problem", "method", "tol", "error", "CPU time", "/ heyoka const 1e-15"],
           [str, str, _g, _g, _time, _g]),
    "b3": (["method", "cores", "cells", "median_s", "cells_per_s", "max_rel_dev",
            "heyoka_batch_ratio", "heyoka_2core_ratio"],
           ["contender", "cores", "plucks", "time", "plucks/s", "max rel. dev.",
            "/ heyoka batch", "/ heyoka 2-core best"],
           [str, str, str, _time, _g, _g, _g, _g]),
    "b5": (["problem", "method", "cores", "median_s", "cell_revs_per_s", "median_rel_dev",
            "max_rel_dev", "within_1e-06", "heyoka_batch_ratio", "heyoka_ensemble_ratio",
            "heyoka_2core_ratio"],
           ["problem", "contender", "cores", "time", "cell-revs/s", "median rel. dev.",
            "max rel. dev.", "cells within 1e-6", "/ heyoka batch", "/ heyoka ensemble",
            "/ heyoka 2-core best"],
           [str, str, str, _time, _g, _g, _g, lambda v: _g(v, ".0%"), _g, _g, _g]),
    "b4": (["run", "seconds", "ok"], ["run", "wall", "ok"], [str, _time, str]),
    "b6": (["case", "cells", "median_s", "ratio_to_nominal", "threads", "compile_or_load_s"],
           ["case", "cells", "wall", "/ nominal", "threads", "compile or load (apart)"],
           [str, str, _time, _g, str, _time]),
    "compile": (["entry_point", "compile_cpu_s", "compile_wall_s", "load_wall_s", "loadavg"],
                ["family", "compile (CPU)", "compile (wall)", "warm-cache load (wall)",
                 "load avg"], [str, _time, _time, _time, _g]),
    "startup": (["step", "seconds"], ["step", "wall"], [str, _time]),
    "b8": (["case", "method", "modes", "cpu_s", "ratio", "steps"],
           ["case", "method", "modes N", "CPU", "/ one mode", "steps"],
           [str, str, str, _time, _g, str]),
}
PIVOTS = {"b7": ("case", "circuit", "ratio")}  # rows, columns, value


def _read(name: str):
    """The published table ``name``, or None if no published run has it."""
    path = BENCH / f"{name}.csv"
    return pd.read_csv(path) if path.exists() else None


def _markdown(header, rows) -> str:
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(c.replace("|", "/") for c in r) + " |" for r in rows]
    return "\n".join(lines)


def _missing(name: str) -> str:
    return f"*(no published run has the table `{name}`: run `make bench`)*"


def bench_table(name: str) -> str:
    df = _read(name)
    if df is None:
        return _missing(name)
    cols, header, fmt = BENCH_TABLES[name]
    return _markdown(header, ([f(r[c]) if c in df else "–" for c, f in zip(cols, fmt, strict=True)]
                              for _, r in df.iterrows()))


def pivot_table(name: str) -> str:
    df = _read(name)
    if df is None:
        return _missing(name)
    rows, cols, value = PIVOTS[name]
    pv = df.pivot(index=rows, columns=cols, values=value).reindex(
        df[rows].drop_duplicates(), axis=0).reindex(df[cols].drop_duplicates(), axis=1)
    return _markdown([rows, *pv.columns],
                     ([str(i), *(_g(v) for v in r)] for i, r in pv.iterrows()))


def machine() -> str:
    path = BENCH / "machine.txt"
    return path.read_text().strip().replace("\n", "; ") if path.exists() else "(no run)"


def on_page_markdown(markdown: str, page, config, files) -> str:
    if "{{ bench:" not in markdown:
        return markdown
    markdown = markdown.replace("{{ bench:machine }}", machine())
    for name in BENCH_TABLES:
        markdown = markdown.replace(f"{{{{ bench:{name} }}}}", bench_table(name))
    for name in PIVOTS:
        markdown = markdown.replace(f"{{{{ bench:{name} }}}}", pivot_table(name))
    return markdown


README_START, README_END = "<!-- bench:start (benchmarks/publish.py) -->", "<!-- bench:end -->"


def readme_speed() -> str:
    """The README's speed paragraph from the published targets.csv and machine.txt (written
    into README.md by benchmarks/publish.py, compared with it by tests/test_readme.py)."""
    t = pd.read_csv(BENCH / "targets.csv").set_index("ratio")["value"]

    def r(prefix):
        hits = [v for k, v in t.items() if k.startswith(prefix)]
        return _g(hits[0], ".2g") if hits else "–"
    lines = (BENCH / "machine.txt").read_text().splitlines()
    return "\n".join([
        README_START,
        f"Against heyoka used as its documentation recommends for many parameter sets (batch "
        f"mode with 8 SIMD lanes, ensemble mode on 2 threads), one `make bench` run on "
        f"{lines[0]} ({'; '.join(lines[1:])}):",
        "",
        f"- 30-revolution periodic cells, exact (γ = 0): {r('B5 exact batch / heyoka batch')}× "
        f"heyoka batch mode's throughput per core, {r('B5 exact batch on 2 threads / heyoka ens')}"
        f"× its ensemble mode and {r('B5 exact batch on 2 threads / heyoka' + chr(39))}× its "
        f"best on 2 cores; taylor (γ = 0.01): {r('B5 taylor batch')}× heyoka batch mode.",
        f"- A single-pluck sweep (γ = 0): {r('B3 exact.sweep / heyoka batch')}× heyoka batch "
        "mode per core.",
        f"- One pluck at equal error 1e-10 (γ = 0.01): taylor takes "
        f"{r('B1 taylor, 4501')}× heyoka's time with 4501 samples, "
        f"{r('B1 taylor, summary')}× summary only.",
        README_END])

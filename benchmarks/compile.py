"""JIT compile cost per entry point, the load time from a warm cache, and what a user waits
for at the start: ``plectrum --help``, one figure from a fresh clone, a no-op rerun (issue 21).

    python benchmarks/compile.py [--out results/benchmarks] [--only NAME ...] [--no-workflow]

Each entry point runs in a fresh Python process twice: first with an empty numba cache (the
compile a new user pays), then again on the cache that first run filled (what every later
process pays). Reported per entry point: CPU seconds of the first call (``compile_cpu_s``, the
process's user + system time of the call, so a loaded machine inflates it little), its wall
time, the same for the warm-cache call (``load_cpu_s``, ``load_wall_s``), the import time of
plectrum and the machine's load average when it ran. ``all`` runs every entry point in one
process: what the ``numba_warmup`` job of the whole workflow compiles.

Start-up (``startup.csv``, wall seconds, medians of 5 where cheap): ``plectrum --help``;
``import plectrum``; ``snakemake fig3`` in a fresh directory with an empty numba cache (what a
new clone pays after setup: its own warm-up family, then its jobs); the same target again
(no-op); and the no-op of the whole workflow after that figure (the DAG of every target).

Writes ``compile.csv`` and ``startup.csv`` under --out and prints them as tables.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from plectrum import environment

ROOT = Path(__file__).resolve().parents[1]

# name -> the family of plectrum.warmup that compiles it (one entry point = one family)
ENTRY_POINTS = ("import", "rk", "taylor", "exact", "mdtm", "sweep_exact", "batch_exact",
                "batch_taylor", "all")

CHILD = r"""
import json, os, sys, time, resource
def cpu():
    r = resource.getrusage(resource.RUSAGE_SELF)
    return r.ru_utime + r.ru_stime
c0, w0 = cpu(), time.perf_counter()
import importlib.util
spec = importlib.util.spec_from_file_location("plectrum_warmup", sys.argv[2])
wu = importlib.util.module_from_spec(spec)  # this tree's families (public drivers only), so
spec.loader.exec_module(wu)                 # an older plectrum on PYTHONPATH runs them too
import plectrum
c1, w1 = cpu(), time.perf_counter()
name = sys.argv[1]
families = list(wu.FAMILIES) if name == "all" else ([] if name == "import" else [name])
for fam in families:
    wu.warm(fam)
c2, w2 = cpu(), time.perf_counter()
print(json.dumps({"import_cpu_s": c1 - c0, "import_wall_s": w1 - w0,
                  "cpu_s": c2 - c1, "wall_s": w2 - w1}))
"""


def _child(name, cache_dir, src=None):
    env = {k: v for k, v in os.environ.items() if k != "PLECTRUM_NUMBA_CACHE_SET"}
    env["NUMBA_CACHE_DIR"] = cache_dir
    env.setdefault("NUMBA_NUM_THREADS", "2")
    if src is not None:
        env["PYTHONPATH"] = str(src)
    out = subprocess.run([sys.executable, "-c", CHILD, name,
                          str(ROOT / "src" / "plectrum" / "warmup.py")], env=env,
                         capture_output=True, text=True, check=True, cwd=tempfile.gettempdir())
    return json.loads(out.stdout.strip().splitlines()[-1])


def _cpu_name():
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def measure(name, src=None):
    with tempfile.TemporaryDirectory(prefix="plectrum-compile-") as cache:
        load0 = os.getloadavg()[0]
        cold = _child(name, cache, src)
        warm = _child(name, cache, src)
    return {"entry_point": name, "compile_cpu_s": cold["cpu_s"], "compile_wall_s": cold["wall_s"],
            "load_cpu_s": warm["cpu_s"], "load_wall_s": warm["wall_s"],
            "import_wall_s": warm["import_wall_s"], "loadavg": load0}


def _wall(cmd, env=None, cwd=ROOT, repeat=1):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = subprocess.run(cmd, env=env, cwd=cwd, capture_output=True, text=True)
        times.append(time.perf_counter() - t0)
        if out.returncode != 0:
            raise RuntimeError(f"{' '.join(cmd[:3])} failed: {out.stderr[-2000:]}")
    return statistics.median(times)


def startup():
    """Wall seconds of what a user meets first (see the module docstring)."""
    bindir = Path(sys.executable).parent
    exe = {name: shutil.which(name) or str(bindir / name) for name in ("plectrum", "snakemake")}
    rows = [{"step": "plectrum --help", "seconds": _wall([exe["plectrum"], "--help"], repeat=5)},
            {"step": "python -c 'import plectrum'",
             "seconds": _wall([sys.executable, "-c", "import plectrum"], repeat=5)}]
    with tempfile.TemporaryDirectory(prefix="plectrum-startup-") as tmp:
        env = {k: v for k, v in os.environ.items() if k != "PLECTRUM_NUMBA_CACHE_SET"}
        env["NUMBA_CACHE_DIR"] = str(Path(tmp) / "numba")
        common = ["--cores", "2", "--directory", str(Path(tmp) / "work"), "--snakefile",
                  str(ROOT / "Snakefile"), "--configfile", str(ROOT / "config/config.yaml"),
                  "--quiet"]
        load0 = os.getloadavg()[0]
        rows.append({"step": "snakemake fig3 (fresh results and numba cache)",
                     "seconds": _wall([exe["snakemake"], "fig3", *common], env)})
        rows.append({"step": "snakemake fig3 again (no-op)",
                     "seconds": _wall([exe["snakemake"], "fig3", *common], env, repeat=3)})
        rows.append({"step": "snakemake -n (the whole DAG, after fig3)",
                     "seconds": _wall([exe["snakemake"], "-n", *common], env, repeat=3)})
    for r in rows:
        r["loadavg"] = load0
    return rows


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=str(ROOT / "results" / "benchmarks"))
    ap.add_argument("--only", nargs="*", choices=ENTRY_POINTS, default=list(ENTRY_POINTS))
    ap.add_argument("--no-workflow", action="store_true", help="skip the start-up table")
    ap.add_argument("--against", metavar="SRC",
                    help="the src/ folder of another plectrum version: each family is also "
                         "compiled by it, alternating with this tree's, and the table gets "
                         "its time and the ratio (this / other)")
    args = ap.parse_args(argv)
    import pandas as pd

    rows = []
    for name in args.only:
        row = measure(name)
        if args.against and name != "import":  # alternating: load falls on both alike
            other = measure(name, args.against)
            row["other_compile_cpu_s"] = other["compile_cpu_s"]
            row["ratio"] = row["compile_cpu_s"] / max(other["compile_cpu_s"], 1e-9)
        rows.append(row)
        extra = (f", other {row['other_compile_cpu_s']:.1f} s (ratio {row['ratio']:.2f})"
                 if "ratio" in row else "")
        print(f"{name:14s} compile {row['compile_cpu_s']:7.1f} s CPU "
              f"({row['compile_wall_s']:6.1f} s wall), warm load "
              f"{row['load_wall_s']:5.2f} s, load avg {row['loadavg']:.1f}{extra}", flush=True)
    df = pd.DataFrame(rows)
    print(f"machine: {_cpu_name()}, {os.cpu_count()} cores; {environment.version_line()}")
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    df.to_csv(out / "compile.csv", index=False, float_format="%.3g")
    print(df.to_string(index=False, float_format=lambda v: f"{v:.3g}"))
    if not args.no_workflow:
        st = pd.DataFrame(startup())
        st.to_csv(out / "startup.csv", index=False, float_format="%.3g")
        print(st.to_string(index=False, float_format=lambda v: f"{v:.3g}"))


if __name__ == "__main__":
    main()

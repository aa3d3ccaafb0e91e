"""Side-by-side benchmarks, one process, one run (issue 7).

    python benchmarks/bench_all.py [--quick] [--no-workflow] [--out results/benchmarks]

B1 single pluck: v_p = 24, w_d = 3, contact + 450 time units, 4501 samples, gamma = 0, 0.01;
   work-precision sweep rtol 1e-4 ... 1e-12 for plectrum rk/taylor, scipy RK45/DOP853 and
   heyoka (if installed: pip install -e ".[bench]"), plus plectrum mdtm and the exact linear
   path (gamma = 0). Error = max |x - x_ref| on the samples, x_ref = plectrum rk at rtol 1e-13.
B2 periodic: omega = 0.05, 20 revolutions, both zones.
B3 sweep: 10 000 single plucks over a (speed, overlap) grid: plucks per second.
B4 workflow: cold snakemake run (fresh results and NUMBA cache), warm (fresh results), no-op.

Times are medians of repeated warm runs; JIT compile/build times are reported separately.
Writes b1.csv ... b4.csv and work_precision.png/pdf under --out.
"""

from __future__ import annotations

import argparse
import math
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

os.environ.setdefault("NUMBA_NUM_THREADS", "1")  # per-pluck figures are single-thread

import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
from scipy.integrate import solve_ivp  # noqa: E402

import plectrum  # noqa: E402
from plectrum import linear  # noqa: E402
from plectrum.contact import geometric_separation_time, zone_passes  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
SPEED, W_D, T_FREE, N_SAMPLES = 24.0, 3.0, 450.0, 4501
TOLS = (1e-4, 1e-6, 1e-8, 1e-10, 1e-12)


def median_time(fn, repeat):
    fn()
    ts = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        ts.append(time.perf_counter() - t0)
    return statistics.median(ts)


def repeats(seconds_per_call, budget=0.5, lo=3, hi=51):
    return int(min(hi, max(lo, budget / max(seconds_per_call, 1e-9))))


# --- contenders ------------------------------------------------------------------------


def scipy_pluck(p, t_end, t_eval, rtol, atol, method):
    """What a user writes: contact with a terminal loss event, then free vibration."""
    def rhs(t, s, contact):
        x, v, y = s
        f = p.kappa * (p.R * math.sin(p.omega * t) - x) if contact else 0.0
        return [v, -p.eta * v - x - p.gamma * x**3 + y + f, -p.rho * y - p.theta_e * v]

    def loss(t, s, contact):
        return p.R * math.sin(p.omega * t) - s[0]
    loss.terminal, loss.direction = True, -1
    a = solve_ivp(rhs, (0.0, geometric_separation_time(p)), [0, 0, 0], method=method,
                  rtol=rtol, atol=atol, events=loss, args=(True,), dense_output=True)
    t_s = a.t[-1]
    b = solve_ivp(rhs, (t_s, t_end), a.y[:, -1], method=method, rtol=rtol, atol=atol,
                  args=(False,), dense_output=True)
    return np.where(t_eval <= t_s, a.sol(np.minimum(t_eval, t_s))[0],
                    b.sol(np.maximum(t_eval, t_s))[0])


class Heyoka:
    """heyoka taylor_adaptive: contact integrator with a terminal event on delta, then the
    free integrator on the sample grid. Built once per tolerance (JIT), reused per pluck."""

    def __init__(self, tol):
        import heyoka as hy

        self.hy = hy
        x, v, y = hy.make_vars("x", "v", "y")
        R, om, eta, kap, rho, th, gam = (hy.par[i] for i in range(7))
        u = R * hy.sin(om * hy.time)
        common = [(y, -rho * y - th * v)]
        contact = [(x, v), (v, -eta * v - x - gam * x * x * x + y + kap * (u - x)), *common]
        free = [(x, v), (v, -eta * v - x - gam * x * x * x + y), *common]
        ev = hy.t_event(u - x, direction=hy.event_direction.negative)
        pars = [0.0] * 7
        t0 = time.perf_counter()
        self.ta_c = hy.taylor_adaptive(contact, [0.0, 0.0, 0.0], tol=tol, pars=pars,
                                       t_events=[ev])
        self.ta_f = hy.taylor_adaptive(free, [0.0, 0.0, 0.0], tol=tol, pars=pars)
        self.build_s = time.perf_counter() - t0

    def pluck(self, p, t_end, t_eval):
        pars = [p.R, p.omega, p.eta, p.kappa, p.rho, p.theta_e, p.gamma]
        ta_c, ta_f = self.ta_c, self.ta_f
        ta_c.time = 0.0
        ta_c.state[:] = 0.0
        ta_c.pars[:] = pars
        ta_c.reset_cooldowns()
        out = ta_c.propagate_until(geometric_separation_time(p), c_output=True)
        t_s, c_out = ta_c.time, out[4]
        x = np.empty(len(t_eval))
        m = t_eval <= t_s
        x[m] = c_out(t_eval[m])[:, 0] if m.sum() > 1 else c_out(t_eval[m][0])[0]
        ta_f.time = t_s
        ta_f.state[:] = ta_c.state
        ta_f.pars[:] = pars
        grid = np.concatenate([[t_s], t_eval[~m]])
        x[~m] = ta_f.propagate_grid(grid)[5][1:, 0]
        return x


def b1(quick):
    rows, hy_builds = [], {}
    for gamma in (0.0, 0.01):
        rows += b1_problem(gamma, quick, hy_builds)
    return add_ratios(pd.DataFrame(rows))


def b1_problem(gamma, quick, hy_builds):
    base = plectrum.baseline(w_d=W_D, gamma=gamma).with_speed(SPEED)
    t_end = geometric_separation_time(base) + T_FREE
    t_eval = np.linspace(0.0, t_end, N_SAMPLES)
    ref = plectrum.single_pluck(base, t_end=t_end, n_samples=N_SAMPLES, rtol=1e-13,
                                atol=1e-15).series["x"].to_numpy()
    problem = f"B1 gamma={gamma:g}"
    rows = []

    def record(method, tol, run, x_of, repeat=None, compile_s=float("nan")):
        one = time.perf_counter()
        x = x_of(run())
        one = time.perf_counter() - one
        t = median_time(run, repeat or repeats(one))
        rows.append({"problem": problem, "method": method, "tolerance": tol,
                     "error": float(np.max(np.abs(x - ref))), "median_s": t,
                     "compile_s": compile_s})

    def series_x(res):
        return res.series["x"].to_numpy()

    def plectrum_run(method, tol):
        return lambda: plectrum.single_pluck(base, t_end=t_end, n_samples=N_SAMPLES,
                                             method=method, rtol=tol, atol=tol * 1e-2)

    def scipy_run(method, tol):
        return lambda: scipy_pluck(base, t_end, t_eval, tol, tol * 1e-2, method)

    for tol in TOLS:
        for method in ("rk", "taylor"):
            record(f"plectrum {method}", tol, plectrum_run(method, tol), series_x)
        for method in ("RK45", "DOP853"):
            if (method == "RK45" and tol < 1e-8) or (quick and tol < 1e-8):
                continue  # seconds per pluck; the trend is clear
            record(f"scipy {method}", tol, scipy_run(method, tol), lambda x: x, repeat=3)
        try:
            if tol not in hy_builds:
                hy_builds[tol] = Heyoka(tol)
        except ImportError:
            continue
        h = hy_builds[tol]
        record("heyoka", tol, lambda h=h: h.pluck(base, t_end, t_eval), lambda x: x,
               compile_s=h.build_s)
    record("plectrum mdtm", float("nan"), plectrum_run("mdtm", 1.0), series_x)
    if gamma == 0.0:
        exact = linear.ExactPluck(plectrum.baseline(w_d=W_D))
        record("plectrum linear (exact)", float("nan"),
               lambda: exact.series(SPEED, W_D, t_eval), lambda out: out[0])
    return rows


def add_ratios(df):
    for other, col in (("scipy DOP853", "ratio_dop853"), ("heyoka", "ratio_heyoka")):
        ref = df[df["method"] == other].set_index(["problem", "tolerance"])["median_s"]
        df[col] = [ref.get((p, t), np.nan) / s for p, t, s in
                   zip(df["problem"], df["tolerance"], df["median_s"], strict=True)]
    return df


def b1_summary_only():
    """The pluck summary without a sampled series (what a sweep needs), gamma = 0."""
    base = plectrum.baseline(w_d=W_D).with_speed(SPEED)
    t_end = geometric_separation_time(base) + T_FREE
    rows = []
    for method, tol in (("rk", 1e-10), ("taylor", 1e-12), ("mdtm", 1.0)):
        def run(method=method, tol=tol):
            return plectrum.single_pluck(base, t_end=t_end, n_samples=2, method=method,
                                         rtol=tol, atol=tol * 1e-2)
        rows.append({"problem": "B1 summary gamma=0", "method": f"plectrum {method}",
                     "tolerance": tol if method != "mdtm" else np.nan,
                     "median_s": median_time(run, 41)})

    def run_linear():
        return linear.sweep(base, [SPEED], [W_D], t_end=t_end)
    rows.append({"problem": "B1 summary gamma=0", "method": "plectrum linear (exact)",
                 "tolerance": np.nan, "median_s": median_time(run_linear, 201)})
    return pd.DataFrame(rows)


# --- B2 periodic ---------------------------------------------------------------------------


def scipy_periodic(p, zone, revs, t_end, t_eval, rtol, atol):
    """Event-driven scipy loop over the zone passes (the contact law of DESIGN.md)."""
    entries, exits = zone_passes(p, zone, 0.0, revs)

    def rhs(t, s, contact):
        x, v, y = s
        f = p.kappa * (p.R * math.sin(p.omega * t + p.phi0) - x) if contact else 0.0
        return [v, -p.eta * v - x - p.gamma * x**3 + y + f, -p.rho * y - p.theta_e * v]

    def delta(t, s, contact):
        return p.R * math.sin(p.omega * t + p.phi0) - s[0]
    delta.terminal = True
    segs, t, s = [], 0.0, np.zeros(3)

    def go(t, s, stop, contact, watch):
        delta.direction = -1.0 if contact else 1.0
        sol = solve_ivp(rhs, (t, stop), s, rtol=rtol, atol=atol, method="DOP853",
                        args=(contact,), events=delta if watch else None, dense_output=True)
        segs.append((t, sol.t[-1], sol.sol))
        hit = watch and sol.t_events[0].size > 0
        return (sol.t_events[0][0], sol.y_events[0][0], True) if hit else (sol.t[-1],
                                                                           sol.y[:, -1], False)

    for a, b in zip(entries, exits, strict=True):
        t, s, _ = go(t, s, a, False, False) if a > t else (t, s, False)
        d = p.R * math.sin(p.omega * t + p.phi0) - s[0]
        contact = abs(d) < 1e-12 and p.R * p.omega * math.cos(p.omega * t + p.phi0) > s[1]
        while t < b:
            t, s, hit = go(t, s, b, contact, True)
            if not hit:
                break
            contact = not contact
    go(t, s, t_end, False, False)
    x = np.empty(len(t_eval))
    for a, b, sol in segs:
        m = (t_eval >= a) & (t_eval <= b)
        if m.any() and b > a:
            x[m] = sol(t_eval[m])[0]
    return x


def b2():
    return pd.DataFrame([row for zone in ("rising", "symmetric") for row in b2_zone(zone)])


def b2_zone(zone):
    base = plectrum.baseline()
    ref = plectrum.periodic_pluck(base, omega=0.05, revolutions=20, zone=zone, rtol=1e-13,
                                  atol=1e-15)
    t_eval = ref.series["t"].to_numpy()
    x_ref = ref.series["x"].to_numpy()
    t_end = ref.stats["t_end"]
    p = base.replace(omega=0.05)

    def run(method, tol):
        return lambda: plectrum.periodic_pluck(
            base, omega=0.05, revolutions=20, zone=zone, method=method, rtol=tol,
            atol=tol * 1e-2).series["x"].to_numpy()

    cases = [(f"plectrum {m}", tol, run(m, tol)) for m in ("rk", "taylor")
             for tol in (1e-8, 1e-10, 1e-12)]
    cases.append(("plectrum mdtm", np.nan, run("mdtm", 1.0)))
    cases.append(("scipy DOP853", 1e-10,
                  lambda: scipy_periodic(p, zone, 20, t_end, t_eval, 1e-10, 1e-12)))
    rows = []
    for name, tol, fn in cases:
        x = fn()
        rows.append({"problem": f"B2 periodic {zone}", "method": name, "tolerance": tol,
                     "error": float(np.max(np.abs(x - x_ref))),
                     "median_s": median_time(fn, 3 if "scipy" in name else 11)})
    return rows


# --- B3 sweep ------------------------------------------------------------------------------


def b3(quick):
    base = plectrum.baseline()
    speeds = np.linspace(5.0, 60.0, 100)
    overlaps = np.linspace(0.1, 6.0, 100)
    rows = []
    linear.sweep(base, speeds[:2], overlaps[:2])
    t = median_time(lambda: linear.sweep(base, speeds, overlaps), 5)
    rows.append({"problem": "B3 sweep 10000 plucks gamma=0", "method": "plectrum linear",
                 "plucks": 10000, "median_s": t, "plucks_per_s": 10000 / t})
    sub_s, sub_w = speeds[::10], overlaps[::20]  # 50 plucks for the slower paths
    for method, tol in (("mdtm", 1.0), ("taylor", 1e-10), ("rk", 1e-8)):
        def run(method=method, tol=tol):
            for v in sub_s:
                for w in sub_w:
                    plectrum.single_pluck(base.replace(w_d=w), v, n_samples=2, method=method,
                                          rtol=tol, atol=tol * 1e-2)
        n = len(sub_s) * len(sub_w)
        t = median_time(run, 3)
        rows.append({"problem": "B3 sweep gamma=0", "method": f"plectrum {method}",
                     "plucks": n, "median_s": t, "plucks_per_s": n / t})
    return pd.DataFrame(rows)


# --- B4 workflow ---------------------------------------------------------------------------


def b4():
    exe = shutil.which("snakemake") or str(Path(sys.executable).parent / "snakemake")
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        env = dict(os.environ, NUMBA_CACHE_DIR=str(Path(tmp) / "numba"))
        work = Path(tmp) / "work"
        cmd = [exe, "--cores", "2", "--directory", str(work), "--snakefile",
               str(ROOT / "Snakefile"), "--configfile", str(ROOT / "config/config.yaml"),
               "--quiet", "all"]
        for label, prep in (("cold (fresh results + NUMBA cache)", None),
                            ("warm (fresh results)", "results"), ("no-op rerun", "none")):
            if prep == "results":
                shutil.rmtree(work / "results")
            t0 = time.perf_counter()
            out = subprocess.run(cmd, env=env, capture_output=True, text=True)
            dt = time.perf_counter() - t0
            rows.append({"problem": "B4 workflow", "run": label, "seconds": dt,
                         "ok": out.returncode == 0})
    return pd.DataFrame(rows)


def work_precision_figure(df, out):
    from plectrum import plotting

    plt = plotting.plt
    with plt.rc_context(plotting.STYLE):
        fig, axes = plt.subplots(1, 2, figsize=(10, 3.8), sharey=True)
        for ax, problem in zip(axes, ["B1 gamma=0", "B1 gamma=0.01"], strict=True):
            d = df[df["problem"] == problem]
            colors = plt.cm.tab10.colors
            single = iter(["*", "D", "s"])
            for i, (m, g) in enumerate(d.groupby("method", sort=False)):
                style = "o-" if len(g) > 1 else next(single)
                ax.loglog(np.maximum(g["error"], 1e-16), g["median_s"] * 1e3, style, ms=6,
                          color=colors[i % 10], label=m)
            ax.set(xlabel=r"error $\max|x - x_{\mathrm{ref}}|$", title=problem)
            ax.invert_xaxis()
            ax.legend(fontsize=7, loc="upper left")
        axes[0].set_ylabel("median time per pluck (ms)")
        fig.tight_layout()
    plotting.save(fig, out / "work_precision")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=str(ROOT / "results/benchmarks"))
    ap.add_argument("--quick", action="store_true", help="skip scipy at tight tolerances")
    ap.add_argument("--no-workflow", action="store_true", help="skip B4")
    ap.add_argument("--plot-only", action="store_true", help="redraw the figure from b1.csv")
    args = ap.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    if args.plot_only:
        work_precision_figure(pd.read_csv(out / "b1.csv"), out)
        return
    t0 = time.perf_counter()
    base = plectrum.baseline()
    for method in ("rk", "taylor", "mdtm"):
        plectrum.single_pluck(base, speed=24.0, t_end=5.0, method=method)
    linear.sweep(base, [24.0], [3.0])
    print(f"numba first calls (compile or cache load): {time.perf_counter() - t0:.2f} s")
    pd.set_option("display.width", 200)
    results = {"b1": b1(args.quick), "b1_summary": b1_summary_only(), "b2": b2(),
               "b3": b3(args.quick)}
    if not args.no_workflow:
        results["b4"] = b4()
    for name, df in results.items():
        df.to_csv(out / f"{name}.csv", index=False)
        print(f"\n== {name} ==\n{df.to_string(index=False, float_format=lambda v: f'{v:.3g}')}")
    work_precision_figure(results["b1"], out)


if __name__ == "__main__":
    main()

"""Warm single pluck: plectrum's rk, taylor and mdtm against scipy solve_ivp, in one run.

Problem (B1): v_p = 24, w_d = 3, contact + 450 time units, 4501 samples, gamma = 0 and 0.01.
Reports JIT compile time separately, then medians of warm runs, and the max |x| difference of
each contender from a plectrum rk run at rtol 1e-13 (the reference).

    python benchmarks/bench_single_pluck.py
"""

from __future__ import annotations

import math
import statistics
import time

import numpy as np
from scipy.integrate import solve_ivp

import plectrum
from plectrum.contact import geometric_separation_time

SPEED, W_D, T_FREE, N_SAMPLES = 24.0, 3.0, 450.0, 4501


def median_time(fn, repeat):
    ts = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        ts.append(time.perf_counter() - t0)
    return statistics.median(ts)


def scipy_pluck(p, t_end, t_eval, rtol, atol, method):
    """What a user writes: contact phase with a terminal loss event, then free vibration."""
    def rhs(t, s, contact):
        x, v, y = s
        f = p.kappa * (p.R * math.sin(p.omega * t) - x) if contact else 0.0
        return [v, -p.eta * v - x - p.gamma * x**3 + y + f, -p.rho * y - p.theta_e * v]

    def loss(t, s, contact):
        return p.R * math.sin(p.omega * t) - s[0]
    loss.terminal, loss.direction = True, -1
    t_geo = geometric_separation_time(p)
    a = solve_ivp(rhs, (0.0, t_geo), [0, 0, 0], method=method, rtol=rtol, atol=atol,
                  events=loss, args=(True,), dense_output=True)
    t_s = a.t[-1]
    b = solve_ivp(rhs, (t_s, t_end), a.y[:, -1], method=method, rtol=rtol, atol=atol,
                  args=(False,), dense_output=True)
    x = np.where(t_eval <= t_s, a.sol(np.minimum(t_eval, t_s))[0], b.sol(
        np.maximum(t_eval, t_s))[0])
    return x


def run_problem(gamma):
    base = plectrum.baseline(w_d=W_D, gamma=gamma).with_speed(SPEED)
    t_end = geometric_separation_time(base) + T_FREE
    t_eval = np.linspace(0.0, t_end, N_SAMPLES)
    ref = plectrum.single_pluck(base, t_end=t_end, n_samples=N_SAMPLES, rtol=1e-13,
                                atol=1e-15).series["x"].to_numpy()

    def pluck(method, tol, **kw):
        return lambda: plectrum.single_pluck(base, t_end=t_end, n_samples=N_SAMPLES,
                                             method=method, rtol=tol, atol=tol * 1e-2, **kw)

    contenders = []
    for tol in (1e-6, 1e-8, 1e-10, 1e-12):
        contenders.append(("plectrum rk", tol, pluck("rk", tol), 21, "series"))
        contenders.append(("plectrum taylor", tol, pluck("taylor", tol), 21, "series"))
        for method in ("RK45", "DOP853"):
            if method == "RK45" and tol < 1e-10:
                continue  # minutes per pluck; the trend is clear from the looser tolerances
            contenders.append((f"scipy {method}", tol,
                               lambda tol=tol, method=method: scipy_pluck(
                                   base, t_end, t_eval, tol, tol * 1e-2, method), 3, "x"))
    contenders.append(("plectrum mdtm", 0.0, pluck("mdtm", 1.0), 21, "series"))

    rows = []
    for name, tol, fn, repeat, kind in contenders:
        out = fn()
        x = out.series["x"].to_numpy() if kind == "series" else out
        rows.append((name, tol, float(np.max(np.abs(x - ref))), median_time(fn, repeat)))
    return rows


def summary_only(gamma):
    """The pluck's summary (separation, impulse, release state, RMS over the run, energy)
    without sampling a series: what a sweep needs. Returns [(method, rtol, us, |dE|/E)]."""
    base = plectrum.baseline(w_d=W_D, gamma=gamma).with_speed(SPEED)
    t_end = geometric_separation_time(base) + T_FREE
    ref = plectrum.single_pluck(base, t_end=t_end, n_samples=2, rtol=1e-13, atol=1e-15)
    rows = []
    for method, tol in (("rk", 1e-10), ("taylor", 1e-10), ("taylor", 1e-12), ("mdtm", 1.0)):
        def fn(method=method, tol=tol):
            return plectrum.single_pluck(base, t_end=t_end, n_samples=2, method=method,
                                         rtol=tol, atol=tol * 1e-2)
        err = abs(fn().harvested_energy / ref.harvested_energy - 1.0)
        rows.append((method, tol, median_time(fn, 41) * 1e6, err))
    return rows


def main():
    t0 = time.perf_counter()
    plectrum.single_pluck(plectrum.baseline(), t_end=10.0)
    plectrum.single_pluck(plectrum.baseline(), t_end=10.0, method="taylor")
    plectrum.single_pluck(plectrum.baseline(), t_end=10.0, method="mdtm")
    print(f"first calls (JIT compile or cache load): {time.perf_counter() - t0:.3f} s")
    for gamma in (0.0, 0.01):
        rows = run_problem(gamma)
        dop = {tol: t for name, tol, _, t in rows if name == "scipy DOP853"}
        print(f"\nB1 single pluck, v_p={SPEED}, w_d={W_D}, gamma={gamma}, {N_SAMPLES} samples;"
              " error = max|x - x_ref|, x_ref = plectrum rk at rtol 1e-13")
        print(f"{'method':<17}{'rtol':>8}{'error':>11}{'median ms':>11}{'DOP853/this':>13}")
        for name, tol, err, t in rows:
            ratio = f"{dop[tol] / t:11.1f}x" if tol in dop else " " * 12
            tol_s = f"{tol:8.0e}" if tol else "       -"
            print(f"{name:<17}{tol_s}{err:>11.2e}{t * 1e3:>11.3f} {ratio}")
    print("\nB1 summary only (no series; gamma = 0): microseconds per pluck")
    print(f"{'method':<17}{'rtol':>8}{'us':>11}{'|dE/E|':>11}")
    for method, tol, us, err in summary_only(0.0):
        tol_s = f"{tol:8.0e}" if method != "mdtm" else "       -"
        print(f"plectrum {method:<8}{tol_s}{us:>11.1f}{err:>11.1e}")


if __name__ == "__main__":
    main()

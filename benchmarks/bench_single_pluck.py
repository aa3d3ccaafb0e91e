"""Warm single pluck: plectrum's numba RK against scipy solve_ivp, in one run.

Problem (issue 2 / B1): v_p = 24, w_d = 3, gamma = 0, contact + 450 time units, 4501 samples.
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


def main():
    base = plectrum.baseline(w_d=W_D).with_speed(SPEED)
    t_end = geometric_separation_time(base) + T_FREE
    t_eval = np.linspace(0.0, t_end, N_SAMPLES)

    t0 = time.perf_counter()
    plectrum.single_pluck(base, t_end=t_end, n_samples=N_SAMPLES)
    first_call = time.perf_counter() - t0
    print(f"first call (JIT compile or cache load + run): {first_call:.3f} s")

    ref = plectrum.single_pluck(base, t_end=t_end, n_samples=N_SAMPLES, rtol=1e-13,
                                atol=1e-15).series["x"].to_numpy()
    rows = []
    for rtol in (1e-6, 1e-8, 1e-10):
        def run_rk(rtol=rtol):
            return plectrum.single_pluck(base, t_end=t_end, n_samples=N_SAMPLES, rtol=rtol,
                                         atol=rtol * 1e-2)
        err = np.max(np.abs(run_rk().series["x"].to_numpy() - ref))
        rows.append(("plectrum rk", rtol, err, median_time(run_rk, 21)))
        for method in ("RK45", "DOP853"):
            def run_sp(rtol=rtol, method=method):
                return scipy_pluck(base, t_end, t_eval, rtol, rtol * 1e-2, method)
            err = np.max(np.abs(run_sp() - ref))
            rows.append((f"scipy {method}", rtol, err, median_time(run_sp, 3)))

    print(f"\nB1 single pluck, v_p={SPEED}, w_d={W_D}, gamma=0, {N_SAMPLES} samples")
    print(f"{'method':<14}{'rtol':>8}{'max|dx|':>12}{'median ms':>12}{'vs scipy DOP853':>18}")
    by_tol = {}
    for name, rtol, _err, t in rows:
        by_tol.setdefault(rtol, {})[name] = t
    for name, rtol, err, t in rows:
        ratio = by_tol[rtol]["scipy DOP853"] / t
        print(f"{name:<14}{rtol:>8.0e}{err:>12.2e}{t * 1e3:>12.3f}{ratio:>17.1f}x")


if __name__ == "__main__":
    main()

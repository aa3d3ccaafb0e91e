"""Where the time of the slow paths goes (CPU time, medians): sampling vs stepping vs Python.

    python benchmarks/profile_paths.py

Reaches into library kernels (``exact._series``, ``exact._summary_into``,
``exact.exact_kernel`` with its track_x/lean flags, ``taylor.taylor_stepper_step``,
``taylor.taylor_poly``, ``taylor.dtm_series``) to split the public calls of bench_all.py into their
parts; a library refactor may rename them (update here).
"""

from __future__ import annotations

import os
import statistics
import time

os.environ.setdefault("NUMBA_NUM_THREADS", "1")

# isort: off
# plectrum first: it points numba at the source-hashed cache, and numba reads that once (with
# numba imported first, kernels compiled from an older source could load and be timed)
import plectrum  # noqa: E402
import numpy as np  # noqa: E402
from numba import njit  # noqa: E402
# isort: on
import plectrum.batch  # noqa: E402
from plectrum.kernels import exact, taylor  # noqa: E402
from plectrum.kernels.columns import N_EVENT_COLS, N_SAMPLE_COLS  # noqa: E402
from plectrum.kernels.contact import geometric_separation_time, zone_passes  # noqa: E402
from plectrum.kernels.workspace import new_workspace  # noqa: E402


def cpu(fn, n=21):
    fn()
    ts = []
    for _ in range(n):
        t0 = time.process_time()
        fn()
        ts.append(time.process_time() - t0)
    return statistics.median(ts)


@njit
def _bare_taylor(p, s0, t0, t_end, rtol):
    """The Taylor stepper alone over a free phase (no event loop, no samples)."""
    ws = new_workspace()
    s = s0.copy()
    t, n = t0, 0
    while t < t_end:
        _, _, h, _ = taylor.taylor_stepper_step(t, s, t_end - t, False, p, ws, rtol, rtol * 1e-2)
        s[:] = ws.s_new
        t += h
        n += 1
    return n


@njit
def _summaries(p, sys, w_d, t_end, out, m):
    """m exact pluck summaries on one set of arrays, in jitted code (no dispatch per pluck)."""
    arrays = exact._summary_arrays(sys)
    for _ in range(m):
        exact._summary_into(p, sys, w_d, t_end, out, arrays)
    return out[0]


@njit
def _poly_loop(p, n, order, full):
    ws = new_workspace()
    s = np.zeros(7)
    s[0], s[1] = 20.0, 5.0
    for _ in range(n):
        if full:
            taylor.taylor_poly(0.0, s, 1.0, order, False, p, ws.X, ws.Y, ws.poly, ws.series)
        else:
            taylor.dtm_series(0.0, s[0], s[1], 0.0, 1.0, order, False, p, ws.X, ws.Y)
    return ws.X[3]


def us(seconds):
    return f"{seconds * 1e6:.1f} us"


def exact_paths():
    base = plectrum.baseline(w_d=3.0).with_speed(24.0).replace(phi0=0.0)
    t_end = geometric_separation_time(base) + 450.0
    t = np.linspace(0.0, t_end, 4501)
    sys_, p = exact.system(base), base.kernel_array()
    xy = np.empty((4501, 2))
    out = np.empty(len(exact.SUMMARY_COLUMNS))
    full = cpu(lambda: exact._series(p, sys_, 3.0, t, xy), 51)
    ends = cpu(lambda: exact._series(p, sys_, 3.0, t[[0, -1]], xy[:2]), 51)
    print("exact B1: _series kernel 4501 samples", us(full), "| 2 samples", us(ends),
          f"| sampling {(full - ends) / 4499 * 1e9:.0f} ns/sample (x and y)")
    print("exact B1: ExactPluck.series", us(cpu(lambda: exact.ExactPluck(base).series(
        24.0, 3.0, t), 51)), "(incl. system())", "| system()",
        us(cpu(lambda: exact.system(base), 51)))
    m = 1000
    print("exact summary: _summary_into kernel", us(cpu(lambda: _summaries(
        p, sys_, 3.0, t_end, out, m), 21) / m), "per pluck (arrays reused, as in a sweep)",
        "| exact.sweep 1 cell (public)",
        us(cpu(lambda: exact.sweep(base, [24.0], [3.0], t_end=t_end), 51)))
    b0 = plectrum.baseline()
    q = b0.replace(omega=0.05)
    en, ex = zone_passes(q, "rising", 0.0, 30)
    te = ex[-1] + 0.5 * q.period
    ev = np.zeros((16 * 31, N_EVENT_COLS))
    k = cpu(lambda: exact.exact_kernel(q.kernel_array(), sys_, en, ex, te, np.zeros(0),
                                np.zeros((0, N_SAMPLE_COLS)), ev, True, True), 51)
    print("exact periodic 30 rev: _run kernel", us(k), f"({us(k / 30)} per pass)",
          "| periodic_batch 1 cell", us(cpu(lambda: plectrum.batch.periodic_batch(
              b0, [0.05], b0.w_d, revolutions=30, method="exact"), 51)),
          "| periodic_pluck exact 2 samples", us(cpu(lambda: plectrum.periodic_pluck(
              b0, omega=0.05, revolutions=30, method="exact", dt_sample=1e9), 11)))


def taylor_path(gamma, rtol=1e-10):
    base = plectrum.baseline(w_d=3.0, gamma=gamma).with_speed(24.0).replace(phi0=0.0)
    p = base.kernel_array()
    t_end = geometric_separation_time(base) + 450.0
    order = taylor.taylor_order(rtol)

    def pluck():
        return plectrum.single_pluck(base, t_end=t_end, n_samples=2, method="taylor",
                                     rtol=rtol, atol=rtol * 1e-2)
    r = pluck()
    s0 = np.zeros(7)
    s0[:3] = r.release_state
    n_bare = _bare_taylor(p, s0, r.separation_time, t_end, rtol)
    bare = cpu(lambda: _bare_taylor(p, s0, r.separation_time, t_end, rtol))
    total = cpu(pluck)
    n = r.stats["n_steps"]
    m = 20000
    poly = cpu(lambda: _poly_loop(p, m, order, True), 7) / m
    series = cpu(lambda: _poly_loop(p, m, order, False), 7) / m
    short = cpu(lambda: plectrum.single_pluck(base, t_end=1.0, n_samples=2, method="taylor"),
                21)
    print(f"taylor gamma={gamma:g} rtol {rtol:g} order {order}: single_pluck summary "
          f"{total * 1e3:.2f} ms over {n} steps = {us(total / n)}/step; bare stepper "
          f"{us(bare / n_bare)}/step; taylor_poly (all 7 series, allocation-free) {us(poly)}; "
          f"dtm_series (x, y only, allocating: the MDTM's series) {us(series)}; "
          f"single_pluck t_end=1 (fixed cost) {us(short)}")


if __name__ == "__main__":
    exact_paths()
    for g in (0.0, 0.01):
        taylor_path(g)

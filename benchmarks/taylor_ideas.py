"""What the ideas of issue 25 for the Taylor path would buy, measured (not library code).

    python benchmarks/taylor_ideas.py     # ~2 minutes, most of it compiling the lane kernels

* `norm_probe`: heyoka's step-size norm (every state variable, quadratures included, with
  M = max(1, max |s|)) against the library's (x, v, y only) over B1's free phase: steps,
  error and CPU time, and steps against error order by order.
* `lanes_probe`: "SIMD across cells": the free-phase Taylor coefficients of `taylor_poly`
  for L cells at once (lane-major arrays), with and without numba's SLP vectoriser, against
  the scalar `taylor_poly`: ns per lane-step, bit-identity, packed instructions in the asm.

Reaches into `plectrum.kernels.taylor` (``taylor_poly``, ``taylor_order``,
``taylor_stepper_step``, ``STEP_SAFETY``) and the event log's columns; a library refactor
may rename them (update here). `benchmarks/profile_paths.py` measures where the time of the
library's paths goes today.
"""

from __future__ import annotations

import math
import re
import statistics
import time
from contextlib import contextmanager
from functools import partial

# isort: off
# profile_paths first: it imports plectrum before numba (the source-hashed cache, see there)
from profile_paths import _poly_loop  # noqa: E402
import numpy as np  # noqa: E402
import plectrum  # noqa: E402
from numba import njit  # noqa: E402
from numba.core import config as numba_config  # noqa: E402
# isort: on
from plectrum import parameters as par  # noqa: E402
from plectrum.kernels import taylor  # noqa: E402
from plectrum.kernels.columns import EV_HARVESTED, EV_IMPULSE, EV_T  # noqa: E402
from plectrum.kernels.contact import geometric_separation_time  # noqa: E402
from plectrum.kernels.workspace import new_workspace  # noqa: E402

# --- heyoka's step norm vs the library's ----------------------------------------------------

ALL_STATE = np.arange(7)  # heyoka's norm as the brief states it: every component of s
# the state heyoka_pluck.py integrates (quadratures=True): x, v, y, impulse, load energy
HEYOKA_STATE = np.array([0, 1, 2, 3, 6])
LIBRARY = np.zeros(0, np.int64)  # no components: the library's own rule (x, v, y)


@njit
def _heyoka_norm_step(t, s, h, p, ws, tol, comps):
    """`taylor.taylor_stepper_step` (free phase) with heyoka's step rule for atol = rtol = tol:
    the Jorba-Zou formula with M = max(1, max_{j in comps} |s_j|) and ||c_k|| over comps."""
    n = taylor.taylor_order(tol)
    poly, s_new = ws.poly, ws.s_new
    n_coef = taylor.taylor_poly(t, s, 1.0, n, False, p, ws.X, ws.Y, poly, ws.series)
    m = 1.0
    for j in comps:
        m = max(m, abs(s[j]))
    rho = math.inf
    for k in (n - 1, n):
        c = 0.0
        for j in comps:
            c = max(c, abs(poly[j, k]))
        if c > 0.0:
            rho = min(rho, (m / c) ** (1.0 / k))
    h_done = min(h, rho * taylor.STEP_SAFETY * math.exp(-0.7 / (n - 1)))
    scale = 1.0  # scale and evaluate: as taylor_stepper_step
    for k in range(n_coef):
        for j in range(7):
            poly[j, k] *= scale
        scale *= h_done
    for j in range(7):
        acc = 0.0
        for k in range(n_coef - 1, -1, -1):
            acc += poly[j, k]
        s_new[j] = acc
    return h_done


@njit
def _free_loop(p, s0, t0, t_end, rtol, atol, comps):
    """(steps, final state) of a bare Taylor loop over a free phase: the library's
    `taylor.taylor_stepper_step` if ``comps`` is empty, else `_heyoka_norm_step` with the norm
    over ``comps`` (and tol = rtol)."""
    ws = new_workspace()
    s = s0.copy()
    t, n = t0, 0
    while t < t_end:
        if comps.shape[0] == 0:
            _, _, h, _ = taylor.taylor_stepper_step(t, s, t_end - t, False, p, ws, rtol, atol)
        else:
            h = _heyoka_norm_step(t, s, t_end - t, p, ws, rtol, comps)
        s[:] = ws.s_new
        t += h
        n += 1
    return n, s


def _lib_loop(p, s0, t0, t_end, rtol, atol):
    """The library's stepper over the free phase: (steps, final state)."""
    return _free_loop(p, s0, t0, t_end, rtol, atol, LIBRARY)


def _heyoka_loop(p, s0, t0, t_end, tol, comps):
    """heyoka's norm over ``comps``: (steps, final state)."""
    return _free_loop(p, s0, t0, t_end, tol, tol, comps)


def _release_state(base, t_end, rtol):
    """(separation time, the 7-component state there: x, v, y and the running quadratures)."""
    r = plectrum.single_pluck(base, t_end=t_end, n_samples=2, method="taylor", rtol=rtol,
                              atol=rtol)
    ev = r.trajectory.events
    row = ev[ev[:, EV_T] == r.separation_time][0]
    s0 = np.empty(7)
    s0[:3] = r.release_state
    s0[3:] = row[EV_IMPULSE:EV_HARVESTED + 1]
    return r.separation_time, s0


def _interleaved(fns, rounds):
    """CPU seconds per call of each fn, run in turn within each round: (min, median)."""
    ts = [[] for _ in fns]
    for _ in range(rounds):
        for f, t in zip(fns, ts, strict=True):
            t0 = time.process_time()
            f()
            t.append(time.process_time() - t0)
    return [(min(t), statistics.median(t)) for t in ts]


def norm_probe(gamma=0.01, rounds=41):
    """Steps, error and CPU time of the free phase under the library's step norm and heyoka's.

    From the release state of a taylor single pluck (B1, ``rtol = atol = tol``; quadratures at
    their values at separation) to t_end, a bare Taylor loop with (a) the library's
    `taylor.taylor_stepper_step` (M and ||c_k|| over x, v, y, M >= atol/rtol = 1) and (b)
    heyoka's norm (M = max(1, max |s_j|), ||c_k|| over the components j; "all 7" is the brief's
    reading, "x v y I Q" the state heyoka_pluck.py integrates). The error of x(t_end) and
    v(t_end) is against the library stepper at rtol = atol = 1e-14 from the same state (so the
    contact phase does not enter); the heyoka-norm loop at 1e-14 is printed as a check of it.
    Then, with no timing, steps and error of the three rules for the orders of tol 1e-9..1e-13
    (equal error at which steps?).
    """
    base = plectrum.baseline(w_d=3.0, gamma=gamma).with_speed(24.0).replace(phi0=0.0)
    p = base.kernel_array()
    t_end = geometric_separation_time(base) + 450.0
    for tol in (1e-10, 1e-12):
        t0, s0 = _release_state(base, t_end, tol)
        _, ref = _lib_loop(p, s0, t0, t_end, 1e-14, 1e-14)
        _, ref_h = _heyoka_loop(p, s0, t0, t_end, 1e-14, ALL_STATE)
        runs = {"library (x v y)": partial(_lib_loop, p, s0, t0, t_end, tol, tol),
                "heyoka norm (all 7)": partial(_heyoka_loop, p, s0, t0, t_end, tol, ALL_STATE),
                "heyoka norm (x v y I Q)": partial(_heyoka_loop, p, s0, t0, t_end, tol,
                                                   HEYOKA_STATE)}
        times = _interleaved(list(runs.values()), rounds)
        print(f"norm probe gamma={gamma:g} tol {tol:g} (order {taylor.taylor_order(tol)}), "
              f"free phase {t0:.4f}..{t_end:.2f}, |s| at release {np.abs(s0).max():.1f}, at "
              f"t_end {np.abs(ref).max():.1f}; reference library 1e-14 x {ref[0]:.15g} v "
              f"{ref[1]:.15g} (heyoka-norm 1e-14 differs by {abs(ref_h[0] - ref[0]):.1e}, "
              f"{abs(ref_h[1] - ref[1]):.1e})")
        for (name, run), (tmin, tmed) in zip(runs.items(), times, strict=True):
            n, s = run()
            print(f"  {name:24s} {n:5d} steps  err x {abs(s[0] - ref[0]):.2e} v "
                  f"{abs(s[1] - ref[1]):.2e}  CPU min {tmin * 1e3:.3f} ms median "
                  f"{tmed * 1e3:.3f} ms ({tmin / n * 1e9:.0f} ns/step)")
    # tol enters the step only through the order: steps and max(err x, err v) per order
    rules = {"library": lambda tol: _lib_loop(p, s0, t0, t_end, tol, tol),
             "heyoka all 7": lambda tol: _heyoka_loop(p, s0, t0, t_end, tol, ALL_STATE),
             "heyoka x v y I Q": lambda tol: _heyoka_loop(p, s0, t0, t_end, tol, HEYOKA_STATE)}
    print("  steps / error by order (release state and reference of tol 1e-12):")
    for tol in (1e-9, 1e-10, 1e-11, 1e-12, 1e-13):
        cells = []
        for name, run in rules.items():
            n, s = run(tol)
            cells.append(f"{name} {n:5d} {max(abs(s[0] - ref[0]), abs(s[1] - ref[1])):.1e}")
        print(f"    tol {tol:.0e} order {taylor.taylor_order(tol)}: " + " | ".join(cells))


# --- SIMD across cells: the free-phase coefficients of L lanes at once -----------------------


def _make_lanes(L, fastmath=False):
    """(poly_lanes, loop) for L lanes, L a compile-time constant (numba freezes the closure's
    int), so LLVM may vectorise every innermost lane loop at its known trip count.

    poly_lanes(S, n, p, X, Y, Q, C, poly) is `taylor.taylor_poly` with in_contact False,
    h = 1 and q_offset 0, per lane l: S (7, L) the states, X, Y, Q (n + 2, L) the x, y and x~*x~
    series, C (L,) the cubic term's accumulator, poly (7, n + 1, L) the coefficients (poly[1]
    is V). The per-lane operations are taylor_poly's in its order (h dropped: x * 1.0 == x;
    the free force f = 0.0 kept, x + 0.0 is not x for x = -0.0); loop(p, S, n, m) calls it m
    times with arrays allocated once, as `_poly_loop`. The accumulators (Q[k], C, the quadrature
    rows) are in memory: LLVM cannot tell the arrays apart, and unrolls the short lane loops.
    """
    @njit(fastmath=fastmath)
    def poly_lanes(S, n, p, X, Y, Q, C, poly):
        eta, gam = p[par.P_ETA], p[par.P_GAMMA]
        rho, th, ec = p[par.P_E_RHO], p[par.P_E_THETA], p[par.P_E_CONST]
        for l in range(L):
            X[0, l] = S[0, l]
            X[1, l] = S[1, l]
            Y[0, l] = S[2, l]
        for k in range(n):
            for l in range(L):
                C[l] = 0.0
            if gam != 0.0:
                for l in range(L):
                    Q[k, l] = 0.0
                for r in range((k + 1) // 2):
                    for l in range(L):
                        Q[k, l] += X[r, l] * X[k - r, l]
                for l in range(L):
                    Q[k, l] *= 2.0
                if k % 2 == 0:
                    for l in range(L):
                        Q[k, l] += X[k // 2, l] * X[k // 2, l]
                for r in range(k + 1):
                    for l in range(L):
                        C[l] += Q[r, l] * X[k - r, l]
            a, b, i0, i1 = -eta * (k + 1), th * (k + 1), taylor.INV[k], taylor.INV[k + 1]
            for l in range(L):
                X[k + 2, l] = (a * X[k + 1, l]
                               + (-X[k, l] + Y[k, l] - gam * C[l] + 0.0)) * i0 * i1
                Y[k + 1, l] = (-rho * Y[k, l] - b * X[k + 1, l]) * i0
            if k == 0 and ec != 0.0:
                for l in range(L):
                    Y[1, l] += ec
        V = poly[1]
        for k in range(n + 1):
            for l in range(L):
                poly[0, k, l] = X[k, l]
                V[k, l] = (k + 1) * X[k + 1, l]
                poly[2, k, l] = Y[k, l]
        for j in range(3, 7):
            for l in range(L):
                poly[j, 0, l] = S[j, l]
        ratio = p[par.P_Q_RHO] / p[par.P_THETA]
        for k in range(n):
            de, dl = taylor.INV[k] * eta, taylor.INV[k] * ratio
            vv, yy = poly[5, k + 1], poly[6, k + 1]  # the accumulators, then the coefficients
            for l in range(L):
                poly[3, k + 1, l] = 0.0
                poly[4, k + 1, l] = 0.0
                vv[l] = 0.0
                yy[l] = 0.0
            for r in range((k + 1) // 2):
                for l in range(L):
                    vv[l] += V[r, l] * V[k - r, l]
                    yy[l] += Y[r, l] * Y[k - r, l]
            for l in range(L):
                vv[l] *= 2.0
                yy[l] *= 2.0
            if k % 2 == 0:
                for l in range(L):
                    vv[l] += V[k // 2, l] * V[k // 2, l]
                    yy[l] += Y[k // 2, l] * Y[k // 2, l]
            for l in range(L):
                vv[l] = de * vv[l]
                yy[l] = dl * yy[l]

    @njit(fastmath=fastmath)
    def loop(p, S, n, m):
        X, Y, Q = np.zeros((n + 2, L)), np.zeros((n + 2, L)), np.zeros((n + 2, L))
        C, poly = np.zeros(L), np.zeros((7, n + 1, L))
        for _ in range(m):
            poly_lanes(S, n, p, X, Y, Q, C, poly)
        return poly

    return poly_lanes, loop


# One lane-unrolled kernel: a line with "@" is repeated once per lane l ("@" -> l), so each
# lane's accumulator is a local (a register) and only the arrays are lane-major.
_UNROLLED = """
def poly_lanes(S, n, p, X, Y, poly):
    eta, gam = p[par.P_ETA], p[par.P_GAMMA]
    rho, th, ec = p[par.P_E_RHO], p[par.P_E_THETA], p[par.P_E_CONST]
    Q, V = poly[3], poly[1]  # poly[3]: x~*x~ until the impulse row is written
    X[0, @] = S[0, @]
    X[1, @] = S[1, @]
    Y[0, @] = S[2, @]
    for k in range(n):
        c@ = 0.0
        if gam != 0.0:
            q@ = 0.0
            for r in range((k + 1) // 2):
                q@ += X[r, @] * X[k - r, @]
            q@ *= 2.0
            if k % 2 == 0:
                q@ += X[k // 2, @] * X[k // 2, @]
            Q[k, @] = q@
            for r in range(k + 1):
                c@ += Q[r, @] * X[k - r, @]
        a, b, i0, i1 = -eta * (k + 1), th * (k + 1), taylor.INV[k], taylor.INV[k + 1]
        X[k + 2, @] = (a * X[k + 1, @] + (-X[k, @] + Y[k, @] - gam * c@ + 0.0)) * i0 * i1
        Y[k + 1, @] = (-rho * Y[k, @] - b * X[k + 1, @]) * i0
        if k == 0 and ec != 0.0:
            Y[1, @] += ec
    for k in range(n + 1):
        poly[0, k, @] = X[k, @]
        V[k, @] = (k + 1) * X[k + 1, @]
        poly[2, k, @] = Y[k, @]
    ratio = p[par.P_Q_RHO] / p[par.P_THETA]
    for k in range(n):
        de, dl = taylor.INV[k] * eta, taylor.INV[k] * ratio
        v@ = 0.0
        y@ = 0.0
        for r in range((k + 1) // 2):
            v@ += V[r, @] * V[k - r, @]
            y@ += Y[r, @] * Y[k - r, @]
        v@ *= 2.0
        y@ *= 2.0
        if k % 2 == 0:
            v@ += V[k // 2, @] * V[k // 2, @]
            y@ += Y[k // 2, @] * Y[k // 2, @]
        poly[5, k + 1, @] = de * v@
        poly[6, k + 1, @] = dl * y@
    for k in range(n + 1):
        poly[3, k, @] = 0.0
        poly[4, k, @] = 0.0
    for j in range(3, 7):
        poly[j, 0, @] = S[j, @]
"""


def _make_unrolled(L, fastmath=False):
    """(poly_lanes, loop) as `_make_lanes`, the kernel written out lane by lane (`_UNROLLED`):
    per lane the same operations in the same order, its accumulators in registers (no Q, C)."""
    ns = {"par": par, "taylor": taylor}
    exec("\n".join("\n".join(line.replace("@", str(l)) for l in range(L)) if "@" in line
                   else line for line in _UNROLLED.splitlines()), ns)
    poly_lanes = njit(fastmath=fastmath)(ns["poly_lanes"])

    @njit(fastmath=fastmath)
    def loop(p, S, n, m):
        X, Y, poly = np.zeros((n + 2, L)), np.zeros((n + 2, L)), np.zeros((7, n + 1, L))
        for _ in range(m):
            poly_lanes(S, n, p, X, Y, poly)
        return poly

    return poly_lanes, loop


@contextmanager
def _slp(on):
    """numba's SLP vectoriser on (if ``on``) for what compiles inside (numba reads
    ``config.SLP_VECTORIZE`` per compile; its default is off)."""
    old = numba_config.SLP_VECTORIZE
    numba_config.SLP_VECTORIZE = int(on) or old
    try:
        yield
    finally:
        numba_config.SLP_VECTORIZE = old


@njit
def _poly_one(p, s, n):
    """taylor.taylor_poly's coefficients (free phase, h = 1) of one state, as (7, n + 1)."""
    ws = new_workspace()
    taylor.taylor_poly(0.0, s, 1.0, n, False, p, ws.X, ws.Y, ws.poly, ws.series)
    return ws.poly[:, :n + 1].copy()


def _packed(asm):
    """Counts of packed (ymm, zmm) and scalar double arithmetic in an assembly listing."""
    ops = r"v(?:mul|add|sub|fmadd\w*|fmsub\w*|fnmadd\w*)"
    return {"zmm": len(re.findall(ops + r"pd\s[^\n]*%zmm", asm)),
            "ymm": len(re.findall(ops + r"pd\s[^\n]*%ymm", asm)),
            "xmm pd": len(re.findall(ops + r"pd\s[^\n]*%xmm", asm)),
            "sd": len(re.findall(ops + r"sd\s", asm)),
            "fma": len(re.findall(r"vf\w*m\w*(?:add|sub)\w*[ps]d\s", asm))}


def lanes_probe(lanes=(1, 4, 8, 16), m=20000, rounds=21, gamma=0.01):
    """ns per lane-step of the free-phase Taylor coefficients for L lanes at once vs the scalar.

    At the order of rtol 1e-10 (the same p, a different release-like state per lane), each
    lane kernel is checked lane by lane against `taylor.taylor_poly` (bit-identical, or the
    largest relative difference; <= 1e-15 asserted without fastmath), then timed against
    `_poly_loop` (taylor_poly in a loop, all 7 series): m calls per timing, all contenders in
    turn in each of ``rounds`` rounds in this process, min and median CPU time / (m L).
    Contenders: `_make_lanes` ("loops"), `_make_unrolled` ("unrolled") as numba compiles by
    default, and "unrolled" with numba's SLP vectoriser on for its compile only (off by default
    since numba#8705, a miscompilation); a fastmath build of the last (not acceptable in the
    library: its results depend on the CPU) is labelled. ``asm`` counts the packed (ymm, zmm)
    and scalar (sd) double arithmetic of the kernel: is the lane arithmetic vectorised?
    """
    import heyoka

    base = plectrum.baseline(w_d=3.0, gamma=gamma).with_speed(24.0).replace(phi0=0.0)
    p = base.kernel_array()
    n = taylor.taylor_order(1e-10)
    runs = {"scalar taylor_poly": (partial(_poly_loop, p, m, n, True), m, "")}
    kinds = [("loops", _make_lanes, False, False, lanes),
             ("unrolled", _make_unrolled, False, False, lanes),
             ("unrolled SLP", _make_unrolled, False, True, lanes[1:]),
             ("unrolled SLP fastmath", _make_unrolled, True, True, lanes[1:])]
    for name, make, fm, slp, ls in kinds:
        for L in ls:
            S = np.empty((7, L))
            for l in range(L):  # release-like states, one per lane
                S[:, l] = (1.9 + 0.1 * l, 38.5 - 1.5 * l, -0.058 + 0.003 * l, 38.6, 743.2,
                           0.71, 0.0095 * (l + 1))
            kernel, loop = make(L, fm)
            with _slp(slp):  # compiles both
                poly = loop(p, S, n, 1)
            same, worst = True, 0.0
            for l in range(L):
                ref = _poly_one(p, S[:, l].copy(), n)
                same &= bool(np.array_equal(poly[:, :, l], ref))
                worst = max(worst, float(np.max(np.abs(poly[:, :, l] - ref)
                                                / np.maximum(np.abs(ref), 1e-300))))
            assert fm or worst <= 1e-15, (name, L, worst)
            asm = _packed(kernel.inspect_asm(kernel.signatures[0]))
            note = ("bit-identical" if same else f"rel diff {worst:.0e}") + " | asm " + " ".join(
                f"{k} {v}" for k, v in asm.items())
            runs[f"{name} L={L}"] = (partial(loop, p, S, n, m), m * L, note)
    times = _interleaved([f for f, _, _ in runs.values()], rounds)
    print(f"lanes probe gamma={gamma:g} order {n} (rtol 1e-10): {m} calls x {rounds} rounds, "
          f"interleaved; ns per lane-step min / median (speed-up of the min vs scalar); "
          f"heyoka.recommended_simd_size() = {heyoka.recommended_simd_size()}")
    t_scalar = times[0][0] / m
    for (name, (_, per, note)), (tmin, tmed) in zip(runs.items(), times, strict=True):
        print(f"  {name:28s} {tmin / per * 1e9:6.1f} / {tmed / per * 1e9:6.1f} ns "
              f"(x{t_scalar * per / tmin:.2f})  {note}")


if __name__ == "__main__":
    norm_probe()
    lanes_probe()

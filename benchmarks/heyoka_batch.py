"""heyoka.py for throughput: many plucks in batch mode and in ensemble mode (B3, B5).

heyoka's documentation recommends, for many parameter sets of one system,
``taylor_adaptive_batch`` (one SIMD lane per parameter set; batch size = the SIMD width for
doubles, ``heyoka.recommended_simd_size()``: 8 on AVX-512) and, across cores,
``ensemble_propagate_until`` (threads), whose template may itself be a batch integrator.
Two forms (classes below): `PhaseChain`, the batch integrators chained phase by phase (events
only inside the zone), and `SwitchedCells`, one integrator for the whole run, which
``ensemble_propagate_until`` needs. Both make the contact a runtime parameter that event
callbacks switch (the "wavy ramp" pattern of heyoka's batch tutorial: terminal events whose
callbacks change the dynamics and return True to go on):

    x' = v,  v' = -eta v - x - gamma x^3 + y + s kappa (u - x),  y' = -rho y - theta_e v,
    impulse' = s kappa (u - x),  load' = (rho / theta_e) y^2,      u = R sin(omega t + phi0).

* ``s`` (contact) is a parameter per lane. Terminal events: delta = u - x crossing zero
  (rising inside the zone: contact starts; falling in contact: loss) and, in `SwitchedCells`,
  u - w_d rising (the zone exit: a contact ends there, geometric); whether t is inside the
  rising zone is computed from the lane's omega, phi0 and w_d (`_in_zone`). The contact law is
  the one of docs/architecture.md for one plectrum and the rising zone; from rest the first
  pass starts in contact at tau = 0 (delta = 0 and rising there).
* The parameters the cells share (R, eta, kappa, rho, theta_e, gamma) are folded into the
  expressions as constants (the fastest code heyoka makes); omega, phi0, w_d and s are
  runtime parameters. The callbacks count each lane's contact episodes and the end of its last
  contact (`_Lanes`: an ensemble deep-copies every callback, so each keeps its own).
* Integrators are built once (their LLVM build is timed apart, ``build_s``) and reused.
* Batch mode: per-lane end times (``propagate_until`` with one time per lane); a batch not
  filled by the cells is padded with copies of its last cell. Ensemble mode: the template is
  the batch integrator, one ensemble iteration per batch of cells; ``ensemble_propagate_until``
  takes one end time for all iterations, so each lane starts at T - t_end_c (phase shifted by
  -omega (T - t_end_c)), which integrates exactly t_end_c.
"""

from __future__ import annotations

import copy
import math
import threading
import time

import numpy as np

P_OMEGA, P_PHI0, P_WD, P_S = range(4)
N_PARS = 4
N_STATE = 5  # x, v, y, impulse, load energy


def _system(hy, base):
    x, v, y, imp, load = hy.make_vars("x", "v", "y", "impulse", "load")
    om, ph, wd, s = (hy.par[i] for i in (P_OMEGA, P_PHI0, P_WD, P_S))
    u = base.R * hy.sin(om * hy.time + ph)
    delta = u - x
    force = s * base.kappa * delta
    acc = -base.eta * v - x + y + force
    if base.gamma != 0.0:
        acc = acc - base.gamma * x * x * x
    rhs = [(x, v), (v, acc), (y, -base.rho * y - base.theta_e * v), (imp, force),
           (load, base.rho / base.theta_e * y * y)]
    return rhs, delta, u, wd


def _in_zone(t, omega, phi0, w_d, R, periodic):
    """Is the plectrum in the rising zone at t (0 <= psi mod 2 pi <= asin(w_d/R)); a single
    pluck has one pass, psi in [0, asin(w_d/R)]."""
    psi = omega * t + phi0
    if periodic:
        psi = math.fmod(psi, 2.0 * math.pi)
    return 0.0 <= psi <= math.asin(w_d / R)


class _Lanes:
    """Per-lane records of an event's callback (arrays over the batch; scalar: length 1).
    Each callback keeps its own: an ensemble deep-copies every callback apart."""

    def __init__(self, n, R, periodic):
        self.R, self.periodic = R, periodic
        self.count = np.zeros(n)  # contact starts (delta) / contacts ended at the exit (exit)
        self.last = np.zeros(n)  # time of the last contact end this callback made

    def reset(self, t0):
        self.count[:] = 0.0
        self.last[:] = t0


class _OnDelta(_Lanes):
    """delta = u - x crossing zero: rising inside the zone, contact starts (s = 1); falling
    in contact, the loss (s = 0). ``periodic=None``: the integrator runs only inside a pass
    (`PhaseChain`), so the zone test is skipped."""

    def lane(self, pars, t, d_sgn, i):
        if pars[P_S] == 0.0:
            if d_sgn > 0 and (self.periodic is None or _in_zone(
                    t, pars[P_OMEGA], pars[P_PHI0], pars[P_WD], self.R, self.periodic)):
                pars[P_S] = 1.0
                self.count[i] += 1.0
        elif d_sgn < 0:
            pars[P_S] = 0.0
            self.last[i] = t
        return True


class _OnExit(_Lanes):
    """u - w_d rising: the plectrum leaves the zone, a contact ends there (geometric)."""

    def lane(self, pars, t, d_sgn, i):
        if pars[P_S] == 1.0:
            pars[P_S] = 0.0
            self.count[i] += 1.0
            self.last[i] = t
        return True


class _Scalar:
    def __init__(self, rule):
        self.rule = rule

    def __call__(self, ta, d_sgn):
        return self.rule.lane(ta.pars, ta.time, int(d_sgn), 0)


class _Batch:
    def __init__(self, rule):
        self.rule = rule

    def __call__(self, ta, d_sgn, i):
        return self.rule.lane(ta.pars[:, i], ta.time[i], int(d_sgn), i)


def _check(base):
    if base.n_plectra != 1:
        raise ValueError("the heyoka contenders model one plectrum")


class SwitchedCells:
    """Cells (omega_c, w_d_c) of ``base`` from rest (tau = 0 at the first contact, phi0 = 0)
    for ``t_end`` each, by heyoka in one of three modes: ``scalar`` (one ``taylor_adaptive``,
    cell after cell), ``batch`` (``taylor_adaptive_batch``, ``batch_size`` cells at once),
    ``ensemble`` (``ensemble_propagate_until`` of the batch integrator on ``workers``
    threads). ``periodic``: the plectrum comes back every revolution; otherwise a single pluck
    (one pass)."""

    def __init__(self, base, tol, mode="batch", periodic=False, batch_size=None, workers=2):
        import heyoka as hy

        _check(base)
        if mode not in ("scalar", "batch", "ensemble"):
            raise ValueError(mode)
        self.hy, self.mode, self.workers = hy, mode, workers
        rhs, delta, u, wd = _system(hy, base)
        batch = mode != "scalar"
        self.batch_size = (batch_size or hy.recommended_simd_size()) if batch else 1
        n = self.batch_size
        wrap, event = (_Batch, hy.t_event_batch) if batch else (_Scalar, hy.t_event)
        events = [event(delta, callback=wrap(_OnDelta(n, base.R, periodic))),
                  event(u - wd, callback=wrap(_OnExit(n, base.R, periodic)),
                        direction=hy.event_direction.positive)]
        t0 = time.perf_counter()
        if batch:
            self.ta = hy.taylor_adaptive_batch(rhs, np.zeros((N_STATE, n)), tol=tol,
                                               t_events=events, pars=np.zeros((N_PARS, n)))
        else:
            self.ta = hy.taylor_adaptive(rhs, np.zeros(N_STATE), tol=tol, t_events=events,
                                         pars=np.zeros(N_PARS))
        self.build_s = time.perf_counter() - t0

    @staticmethod
    def _start(ta, pars, t0):
        """Reset ``ta`` to rest at t0 in contact (the pluck from rest: delta = 0 rising)."""
        if np.ndim(t0):
            ta.set_time(t0)
        else:
            ta.time = t0
        ta.state[:] = 0.0
        ta.pars[:] = pars
        ta.reset_cooldowns()
        for ev in ta.t_events:
            ev.callback.rule.reset(t0)

    @staticmethod
    def _read(ta):
        """(contact episodes, end of the last contact) per lane, from the callbacks."""
        on_delta, on_exit = (ev.callback.rule for ev in ta.t_events)
        return 1.0 + on_delta.count, np.maximum(on_delta.last, on_exit.last)

    def run(self, omega, w_d, t_end):
        """Per cell (arrays over the cells): n_contacts, separation_time (end of the last
        contact) [T], impulse [W/T], harvested_energy [E], x_end [W]."""
        omega = np.asarray(omega, dtype=float)
        w_d = np.broadcast_to(np.asarray(w_d, dtype=float), omega.shape)
        t_end = np.broadcast_to(np.asarray(t_end, dtype=float), omega.shape)
        n = len(omega)
        t0 = np.zeros(n)
        if self.mode == "ensemble":  # one end time T: each lane integrates exactly t_end
            t0 = float(t_end.max()) - t_end
        pars = np.zeros((N_PARS, n))
        pars[P_OMEGA], pars[P_WD], pars[P_S] = omega, w_d, 1.0
        pars[P_PHI0] = np.mod(-omega * t0, 2.0 * math.pi)
        out = np.empty((N_STATE + 2, n))
        if self.mode == "scalar":
            self._scalar(pars, t0, t_end, out)
        elif self.mode == "batch":
            self._batch(pars, t0, t_end, out)
        else:
            self._ensemble(pars, t0, t_end, out)
        return {"n_contacts": out[N_STATE], "separation_time": out[N_STATE + 1] - t0,
                "impulse": out[3], "harvested_energy": out[4], "x_end": out[0]}

    def _scalar(self, pars, t0, t_end, out):
        ta = self.ta
        for c in range(pars.shape[1]):
            self._start(ta, pars[:, c], float(t0[c]))
            ta.propagate_until(float(t_end[c]))
            out[:N_STATE, c] = ta.state
            nc, last = self._read(ta)
            out[N_STATE, c], out[N_STATE + 1, c] = nc[0], last[0]

    def _lanes(self, n):
        """Cell indices of each batch (the last padded with copies of its last cell)."""
        b = self.batch_size
        return [np.minimum(np.arange(i, i + b), n - 1) for i in range(0, n, b)]

    def _batch(self, pars, t0, t_end, out):
        ta = self.ta
        for idx in self._lanes(pars.shape[1]):
            self._start(ta, pars[:, idx], t0[idx])
            ta.propagate_until(t_end[idx] + t0[idx])
            out[:N_STATE, idx] = ta.state
            out[N_STATE, idx], out[N_STATE + 1, idx] = self._read(ta)

    def _ensemble(self, pars, t0, t_end, out):
        lanes = self._lanes(pars.shape[1])

        def gen(ta, i):
            self._start(ta, pars[:, lanes[i]], t0[lanes[i]])
            return ta
        T = float((t0 + t_end).max())
        res = self.hy.ensemble_propagate_until(self.ta, T, len(lanes), gen,
                                               max_workers=self.workers)
        for idx, r in zip(lanes, res, strict=True):
            out[:N_STATE, idx] = r[0].state
            out[N_STATE, idx], out[N_STATE + 1, idx] = self._read(r[0])


class PhaseChain:
    """The phase chain of heyoka_pluck.py in batch mode: per lane the passes' entry and exit
    times are known (closed form), so a batch integrator without events carries every lane to
    its next zone entry and one with the delta event (the contact switch ``s``) from there to
    the exit, lane times per lane; event detection runs only inside the zone. One thread;
    ``map`` runs the batches on a thread pool (heyoka releases the GIL while it integrates)."""

    def __init__(self, base, tol, batch_size=None):
        import heyoka as hy

        _check(base)
        self.hy = hy
        self.batch_size = n = batch_size or hy.recommended_simd_size()
        rhs, delta, _, _ = _system(hy, base)
        x, v, y = hy.make_vars("x", "v", "y")
        acc = -base.eta * v - x + y
        if base.gamma != 0.0:
            acc = acc - base.gamma * x * x * x
        free = [(lhs, r) for (lhs, _), r in
                zip(rhs, [v, acc, -base.rho * y - base.theta_e * v, 0.0 * x,
                          base.rho / base.theta_e * y * y], strict=True)]
        t0 = time.perf_counter()
        self.ta_f = hy.taylor_adaptive_batch(free, np.zeros((N_STATE, n)), tol=tol)
        self.ta_z = hy.taylor_adaptive_batch(
            rhs, np.zeros((N_STATE, n)), tol=tol, pars=np.zeros((N_PARS, n)),
            t_events=[hy.t_event_batch(delta, callback=_Batch(_OnDelta(n, base.R, None)))])
        self.build_s = time.perf_counter() - t0
        self._local = threading.local()

    def _pair(self):
        """This thread's copies of the two integrators (made on its first batch)."""
        if not hasattr(self._local, "pair"):
            self._local.pair = copy.deepcopy(self.ta_f), copy.deepcopy(self.ta_z)
        return self._local.pair

    def run(self, omega, w_d, entries, exits, t_end, pool=None):
        """Cells from rest (pass 1 plucks at its entry, tau = 0), passes (entries, exits) of
        shape (cells, passes), to t_end per cell. Same outputs as SwitchedCells.run."""
        omega = np.asarray(omega, dtype=float)
        n = len(omega)
        out = np.empty((N_STATE + 2, n))
        lanes = [np.minimum(np.arange(i, i + self.batch_size), n - 1)
                 for i in range(0, n, self.batch_size)]
        args = (omega, np.broadcast_to(w_d, omega.shape), np.asarray(entries),
                np.asarray(exits), np.broadcast_to(t_end, omega.shape), out)
        if pool is None:
            for idx in lanes:
                self._lanes(self.ta_f, self.ta_z, idx, *args)
        else:  # each worker thread keeps its own pair of integrators across calls
            list(pool.map(lambda idx: self._lanes(*self._pair(), idx, *args), lanes))
        return {"n_contacts": out[N_STATE], "separation_time": out[N_STATE + 1],
                "impulse": out[3], "harvested_energy": out[4], "x_end": out[0]}

    @staticmethod
    def _lanes(ta_f, ta_z, idx, omega, w_d, entries, exits, t_end, out):
        b = len(idx)
        state, t = np.zeros((N_STATE, b)), np.zeros(b)
        pars = np.zeros((N_PARS, b))
        pars[P_OMEGA], pars[P_WD], pars[P_S] = omega[idx], w_d[idx], 1.0
        count, last = np.ones(b), np.zeros(b)  # pass 1 plucks from rest at its entry
        rule = ta_z.t_events[0].callback.rule

        def free_to(stop):
            ta_f.set_time(t)
            ta_f.state[:] = state
            ta_f.propagate_until(stop)
            return ta_f.state.copy()
        for k in range(entries.shape[1]):
            if k:
                state = free_to(entries[idx, k])
            t = entries[idx, k]
            ta_z.set_time(t)
            ta_z.state[:] = state
            ta_z.pars[:] = pars
            ta_z.reset_cooldowns()
            rule.reset(0.0)
            ta_z.propagate_until(exits[idx, k])
            state, t = ta_z.state.copy(), exits[idx, k]
            count += rule.count
            last = np.maximum(last, rule.last)
            geometric = ta_z.pars[P_S] == 1.0  # in contact at the exit: it ends there
            last[geometric] = t[geometric]
            pars[P_S] = 0.0
        state = free_to(t_end[idx])
        out[:N_STATE, idx] = state
        out[N_STATE, idx], out[N_STATE + 1, idx] = count, last

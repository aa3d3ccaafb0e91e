"""An independent oracle for the interface circuits: scipy solve_ivp, one segment per phase,
terminal events and restarts, written from the circuit table of docs/architecture.md.

Nothing here imports plectrum. Unlike the library (which books the battery's, the diodes' and
the blocked storage's energies in closed form and ties y_s to y while conducting), it carries
the storage voltage y_s, the harvested energy and the circuit loss as integrated states.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.integrate import solve_ivp

# state: x, v, y, impulse, work, damping, harvested, loss, y_s
X, V, Y, IMP, WORK, DAMP, HARV, LOSS, YS = range(9)


def _rates(t, s, p, c, phase, contact, u):
    x, v, y, ys = s[X], s[V], s[Y], s[YS]
    f = p["kappa"] * (u(t) - x) if contact else 0.0
    th = p["theta_e"]
    kind = c["circuit"]
    out = np.zeros(9)
    out[X] = v
    out[V] = -p["eta"] * v - x - p["gamma"] * x**3 + y + f
    out[IMP], out[WORK], out[DAMP] = f, f * v, p["eta"] * v * v
    if kind == "resistor":
        out[Y] = -c["rho"] * y - th * v
        out[HARV] = c["rho"] / th * y * y
    elif kind == "storage":
        cs, rs = c["capacitance_ratio"], c["load"]
        if phase == 0:
            out[Y] = -th * v
            out[YS] = -rs / cs * ys
        else:
            out[YS] = (-phase * th * v - rs * ys) / (1.0 + cs)
            out[Y] = phase * out[YS]
            i_b = cs * out[YS] + rs * ys
            out[LOSS] = c["diode_drop"] * i_b / th
        out[HARV] = rs * ys * ys / th
    else:  # battery, sshi conduct on a constant voltage; sece is open between switches
        if phase == 0:
            out[Y] = -th * v
        else:
            out[HARV] = c["voltage"] * (-phase * v)
            out[LOSS] = c["diode_drop"] * (-phase * v)
    return out


def _threshold(c, s):
    if c["circuit"] == "storage":
        return s[YS] + c["diode_drop"]
    return c["voltage"] + c["diode_drop"]


def circuit_run(p, c, zone_passes, t_end, t_eval=(), rtol=1e-12, atol=1e-14):
    """Run from rest through ``zone_passes`` [(entry, exit)] to t_end. ``p``: eta, gamma,
    kappa, R, omega, phi0, theta_e; ``c``: {"circuit": name, fields...}. Returns a dict with
    ``events`` [(name, t)], ``state`` (the final 9-vector), ``x`` at t_eval and ``episodes``."""
    R, om, ph = p["R"], p["omega"], p["phi0"]

    def u(t):
        return R * math.sin(om * t + ph)

    def du(t):
        return R * om * math.cos(om * t + ph)

    kind = c["circuit"]
    switching = kind in ("sece", "sshi")
    bridge = kind in ("battery", "storage", "sshi")
    s = np.zeros(9)
    if kind == "storage":
        s[YS] = c.get("voltage0", 0.0)
    t, phase, contact, sref = 0.0, 0, False, 0.0
    events, episodes, segments = [], [], []
    boundary = kind == "storage" and s[YS] + c["diode_drop"] == 0.0

    def watch(in_zone):
        """(name, function, direction) of every event the current state can meet."""
        out = []
        if in_zone:
            out.append(("contact", lambda tt, ss: u(tt) - ss[X], -1.0 if contact else 1.0))
        if bridge and phase == 0:
            for side in (1, -1):
                out.append((f"start{side:+d}",
                            lambda tt, ss, sd=side: sd * ss[Y] - _threshold(c, ss), 1.0))
        if phase != 0 and kind == "battery":
            out.append(("end", lambda tt, ss: ss[V], float(phase)))
        if phase != 0 and kind == "storage":
            def i_b(tt, ss):
                r = _rates(tt, ss, p, c, phase, contact, u)
                return c["capacitance_ratio"] * r[YS] + c["load"] * ss[YS]
            out.append(("end", i_b, -1.0))
        if switching and sref != 0.0:
            out.append(("switch", lambda tt, ss: ss[V], -sref))
        return out

    def advance(t_stop, in_zone):
        nonlocal t, s
        active = watch(in_zone)
        fns = []
        for _, g, d in active:
            fn = (lambda g_: lambda tt, ss, *_args: g_(tt, ss))(g)
            fn.terminal, fn.direction = True, d
            fns.append(fn)
        sol = solve_ivp(_rates, (t, t_stop), s, method="DOP853", rtol=rtol, atol=atol,
                        args=(p, c, phase, contact, u), events=fns or None, dense_output=True)
        segments.append((t, sol.t[-1], sol.sol))
        hits = [(sol.t_events[i][0], i) for i in range(len(fns)) if sol.t_events[i].size]
        hits = [h for h in hits if not (h[0] == t and active[h[1]][0] == "switch")]
        if not hits:
            t, s = sol.t[-1], sol.y[:, -1].copy()
            return None
        t_hit, i = min(hits)
        s = sol.sol(t_hit).copy()
        t = t_hit
        return active[i][0]

    def apply(name):
        nonlocal phase, contact, sref, boundary
        if name == "contact":
            contact = not contact
            return
        if name.startswith("start"):
            phase = int(name[5:])
            s[Y] = phase * _threshold(c, s)
            boundary = False
            events.append(("conduction_start", t))
            return
        if name == "end":
            if kind == "storage":
                s[Y] = phase * _threshold(c, s)
            phase = 0
            events.append(("conduction_end", t))
            return
        # a switch at a zero of x'
        if phase != 0:
            phase = 0
            events.append(("conduction_end", t))
        e = s[Y] ** 2 / (2.0 * p["theta_e"])
        if kind == "sece":
            s[HARV] += c["efficiency"] * e
            s[LOSS] += (1.0 - c["efficiency"]) * e
            s[Y] = 0.0
        else:
            s[LOSS] += (1.0 - c["inversion"] ** 2) * e
            s[Y] = -c["inversion"] * s[Y]
        a = _rates(t, s, p, c, phase, contact, u)[V]
        sref = 0.0 if a == 0.0 else math.copysign(1.0, a)
        events.append(("switch", t))

    def run_to(t_stop, in_zone):
        nonlocal sref, contact
        while t < t_stop:
            if boundary and phase == 0 and s[V] != 0.0:
                apply(f"start{1 if s[V] < 0 else -1:+d}")  # the current flows into the bridge
            hit = advance(t_stop, in_zone)
            if switching and sref == 0.0 and s[V] != 0.0:
                sref = math.copysign(1.0, s[V])
            if hit is None:
                return
            if hit == "contact":
                if contact:
                    episodes.append((start[0], t, "loss"))
                else:
                    start[0] = t
            apply(hit)

    start = [0.0]
    for t_in, t_out in zone_passes:
        if t_in >= t_end:
            break
        run_to(t_in, False)
        contact = abs(u(t) - s[X]) <= 1e-12 and du(t) - s[V] > 0
        if contact:
            start[0] = t
        run_to(t_out, True)
        if contact:
            episodes.append((start[0], t, "geometric"))
            contact = False
    run_to(t_end, False)
    t_eval = np.asarray(t_eval, dtype=float)
    x_eval = np.full(len(t_eval), np.nan)
    for a, b, sol in segments:
        m = (t_eval >= a) & (t_eval <= b)
        if m.any() and b > a:
            x_eval[m] = sol(t_eval[m])[X]
    return {"events": events, "state": s, "x": x_eval, "episodes": episodes}

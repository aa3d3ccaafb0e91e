"""Independent oracles written the way a user would: scipy solve_ivp with terminal events and
restarts, and the exact solution of the linear (gamma = 0) system by matrix exponentials.

Nothing here imports plectrum's numerics: the contact law is re-implemented from DESIGN.md.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.integrate import solve_ivp
from scipy.linalg import expm


def passes(R, omega, phi0, w_d, zone, n, n_plectra=1):
    """Zone passes [entry, exit] after t = 0, from the phase intervals (independent of plectrum).
    With N plectra the k-th plectrum's intervals are shifted by 2 pi k / N."""
    a = math.asin(w_d / R)
    lo = 0.0 if zone == "rising" else -a
    out = []
    k = -n_plectra
    while len(out) < n:
        t_in = (2 * math.pi * k / n_plectra + lo - phi0) / omega
        t_out = (2 * math.pi * k / n_plectra + a - phi0) / omega
        if t_out > 0:
            out.append((max(t_in, 0.0), t_out))
        k += 1
    return out


def scipy_run(p, zone_passes, t_end, t_eval, rtol=1e-12, atol=1e-14, method="DOP853"):
    """Event-driven scipy run. ``p`` is a dict with eta, gamma, kappa, R, omega, phi0, rho,
    theta_e (and optionally n_plectra: the plectrum in the zone during pass j is the one at
    phase omega t + phi0 - 2 pi j' / N, j' its index on the rotor). Returns (episodes, x at
    t_eval) with episodes = [(start, end, ending, impulse)]."""
    eta, gam, kap = p["eta"], p["gamma"], p["kappa"]
    R, om, rho, th = p["R"], p["omega"], p["rho"], p["theta_e"]
    n_plectra = p.get("n_plectra", 1)
    shift = [p["phi0"]]  # the phase of the plectrum in the zone (set per pass below)

    def u(t):
        return R * np.sin(om * t + shift[0])

    def f(t, s, contact):
        x, v, y = s[0], s[1], s[2]
        fc = kap * (u(t) - x) if contact else 0.0
        return [v, -eta * v - x - gam * x**3 + y + fc, -rho * y - th * v, fc,
                rho / th * y * y]

    def delta(t, s):
        return u(t) - s[0]

    s = np.zeros(5)
    t = 0.0
    segments = []
    episodes = []
    start = None

    def advance(t, s, t_stop, contact, watch):
        ev = None
        if watch:
            ev = lambda tt, ss, _contact: delta(tt, ss)  # noqa: E731
            ev.terminal = True
            ev.direction = -1.0 if contact else 1.0
        while t < t_stop:
            sol = solve_ivp(f, (t, t_stop), s, method=method, rtol=rtol, atol=atol,
                            args=(contact,), events=ev, dense_output=True)
            segments.append((t, sol.t[-1], sol.sol))
            if watch and sol.t_events[0].size:
                return sol.t_events[0][0], sol.y_events[0][0], True
            return sol.t[-1], sol.y[:, -1], False
        return t, s, False

    for t_in, t_out in zone_passes:
        if t_in >= t_end:
            break
        t, s, _ = advance(t, s, t_in, False, False)
        # the plectrum whose zone this is: its index j' rounds (omega t_out + phi0) N / 2 pi
        j = round((om * t_out + p["phi0"]) * n_plectra / (2 * math.pi))
        shift[0] = p["phi0"] - 2 * math.pi * j / n_plectra
        ph = shift[0]
        contact = abs(delta(t, s)) <= 1e-12 and R * om * math.cos(om * t + ph) - s[1] > 0
        if contact:
            start = (t, s[3])
        while t < t_out:
            t, s, hit = advance(t, s, t_out, contact, True)
            if not hit:
                break
            if contact:
                episodes.append((start[0], t, "loss", s[3] - start[1]))
                contact = False
            else:
                contact = True
                start = (t, s[3])
        if contact:
            episodes.append((start[0], t, "geometric", s[3] - start[1]))
    t, s, _ = advance(t, s, t_end, False, False)

    x_eval = np.full(len(t_eval), np.nan)
    for a, b, sol in segments:
        m = (t_eval >= a) & (t_eval <= b)
        if m.any() and b > a:
            x_eval[m] = sol(t_eval[m])[0]
    return episodes, x_eval, s


def linear_contact_matrix(p):
    """5x5 generator of (x, v, y, sin(omega t), cos(omega t)) in contact, gamma = 0, phi0 = 0."""
    eta, kap, R, om, rho, th = (p[k] for k in ("eta", "kappa", "R", "omega", "rho", "theta_e"))
    return np.array([
        [0, 1, 0, 0, 0],
        [-1 - kap, -eta, 1, kap * R, 0],
        [0, -th, -rho, 0, 0],
        [0, 0, 0, 0, om],
        [0, 0, 0, -om, 0],
    ], dtype=float)


def linear_free_matrix(p):
    return np.array([[0, 1, 0], [-1, -p["eta"], 1], [0, -p["theta_e"], -p["rho"]]], dtype=float)


def exact_linear_pluck(p, w_d, t_eval):
    """Exact single pluck from rest for gamma = 0: contact end by brentq on the exact contact
    solution, then free vibration by expm. Returns (t_end_contact, ending, release, x(t_eval))."""
    from scipy.optimize import brentq

    A = linear_contact_matrix(p)
    z0 = np.array([0, 0, 0, 0, 1.0])
    t_geo = math.asin(w_d / p["R"]) / p["omega"]

    def z(t):
        return expm(A * t) @ z0

    def delta(t):
        zz = z(t)
        return p["R"] * zz[3] - zz[0]

    grid = np.linspace(0, t_geo, 2001)[1:]
    d = np.array([delta(t) for t in grid])
    neg = np.flatnonzero(d < 0)
    if neg.size:
        i = neg[0]
        lo = grid[i - 1] if i > 0 else 1e-9
        t_s = brentq(delta, lo, grid[i], xtol=1e-15, rtol=1e-15)
        ending = "loss"
    else:
        t_s, ending = t_geo, "geometric"
    release = z(t_s)[:3]
    F = linear_free_matrix(p)
    x = np.empty(len(t_eval))
    for i, t in enumerate(t_eval):
        x[i] = z(t)[0] if t <= t_s else (expm(F * (t - t_s)) @ release)[0]
    return t_s, ending, release, x

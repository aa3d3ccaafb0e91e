"""Evidence for the paper's ambiguities and misprints: small tables, one function each.

E1 rms_window        the unstated RMS window (Figs. 4 and 6)
E2 zone_comparison   eq. (24) 0 <= u <= w_d against eq. (25) |u| <= w_d (Figs. 7-8)
E3 phase_comparison  phi0 = 2 pi/3 (text) against 0 (Fig. 2 caption); eq. (23)'s "at u = w_d"
E4 laplace_coefficients  eq. (18)'s X(k)/k! against the correct k! X(k)
E5 speed_parametrisation plucking speed through omega (fixed R) or through R (fixed omega)
E6 critical_overlap  the overlap at which contact is lost, per speed (Fig. 5's S4 = 2.8)

E7 (theta_e's factor 2 in eq. (5), Appendix B's 50.3 ms) is computed from
`plectrum.physical`, E8 (single-stage MDTM for gamma != 0) from
`plectrum.replication.accuracy`; the report's text for all eight is in
`plectrum.presentation.report`.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from ..kernels import pade, taylor
from ..kernels.contact import geometric_separation_time
from ..parameters import Parameters
from ..simulate import periodic_pluck, single_pluck

__all__ = ["critical_overlap", "laplace_coefficients", "phase_comparison", "rms_window",
           "speed_parametrisation", "zone_comparison"]


def rms_window(series: dict[str, pd.DataFrame], paper: dict[str, float], rho, theta_e,
               windows) -> pd.DataFrame:
    """RMS voltage over [0, window] for each series (cumulative load energy column), and the
    window that fits the paper's values best (least squares in log ratio).

    Parameters
    ----------
    series : dict of str to pandas.DataFrame
        Table name -> a single pluck's series (t [T], cumulative harvested_energy [E]) [ND].
    paper : dict of str to float
        Table name -> the paper's RMS voltage [V] (series without one do not count in the
        fit).
    rho : float
        Circuit time-constant ratio [ND].
    theta_e : float
        Electromechanical coupling [ND].
    windows : sequence of float
        Window lengths w, the RMS over (0, w) [T] (> 0).

    Returns
    -------
    pandas.DataFrame
        One row per window [ND]: window [T], each series' RMS voltage [V] (a column per
        name), log_misfit [ND] (RMS of the log ratios to the paper) and best [ND] (the
        smallest misfit).
    """
    rows = []
    for w in windows:
        row = {"window": float(w)}
        for name, df in series.items():
            q = np.interp(w, df["t"], df["harvested_energy"])
            row[name] = math.sqrt(q * theta_e / rho / w)
        logs = [math.log(row[n] / paper[n]) ** 2 for n in series if n in paper]
        row["log_misfit"] = float(np.sqrt(np.mean(logs))) if logs else float("nan")
        rows.append(row)
    out = pd.DataFrame(rows)
    out["best"] = out["log_misfit"] == out["log_misfit"].min()
    return out


def zone_comparison(base: Parameters, cases, **solver) -> pd.DataFrame:
    """E2: periodic plucking from rest in the rising zone (eq. 24) and the symmetric one
    (eq. 25), case by case.

    Parameters
    ----------
    base : Parameters
        The model [ND].
    cases : iterable of tuple
        (omega [1/T], revolutions [ND]) per case.
    **solver
        Options of `plectrum.simulate.periodic_pluck` (method, rtol, atol, ...) [ND].

    Returns
    -------
    pandas.DataFrame
        One row per (case, zone) [ND]: omega [1/T], zone, revolutions, plucked (the
        plucked passes, space-separated), rms_voltage [V].
    """
    rows = []
    for omega, revs in cases:
        for zone in ("rising", "symmetric"):
            r = periodic_pluck(base, omega=omega, revolutions=revs, zone=zone, **solver)
            rows.append({"omega": omega, "zone": zone, "revolutions": revs,
                         "plucked": " ".join(map(str, r.plucked_passes)),
                         "rms_voltage": r.rms_voltage})
    return pd.DataFrame(rows)


def phase_comparison(base: Parameters, phases=(0.0, 2 * math.pi / 3), **solver):
    """A pluck from rest with the plectrum starting at phi0: first contact where u = 0
    rising, t_p = (2 pi - phi0)/omega (mod the period); the dynamics in tau = t - t_p are the
    same for every phi0.

    Parameters
    ----------
    base : Parameters
        The model [ND]; its phi0 is replaced by each of ``phases``.
    phases : sequence of float, default (0, 2 pi/3)
        Plectrum phases phi0 at t = 0 [rad].
    **solver
        Options of `plectrum.simulate.periodic_pluck` [ND].

    Returns
    -------
    pandas.DataFrame
        One row per phase [ND]: phi0 [rad], t_p [T] (the first contact's start), t_p_eq23
        [T], u_at_t_p [W], separation_tau [T] (the separation time from t_p), impulse
        [W/T].
    """
    rows = []
    for phi0 in phases:
        p = base.replace(phi0=phi0)
        r = periodic_pluck(p, revolutions=1, **solver)
        ep = r.episodes.iloc[0]
        t_p = float(ep["contact_start"])
        rows.append({"phi0": phi0, "t_p": t_p,
                     "t_p_eq23": ((2 * math.pi - phi0) / p.omega) % p.period,
                     "u_at_t_p": p.R * math.sin(p.omega * t_p + phi0),
                     "separation_tau": float(ep["separation_time"]) - t_p,
                     "impulse": float(ep["impulse"])})
    return pd.DataFrame(rows)


def laplace_coefficients(base: Parameters, speed: float, M: int = 5, n_eval: int = 201):
    """The contact phase (gamma = 0) by Laplace-Pade with the correct k! X(k) and with
    eq. (18)'s X(k)/k!, against the exact solution (matrix exponential).

    One DTM series from rest at u = 0 (phi0 = 0) with order 2M + 4, resummed both ways and
    compared on the contact phase up to the zone exit, as if contact lasted to it.

    Parameters
    ----------
    base : Parameters
        The model [ND]; gamma and phi0 are set to 0.
    speed : float
        Plucking speed v_p [W/T] (through omega at base's R).
    M : int, default 5
        Pade order [ND].
    n_eval : int, default 201
        Comparison points over the contact phase [ND].

    Returns
    -------
    pandas.DataFrame
        Two rows [ND]: laplace_coefficients (the variant), max_error_contact_phase [W],
        max_abs_x [W], poles [ND].
    """
    from scipy.linalg import expm

    p = base.with_speed(speed).replace(gamma=0.0, phi0=0.0)
    t_geo = geometric_separation_time(p)
    n = 2 * M + 4
    h = pade.series_scale(p, True, 0.0)
    X, Y = np.zeros(n + 3), np.zeros(n + 3)
    taylor.dtm_series(0.0, 0.0, 0.0, 0.0, h, n, True, p.kernel_array(), X, Y)
    t = np.linspace(0.0, t_geo, n_eval)
    A = np.array([[0, 1, 0, 0, 0], [-1 - p.kappa, -p.eta, 1, p.kappa * p.R, 0],
                  [0, -p.theta_e, -p.rho, 0, 0], [0, 0, 0, 0, p.omega],
                  [0, 0, 0, -p.omega, 0]], dtype=float)
    exact = np.array([(expm(A * ti) @ np.array([0, 0, 0, 0, 1.0]))[0] for ti in t])
    fact = np.array([math.factorial(k) for k in range(n + 1)], dtype=float)
    rows = []
    for label, coeffs in (("k! X(k) (correct)", X[: n + 1]),
                          ("X(k)/k! (eq. 18 as printed)", X[: n + 1] / fact**2)):
        cf = pade.closed_form_from_series(coeffs, h, 0.0, M)
        err = float(np.max(np.abs(cf(t) - exact)))
        rows.append({"laplace_coefficients": label, "max_error_contact_phase": err,
                     "max_abs_x": float(np.max(np.abs(exact))), "poles": len(cf.poles)})
    return pd.DataFrame(rows)


def speed_parametrisation(base: Parameters, speeds, t_end=500.0, **solver) -> pd.DataFrame:
    """E5: a single pluck at each speed reached through omega (R fixed) and through R (omega
    fixed).

    Parameters
    ----------
    base : Parameters
        The model [ND].
    speeds : iterable of float
        Plucking speeds v_p [W/T].
    t_end : float, default 500
        End of each pluck [T].
    **solver
        Options of `plectrum.simulate.single_pluck` (method, rtol, atol, ...) [ND].

    Returns
    -------
    pandas.DataFrame
        One row per (speed, vary) [ND]: speed [W/T], vary ("omega", "radius"), R [W],
        omega [1/T], separation_time [T], contact_end, impulse [W/T], rms_voltage [V].
    """
    rows = []
    for v in speeds:
        for vary in ("omega", "radius"):
            r = single_pluck(base, v, t_end=t_end, n_samples=2, vary=vary, **solver)
            rows.append({"speed": v, "vary": vary, "R": r.params.R, "omega": r.params.omega,
                         "separation_time": r.separation_time, "contact_end": r.contact_end,
                         "impulse": r.impulse, "rms_voltage": r.rms_voltage})
    return pd.DataFrame(rows)


def critical_overlap(base: Parameters, speeds, **solver) -> pd.DataFrame:
    """For each speed: the loss-of-contact time with an overlap too large to end the contact
    geometrically, and the overlap u(t_loss) = R sin(omega t_loss) it corresponds to: below
    it contact ends geometrically, above it by loss (and the impulse saturates).

    Each pluck runs with w_d = 0.99 R, to just past the zone exit.

    Parameters
    ----------
    base : Parameters
        The model [ND]; speeds change omega at its R.
    speeds : iterable of float
        Plucking speeds v_p [W/T].
    **solver
        Options of `plectrum.simulate.single_pluck` [ND].

    Returns
    -------
    pandas.DataFrame
        One row per speed [ND]: speed [W/T], first_contact_end (how the first contact
        ended; "geometric": even 0.99 R loses no contact, and the overlap is no critical
        one), t_loss [T], critical_overlap [W].
    """
    rows = []
    for v in speeds:
        p = base.with_speed(v).replace(w_d=0.99 * base.R)
        r = single_pluck(p, t_end=geometric_separation_time(p) + 1.0, n_samples=2, **solver)
        t_loss = float(r.episodes["separation_time"].iloc[0])
        ending = str(r.episodes["contact_end"].iloc[0])
        rows.append({"speed": v, "first_contact_end": ending, "t_loss": t_loss,
                     "critical_overlap": p.R * math.sin(p.omega * t_loss)})
    return pd.DataFrame(rows)

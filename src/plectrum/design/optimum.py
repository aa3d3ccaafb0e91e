"""The best design under limits: differential evolution over (omega, w_d, rho), a pattern
search and a brute-force grid check around it; every design is a cell of
:func:`plectrum.design.maps.simulate_cells`."""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import pandas as pd

from ..parameters import Parameters
from .maps import cells_table, simulate_cells

__all__ = ["DESIGN_VARS", "GRID_REL_TOL", "MAX_STEP", "best_design", "design_table", "grid_check",
           "pattern_search"]

# --- best design under limits -------------------------------------------------------------------

DESIGN_VARS = ("omega", "w_d", "rho")
GRID_REL_TOL = 1e-4
MAX_STEP = 0.2


def design_table(base: Parameters, X: np.ndarray, limits: Mapping, revolutions: int,
                 zone: str, **kw) -> pd.DataFrame:
    """Map columns for the designs X (rows: omega, w_d, rho) with their feasibility: every
    pass plucks, max contact force <= limits['max_contact_force'], max |x| <=
    limits['max_displacement']
    (the violation is the sum of the relative excesses)."""
    X = np.atleast_2d(np.asarray(X, dtype=np.float64))
    cells = dict(zip(DESIGN_VARS, X.T, strict=True))
    sim = simulate_cells(base, cells, revolutions, zone, **kw)
    df = cells_table(sim, cells, zone)
    f_lim, x_lim = float(limits["max_contact_force"]), float(limits["max_displacement"])
    violation = ((1.0 - df["pluck_fraction"])
                 + np.maximum(df["max_contact_force"] / f_lim - 1.0, 0.0)
                 + np.maximum(df["max_displacement"] / x_lim - 1.0, 0.0))
    df["violation"] = violation
    df["feasible"] = violation <= 0.0
    return df


def _score(df: pd.DataFrame) -> np.ndarray:
    """Objective to minimise: -mean_power if feasible, else the violation (> 0)."""
    return np.where(df["feasible"], -df["mean_power"], df["violation"]).astype(float)


def pattern_search(base: Parameters, x0, bounds: Mapping, limits: Mapping,
                   revolutions: int = 30, zone: str = "rising", step: float = 0.01,
                   min_step: float = 1e-4, max_iter: int = 150, **kw) -> tuple[np.ndarray, int]:
    """Deterministic pattern search from x0: each iteration evaluates, as one batch, the 26
    neighbours x * (1 + h d), d in {-1, 0, 1}^3 without 0, moves to the best if it improves
    (and doubles h, up to MAX_STEP) and halves h otherwise; when h falls below ``min_step``
    after a round that moved, it starts again at ``step``, so the result beats all its
    neighbours at every scale
    step, step/2, ..., min_step (the polish after differential evolution: the power landscape
    has edges where a pass stops plucking, which gradient polishers cannot handle).
    Returns (x, evaluations)."""
    lo = np.array([float(bounds[k][0]) for k in DESIGN_VARS])
    hi = np.array([float(bounds[k][1]) for k in DESIGN_VARS])
    dirs = np.array([d for d in np.ndindex(3, 3, 3) if d != (1, 1, 1)], dtype=float) - 1.0
    x = np.clip(np.asarray(x0, dtype=np.float64), lo, hi)
    f = _score(design_table(base, x[None, :], limits, revolutions, zone, **kw))[0]
    nfev, h, moved = 1, float(step), False
    for _ in range(int(max_iter)):
        if h < min_step:
            if not moved:
                break
            h, moved = float(step), False
        cand = np.clip(x[None, :] * (1.0 + h * dirs), lo, hi)
        scores = _score(design_table(base, cand, limits, revolutions, zone, **kw))
        nfev += len(cand)
        k = int(np.argmin(scores))
        if scores[k] < f:
            x, f, moved = cand[k], scores[k], True
            h = min(2.0 * h, MAX_STEP)  # a walk along a ridge speeds up
        else:
            h *= 0.5
    return x, nfev


def best_design(base: Parameters, bounds: Mapping, limits: Mapping, revolutions: int = 30,
                zone: str = "rising", seed: int = 1, popsize: int = 15, maxiter: int = 40,
                tol: float = 1e-6, polish_step: float = 0.01, polish_iter: int = 150,
                polish_min_step: float = 1e-4, **kw) -> dict:
    """Maximise the mean power over (omega, w_d, rho) within ``bounds`` subject to ``limits``
    with scipy's differential evolution (seeded, deterministic: the population is evaluated as
    one batch per generation through simulate_cells, ``updating='deferred'``), then polish with
    :func:`pattern_search` (deterministic too).

    Infeasible designs score their constraint violation (> 0), feasible ones -mean_power (< 0),
    so any feasible design beats any infeasible one. Returns the optimum's row, the baseline's
    row (base's omega, w_d, rho), the DE result before polishing and the evaluation counts
    (``nfev``: designs DE evaluated, ``polish_nfev``: designs the polish evaluated).
    """
    from scipy.optimize import differential_evolution

    b = [tuple(float(v) for v in bounds[k]) for k in DESIGN_VARS]
    n_cells = [0]

    def objective(X):  # X: (3, S), scipy's vectorized layout
        n_cells[0] += X.shape[1]
        return _score(design_table(base, X.T, limits, revolutions, zone, **kw))

    res = differential_evolution(objective, b, seed=int(seed), popsize=int(popsize),
                                 maxiter=int(maxiter), tol=tol, polish=False,
                                 vectorized=True, updating="deferred", init="sobol")
    x, n_polish = pattern_search(base, res.x, bounds, limits, revolutions, zone,
                                 step=polish_step, max_iter=polish_iter,
                                 min_step=polish_min_step, **kw)
    X = np.array([x, res.x, [base.omega, base.w_d, base.rho]])
    rows = design_table(base, X, limits, revolutions, zone, **kw)
    return {"optimum": rows.iloc[0], "de": rows.iloc[1], "baseline": rows.iloc[2],
            "nfev": n_cells[0], "nit": int(res.nit), "polish_nfev": n_polish,
            "message": str(res.message)}


def grid_check(base: Parameters, optimum: Mapping, bounds: Mapping, limits: Mapping,
               revolutions: int = 30, zone: str = "rising", rel_width: float = 0.05,
               n: int = 5, rel_tol: float = GRID_REL_TOL, **kw) -> pd.DataFrame:
    """Brute force around the optimum: an n x n x n grid over +-rel_width (relative, clipped to
    the bounds) of omega, w_d and rho, each with its feasibility and mean power; the column
    ``better`` marks feasible points whose mean power exceeds the optimum's by more than
    ``rel_tol`` (relative; the optimum is a local one to that accuracy: near it the power
    surface is flat to ~1e-5 along a ridge the compass search follows slowly)."""
    axes = []
    for k in DESIGN_VARS:
        c = float(optimum[k])
        lo, hi = (float(v) for v in bounds[k])
        axes.append(np.linspace(max(lo, c * (1 - rel_width)), min(hi, c * (1 + rel_width)), n))
    G = np.stack([g.ravel() for g in np.meshgrid(*axes, indexing="ij")], axis=1)
    df = design_table(base, G, limits, revolutions, zone, **kw)
    p_opt = float(optimum["mean_power"])
    df["gain_over_optimum"] = df["mean_power"] / p_opt - 1.0
    df["better"] = df["feasible"] & (df["gain_over_optimum"] > rel_tol)
    return df

"""The best design under limits: differential evolution over (omega, w_d, rho), a pattern
search and a brute-force grid check around it; every design is a cell of
:func:`plectrum.design.maps.evaluate_cells`.

A *robust* design (``speed_band = b > 0``) maximises ``band_mean_power``, the mean power over
the speeds omega (1 + s), s in linspace(-b, b, band_points), subject to the limits at every
band point; the nominal (``speed_band = 0``) maximises ``mean_power`` at omega itself. With
``check=True`` (the default) a design whose recomputation disagrees
(:func:`plectrum.design.maps.check_convergence`) is infeasible, so the optimiser never returns
an unconverged cell.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import pandas as pd

from ..parameters import Parameters, SimulationError
from .maps import DEFAULT_BAND_POINTS, band_offsets, evaluate_cells

__all__ = ["DESIGN_VARS", "GRID_REL_TOL", "MAX_STEP", "band_profile", "best_design",
           "design_table", "grid_check", "pattern_search"]

# --- best design under limits -------------------------------------------------------------------

DESIGN_VARS = ("omega", "w_d", "rho")
GRID_REL_TOL = 1e-4
MAX_STEP = 0.2


def design_table(base: Parameters, X: np.ndarray, limits: Mapping, revolutions: int,
                 zone: str, *, speed_band: float = 0.0,
                 band_points: int = DEFAULT_BAND_POINTS, check: bool = True,
                 **kw) -> pd.DataFrame:
    """Map columns for the designs X (rows: omega, w_d, rho) with their feasibility:
    pluck_fraction >= limits['min_pluck_fraction'] (default 1: every pass plucks), max
    contact force <= limits['max_contact_force'], max |x| <= limits['max_displacement'] (with
    a speed band: at every band point), and with ``check``
    the design converged (at every band point). The violation is the sum of the relative
    excesses (+1 if unconverged); ``objective`` is ``band_mean_power`` with a band, else
    ``mean_power``."""
    X = np.atleast_2d(np.asarray(X, dtype=np.float64))
    cells = dict(zip(DESIGN_VARS, X.T, strict=True))
    df = evaluate_cells(base, cells, revolutions, zone, speed_band=speed_band,
                        band_points=band_points, check=check, **kw)
    band = "band_" if speed_band else ""
    fraction = df["band_min_pluck_fraction" if band else "pluck_fraction"]
    f_lim, x_lim = float(limits["max_contact_force"]), float(limits["max_displacement"])
    min_fraction = float(limits.get("min_pluck_fraction", 1.0))
    violation = (np.maximum(min_fraction - fraction, 0.0)
                 + np.maximum(df[f"{band}max_contact_force"] / f_lim - 1.0, 0.0)
                 + np.maximum(df[f"{band}max_displacement"] / x_lim - 1.0, 0.0))
    if check:
        violation = violation + (~df[f"{band}converged"].astype(bool)).astype(float)
    df["objective"] = df["band_mean_power" if band else "mean_power"]
    df["violation"] = violation
    df["feasible"] = violation <= 0.0
    return df


def _score(df: pd.DataFrame) -> np.ndarray:
    """Objective to minimise: -objective if feasible, else the violation (> 0)."""
    return np.where(df["feasible"], -df["objective"], df["violation"]).astype(float)


def pattern_search(base: Parameters, x0, bounds: Mapping, limits: Mapping,
                   revolutions: int = 30, zone: str = "rising", step: float = 0.01,
                   min_step: float = 1e-4, max_iter: int = 150, check: bool = True,
                   **kw) -> tuple[np.ndarray, int]:
    """Deterministic pattern search from x0: each iteration evaluates, as one batch, the 26
    neighbours x * (1 + h d), d in {-1, 0, 1}^3 without 0, moves to the best if it improves
    (and doubles h, up to MAX_STEP) and halves h otherwise; when h falls below ``min_step``
    after a round that moved, it starts again at ``step``, so the result beats all its
    neighbours at every scale
    step, step/2, ..., min_step (the polish after differential evolution: the power landscape
    has edges where a pass stops plucking, which gradient polishers cannot handle).
    With ``check`` a move needs the candidate to be converged too: the improving candidates
    are checked best first (:func:`plectrum.design.maps.check_convergence`), so a round costs
    one check, not 26. Returns (x, evaluations)."""
    lo = np.array([float(bounds[k][0]) for k in DESIGN_VARS])
    hi = np.array([float(bounds[k][1]) for k in DESIGN_VARS])
    dirs = np.array([d for d in np.ndindex(3, 3, 3) if d != (1, 1, 1)], dtype=float) - 1.0
    x = np.clip(np.asarray(x0, dtype=np.float64), lo, hi)
    f = _score(design_table(base, x[None, :], limits, revolutions, zone, check=check,
                            **kw))[0]
    nfev, h, moved = 1, float(step), False
    for _ in range(int(max_iter)):
        if h < min_step:
            if not moved:
                break
            h, moved = float(step), False
        cand = np.clip(x[None, :] * (1.0 + h * dirs), lo, hi)
        scores = _score(design_table(base, cand, limits, revolutions, zone, check=False, **kw))
        nfev += len(cand)
        best = None
        for k in np.argsort(scores, kind="stable"):
            if scores[k] >= f:
                break
            score = scores[k]
            if check:  # the same row again, with its independent recomputation
                score = _score(design_table(base, cand[k:k + 1], limits, revolutions, zone,
                                            check=True, **kw))[0]
            if score < f:
                best = (cand[k], score)
                break
        if best is not None:
            x, f = best
            moved = True
            h = min(2.0 * h, MAX_STEP)  # a walk along a ridge speeds up
        else:
            h *= 0.5
    return x, nfev


def best_design(base: Parameters, bounds: Mapping, limits: Mapping, revolutions: int = 30,
                zone: str = "rising", seed: int = 1, popsize: int = 15, maxiter: int = 40,
                tol: float = 1e-6, polish_step: float = 0.01, polish_iter: int = 150,
                polish_min_step: float = 1e-4, check: bool = True, **kw) -> dict:
    """Maximise the mean power over (omega, w_d, rho) within ``bounds`` subject to ``limits``
    with scipy's differential evolution (seeded, deterministic: the population is evaluated as
    one batch per generation through simulate_cells, ``updating='deferred'``), then polish with
    :func:`pattern_search` (deterministic too).

    Infeasible designs score their constraint violation (> 0), feasible ones -mean_power (< 0),
    so any feasible design beats any infeasible one. Returns the optimum's row, the baseline's
    row (base's omega, w_d, rho), the DE result before polishing and the evaluation counts
    (``nfev``: designs DE evaluated, ``polish_nfev``: designs the polish evaluated).
    ``kw`` reaches :func:`design_table`: ``speed_band``/``band_points`` make it the robust
    optimum; method, dt_sample, rtol, atol. ``check`` (default True): the polish moves only
    to converged designs and the returned rows are checked, so an optimum that is not
    feasible and converged raises SimulationError (differential evolution explores without
    the check; it only seeds the polish).
    """
    from scipy.optimize import differential_evolution

    b = [tuple(float(v) for v in bounds[k]) for k in DESIGN_VARS]
    n_cells = [0]

    def objective(X):  # X: (3, S), scipy's vectorized layout
        n_cells[0] += X.shape[1]
        return _score(design_table(base, X.T, limits, revolutions, zone, check=False, **kw))

    res = differential_evolution(objective, b, seed=int(seed), popsize=int(popsize),
                                 maxiter=int(maxiter), tol=tol, polish=False,
                                 vectorized=True, updating="deferred", init="sobol")
    x, n_polish = pattern_search(base, res.x, bounds, limits, revolutions, zone,
                                 step=polish_step, max_iter=polish_iter,
                                 min_step=polish_min_step, check=check, **kw)
    X = np.array([x, res.x, [base.omega, base.w_d, base.rho]])
    rows = design_table(base, X, limits, revolutions, zone, check=check, **kw)
    if check and not bool(rows["feasible"].iloc[0]):
        raise SimulationError("the optimiser found no feasible, converged design within the "
                              f"bounds (best violation {rows['violation'].iloc[0]:.3g}); "
                              "widen the bounds or the limits")
    return {"optimum": rows.iloc[0], "de": rows.iloc[1], "baseline": rows.iloc[2],
            "nfev": n_cells[0], "nit": int(res.nit), "polish_nfev": n_polish,
            "message": str(res.message)}


def grid_check(base: Parameters, optimum: Mapping, bounds: Mapping, limits: Mapping,
               revolutions: int = 30, zone: str = "rising", rel_width: float = 0.05,
               n: int = 5, rel_tol: float = GRID_REL_TOL, **kw) -> pd.DataFrame:
    """Brute force around the optimum: an n x n x n grid over +-rel_width (relative, clipped to
    the bounds) of omega, w_d and rho, each with its feasibility and objective (``kw`` as for
    :func:`design_table`); the column
    ``better`` marks feasible points whose objective exceeds the optimum's by more than
    ``rel_tol`` (relative; the optimum is a local one to that accuracy: near it the power
    surface is flat to ~1e-5 along a ridge the compass search follows slowly)."""
    axes = []
    for k in DESIGN_VARS:
        c = float(optimum[k])
        lo, hi = (float(v) for v in bounds[k])
        axes.append(np.linspace(max(lo, c * (1 - rel_width)), min(hi, c * (1 + rel_width)), n))
    G = np.stack([g.ravel() for g in np.meshgrid(*axes, indexing="ij")], axis=1)
    df = design_table(base, G, limits, revolutions, zone, **kw)
    p_opt = float(optimum["objective"])
    df["gain_over_optimum"] = df["objective"] / p_opt - 1.0
    df["better"] = df["feasible"] & (df["gain_over_optimum"] > rel_tol)
    return df


def band_profile(base: Parameters, designs: Mapping, speed_band: float, revolutions: int = 30,
                 zone: str = "rising", n: int = 41, **kw) -> pd.DataFrame:
    """Mean power of each design (name -> row with omega, w_d, rho) at omega (1 + s), s on
    ``n`` points of [-speed_band, speed_band]: the power across the band (the robust-design
    figure). Columns: design, s, omega, mean_power, pluck_fraction, pattern."""
    s = band_offsets(speed_band, n)
    frames = []
    for name, row in designs.items():
        cells = {"omega": float(row["omega"]) * (1.0 + s), "w_d": float(row["w_d"]),
                 "rho": float(row["rho"])}
        df = evaluate_cells(base, cells, revolutions, zone, **kw)
        frames.append(pd.DataFrame({"design": name, "s": s, "omega": cells["omega"],
                                    "mean_power": df["mean_power"],
                                    "pluck_fraction": df["pluck_fraction"],
                                    "pattern": df["pattern"]}))
    return pd.concat(frames, ignore_index=True)

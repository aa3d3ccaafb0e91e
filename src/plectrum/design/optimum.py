"""The best design under limits: differential evolution over (omega, w_d, rho), a pattern
search and a brute-force grid check around it; every design is a cell of
`plectrum.design.maps.evaluate_cells`.

A *robust* design (``speed_band = b > 0``) maximises ``band_mean_power``, the mean power over
the speeds omega (1 + s), s in linspace(-b, b, band_points), subject to the limits at every
band point; the nominal (``speed_band = 0``) maximises ``mean_power`` at omega itself. With
``check=True`` (the default) a design whose recomputation disagrees
(`plectrum.design.maps.check_convergence`) is infeasible, so the optimiser never returns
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
    """The map columns of the designs X with their feasibility and objective.

    A design is feasible when pluck_fraction >= limits['min_pluck_fraction'] (default 1: every
    pass plucks), max contact force <= limits['max_contact_force'], max |x| <=
    limits['max_displacement'] (with a speed band: at every band point) and, with ``check``,
    the design converged (at every band point). The violation is the sum of the relative
    excesses (+1 if unconverged).

    Parameters
    ----------
    base : Parameters
        The model [ND].
    X : numpy.ndarray
        Designs, one per row: omega [1/T], w_d [W], rho [ND].
    limits : Mapping
        ``max_contact_force`` [W] (in units of the modal stiffness times W),
        ``max_displacement`` [W], optional ``min_pluck_fraction`` [ND].
    revolutions : int
        Zone passes per design [ND].
    zone : {"rising", "symmetric"}
        The contact zone [ND].
    speed_band : float, default 0
        Relative speed drift [ND]; > 0: the robust objective ``band_mean_power``.
    band_points : int, default 9
        Points of the speed band [ND].
    check : bool, default True
        Recompute each design independently (convergence) [ND].
    **kw
        Options of `plectrum.design.maps.simulate_cells` [ND].

    Returns
    -------
    pandas.DataFrame
        One row per design [ND]: the map columns (mean_power [E/T], pattern, ...),
        ``feasible``, ``violation`` [ND] and ``objective`` [E/T] (``band_mean_power`` with a
        band, else ``mean_power``).
    """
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
    """Deterministic pattern search from x0, the polish after differential evolution.

    Each iteration evaluates, as one batch, the 26 neighbours x (1 + h d), d in {-1, 0, 1}^3
    without 0, moves to the best if it improves (and doubles h, up to MAX_STEP) and halves h
    otherwise; when h falls below ``min_step`` after a round that moved, it starts again at
    ``step``, so the result beats all its neighbours at every scale step, step/2, ...,
    min_step (the power landscape has edges where a pass stops plucking, which gradient
    polishers cannot handle). With ``check`` a move needs the candidate to be converged too:
    the improving candidates are checked best first
    (`plectrum.design.maps.check_convergence`), so a round costs one check, not 26.

    Parameters
    ----------
    base : Parameters
        The model [ND].
    x0 : array_like
        The start (omega [1/T], w_d [W], rho [ND]).
    bounds : Mapping
        ``omega``, ``w_d``, ``rho`` -> (low, high), in their units [1/T, W, ND].
    limits : Mapping
        As for `design_table` [W, ND].
    revolutions : int, default 30
        Zone passes per design [ND].
    zone : {"rising", "symmetric"}
        The contact zone [ND].
    step : float, default 0.01
        Starting relative step h [ND].
    min_step : float, default 1e-4
        Smallest relative step [ND].
    max_iter : int, default 150
        Iterations at most [ND].
    check : bool, default True
        Moves need converged candidates [ND].
    **kw
        Options of `design_table` [ND].

    Returns
    -------
    tuple of (numpy.ndarray, int)
        The polished design (omega [1/T], w_d [W], rho [ND]) and the designs evaluated [ND].
    """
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
    """The best design: maximise the mean power over (omega, w_d, rho) under limits.

    scipy's differential evolution (seeded, deterministic: the population is evaluated as one
    batch per generation through simulate_cells, ``updating='deferred'``), then
    `pattern_search` (deterministic too). Infeasible designs score their constraint
    violation (> 0), feasible ones -mean_power (< 0), so any feasible design beats any
    infeasible one. With ``speed_band`` (in ``kw``) it is the robust optimum: the band's mean
    power, the limits at every band point.

    Parameters
    ----------
    base : Parameters
        The model [ND]; its omega, w_d, rho are the baseline design.
    bounds : Mapping
        ``omega``, ``w_d``, ``rho`` -> (low, high) [1/T, W, ND].
    limits : Mapping
        ``max_contact_force`` [W], ``max_displacement`` [W], optional
        ``min_pluck_fraction`` [ND].
    revolutions : int, default 30
        Zone passes per design [ND].
    zone : {"rising", "symmetric"}
        The contact zone [ND].
    seed : int, default 1
        Differential evolution's seed [ND].
    popsize : int, default 15
        Its population per dimension [ND].
    maxiter : int, default 40
        Its generations at most [ND].
    tol : float, default 1e-6
        Its relative convergence tolerance [ND].
    polish_step, polish_iter, polish_min_step : float, int, float
        `pattern_search`'s step [ND], iterations [ND] and smallest step [ND].
    check : bool, default True
        The polish moves only to converged designs and the returned rows are checked [ND]:
        an optimum that is not feasible and converged raises SimulationError.
    **kw
        Options of `design_table` [ND]: speed_band, band_points, method, dt_sample,
        rtol, atol.

    Returns
    -------
    dict
        ``optimum``, ``de`` (before the polish) and ``baseline`` rows of `design_table`
        [ND, 1/T, W, E/T]; ``nfev``, ``nit``, ``polish_nfev`` [ND] and DE's ``message`` [ND].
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
    """Brute force around the optimum: an n × n × n grid over ±rel_width of omega, w_d and rho.

    Parameters
    ----------
    base : Parameters
        The model [ND].
    optimum : Mapping
        The optimum's row (omega [1/T], w_d [W], rho [ND], objective [E/T]).
    bounds : Mapping
        As for `best_design` [1/T, W, ND]; the grid is clipped to them.
    limits : Mapping
        As for `design_table` [W, ND].
    revolutions : int, default 30
        Zone passes per design [ND].
    zone : {"rising", "symmetric"}
        The contact zone [ND].
    rel_width : float, default 0.05
        Half-width of the grid, relative [ND].
    n : int, default 5
        Points per axis [ND].
    rel_tol : float, default 1e-4
        How much better a point must be to count as ``better`` [ND] (relative: the optimum is
        a local one to that accuracy; near it the power surface is flat to ~1e-5 along a
        ridge the compass search follows slowly).
    **kw
        Options of `design_table` [ND].

    Returns
    -------
    pandas.DataFrame
        One row per grid point [ND]: the `design_table` columns and ``better``.
    """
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
    """The power across the speed band for each design (the robust-design figure).

    Parameters
    ----------
    base : Parameters
        The model [ND].
    designs : Mapping
        Name -> row with omega [1/T], w_d [W], rho [ND].
    speed_band : float
        Relative speed drift b [ND]: omega (1 + s), s on ``n`` points of [-b, b].
    revolutions : int, default 30
        Zone passes per run [ND].
    zone : {"rising", "symmetric"}
        The contact zone [ND].
    n : int, default 41
        Points across the band [ND].
    **kw
        Options of `plectrum.design.maps.simulate_cells` [ND].

    Returns
    -------
    pandas.DataFrame
        Columns design [ND], s [ND], omega [1/T], mean_power [E/T], pluck_fraction [ND],
        pattern [ND].
    """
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

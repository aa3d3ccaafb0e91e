"""Global sensitivity of the periodic harvester (Sobol indices, SALib's Saltelli sampling):
every model evaluation is one cell of `plectrum.design.maps.simulate_cells`."""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import pandas as pd

from ..parameters import Parameters
from .maps import cells_table, simulate_cells

__all__ = ["DUMMY", "SENSITIVITY_INPUTS", "SENSITIVITY_OUTPUTS", "sensitivity_model",
           "sobol_indices", "sobol_problem"]

# --- global sensitivity -----------------------------------------------------------------------

SENSITIVITY_INPUTS = ("eta", "kappa", "w_d", "v_p", "rho", "theta_e", "gamma")
SENSITIVITY_OUTPUTS = ("mean_power", "energy_per_pluck")
DUMMY = "dummy"


def sobol_problem(ranges: Mapping, dummy: bool = True) -> dict:
    """The SALib problem of the Sobol analysis.

    Parameters
    ----------
    ranges : Mapping
        Input name -> (low, high), in the input's unit (eta [ND], kappa [ND], w_d [W],
        v_p [W/T], rho [ND], theta_e [ND], gamma [1/W^2]).
    dummy : bool, default True
        Add an input the model ignores (its indices measure the estimator's noise) [ND].

    Returns
    -------
    dict
        SALib's problem [ND]: ``num_vars``, ``names``, ``bounds``.
    """
    names = [k for k in ranges]
    bounds = [[float(ranges[k][0]), float(ranges[k][1])] for k in names]
    if dummy:
        names.append(DUMMY)
        bounds.append([0.0, 1.0])
    return {"num_vars": len(names), "names": names, "bounds": bounds}


def sensitivity_model(base: Parameters, X: np.ndarray, names, revolutions: int, zone: str,
                      **kw) -> pd.DataFrame:
    """The model the Sobol analysis sees: one periodic run per row of X.

    Parameters
    ----------
    base : Parameters
        The model [ND].
    X : numpy.ndarray
        Samples, one per row, columns ``names``, in each input's unit [ND, W, W/T, 1/W^2];
        v_p enters as omega = v_p / R, the dummy column is ignored.
    names : sequence of str
        The inputs' names [ND].
    revolutions : int
        Zone passes per run [ND].
    zone : {"rising", "symmetric"}
        The contact zone [ND].
    **kw
        Options of `plectrum.design.maps.simulate_cells` [ND].

    Returns
    -------
    pandas.DataFrame
        One row per sample [ND]: SENSITIVITY_OUTPUTS (mean power [E/T], energy per pluck
        [E], pluck fraction [ND], ...).
    """
    cells = {}
    for j, name in enumerate(names):
        if name == DUMMY:
            continue
        if name == "v_p":
            cells["omega"] = X[:, j] / base.R
        else:
            cells[name] = X[:, j]
    sim = simulate_cells(base, cells, revolutions, zone, displacement=False, **kw)
    return cells_table(sim, cells, zone)


def sobol_indices(base: Parameters, ranges: Mapping, n_base: int = 1024, revolutions: int = 10,
                  zone: str = "rising", seed: int = 1, num_resamples: int = 200,
                  conf_level: float = 0.95, dummy: bool = True, model=None,
                  **kw) -> tuple[pd.DataFrame, pd.DataFrame]:
    """First- and total-order Sobol indices of the outputs to the inputs (SALib).

    Saltelli's scheme on a scrambled Sobol sequence, N (D + 2) runs, bootstrap confidence
    intervals; every input uniform over its range, plus a dummy input the model ignores.

    Parameters
    ----------
    base : Parameters
        The model [ND].
    ranges : Mapping
        Input name -> (low, high), as for `sobol_problem` [ND, W, W/T, 1/W^2].
    n_base : int, default 1024
        N, the base sample size [ND].
    revolutions : int, default 10
        Zone passes per run [ND].
    zone : {"rising", "symmetric"}
        The contact zone [ND].
    seed : int, default 1
        The sequence's scrambling seed [ND].
    num_resamples : int, default 200
        Bootstrap resamples [ND].
    conf_level : float, default 0.95
        Confidence level of the intervals [ND].
    dummy : bool, default True
        Add the dummy input [ND].
    model : callable, optional
        ``model(X, names) -> DataFrame`` with the output columns, in place of the plucking
        model (tests) [ND].
    **kw
        Options of `sensitivity_model` [ND].

    Returns
    -------
    tuple of (pandas.DataFrame, pandas.DataFrame)
        The indices [ND] (output, input, S1, S1_conf, ST, ST_conf) and the samples with their
        outputs [ND, E/T, E].
    """
    from SALib.analyze import sobol as sobol_analyze
    from SALib.sample import sobol as sobol_sample

    problem = sobol_problem(ranges, dummy)
    X = sobol_sample.sample(problem, int(n_base), calc_second_order=False, seed=int(seed))
    if model is None:
        out = sensitivity_model(base, X, problem["names"], revolutions, zone, **kw)
    else:
        out = model(X, problem["names"])
    rows = []
    for q in SENSITIVITY_OUTPUTS:
        Y = np.asarray(out[q], dtype=np.float64)
        Si = sobol_analyze.analyze(problem, Y, calc_second_order=False,
                                   num_resamples=int(num_resamples), conf_level=conf_level,
                                   seed=int(seed))
        for j, name in enumerate(problem["names"]):
            rows.append({"output": q, "input": name, "S1": float(Si["S1"][j]),
                         "S1_conf": float(Si["S1_conf"][j]), "ST": float(Si["ST"][j]),
                         "ST_conf": float(Si["ST_conf"][j])})
    samples = pd.DataFrame(X, columns=problem["names"])
    for q in SENSITIVITY_OUTPUTS:
        samples[q] = np.asarray(out[q], dtype=np.float64)
    return pd.DataFrame(rows), samples

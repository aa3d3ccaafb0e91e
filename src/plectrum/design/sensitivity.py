"""Global sensitivity of the periodic harvester (Sobol indices, SALib's Saltelli sampling):
every model evaluation is one cell of :func:`plectrum.design.maps.simulate_cells`."""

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
    names = [k for k in ranges]
    bounds = [[float(ranges[k][0]), float(ranges[k][1])] for k in names]
    if dummy:
        names.append(DUMMY)
        bounds.append([0.0, 1.0])
    return {"num_vars": len(names), "names": names, "bounds": bounds}


def sensitivity_model(base: Parameters, X: np.ndarray, names, revolutions: int, zone: str,
                      **kw) -> pd.DataFrame:
    """The model the Sobol analysis sees: one periodic run per row of X (columns ``names``;
    v_p enters as omega = v_p / R; the dummy column is ignored)."""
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
    """First- and total-order Sobol indices (SALib: Saltelli's scheme on a scrambled Sobol
    sequence, N (D + 2) runs, bootstrap confidence intervals) of SENSITIVITY_OUTPUTS to the
    inputs of ``ranges`` (uniform over each range) and a dummy input the model ignores.

    Returns (indices table: output, input, S1, S1_conf, ST, ST_conf; the samples with outputs).
    ``model(X, names) -> DataFrame with the output columns`` replaces the plucking model (tests).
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

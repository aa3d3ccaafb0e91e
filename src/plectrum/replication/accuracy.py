"""How good is the paper's method? Errors of ``mdtm`` and ``taylor`` against a tight RK run.

`error_study` returns a long table (one row per method, gamma, M and sample time) that
the workflow can plot, and `usable_horizon` condenses it: the first time at which the
error exceeds a fraction of the vibration amplitude.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from ..parameters import Parameters
from ..simulate import single_pluck

__all__ = ["REF_ATOL", "REF_RTOL", "error_study", "usable_horizon"]

REF_RTOL, REF_ATOL = 1e-13, 1e-15


def error_study(base: Parameters, speed: float, *, t_end: float = 500.0, n_samples: int = 501,
                gammas=(0.0, 0.001, 0.005, 0.01, 0.02, 0.05), pade_orders=(3, 5, 8),
                series_orders=(None,), taylor_rtol: float = 1e-15) -> pd.DataFrame:
    """Error |x - x_ref| of mdtm (each Pade order M and series order N) and taylor.

    The reference x_ref is rk at rtol REF_RTOL, atol REF_ATOL; every run is a single pluck
    from rest on the same sample grid.

    Parameters
    ----------
    base : Parameters
        The model [ND]; its gamma is replaced by each of ``gammas``.
    speed : float
        Plucking speed v_p [W/T].
    t_end : float, default 500
        End of each pluck [T].
    n_samples : int, default 501
        Samples over 0 <= tau <= t_end [ND].
    gammas : sequence of float
        Cubic stiffnesses [1/W^2].
    pade_orders : sequence of int, default (3, 5, 8)
        Pade orders M of the mdtm runs [ND].
    series_orders : sequence of int or None, default (None,)
        DTM series orders N [ND]; None means the default 2M + 4.
    taylor_rtol : float, default 1e-15
        Relative tolerance of the taylor run [ND], also its absolute one [W, W/T, V].

    Returns
    -------
    pandas.DataFrame
        Columns gamma [1/W^2], method, M, N [ND] (N resolved to 2M + 4 for None; taylor rows
        have M = N = 0), t [T], x_ref [W], error [W].
    """
    rows = []
    for gamma in gammas:
        p = base.replace(gamma=gamma)
        ref = single_pluck(p, speed, t_end=t_end, n_samples=n_samples, rtol=REF_RTOL,
                           atol=REF_ATOL)
        t = ref.series["t"].to_numpy()
        x_ref = ref.series["x"].to_numpy()
        runs = [("taylor", 0, 0, single_pluck(p, speed, t_end=t_end, n_samples=n_samples,
                                              method="taylor", rtol=taylor_rtol,
                                              atol=taylor_rtol))]
        for M in pade_orders:
            for N in series_orders:
                res = single_pluck(p, speed, t_end=t_end, n_samples=n_samples, method="mdtm",
                                   M=M, order=N)
                runs.append(("mdtm", M, N if N is not None else 2 * M + 4, res))
        for method, M, N, res in runs:
            err = np.abs(res.series["x"].to_numpy() - x_ref)
            rows.append(pd.DataFrame({"gamma": gamma, "method": method, "M": M, "N": N,
                                      "t": t, "x_ref": x_ref, "error": err}))
    return pd.concat(rows, ignore_index=True)


def usable_horizon(study: pd.DataFrame, fraction: float = 0.01) -> pd.DataFrame:
    """Per (gamma, method, M, N): max error and the first time the error exceeds
    ``fraction`` of max |x_ref| (NaN if never within the run).

    Parameters
    ----------
    study : pandas.DataFrame
        An `error_study` table [ND].
    fraction : float, default 0.01
        The error threshold relative to the amplitude max |x_ref| [ND].

    Returns
    -------
    pandas.DataFrame
        One row per (gamma, method, M, N) [ND]: those columns, max_error [W] and
        horizon [T].
    """
    out = []
    for key, g in study.groupby(["gamma", "method", "M", "N"], sort=True):
        amp = np.max(np.abs(g["x_ref"]))
        bad = g["t"][g["error"] > fraction * amp]
        out.append(dict(zip(["gamma", "method", "M", "N"], key, strict=True),
                        max_error=float(g["error"].max()),
                        horizon=float(bad.iloc[0]) if len(bad) else np.nan))
    return pd.DataFrame(out)

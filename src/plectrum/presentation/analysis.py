"""Named points of a sweep table: the critical point (where contact starts to be lost) and the
optimum (the largest impulse). One definition, shared by the figures and the scorecard.

A sweep table is what `plectrum.simulate.pluck_sweep` returns: one row per pluck with the
swept column (``speed`` or ``w_d``), ``separation_time``, ``contact_end`` ("loss" or
"geometric") and ``impulse``.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import pandas as pd

__all__ = ["SweepPoint", "critical_point", "optimum_point", "AXIS_COLUMNS"]

#: the swept quantity of each sweep axis and its column in the sweep table
AXIS_COLUMNS = {"speed": "speed", "w_d": "w_d"}


class SweepPoint(NamedTuple):
    """One row of a sweep picked out by a rule: the swept value, the separation time and the
    impulse there.

    Attributes
    ----------
    value : float
        The swept value: a plucking speed [W/T] or an overlap [W].
    separation_time : float
        The pluck's separation time [T].
    impulse : float
        The pluck's linear impulse [W/T].
    """

    value: float
    separation_time: float
    impulse: float


def _point(row) -> SweepPoint:
    return SweepPoint(float(row.iloc[0]), float(row["separation_time"]), float(row["impulse"]))


def critical_point(sweep: pd.DataFrame, axis: str,
                   R: float | None = None) -> SweepPoint | None:
    """The loss-of-contact pluck next to the geometric ones: beyond it (towards the loss side)
    the separation time saturates. For the plucking speed the loss side is the slow end
    (Fig. 3b); for the overlap it is the large end (Fig. 5b). The point's separation time and
    impulse are that pluck's; its value is the exact boundary between the grid points
    (`_boundary`) when R is given or the table's metadata records it, else the
    pluck's own grid value.

    Parameters
    ----------
    sweep : pandas.DataFrame
        A sweep table (`plectrum.simulate.pluck_sweep`) [ND].
    axis : {"speed", "w_d"}
        The swept quantity [ND].
    R : float, optional
        The plectrum radius [W]; default ``sweep.attrs["meta"]["params"]["R"]`` if recorded.

    Returns
    -------
    SweepPoint or None
        The critical point [ND] (value [W/T] or [W], separation_time [T], impulse [W/T]);
        None when the sweep has no loss-ended pluck or no geometric one.
    """
    col = AXIS_COLUMNS[axis]
    s = sweep.sort_values(col)
    loss = s[s["contact_end"] == "loss"]
    geo = s[s["contact_end"] == "geometric"]
    if len(loss) == 0 or len(geo) == 0:
        return None
    # the loss side is the side of the geometric plucks' opposite end
    row = loss.iloc[-1] if loss[col].max() < geo[col].max() else loss.iloc[0]
    point = _point(row[[col, "separation_time", "impulse"]])
    if R is None:
        R = sweep.attrs.get("meta", {}).get("params", {}).get("R")
    if R is None:
        return point
    return point._replace(value=_boundary(axis, float(R), row, point.separation_time))


def _boundary(axis: str, R: float, row, t_loss: float) -> float:
    """The exact critical value between the sweep's grid points. Contact is lost at the same
    tau_loss whatever the speed or overlap (the contact phase does not depend on them until
    it ends), and it ends by loss iff tau_loss precedes the geometric exit
    asin(w_d / R) R / v_p: the critical overlap is R sin(v_p tau_loss / R), the critical speed
    R asin(w_d / R) / tau_loss (the same number as errata E6, which computes tau_loss with
    the overlap out of the way)."""
    if axis == "w_d":
        return R * math.sin(float(row["speed"]) * t_loss / R)
    return R * math.asin(min(1.0, float(row["w_d"]) / R)) / t_loss


def optimum_point(sweep: pd.DataFrame, axis: str) -> SweepPoint:
    """The pluck with the largest linear impulse (Fig. 3c's optimal plucking speed).

    Parameters
    ----------
    sweep : pandas.DataFrame
        A sweep table (`plectrum.simulate.pluck_sweep`) [ND].
    axis : {"speed", "w_d"}
        The swept quantity [ND].

    Returns
    -------
    SweepPoint
        Its grid value ([W/T] or [W]), separation time [T] and impulse [W/T].
    """
    col = AXIS_COLUMNS[axis]
    row = sweep.loc[sweep["impulse"].idxmax()]
    return _point(row[[col, "separation_time", "impulse"]])

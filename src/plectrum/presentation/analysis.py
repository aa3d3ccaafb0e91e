"""Named points of a sweep table: the critical point (where contact starts to be lost) and the
optimum (the largest impulse). One definition, shared by the figures and the scorecard.

A sweep table is what :func:`plectrum.simulate.pluck_sweep` returns: one row per pluck with the
swept column (``speed`` or ``w_d``), ``separation_time``, ``contact_end`` ("loss" or
"geometric") and ``impulse``.
"""

from __future__ import annotations

from typing import NamedTuple

import pandas as pd

__all__ = ["SweepPoint", "critical_point", "optimum_point", "AXIS_COLUMNS"]

#: the swept quantity of each sweep axis and its column in the sweep table
AXIS_COLUMNS = {"speed": "speed", "w_d": "w_d"}


class SweepPoint(NamedTuple):
    """One row of a sweep picked out by a rule: the swept value, the separation time and the
    impulse there."""

    value: float
    separation_time: float
    impulse: float


def _point(row) -> SweepPoint:
    return SweepPoint(float(row.iloc[0]), float(row["separation_time"]), float(row["impulse"]))


def critical_point(sweep: pd.DataFrame, axis: str) -> SweepPoint | None:
    """The loss-of-contact pluck next to the geometric ones: beyond it (towards the loss side)
    the separation time saturates. For the plucking speed the loss side is the slow end (the
    critical speed is the largest loss-ended speed, Fig. 3b); for the overlap it is the large
    end (the critical overlap is the smallest loss-ended overlap, Fig. 5b). None when the sweep
    has no loss-ended pluck or no geometric one."""
    col = AXIS_COLUMNS[axis]
    s = sweep.sort_values(col)
    loss = s[s["contact_end"] == "loss"]
    geo = s[s["contact_end"] == "geometric"]
    if len(loss) == 0 or len(geo) == 0:
        return None
    # the loss side is the side of the geometric plucks' opposite end
    row = loss.iloc[-1] if loss[col].max() < geo[col].max() else loss.iloc[0]
    return _point(row[[col, "separation_time", "impulse"]])


def optimum_point(sweep: pd.DataFrame, axis: str) -> SweepPoint:
    """The pluck with the largest linear impulse (Fig. 3c's optimal plucking speed)."""
    col = AXIS_COLUMNS[axis]
    row = sweep.loc[sweep["impulse"].idxmax()]
    return _point(row[[col, "separation_time", "impulse"]])

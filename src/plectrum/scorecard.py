"""The scorecard: every claim of the paper measured from the cached tables.

Claims live in ``config/paper_claims.yaml``: an id, where the claim is, the paper's value or
statement, a ``measure`` (one of :data:`MEASURES`, with its arguments) and a tolerance. A
verdict is computed, never typed: ``reproduced`` when the measurement is within tolerance (or
the statement holds), else ``explained`` when the claim names an ``explained_by`` measurement
(e.g. the same quantity under the best-fitting reading of an ambiguity) that is within
tolerance, else ``not reproduced``.
"""

from __future__ import annotations

import math
from functools import cache
from pathlib import Path

import numpy as np
import pandas as pd

from .tables import read_table

VERDICTS = ("reproduced", "explained", "not reproduced")


class Tables:
    """Read-only access to ``results/tables`` (cached)."""

    def __init__(self, root):
        self.root = Path(root)

    @cache  # noqa: B019 - one instance per scorecard run
    def read(self, name):
        return read_table(self.root / name)

    def frame(self, name) -> pd.DataFrame:
        return self.read(name)[0]

    def meta(self, name) -> dict:
        return self.read(name)[1]


# --- measurements: (tables, **args) -> value (float or bool) ------------------------------


def summary(t: Tables, table, key):
    return float(t.meta(table)["summary"][key])


def period(t: Tables, table):
    """Mean spacing of the zone exits (an entry at t = 0 may be clipped; exits never are)."""
    exits = t.frame(table)["zone_exit"].to_numpy()
    return float(np.mean(np.diff(exits))) if len(exits) > 1 else float("nan")


def inverse_omega(t: Tables, table):
    return 1.0 / float(t.meta(table)["params"]["omega"])


def critical_speed(t: Tables, table):
    """Largest swept speed whose contact ends by loss (separation time saturated below it)."""
    s = t.frame(table)
    loss = s[s["contact_end"] == "loss"]
    return float(loss["speed"].max()) if len(loss) else float("nan")


def saturates_below_critical(t: Tables, table):
    """The separation time is constant (to 1 %) over all loss-ended plucks, and the sweep
    contains geometric endings above them: a critical speed exists (Fig. 3b)."""
    s = t.frame(table)
    loss = s[s["contact_end"] == "loss"]["separation_time"]
    geo = s[s["contact_end"] == "geometric"]
    return bool(len(loss) >= 2 and len(geo) >= 2 and loss.std() <= 0.01 * loss.mean())


def optimum_speed(t: Tables, table):
    s = t.frame(table)
    return float(s.loc[s["impulse"].idxmax(), "speed"])


def interior_maximum(t: Tables, table, column, by):
    s = t.frame(table).sort_values(by)
    i = int(np.argmax(s[column].to_numpy()))
    return bool(0 < i < len(s) - 1)


def monotone_nondecreasing(t: Tables, table, column, by, rel=1e-9):
    s = t.frame(table).sort_values(by)[column].to_numpy()
    return bool(np.all(np.diff(s) >= -rel * np.max(np.abs(s))))


def critical_overlap(t: Tables, table):
    """Smallest swept overlap whose contact ends by loss: beyond it the impulse saturates."""
    s = t.frame(table)
    loss = s[s["contact_end"] == "loss"]
    return float(loss["w_d"].min()) if len(loss) else float("nan")


def cycles_repeat(t: Tables, table, rel=0.01):
    r = t.frame(table)
    imp = r["impulse"].to_numpy()
    return bool(r["plucked"].all() and np.ptp(imp) <= rel * np.max(imp))


def first_impulse_largest(t: Tables, table):
    r = t.frame(table)
    imp = r.loc[r["plucked"], "impulse"].to_numpy()
    return bool(len(imp) >= 2 and imp[0] > np.max(imp[1:]))


def revolution_plucked(t: Tables, table, revolution):
    r = t.frame(table)
    return bool(r.loc[r["revolution"] == revolution, "plucked"].iloc[0])


def plucked_revolutions(t: Tables, table):
    r = t.frame(table)
    return [int(v) for v in r.loc[r["plucked"], "revolution"]]


def plucked_pattern(t: Tables, table, expected):
    return plucked_revolutions(t, table) == list(expected)


def greater(t: Tables, a, b, key="rms_voltage"):
    return bool(summary(t, a, key) > summary(t, b, key))


def peak_order(t: Tables, largest, others, column="x"):
    peak = {name: float(np.max(np.abs(t.frame(name)[column]))) for name in [largest, *others]}
    return bool(all(peak[largest] > peak[o] for o in others))


def increasing_peaks(t: Tables, tables, column="x"):
    peaks = [float(np.max(np.abs(t.frame(name)[column]))) for name in tables]
    return bool(np.all(np.diff(peaks) > 0))


def relative_difference(t: Tables, a, b, column="x"):
    """max |a - b| / max |b| of a column of two series tables on the same grid."""
    x, y = t.frame(a)[column].to_numpy(), t.frame(b)[column].to_numpy()
    return float(np.max(np.abs(x - y)) / np.max(np.abs(y)))


def rms_at_best_window(t: Tables, table, window_table, key="rms_voltage"):
    """The RMS voltage over the window length that fits the paper's six values best
    (``window_table``, written by the errata stage)."""
    w = t.frame(window_table)
    best = w.loc[w["best"], "window"].iloc[0]
    row = w[(w["window"] == best)]
    return float(row[table].iloc[0])


MEASURES = {f.__name__: f for f in (
    summary, period, inverse_omega, critical_speed, saturates_below_critical, optimum_speed,
    interior_maximum, monotone_nondecreasing, critical_overlap, cycles_repeat,
    first_impulse_largest, revolution_plucked, plucked_pattern, greater, peak_order,
    increasing_peaks, relative_difference, rms_at_best_window)}


def _measure(tables: Tables, spec: dict):
    spec = dict(spec)
    name = spec.pop("name")
    if name not in MEASURES:
        raise KeyError(f"unknown measure {name!r} (known: {', '.join(MEASURES)})")
    return MEASURES[name](tables, **spec)


def _within(value, paper, tol: dict) -> tuple[bool, float]:
    """(ok, relative error) of a numeric measurement against the paper's value."""
    if isinstance(value, bool) or paper is None or isinstance(paper, bool | str):
        return bool(value) == bool(paper if isinstance(paper, bool) else True), float("nan")
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return False, float("nan")
    err = abs(value - paper)
    rel = err / abs(paper) if paper else float("inf")
    ok = ("rel" in tol and rel <= tol["rel"]) or ("abs" in tol and err <= tol["abs"])
    return bool(ok), float(rel)


def _fmt(v):
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, float):
        return f"{v:.4g}"
    return str(v)


def evaluate(claims: list[dict], tables_root) -> pd.DataFrame:
    """One row per claim: id, where, paper, reproduced, relative_error, tolerance, verdict,
    reason."""
    tables = Tables(tables_root)
    rows = []
    for c in claims:
        tol = c.get("tolerance", {})
        paper = c.get("paper")
        expect = c.get("expect", True)
        value = _measure(tables, c["measure"])
        statement = isinstance(value, bool)
        if statement:
            ok, rel = value == expect, float("nan")
        else:
            ok, rel = _within(value, paper, tol)
        verdict, reason = "reproduced", c.get("note", "")
        tol_text = ", ".join(f"{k} {v:g}" for k, v in tol.items()) or "statement"
        if ok:
            reason = reason or (f"within {tol_text}" if not isinstance(value, bool)
                                else "statement holds")
        else:
            alt = c.get("explained_by")
            alt_ok = False
            if alt:
                alt_value = _measure(tables, alt)
                alt_ok, alt_rel = ((alt_value == expect, float("nan"))
                                   if isinstance(alt_value, bool)
                                   else _within(alt_value, paper, tol))
            if alt_ok:
                verdict = "explained"
                reason = f"{c.get('explanation', 'see errata')} ({_fmt(alt_value)})"
            else:
                verdict = "not reproduced"
                measured = ("the statement does not hold" if statement
                            else f"measured {_fmt(value)} against {_fmt(paper)}")
                reason = f"{measured}: {c.get('failure', 'outside tolerance')}" + (
                    f" [{c['errata']}]" if c.get("errata") else "")
        rows.append({
            "id": c["id"],
            "where": c.get("where", ""),
            "claim": c.get("claim", ""),
            "paper": c.get("statement", "holds" if statement else _fmt(paper)),
            "reproduced": ("holds" if ok else "does not hold") if statement else _fmt(value),
            "relative_error": rel,
            "tolerance": tol_text,
            "verdict": verdict,
            "reason": reason,
            "errata": c.get("errata", ""),
        })
    return pd.DataFrame(rows)

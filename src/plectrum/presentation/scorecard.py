"""The scorecard: every claim of the paper measured from the cached tables.

Claims live in ``config/paper_claims.yaml``: an id, where the claim is, the paper's value or
statement, a ``measure`` (one of `MEASURES`, with its arguments) and a tolerance.

**Scenarios, not positions.** A measure's table arguments are *selectors*: a mapping with the
key ``in`` (a glob over the table names of this run, relative to ``results/tables``) and the
parameters the table must have recorded, e.g. ``{in: "fig3/S*.parquet", speed: 32, w_d: 3}``
or ``{in: "periodic/*_passes.csv", omega: 0.05, revolutions: {min: 2}}``. The scorecard
picks the table whose recorded parameters (`recorded`) match. When no table of this run
matches, the claim is ``not evaluated`` (scenario not in this run) — never a verdict computed
on another scenario's table.

**Verdicts** (computed, never typed):

- ``reproduced``: the measurement is within the claim's tolerance (or the statement holds).
- ``explained``: it is not, and a side calculation the claim names (``explained_by``, on an
  errata table E1-E8 of this run) accounts for the paper's value, in one of two ways:
  ``reading`` — the same measurement under an alternative reading that the paper's own text
  allows (e.g. another RMS window, the other contact zone) is within the claim's tolerance;
  ``inconsistency`` — a computed check shows that the paper's value contradicts another of its
  own printed values under every such reading (e.g. no RMS window brings both within
  tolerance), so no implementation can reproduce both. A side calculation that only names a
  probable cause (E6's critical overlap per speed, E8's drift of the single-stage closed form)
  is not an explanation: those claims stay ``not reproduced`` and cite the erratum.
- ``not reproduced``: otherwise.

**Errors.** A numeric claim states its error measure through its tolerance: ``{rel: r}`` is
the relative error |ours - paper| / |paper|, ``{abs: a}`` the absolute error |ours - paper|.
A claim whose paper value is 0 must use ``abs`` (a relative error to 0 is undefined).
"""

from __future__ import annotations

import fnmatch
import math
from functools import cache
from pathlib import Path

import numpy as np
import pandas as pd

from ..tables import read_table
from . import analysis

__all__ = ["VERDICTS", "STATUSES", "MEASURES", "NotEvaluated", "Tables", "recorded",
           "evaluate", "check_claims", "format_value"]

VERDICTS = ("reproduced", "explained", "not reproduced")
#: what a scorecard row's ``verdict`` column can hold: a verdict, or no verdict at all
STATUSES = (*VERDICTS, "not evaluated")


class NotEvaluated(Exception):
    """A claim's scenario is not among this run's tables."""


def recorded(meta: dict) -> dict:
    """The parameters a table recorded: its model parameters, then its summary's and its own
    top-level scalar entries (speed, zone, axis, revolutions, method, ...).

    Later sources win: a summary entry overrides a model parameter of the same name, a
    top-level entry both.

    Parameters
    ----------
    meta : dict
        A table's metadata (`plectrum.tables.read_table`) [ND].

    Returns
    -------
    dict
        Name -> recorded value, each in its own unit (model parameters as
        `plectrum.Parameters`) [ND].
    """
    out = dict(meta.get("params", {}))
    for source in (meta.get("summary", {}), meta):
        out.update({k: v for k, v in source.items() if isinstance(v, int | float | str)})
    return out


def _matches(value, want) -> bool:
    if isinstance(want, dict):  # a range {min:, max:}
        return (value is not None and not isinstance(value, str)
                and value >= want.get("min", -math.inf) and value <= want.get("max", math.inf))
    if isinstance(want, str) or isinstance(value, str):
        return str(value) == str(want)
    return value is not None and math.isclose(float(value), float(want), rel_tol=1e-9,
                                              abs_tol=1e-12)


def _glob(name: str, pattern: str) -> bool:
    """Shell-style match part by part (``*`` does not cross a ``/``)."""
    a, b = name.split("/"), pattern.split("/")
    return len(a) == len(b) and all(fnmatch.fnmatchcase(x, y) for x, y in zip(a, b, strict=True))


def describe_selector(sel: dict) -> str:
    conds = []
    for k, v in sel.items():
        if k == "in":
            continue
        if isinstance(v, dict):
            conds.append(" and ".join(
                f"{k} {op} {v[key]:g}" for key, op in (("min", ">="), ("max", "<="))
                if key in v))
        else:
            conds.append(f"{k} = {v:g}" if isinstance(v, float | int) else f"{k} = {v}")
    return f"{sel['in']} with {', '.join(conds)}" if conds else sel["in"]


class Tables:
    """Read-only access to the tables of one run (cached).

    ``used`` lists the tables that ``select`` picked since it was last cleared (a claim's
    ``tables`` column).

    Parameters
    ----------
    root : str or pathlib.Path
        The tables' directory (``results/tables``) [ND].
    names : list of str, optional
        The run's tables, relative to ``root`` [ND]; default every .parquet and .csv file
        under it.
    """

    def __init__(self, root, names=None):
        self.root = Path(root)
        if names is None:
            names = [p.relative_to(self.root).as_posix() for p in sorted(self.root.rglob("*"))
                     if p.suffix in (".parquet", ".csv")]
        self.names = sorted(names)
        self.used: list[str] = []

    @cache  # noqa: B019 - one instance per scorecard run
    def read(self, name):
        """(frame, metadata) of the table ``name`` (read once)."""
        return read_table(self.root / name)

    def frame(self, name) -> pd.DataFrame:
        """The table ``name``."""
        return self.read(name)[0]

    def meta(self, name) -> dict:
        """The metadata the table ``name`` recorded."""
        return self.read(name)[1]

    def select(self, sel) -> str:
        """The name of the table a selector (or a plain table name) picks out: the first, in
        name order, whose name matches ``in`` and whose `recorded` parameters match the rest;
        raises `NotEvaluated` if none does."""
        if isinstance(sel, str):
            if sel not in self.names:
                raise NotEvaluated(f"table {sel} not in this run")
            return sel
        want = {k: v for k, v in sel.items() if k != "in"}
        for name in self.names:
            if _glob(name, sel["in"]):
                rec = recorded(self.meta(name))
                if all(_matches(rec.get(k), v) for k, v in want.items()):
                    if name not in self.used:
                        self.used.append(name)
                    return name
        raise NotEvaluated(f"scenario not in this run: no table {describe_selector(sel)}")


def _is_selector(v) -> bool:
    return isinstance(v, dict) and "in" in v


def _resolve(tables: Tables, spec: dict) -> dict:
    """A measure spec with every selector replaced by the table name it picks."""
    out = {}
    for k, v in spec.items():
        if _is_selector(v) or (isinstance(v, str) and v.endswith((".csv", ".parquet"))):
            out[k] = tables.select(v)
        elif isinstance(v, list) and v and all(_is_selector(x) for x in v):
            out[k] = [tables.select(x) for x in v]
        else:
            out[k] = v
    return out


# --- measurements: (tables, **args) -> value (float or bool) ------------------------------


def summary(t: Tables, table, key):
    """A summary value the run recorded with its table (e.g. the RMS voltage over the run;
    detail: its window, as recorded)."""
    s = t.meta(table)["summary"]
    window = s.get("rms_window") if key == "rms_voltage" else None
    detail = f"over {window[0]:g} <= tau <= {window[1]:g}" if window else ""
    return float(s[key]), detail


def period(t: Tables, table):
    """Mean spacing of the zone exits (an entry at t = 0 may be clipped; exits never are)."""
    exits = t.frame(table)["zone_exit"].to_numpy()
    return float(np.mean(np.diff(exits))) if len(exits) > 1 else float("nan")


def inverse_omega(t: Tables, table):
    """1/omega = omega_n/Omega (time in units of 1/omega_n)."""
    return 1.0 / float(t.meta(table)["params"]["omega"])


def _axis(t: Tables, table):
    return t.meta(table).get("axis", "speed")


def _radius(t: Tables, table):
    return t.meta(table).get("params", {}).get("R")


def critical_speed(t: Tables, table):
    """The critical speed of `plectrum.presentation.analysis.critical_point`."""
    p = analysis.critical_point(t.frame(table), _axis(t, table), R=_radius(t, table))
    return p.value if p else float("nan")


def critical_overlap(t: Tables, table):
    """The critical overlap of `plectrum.presentation.analysis.critical_point` (Fig. 5b)."""
    p = analysis.critical_point(t.frame(table), _axis(t, table), R=_radius(t, table))
    return p.value if p else float("nan")


def optimum_speed(t: Tables, table):
    """The speed of the largest impulse, `plectrum.presentation.analysis.optimum_point`."""
    return analysis.optimum_point(t.frame(table), _axis(t, table)).value


def saturates_below_critical(t: Tables, table):
    """The separation time is constant (to 1 %) over all loss-ended plucks, and the sweep
    contains geometric endings above them: a critical speed exists (Fig. 3b)."""
    s = t.frame(table)
    loss = s[s["contact_end"] == "loss"]["separation_time"]
    geo = s[s["contact_end"] == "geometric"]
    return bool(len(loss) >= 2 and len(geo) >= 2 and loss.std() <= 0.01 * loss.mean())


def interior_maximum(t: Tables, table, column, by):
    s = t.frame(table).sort_values(by)
    i = int(np.argmax(s[column].to_numpy()))
    return bool(0 < i < len(s) - 1)


def monotone_nondecreasing(t: Tables, table, column, by, rel=1e-9):
    s = t.frame(table).sort_values(by)[column].to_numpy()
    return bool(np.all(np.diff(s) >= -rel * np.max(np.abs(s))))


def cycles_repeat(t: Tables, table, rel=0.01):
    r = t.frame(table)
    imp = r["impulse"].to_numpy()
    return bool(r["plucked"].all() and np.ptp(imp) <= rel * np.max(imp))


def first_impulse_largest(t: Tables, table):
    r = t.frame(table)
    imp = r.loc[r["plucked"], "impulse"].to_numpy()
    return bool(len(imp) >= 2 and imp[0] > np.max(imp[1:]))


def pass_missed(t: Tables, table, number):
    """Pass ``number`` (from 1) goes through the zone without plucking."""
    r = t.frame(table)
    return bool(not r.loc[r["pass"] == number, "plucked"].iloc[0])


def plucked_passes(t: Tables, table):
    r = t.frame(table)
    return [int(v) for v in r.loc[r["plucked"], "pass"]]


def plucked_pattern(t: Tables, table, expected):
    """Exactly the ``expected`` passes pluck (detail: the passes that do)."""
    got = plucked_passes(t, table)
    return got == list(expected), "plucked passes: " + (", ".join(map(str, got)) or "none")


def greater(t: Tables, a, b, key="rms_voltage"):
    return bool(summary(t, a, key)[0] > summary(t, b, key)[0])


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
    (``window_table``, written by the errata stage, E1)."""
    w = t.frame(window_table)
    if not w["best"].any():
        raise NotEvaluated("no best-fitting RMS window (no paper RMS value in this run)")
    return float(w.loc[w["best"], table].iloc[0])


def no_common_window(t: Tables, table, reference, window_table, rel):
    """E1's consistency check. A window scales all plucks' RMS voltages nearly alike (they
    decay with one envelope), so what a window cannot change is the ratio of two of them. If
    at every window examined the ratio ours(table)/ours(reference) differs from the paper's
    ratio by more than two tolerances allow, no window — and no common scale factor at all —
    puts both values within ``rel`` of the paper's (``window_table``'s recorded ``paper``):
    the paper's two values contradict each other for this model."""
    w = t.frame(window_table)
    paper = t.meta(window_table)["paper"]
    p_ratio = paper[table] / paper[reference]
    q = (w[table] / w[reference]).to_numpy() / p_ratio  # ours/paper, per window
    lo, hi = (1 - rel) / (1 + rel), (1 + rel) / (1 - rel)
    contradicts = bool(np.all((q < lo) | (q > hi)))
    ours = (w[table] / w[reference]).to_numpy()
    return contradicts, (f"ratio to {reference}: ours {ours.min():.4g}-{ours.max():.4g} over "
                         f"every window, paper's {p_ratio:.4g}")


MEASURES = {f.__name__: f for f in (
    summary, period, inverse_omega, critical_speed, critical_overlap, optimum_speed,
    saturates_below_critical, interior_maximum, monotone_nondecreasing, cycles_repeat,
    first_impulse_largest, pass_missed, plucked_pattern, greater, peak_order,
    increasing_peaks, relative_difference, rms_at_best_window, no_common_window)}


def _measure(tables: Tables, spec: dict):
    """(value, detail) of a measure spec; selectors resolved against the run's tables."""
    spec = _resolve(tables, spec)
    name = spec.pop("name")
    if name not in MEASURES:
        raise KeyError(f"unknown measure {name!r} (known: {', '.join(MEASURES)})")
    out = MEASURES[name](tables, **spec)
    return out if isinstance(out, tuple) else (out, "")


def check_claims(claims: list[dict]) -> None:
    """Reject claims the scorecard could only misreport.

    Parameters
    ----------
    claims : list of dict
        The claims of ``config/paper_claims.yaml`` [ND].

    Returns
    -------
    None
        Nothing [ND]; the claims are fine.

    Raises
    ------
    ValueError
        A paper value 0 with a relative tolerance, or more than one tolerance.
    """
    for c in claims:
        tol = c.get("tolerance", {})
        if "paper" in c and c["paper"] == 0 and "rel" in tol:
            raise ValueError(f"claim {c['id']}: paper value 0 needs an absolute tolerance")
        if len(tol) > 1:
            raise ValueError(f"claim {c['id']}: one tolerance (rel or abs), not {tol}")


def format_value(v) -> str:
    """A measured value as the scorecard prints it.

    Parameters
    ----------
    v : bool, float or object
        The value, in its measure's unit [ND].

    Returns
    -------
    str
        "holds" / "does not hold" for a bool, "never" for NaN, a float to 4 significant
        digits, anything else as ``str`` [ND].
    """
    if isinstance(v, bool):
        return "holds" if v else "does not hold"
    if isinstance(v, float):
        return "never" if math.isnan(v) else f"{v:.4g}"
    return str(v)


def _error(value, paper, tol) -> tuple[float, str]:
    """(error, measure) of a numeric value against the paper's, as the tolerance says."""
    if "abs" in tol:
        return abs(value - paper), "absolute"
    return abs(value - paper) / abs(paper), "relative"


def _explanation(tables, alt, claim, tol):
    """(explains, text) of one ``explained_by`` entry."""
    value, detail = _measure(tables, alt["measure"])
    if alt["kind"] == "inconsistency":
        ok = bool(value)
    elif isinstance(value, bool):
        ok = value == claim.get("expect", True)
    else:
        ok = not math.isnan(value) and _error(value, claim["paper"], tol)[0] <= next(
            iter(tol.values()))
    shown = detail or format_value(value)
    return ok, f"{alt['text']} ({shown})"


def _evaluate_one(tables: Tables, c: dict) -> dict:
    tol = c.get("tolerance", {})
    statement = "paper" not in c
    value, detail = _measure(tables, c["measure"])
    if statement:
        expect = c.get("expect", True)
        ok = bool(value) == expect
        measured = ("holds" if ok else "does not hold") + (f" ({detail})" if detail else "")
        error, measure, tol_text = float("nan"), "", "statement"
    else:
        measured = format_value(value) + (f" ({detail})" if detail else "")
        if isinstance(value, float) and math.isnan(value):
            ok, error, measure = False, float("nan"), ""
        else:
            error, measure = _error(value, c["paper"], tol)
            ok = error <= next(iter(tol.values()))
        key, bound = next(iter(tol.items()))
        tol_text = f"{'relative' if key == 'rel' else 'absolute'} error <= {bound:g}"
    row = {"measured": measured, "error": error, "error_measure": measure,
           "tolerance": tol_text}
    if ok:
        return {**row, "verdict": "reproduced",
                "reason": "statement holds" if statement else f"within tolerance ({tol_text})"}
    refs = f" [{c['errata']}]" if c.get("errata") else ""
    for alt in c.get("explained_by", []):
        try:
            explains, text = _explanation(tables, alt, c, tol)
        except NotEvaluated:  # the side calculation is not in this run: it explains nothing
            continue
        if explains:
            return {**row, "verdict": "explained", "reason": f"{alt['kind']}: {text}{refs}"}
    return {**row, "verdict": "not reproduced",
            "reason": f"{c.get('failure', 'outside tolerance')}{refs}"}


def paper_text(c: dict) -> str:
    """The paper's side of a claim, one wording for the scorecard and the figure boxes."""
    if "paper" not in c:
        return c.get("statement", "holds")
    value = f"{c['paper']:g}"
    return f"{value} ({c['statement']})" if c.get("statement") else value


def evaluate(claims: list[dict], tables_root, tables: list[str] | None = None) -> pd.DataFrame:
    """One row per claim: id, where, claim, paper, measured, error, error_measure, tolerance,
    verdict, reason, errata, tables.

    Parameters
    ----------
    claims : list of dict
        The claims of ``config/paper_claims.yaml`` [ND] (checked by `check_claims`).
    tables_root : str or pathlib.Path
        The tables' directory [ND].
    tables : list of str, optional
        The names (relative to ``tables_root``) of this run's tables [ND]; default every
        table under it. A claim whose scenario is in none of them is ``not evaluated``.

    Returns
    -------
    pandas.DataFrame
        The scorecard, one row per claim [ND]; ``error`` is relative or absolute as
        ``error_measure`` says, in the claim's unit.

    Raises
    ------
    ValueError
        A claim `check_claims` rejects.
    KeyError
        A claim names an unknown measure.
    """
    check_claims(claims)
    rows = []
    t = Tables(tables_root, tables)
    for c in claims:
        t.used = []
        try:
            out = _evaluate_one(t, c)
        except NotEvaluated as exc:
            out = {"measured": "", "error": float("nan"), "error_measure": "",
                   "tolerance": "", "verdict": "not evaluated", "reason": str(exc)}
        rows.append({"id": c["id"], "where": c.get("where", ""), "claim": c.get("claim", ""),
                     "paper": paper_text(c), **out, "errata": c.get("errata", ""),
                     "tables": ", ".join(t.used)})
    return pd.DataFrame(rows)

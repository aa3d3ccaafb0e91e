"""Figure functions: named tables in, (matplotlib figure, facts) out.

One function per kind of figure, registered in `FIGURES` under the name that
``config/figures.yaml`` gives as a figure's ``plot``. Each takes the figure's tables by the
names of its registry entry (DataFrames carrying their provenance in ``df.attrs["meta"]``, see
`load`) and returns the figure and its *facts*: the parameters it drew, read from the
tables (zone, omega, which passes plucked, ...). The caption template fills in the facts
(`caption`), so caption, annotation and tables can never disagree.

Power is the dimensionless load power P = (rho/theta_e) y^2; ND = non-dimensional.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib
import matplotlib.ticker

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.patches import Patch  # noqa: E402

from ..tables import read_table  # noqa: E402
from . import analysis  # noqa: E402

__all__ = ["AXIS_TEXT", "COLORS", "FIGURES", "PASS_HANDLES", "STYLE", "ZONE_TEXT", "appendix_b",
           "caption", "describe_passes", "error_study", "fig2", "load", "periodic", "response",
           "run_figure", "save", "save_one", "sweep"]

STYLE = {"figure.dpi": 110, "savefig.dpi": 200, "font.size": 9, "axes.grid": True,
         "grid.alpha": 0.3, "legend.frameon": False, "svg.hashsalt": "plectrum",
         "axes.titlesize": 9}
COLORS = ["tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple", "tab:brown",
          "tab:pink", "tab:olive"]
PLUCK_COLOR, MISS_COLOR, ZONE_COLOR = "tab:green", "tab:red", "tab:orange"
ZONE_TEXT = {"rising": "rising zone 0 ≤ u ≤ w_d (eq. 24)",
             "symmetric": "symmetric zone |u| ≤ w_d (eq. 25)"}
AXIS_TEXT = {"speed": ("v_p", r"$v_p$", r"plucking speed $v_p=R\omega$ (ND)"),
             "w_d": ("w_d", r"$w_d$", r"overlap length $w_d$ (ND)")}


# --- tables in, captions out ---------------------------------------------------------------


def load(path):
    """A table (or a list of tables) with its provenance in ``attrs``: ``meta`` (everything
    recorded), the summary's keys, ``table`` (the path) and ``label`` (the file's stem).

    Parameters
    ----------
    path : str, pathlib.Path or iterable of them
        A table written by `plectrum.tables.write_table`, or several [ND].

    Returns
    -------
    pandas.DataFrame or list of pandas.DataFrame
        The table(s) [ND], values in their columns' units, provenance in ``attrs``.
    """
    if isinstance(path, list | tuple) or (hasattr(path, "__iter__")
                                          and not isinstance(path, str | Path)):
        return [load(p) for p in path]
    df, meta = read_table(path)
    df.attrs.update(meta.get("summary", {}))
    df.attrs.update(meta=meta, table=str(path), label=Path(path).stem)
    return df


def caption(template: str, facts: dict) -> str:
    """The caption: the template (workflow/report/<fig>.rst) with ``{fact}`` fields filled.
    The result is plain text, valid reStructuredText for Snakemake's own report.

    Parameters
    ----------
    template : str
        The caption template with ``{fact}`` fields [ND].
    facts : dict
        Field -> text, as a figure function returns them [ND].

    Returns
    -------
    str
        The caption on one line, whitespace collapsed, with a final newline [ND].

    Raises
    ------
    KeyError
        The template names a fact the figure did not return.
    """
    return " ".join(template.format_map(facts).split()) + "\n"


def save(fig, stem) -> list[Path]:
    """Write ``stem``.png and ``stem``.pdf with fixed metadata (byte-reproducible).

    The parent directory is created; the figure is closed afterwards.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure [ND].
    stem : str or pathlib.Path
        The files' path without suffix [ND].

    Returns
    -------
    list of pathlib.Path
        The PNG and the PDF written [ND].
    """
    stem = Path(stem)
    stem.parent.mkdir(parents=True, exist_ok=True)
    out = []
    for ext, meta in (("png", {"Software": None}),
                      ("pdf", {"CreationDate": None, "ModDate": None, "Producer": None,
                               "Creator": None})):
        path = stem.with_suffix(f".{ext}")
        fig.savefig(path, metadata=meta, dpi=STYLE["savefig.dpi"], bbox_inches="tight",
                    pad_inches=0.05)
        out.append(path)
    plt.close(fig)
    return out


def _g(v) -> str:
    return f"{float(v):g}"


def _and(items) -> str:
    items = [str(i) for i in items]
    if len(items) <= 1:
        return "".join(items) or "none"
    return ", ".join(items[:-1]) + " and " + items[-1]


def describe_passes(passes) -> str:
    """Which passes pluck, in words: 'the first pass plucks, the next four fail'.

    Parameters
    ----------
    passes : pandas.DataFrame
        A run's per-pass table [ND] (columns ``pass``, from 1, and ``plucked``).

    Returns
    -------
    str
        The sentence fragment [ND].
    """
    plucked = [int(r) for r in passes.loc[passes["plucked"], "pass"]]
    missed = [int(r) for r in passes.loc[~passes["plucked"], "pass"]]
    n = len(passes)
    words = {1: "one", 2: "two", 3: "three", 4: "four", 5: "five", 6: "six"}
    if not missed:
        return {1: "the pass plucks", 2: "both passes pluck"}.get(n, f"all {n} passes pluck")
    if not plucked:
        return "no pass plucks"
    if plucked == [1]:
        return ("the first pass plucks, the second fails" if n == 2 else
                f"the first pass plucks, the next {words.get(n - 1, n - 1)} fail")
    verb = "plucks" if len(plucked) == 1 else "pluck"
    return (f"pass{'es' if len(plucked) > 1 else ''} {_and(plucked)} {verb}, "
            f"pass{'es' if len(missed) > 1 else ''} {_and(missed)} "
            f"fail{'s' if len(missed) == 1 else ''}")


# --- Fig. 2 --------------------------------------------------------------------------------


def fig2(rk, mdtm, rk_contact, mdtm_contact):
    """(a) free vibration, MDTM line against RK markers; (b) the contact phase magnified
    (from the fine-grid contact tables).

    Parameters
    ----------
    rk : pandas.DataFrame
        The rk single pluck's series (t [T], x [W]) [ND]; its ``attrs`` give the params,
        speed and separation time.
    mdtm : pandas.DataFrame
        The mdtm series of the same pluck (t [T], x [W]) [ND].
    rk_contact : pandas.DataFrame
        The rk series on the contact phase's fine grid (t [T], x [W]) [ND].
    mdtm_contact : pandas.DataFrame
        The mdtm series on that grid (t [T], x [W], u [W]) [ND].

    Returns
    -------
    tuple of (matplotlib.figure.Figure, dict)
        The figure and its facts [ND]: w_d, gamma, speed, t_end, separation_time as text.
    """
    p = rk.attrs["meta"]["params"]
    t_s = float(rk.attrs["separation_time"])
    with plt.rc_context(STYLE):
        fig, (a, b) = plt.subplots(1, 2, figsize=(9, 3.4), width_ratios=[2, 1],
                                   layout="constrained")
        a.plot(mdtm["t"], mdtm["x"], color="tab:blue", lw=1.0, label="MDTM")
        step = max(1, len(rk) // 400)
        a.plot(rk["t"][::step], rk["x"][::step], "o", ms=2, color="tab:red", label="RK")
        a.set(xlabel=r"$\tau$ (ND)", ylabel=r"$x$ (ND)", title="(a) free vibration")
        a.legend(loc="upper right")
        m1, m2 = mdtm_contact, rk_contact.iloc[::25]
        b.plot(m1["t"], m1["x"], color="tab:blue", lw=1.2, label=r"$x$ MDTM")
        b.plot(m2["t"], m2["x"], "o", mfc="none", ms=4, color="tab:red", label=r"$x$ RK")
        b.plot(m1["t"], m1["u"], "--", color="gray", lw=1.0, label=r"$u$ plectrum")
        b.axvline(t_s, color="k", lw=0.6, ls=":")
        b.set(xlabel=r"$\tau$ (ND)", ylabel=r"$x$, $u$ (ND)", title="(b) contact phase")
        b.legend(loc="upper left")
    facts = {"w_d": _g(p["w_d"]), "gamma": _g(p["gamma"]), "speed": _g(rk.attrs["meta"]["speed"]),
             "t_end": _g(rk["t"].max()), "separation_time": f"{t_s:.4f}"}
    return fig, facts


# --- Figs. 3 and 5 -------------------------------------------------------------------------


def _force_curves(a, points, values, sym, axis):
    """Panel (a)'s curves up to separation, each ended by a square; returns the ends."""
    n = len(points)
    ends = []
    # longest contact first and widest, so curves that coincide (Fig. 5a: the force does
    # not depend on w_d until separation) stay visible under the shorter ones
    order = sorted(range(n), key=lambda i: -float(points[i].attrs["separation_time"]))
    for rank, i in enumerate(order):
        df, color = points[i], COLORS[i % len(COLORS)]
        t_s = float(df.attrs["separation_time"])
        loss = df.attrs.get("contact_end") == "loss"
        part = df[df["t"] <= t_s + 1e-9]
        # nested widths where the curves coincide (the overlap does not change the force
        # before separation): each stays visible as a sleeve around the shorter ones
        width = 1.2 + 5.0 * (n - 1 - rank) / max(n - 1, 1) if axis != "speed" else 1.5
        a.plot(part["t"], part["force"], color=color, lw=width, ls="--" if loss else "-",
               alpha=0.8, solid_capstyle="butt",
               label=f"{df.attrs['label']}: {sym} = {values[i]:g}", zorder=2 + rank)
        # the separation point: where the curve ends (the force drops to 0 after it)
        f_end = float(part["force"].iloc[-1]) if len(part) else 0.0
        a.plot([t_s], [f_end], "s", mfc="white", mec=color, mew=1.4, ms=7, zorder=20,
               clip_on=False)
        ends.append((t_s, f_end, df.attrs["label"], color))
    return ends


def _force_panel(a, points, values, sym, axis):
    """(a) contact force against tau at the named points, labelled where they separate."""
    ends = _force_curves(a, points, values, sym, axis)
    for t_s, f_end, label, color in ends:
        a.annotate(label, (t_s, f_end), textcoords="offset points", xytext=(0, 8),
                   ha="center", fontsize=8, color=color, zorder=21)
    # the curves are drawn longest first; the legend lists them by label instead
    handles, labels = a.get_legend_handles_labels()
    order_back = sorted(range(len(labels)), key=lambda k: labels[k])
    handles = [handles[k] for k in order_back]
    labels = [labels[k] for k in order_back]
    if any(p.attrs.get("contact_end") == "loss" for p in points):  # a dashed curve is shown
        handles.append(Line2D([], [], color="k", ls="--", lw=1.2))
        labels.append("loss of contact (dashed)")
    handles.append(Line2D([], [], ls="none", marker="s", mfc="white", mec="k"))
    labels.append("separation point")
    a.legend(handles, labels, loc="upper left", fontsize=7)
    a.set(xlabel=r"$\tau$ (ND)", ylabel=r"contact force $f$ (ND)",
          title="(a) contact force")
    a.set_xlim(0.0, 1.08 * max(e[0] for e in ends))
    a.set_ylim(-0.04 * a.get_ylim()[1], 1.15 * a.get_ylim()[1])


def _separation_panel(b, s, x, xlabel, crit, sym):
    """(b) separation time over the sweep, the loss-of-contact stretch thick."""
    is_loss = (s["contact_end"] == "loss").to_numpy()
    b.plot(x, s["separation_time"], color="k", lw=1.0, label="geometric separation")
    b.plot(np.where(is_loss, x, np.nan), np.where(is_loss, s["separation_time"], np.nan),
           color=MISS_COLOR, lw=3.0, solid_capstyle="butt", label="loss of contact")
    b.set(xlabel=xlabel, ylabel=r"separation time $\tau_s$ (ND)",
          title="(b) separation time")
    if crit is not None:
        b.plot([crit.value], [crit.separation_time], "o", color="red", ms=7, zorder=5,
               label=f"critical {sym} = {crit.value:.3g}")
    b.legend(loc="best", fontsize=7)


def _impulse_panel(c, s, x, xlabel, crit, opt, sym):
    """(c) linear impulse over the sweep with the critical point and the optimum."""
    c.plot(x, s["impulse"], color="k", lw=1.0)
    c.set(xlabel=xlabel, ylabel=r"linear impulse $\int f\,d\tau$ (ND)",
          title="(c) linear impulse")
    if crit is not None:
        c.plot([crit.value], [crit.impulse], "o", color="red", ms=7, zorder=5,
               label=f"critical {sym} = {crit.value:.3g}")
    if opt is not None:
        c.plot([opt.value], [opt.impulse], "D", mfc="white", mec="red", ms=7, zorder=6,
               label=f"optimum {sym} = {opt.value:.3g}")
    if crit is not None or opt is not None:
        c.legend(loc="lower right", fontsize=7)


def _sweep_facts(points, sweep, axis, values, crit, opt, x) -> dict:
    """The numbers the caption of Figs. 3 and 5 quotes."""
    fixed = (f"w_d = {_g(sweep.attrs['meta']['params']['w_d'])}" if axis == "speed"
             else f"v_p = {_g(sweep.attrs['meta'].get('speed', 0.0))}")
    return {
        "axis": AXIS_TEXT[axis][0], "fixed": fixed,
        "points": _and(f"{v:g}" for v in values),
        "labels": f"{points[0].attrs['label']}-{points[-1].attrs['label']}" if points else "",
        "loss_clause": ("dashed: loss of contact, for " + _and(
            df.attrs["label"] for df in points if df.attrs.get("contact_end") == "loss"))
        if any(df.attrs.get("contact_end") == "loss" for df in points)
        else "every contact ends geometrically",
        "critical": f"{crit.value:.3g}" if crit else "none in this sweep",
        "optimum": f"{opt.value:.3g}" if opt else "none",
        "sweep_range": f"{x.min():g} to {x.max():g} ({len(x)} plucks)",
    }


def sweep(points, sweep):
    """Figs. 3 and 5: (a) contact force vs tau at the named points, (b) separation time,
    (c) impulse over the sweep, with the critical point and (speed) the optimum of
    `plectrum.presentation.analysis`. The axis is the one the sweep table recorded.

    Parameters
    ----------
    points : list of pandas.DataFrame
        The named points' contact-phase series (t [T], force [W]) [ND], ``attrs`` with
        label, separation_time [T], contact_end and the recorded speed or params.
    sweep : pandas.DataFrame
        The sweep table (`plectrum.simulate.pluck_sweep`) [ND]; its ``attrs["meta"]`` gives
        the axis ("speed" or "w_d") and the fixed parameter.

    Returns
    -------
    tuple of (matplotlib.figure.Figure, dict)
        The figure and its facts [ND]: axis, fixed, points, labels, loss_clause, critical,
        optimum and sweep_range as text.
    """
    axis = sweep.attrs["meta"].get("axis", "speed")
    _, sym, xlabel = AXIS_TEXT[axis]
    crit = analysis.critical_point(sweep, axis)
    opt = analysis.optimum_point(sweep, axis) if axis == "speed" else None
    values = [float(df.attrs["meta"]["speed"]) if axis == "speed"
              else float(df.attrs["meta"]["params"][axis]) for df in points]
    s = sweep.sort_values(analysis.AXIS_COLUMNS[axis])
    x = s[analysis.AXIS_COLUMNS[axis]].to_numpy()
    with plt.rc_context(STYLE):
        fig, (a, b, c) = plt.subplots(1, 3, figsize=(11, 3.5), layout="constrained")
        _force_panel(a, points, values, sym, axis)
        _separation_panel(b, s, x, xlabel, crit, sym)
        _impulse_panel(c, s, x, xlabel, crit, opt, sym)
    return fig, _sweep_facts(points, sweep, axis, values, crit, opt, x)


# --- Figs. 4 and 6 -------------------------------------------------------------------------


def response(points):
    """Figs. 4 and 6: displacement, voltage, power (rows) at the chosen points (columns).

    The axis is the speed when the points share w_d and differ in speed, else w_d.

    Parameters
    ----------
    points : list of pandas.DataFrame
        Single-pluck series (t [T], x [W], y [V], power [E/T]) [ND], ``attrs`` with label,
        rms_voltage [V] and the recorded speed and params.

    Returns
    -------
    tuple of (matplotlib.figure.Figure, dict)
        The figure and its facts [ND]: axis, points, rms and t_end as text.
    """
    axis = "speed" if len({df.attrs["meta"]["params"]["w_d"] for df in points}) == 1 and len(
        {df.attrs["meta"]["speed"] for df in points}) > 1 else "w_d"
    name, sym, _ = AXIS_TEXT[axis]

    def value(df):
        return df.attrs["meta"]["speed"] if axis == "speed" else df.attrs["meta"]["params"][
            "w_d"]

    titles = [f"{df.attrs['label']}: {sym} = {value(df):g}" for df in points]
    with plt.rc_context(STYLE):
        fig, axes = plt.subplots(3, len(points), figsize=(3.4 * len(points), 6.4),
                                 sharex=True, squeeze=False, layout="constrained")
        rows = [("x", r"$x$ (ND)"), ("y", r"$y$ (ND)"),
                ("power", r"$P=(\rho/\theta_e)\,y^2$ (ND)")]
        letters = "abcdefghijklmnopqrstuvwxyz"
        for j, (df, title) in enumerate(zip(points, titles, strict=True)):
            for i, (col, lab) in enumerate(rows):
                ax = axes[i, j]
                ax.plot(df["t"], df[col], lw=0.6, color=COLORS[j % len(COLORS)])
                ax.set_title(f"({letters[i * len(points) + j]}) {title}")
                if j == 0:
                    ax.set_ylabel(lab)
                if i == 1:
                    ax.text(0.97, 0.93, f"RMS $y$ = {df.attrs['rms_voltage']:.4f}",
                            transform=ax.transAxes, ha="right", va="top", fontsize=8)
            axes[-1, j].set_xlabel(r"$\tau$ (ND)")
    facts = {"axis": name,
             "points": _and(f"{df.attrs['label']} ({name} = {value(df):g})" for df in points),
             "rms": _and(f"{df.attrs['rms_voltage']:.4f}" for df in points),
             "t_end": _g(points[0]["t"].max()) if points else ""}
    return fig, facts


# --- Figs. 7, 8 and A1: periodic plucking --------------------------------------------------


def _zone_band(ax, zone, w_d):
    lo = 0.0 if zone == "rising" else -w_d
    ax.axhspan(lo, w_d, color=ZONE_COLOR, alpha=0.35, lw=0)
    for level in (lo, w_d):
        ax.axhline(level, color=ZONE_COLOR, lw=0.8, ls="--")


def _zone_inset(ax, df, rev, zone, w_d, t="t", x="x", u="u", unit="ND"):
    """Magnify one pass through the zone (the first failed pass, else the second): beam tip x
    and plectrum u against the band of the contact zone, its boundaries marked."""
    missed = rev[~rev["plucked"]]
    row = missed.iloc[0] if len(missed) else rev.iloc[min(1, len(rev) - 1)]
    t0, t1 = float(row[f"zone_entry{'' if t == 't' else '_ms'}"]), None
    span = rev.attrs.get("zone_span")
    t1 = t0 + span
    pad = 1.5 * span
    win = df[(df[t] >= t0 - pad) & (df[t] <= t1 + pad)]
    # above the plectrum's swing (the panels leave their top 45 % free for it, see
    # INSET_TOP), room on its right for the band labels
    ins = ax.inset_axes([0.52, 0.53, 0.36, 0.36])
    lo = 0.0 if zone == "rising" else -w_d
    ins.axhspan(lo, w_d, color=ZONE_COLOR, alpha=0.35, lw=0)
    ins.plot(win[t], win[u], color="tab:gray", lw=1.0)
    ins.plot(win[t], win[x], color="tab:blue", lw=1.0)
    ins.axvline(t0, color=PLUCK_COLOR if row["plucked"] else MISS_COLOR, lw=0.8,
                ls="-" if row["plucked"] else "--")
    ymax = max(2.2 * w_d, 1.1 * float(np.max(np.abs(win[x]))) if len(win) else 0.0)
    ins.set_ylim(-ymax, ymax)
    ins.set_xlim(t0 - pad, t1 + pad)
    ins.tick_params(labelsize=6)
    ins.xaxis.set_major_locator(matplotlib.ticker.MaxNLocator(3))
    ins.set_title(f"pass {int(row['pass'])}: beam x (blue), plectrum u (gray)",
                  fontsize=6, pad=2)
    ins.grid(False)
    # the upper label above its line, the lower below its own: apart however thin the band
    for level, text, va in ((w_d, "$w_d$", "bottom"),
                            (lo, "0" if zone == "rising" else "$-w_d$", "top")):
        ins.axhline(level, color=ZONE_COLOR, lw=0.7, ls="--")
        ins.text(1.01, level, text, transform=ins.get_yaxis_transform(), fontsize=6,
                 va=va, color="k")
    return ins


INSET_TOP = 3.3  # the plectrum panels' upper limit in units of R: the inset sits above u


def _zone_span(p, zone):
    """Time the plectrum spends in the zone per pass: asin(w_d/R)/omega (rising) or twice."""
    one = float(np.arcsin(min(1.0, p["w_d"] / p["R"])) / p["omega"])
    return one if zone == "rising" else 2 * one


def _pass_marks(ax, rev, entry="zone_entry"):
    # (column "pass" is a Python keyword, so not an itertuples attribute)
    for number, t0, plucked in zip(rev["pass"], rev[entry], rev["plucked"], strict=True):
        ax.axvline(t0, color=PLUCK_COLOR if plucked else MISS_COLOR, lw=0.9,
                   ls="-" if plucked else "--", zorder=1)
        ax.annotate(str(number), (t0, 1.0), xycoords=("data", "axes fraction"),
                    xytext=(2, -9), textcoords="offset points", fontsize=7,
                    color=PLUCK_COLOR if plucked else MISS_COLOR)


PASS_HANDLES = [Line2D([], [], color=PLUCK_COLOR, lw=0.9, label="pass plucks (number)"),
                Line2D([], [], color=MISS_COLOR, lw=0.9, ls="--", label="pass fails to pluck")]


def periodic(series, passes):
    """Figs. 7 and 8: displacement, plectrum motion (with the zone magnified) and power, one
    column per case; pass lines, the period T and the zone from the tables.

    Parameters
    ----------
    series : list of pandas.DataFrame
        Each case's periodic series (t [T], x [W], u [W], power [E/T]) [ND], ``attrs`` with
        the recorded params and zone.
    passes : list of pandas.DataFrame
        Each case's per-pass table (pass, plucked, zone_entry [T]) [ND], in the same order.
        Its ``attrs["zone_span"]`` is set here.

    Returns
    -------
    tuple of (matplotlib.figure.Figure, dict)
        The figure and its facts [ND]: zone, cases, passes and omega (of the first case) as
        text.
    """
    letters = "abcdefgh"
    n = len(series)
    cases = []
    with plt.rc_context(STYLE):
        fig, axes = plt.subplots(3, n, figsize=(5.6 * n if n > 1 else 8, 6.6), sharex="col",
                                 squeeze=False, layout="constrained")
        for j, (df, rev) in enumerate(zip(series, passes, strict=True)):
            meta = df.attrs["meta"]
            p, zone = meta["params"], meta.get("zone", "rising")
            omega, w_d = float(p["omega"]), float(p["w_d"])
            rev.attrs["zone_span"] = _zone_span(p, zone)
            ax_x, ax_u, ax_p = axes[:, j]
            ax_x.plot(df["t"], df["x"], lw=0.5, color="tab:blue")
            _pass_marks(ax_x, rev)
            ax_u.plot(df["t"], df["u"], lw=0.8, color="tab:gray")
            _zone_band(ax_u, zone, w_d)
            ax_p.plot(df["t"], df["power"], lw=0.5, color="tab:green")
            T = 2 * np.pi / omega
            R = float(p["R"])
            ax_u.set_ylim(-1.25 * R, INSET_TOP * R)
            if len(rev) >= 2:
                t0 = float(rev["zone_entry"].iloc[0])
                y = 1.2 * R
                ax_u.annotate("", (t0, y), (t0 + T, y),
                              arrowprops=dict(arrowstyle="<->", lw=0.8, shrinkA=0, shrinkB=0))
                # the label above the arrow, never on it
                ax_u.annotate(f"T = {T:.1f}", (t0 + T / 2, y), xytext=(0, 2),
                              textcoords="offset points", ha="center", va="bottom", fontsize=8)
            _zone_inset(ax_u, df, rev, zone, w_d)
            title = f"({letters[j]}) " if n > 1 else ""
            ax_x.set(ylabel=r"$x$ (ND)",
                     title=f"{title}$\\omega$ = {omega:g}, {ZONE_TEXT[zone]}")
            ax_u.set(ylabel=r"$u=R\sin(\omega t+\phi_0)$ (ND)")
            ax_p.set(ylabel=r"$P=(\rho/\theta_e)\,y^2$ (ND)", xlabel=r"$t$ (ND)")
            ax_u.legend(handles=[Patch(color=ZONE_COLOR, alpha=0.35,
                                       label=f"contact zone ({'0' if zone == 'rising' else '-w_d'}"
                                       f" ≤ u ≤ w_d = {w_d:g}),\nmagnified in the inset")],
                        loc="upper left", fontsize=7)
            cases.append({"letter": letters[j], "omega": omega, "T": T, "zone": zone,
                          "revolutions": len(rev), "passes": describe_passes(rev)})
        # one legend for the pass lines of every column, outside the traces
        fig.legend(handles=PASS_HANDLES, loc="outside lower center", ncol=2, fontsize=8)
    zones = sorted({c["zone"] for c in cases})
    facts = {
        "zone": " and ".join(ZONE_TEXT[z] for z in zones),
        "cases": "; ".join((f"({c['letter']}) " if n > 1 else "")
                           + f"omega = {c['omega']:g} (T = {c['T']:.1f}), {c['revolutions']} "
                           f"passes from rest: {c['passes']}" for c in cases),
        "passes": cases[0]["passes"] if cases else "",
        "omega": f"{cases[0]['omega']:g}" if cases else "",
    }
    return fig, facts


def appendix_b(series, passes):
    """Fig. A1: tip displacement (mm) and plectrum motion (mm) against time (ms), SI units.

    The paper compares with the experiment of its Ref. [37]; that curve is not public, so the
    figure shows the model alone.

    Parameters
    ----------
    series : pandas.DataFrame
        The SI series (t_ms [ms], x_mm [mm], u_mm [mm]) [ND], ``attrs["meta"]`` with the
        params, zone, scales (W_m [m], T_s [s]) and pluck_frequency_hz [Hz].
    passes : pandas.DataFrame
        Its per-pass table (pass, plucked, zone_entry_ms [ms]) [ND].

    Returns
    -------
    tuple of (matplotlib.figure.Figure, dict)
        The figure and its facts [ND]: frequency, period_ms, zone, passes, revolutions and
        w_d_mm as text.
    """
    meta = series.attrs["meta"]
    p, zone = meta["params"], meta.get("zone", "rising")
    W_mm = meta["scales"]["W_m"] * 1e3
    w_d_mm, R_mm = p["w_d"] * W_mm, p["R"] * W_mm
    f_hz = float(meta["pluck_frequency_hz"])
    rev = passes.copy()
    rev.attrs["zone_span"] = _zone_span(p, zone) * meta["scales"]["T_s"] * 1e3
    with plt.rc_context(STYLE):
        fig, (a, b) = plt.subplots(2, 1, figsize=(8, 5), sharex=True, height_ratios=[2, 1.3],
                                   layout="constrained")
        a.plot(series["t_ms"], series["x_mm"], lw=0.6, color="tab:blue")
        _pass_marks(a, rev, entry="zone_entry_ms")
        a.set(ylabel=r"tip displacement $\tilde w$ (mm)",
              title=f"Fig. A1 (model only; Ref. [37]'s measurement is not public): "
              f"{f_hz:g} Hz plucking, T = {1e3 / f_hz:.1f} ms, {ZONE_TEXT[zone]}")
        a.legend(handles=[Line2D([], [], color="tab:blue", lw=0.6, label="model"),
                          *PASS_HANDLES], loc="upper right", fontsize=7)
        b.plot(series["t_ms"], series["u_mm"], lw=0.8, color="tab:gray")
        _zone_band(b, zone, w_d_mm)
        b.set_ylim(-1.25 * R_mm, INSET_TOP * R_mm)
        _zone_inset(b, series, rev, zone, w_d_mm, t="t_ms", x="x_mm", u="u_mm")
        b.legend(handles=[Patch(color=ZONE_COLOR, alpha=0.35,
                                label=f"contact zone (w_d = {w_d_mm:.2g} mm), magnified")],
                 loc="upper left", fontsize=7)
        b.set(xlabel=r"time $\tilde t$ (ms)", ylabel="plectrum $u$ (mm)")
    facts = {"frequency": f"{f_hz:g}", "period_ms": f"{1e3 / f_hz:.1f}",
             "zone": ZONE_TEXT[zone], "passes": describe_passes(passes),
             "revolutions": str(len(passes)), "w_d_mm": f"{w_d_mm:.2g}"}
    return fig, facts


# --- beyond the paper: the error study ----------------------------------------------------


def _case_title(err) -> str:
    meta = err.attrs["meta"]
    name = {"fig2": "the Fig. 2 case", "baseline": "the baseline"}.get(
        err.attrs["label"], f"case {err.attrs['label']}")
    return f"{name} (w_d = {meta['params']['w_d']:g}, v_p = {meta['speed']:g})"


def error_study(errors, horizons, pade_order=5):
    """MDTM and taylor errors against time, and the usable horizon against gamma, one row per
    case of the study (tables of plectrum.replication.accuracy).

    Parameters
    ----------
    errors : list of pandas.DataFrame
        Per case, `plectrum.replication.accuracy.error_study` [ND]: gamma [1/W^2], method,
        M, t [T], error [W]; ``attrs`` with the label and the recorded params and speed.
    horizons : list of pandas.DataFrame
        Per case, `plectrum.replication.accuracy.usable_horizon` [ND]: gamma [1/W^2],
        method, M, horizon [T] (NaN: never exceeded, drawn at the run's end).
    pade_order : int, default 5
        The Pade order M whose MDTM errors panel (a) draws [ND] (any, if absent).

    Returns
    -------
    tuple of (matplotlib.figure.Figure, dict)
        The figure and its facts [ND]: cases, pade_order and gammas as text.
    """
    cases = list(zip(errors, horizons, strict=True))
    with plt.rc_context(STYLE):
        fig, axes = plt.subplots(len(cases), 2, figsize=(10, 3.4 * len(cases)), squeeze=False,
                                 layout="constrained")
        for row, (err, hor) in enumerate(cases):
            a, b = axes[row]
            title = _case_title(err).removeprefix("the ")
            title = title[0].upper() + title[1:]
            gammas = sorted(err["gamma"].unique(), reverse=True)  # gamma = 0 drawn on top
            shades = plt.cm.viridis(np.linspace(0.0, 0.9, len(gammas)))
            for g, color in zip(gammas, shades, strict=True):
                m = err[(err["gamma"] == g) & (err["method"] == "mdtm")
                        & (err["M"] == pade_order)]
                if len(m) == 0:
                    m = err[(err["gamma"] == g) & (err["method"] == "mdtm")]
                a.semilogy(m["t"], np.maximum(m["error"], 1e-17), color=color, lw=0.8,
                           label=f"$\\gamma$ = {g:g}")
                tay = err[(err["gamma"] == g) & (err["method"] == "taylor")]
                a.semilogy(tay["t"], np.maximum(tay["error"], 1e-17), color=color,
                           lw=0.6, ls=":")
            handles, labels = a.get_legend_handles_labels()
            handles += [Line2D([], [], color="k", lw=0.8), Line2D([], [], color="k", lw=0.6,
                                                                  ls=":")]
            labels += [f"mdtm, M = {pade_order}", "taylor (multistage DTM)"]
            a.set(xlabel=r"$\tau$ (ND)", ylabel=r"$|x - x_{\mathrm{RK}}|$ (ND)",
                  title=f"{title}: error against RK", ylim=(1e-16, 1e2))
            a.legend(handles, labels, fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0),
                     frameon=False)
            t_max = float(err["t"].max())
            styles = [dict(marker="s", ms=7, mfc="none", lw=2.2, ls="-"),
                      dict(marker="o", ms=4, lw=1.4, ls="-"),
                      dict(marker="x", ms=5, lw=1.0, ls="--")]
            for k, M in enumerate(sorted(hor.loc[hor["method"] == "mdtm", "M"].unique())):
                h = hor[(hor["method"] == "mdtm") & (hor["M"] == M)].sort_values("gamma")
                b.plot(h["gamma"], h["horizon"].fillna(t_max), label=f"mdtm M = {M}",
                       color=COLORS[k % len(COLORS)], **styles[k % len(styles)])
            tay = hor[hor["method"] == "taylor"].sort_values("gamma")
            if len(tay):
                b.plot(tay["gamma"], tay["horizon"].fillna(t_max), color="k", lw=0.8, ls=":",
                       marker="^", ms=4, label="taylor")
            b.axhline(t_max, color="gray", lw=0.6, ls="--", label="whole run (never exceeds)")
            dt = float(np.diff(np.unique(err["t"]))[0])
            b.set(xlabel=r"$\gamma$", ylabel=r"usable horizon $\tau$ (ND)",
                  title=f"{title}: first $\\tau$ with error > 1 % of max |x| "
                  f"(errors sampled every $\\Delta\\tau$ = {dt:g})", yscale="log")
            b.set_ylim(0.5, 3 * t_max)
            b.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0), frameon=False)
    facts = {"cases": _and(_case_title(e) for e, _ in cases), "pade_order": str(pade_order),
             "gammas": _and(f"{g:g}" for g in sorted(errors[0]["gamma"].unique()))
             if errors else ""}
    return fig, facts


# --- the command line's --plot ------------------------------------------------------------


def run_figure(series, title, columns=None, zone=None):
    """One run of ``plectrum single`` or ``plectrum periodic``: displacement with the plectrum,
    voltage and load power against time (one column of panels).

    Parameters
    ----------
    series : pandas.DataFrame
        The run's series [ND], dimensionless (t [T], x [W], u [W], y [V], power [E/T]) or
        in the units ``columns`` names.
    title : str
        The figure's title [ND].
    columns : dict, optional
        Role (t, x, u, y, power) -> (column name, axis label) [ND]: dimensionless by
        default; the CLI passes the SI names with --units si, and the harvested energy for
        power with a circuit.
    zone : tuple of float, optional
        (lo, hi) of the contact zone, shaded on the displacement panel, in x's unit
        ([W], or mm in SI).

    Returns
    -------
    matplotlib.figure.Figure
        Three panels against time [ND].
    """
    names = {"t": ("t", r"$\tau$ (ND)"), "x": ("x", r"$x$ (ND)"),
             "u": ("u", r"$u$ (ND)"), "y": ("y", r"$y$ (ND)"),
             "power": ("power", r"$P=(\rho/\theta_e)\,y^2$ (ND)")}
    names.update(columns or {})
    t = series[names["t"][0]]
    with plt.rc_context({**STYLE, "savefig.dpi": 200}):
        fig, axes = plt.subplots(3, 1, figsize=(7.0, 6.0), sharex=True)
        ax_x, ax_y, ax_p = axes
        ax_x.plot(t, series[names["x"][0]], lw=0.7, color="tab:blue", label="beam tip x")
        if zone is not None:
            ax_x.axhspan(*zone, color="tab:orange", alpha=0.3, lw=0, label="contact zone")
        # the plectrum on its own axis (its swing R is far larger than the beam's): drawn
        # whole, never clipped across the beam's scale
        ax_u = ax_x.twinx()
        ax_u.plot(t, series[names["u"][0]], lw=0.6, color="tab:gray", ls="--",
                  label="plectrum u (right axis)")
        ax_u.set_ylabel("plectrum " + names["u"][1], color="tab:gray")
        ax_u.tick_params(axis="y", colors="tab:gray")
        ax_u.grid(False)
        ax_x.set_zorder(ax_u.get_zorder() + 1)  # the beam above the plectrum
        ax_x.patch.set_visible(False)
        ax_x.set(ylabel=names["x"][1], title=title)
        handles = ax_x.get_legend_handles_labels()[0] + ax_u.get_legend_handles_labels()[0]
        ax_x.legend(handles=handles, loc="upper right", fontsize=7, frameon=True)
        ax_y.plot(t, series[names["y"][0]], lw=0.7, color="tab:purple")
        ax_y.set(ylabel=names["y"][1])
        ax_p.plot(t, series[names["power"][0]], lw=0.7, color="tab:green")
        ax_p.set(ylabel=names["power"][1], xlabel=names["t"][1])
        fig.tight_layout()
    return fig


def save_one(fig, path) -> Path:
    """Write one figure file (.png or .pdf, from the suffix) with fixed metadata.

    The figure is closed afterwards.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure [ND].
    path : str or pathlib.Path
        The file [ND]; a suffix other than .png gets the PDF metadata.

    Returns
    -------
    pathlib.Path
        The file written [ND].
    """
    path = Path(path)
    meta = ({"Software": None} if path.suffix == ".png" else
            {"CreationDate": None, "ModDate": None, "Producer": None, "Creator": None})
    fig.savefig(path, metadata=meta, bbox_inches="tight")
    plt.close(fig)
    return path


#: the plotting functions of the figure registry (config/figures.yaml, key ``plot``)
FIGURES = {"fig2": fig2, "sweep": sweep, "response": response, "periodic": periodic,
           "appendix_b": appendix_b, "error_study": error_study}

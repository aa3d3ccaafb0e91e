"""Figure functions: tables in, matplotlib figures out (the paper's symbols on the axes).

Power is the dimensionless load power P = (rho/theta_e) y^2 (DESIGN.md); ND = non-dimensional.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

STYLE = {"figure.dpi": 110, "savefig.dpi": 150, "font.size": 9, "axes.grid": True,
         "grid.alpha": 0.3, "legend.frameon": False, "svg.hashsalt": "plectrum"}
COLORS = ["tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple"]


def save(fig, stem) -> list[Path]:
    """Write ``stem``.png and ``stem``.pdf with fixed metadata (byte-reproducible)."""
    stem = Path(stem)
    stem.parent.mkdir(parents=True, exist_ok=True)
    out = []
    for ext, meta in (("png", {"Software": None}),
                      ("pdf", {"CreationDate": None, "ModDate": None, "Producer": None,
                               "Creator": None})):
        path = stem.with_suffix(f".{ext}")
        fig.savefig(path, metadata=meta, bbox_inches="tight")
        out.append(path)
    plt.close(fig)
    return out


def _contact_part(df, t_s):
    return df[df["t"] <= t_s + 1e-12]


def fig2(rk, mdtm, t_s, rk_contact, mdtm_contact):
    """(a) free vibration, MDTM line against RK markers; (b) the contact phase magnified
    (from the fine-grid contact tables)."""
    with plt.rc_context(STYLE):
        fig, (a, b) = plt.subplots(1, 2, figsize=(9, 3.4), width_ratios=[2, 1])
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
        fig.tight_layout()
    return fig


def sweep_figure(traces, labels, sweep, xcol, xlabel, critical=None, optimum=None,
                 letter="S"):
    """Figs. 3 and 5: (a) contact force vs tau, (b) separation time, (c) impulse."""
    with plt.rc_context(STYLE):
        fig, axes = plt.subplots(1, 3, figsize=(11, 3.4))
        a, b, c = axes
        for i, (df, lab) in enumerate(zip(traces, labels, strict=True)):
            con = df[df["force"] > 0]
            t_s = float(df.attrs.get("separation_time", con["t"].max()))
            ending = df.attrs.get("contact_end", "geometric")
            part = df[df["t"] <= t_s + 1e-9]
            a.plot(part["t"], part["force"], color=COLORS[i], lw=1.2,
                   ls="--" if ending == "loss" else "-", label=lab)
            a.plot([t_s], [0.0], "s", mfc="none", mec=COLORS[i], ms=6)
            a.annotate(f"{letter}{i + 1}", (t_s, 0.0), textcoords="offset points",
                       xytext=(2, 6), fontsize=8, color=COLORS[i])
        a.set(xlabel=r"$\tau$ (ND)", ylabel=r"contact force $f$ (ND)",
              title="(a) contact force")
        a.legend(loc="upper right", fontsize=7)
        x = sweep[xcol]
        loss = sweep["contact_end"] == "loss"
        b.plot(x, sweep["separation_time"], color="k", lw=1.0)
        b.plot(x[loss], sweep["separation_time"][loss], ".", ms=2, color="tab:red",
               label="loss of contact")
        b.set(xlabel=xlabel, ylabel=r"separation time $\tau_s$ (ND)",
              title="(b) separation time")
        c.plot(x, sweep["impulse"], color="k", lw=1.0)
        c.set(xlabel=xlabel, ylabel=r"linear impulse $\int f\,d\tau$ (ND)",
              title="(c) linear impulse")
        if critical is not None:
            b.plot([critical[0]], [critical[1]], "o", color="red", ms=6, label="critical")
        if optimum is not None:
            c.plot([optimum[0]], [optimum[1]], "o", color="red", ms=6, label="optimum")
            c.legend(loc="best", fontsize=7)
        b.legend(loc="best", fontsize=7)
        fig.tight_layout()
    return fig


def response_grid(traces, titles, rms):
    """Figs. 4 and 6: displacement, voltage, power (rows) at three points (columns)."""
    with plt.rc_context(STYLE):
        fig, axes = plt.subplots(3, len(traces), figsize=(3.4 * len(traces), 6.4),
                                 sharex=True, squeeze=False)
        rows = [("x", r"$x$ (ND)"), ("y", r"$y$ (ND)"),
                ("power", r"$P=(\rho/\theta_e)\,y^2$ (ND)")]
        letters = "abcdefghi"
        for j, (df, title) in enumerate(zip(traces, titles, strict=True)):
            for i, (col, lab) in enumerate(rows):
                ax = axes[i, j]
                ax.plot(df["t"], df[col], lw=0.6, color=COLORS[j])
                ax.set_title(f"({letters[i * len(traces) + j]}) {title}", fontsize=8)
                if j == 0:
                    ax.set_ylabel(lab)
                if i == 1:
                    ax.text(0.97, 0.93, f"RMS $y$ = {rms[j]:.4f}", transform=ax.transAxes,
                            ha="right", va="top", fontsize=8)
            axes[-1, j].set_xlabel(r"$\tau$ (ND)")
        fig.tight_layout()
    return fig


def periodic_figure(cases):
    """Figs. 7 and 8: displacement, plectrum motion, power; period T and failed plucks.

    ``cases`` = [(title, series, revolutions_table, omega, w_d)].
    """
    with plt.rc_context(STYLE):
        fig, axes = plt.subplots(3, len(cases), figsize=(5.2 * len(cases), 6.4), sharex="col",
                                 squeeze=False)
        for j, (title, df, rev, omega, w_d) in enumerate(cases):
            ax_x, ax_u, ax_p = axes[:, j]
            ax_x.plot(df["t"], df["x"], lw=0.5, color="tab:blue")
            ax_u.plot(df["t"], df["u"], lw=0.8, color="tab:gray")
            ax_u.axhspan(0.0, w_d, color="tab:orange", alpha=0.25, lw=0, label="contact zone")
            ax_p.plot(df["t"], df["power"], lw=0.5, color="tab:green")
            for r in rev.itertuples():
                mark = dict(color="tab:green" if r.plucked else "tab:red", lw=0.8,
                            ls="-" if r.plucked else "--")
                ax_x.axvline(r.zone_entry, **mark)
                if not r.plucked:
                    ax_x.annotate("fail", (r.zone_entry, 1.0), xycoords=("data", "axes fraction"),
                                  xytext=(2, -10), textcoords="offset points", color="tab:red",
                                  fontsize=7)
            T = 2 * np.pi / omega
            if len(rev) >= 2:
                t0 = rev["zone_entry"].iloc[1]
                ax_u.annotate("", (t0, 1.08 * ax_u.get_ylim()[1]),
                              (t0 + T, 1.08 * ax_u.get_ylim()[1]),
                              arrowprops=dict(arrowstyle="<->", lw=0.8), annotation_clip=False)
                ax_u.text(t0 + T / 2, ax_u.get_ylim()[1], f"T = {T:.1f}", ha="center",
                          va="bottom", fontsize=8)
            ax_x.set(ylabel=r"$x$ (ND)", title=f"{title}: $\\omega$ = {omega:g}")
            ax_u.set(ylabel=r"$u=R\sin(\omega t+\phi_0)$ (ND)")
            ax_p.set(ylabel=r"$P=(\rho/\theta_e)\,y^2$ (ND)", xlabel=r"$t$ (ND)")
            ax_u.legend(loc="lower right", fontsize=7)
        fig.tight_layout()
    return fig


def error_study_figure(cases, pade_order=5):
    """Beyond the paper: MDTM and taylor errors against time and the usable horizon vs gamma.

    ``cases`` = [(name, errors, horizons)] with the tables of plectrum.accuracy."""
    with plt.rc_context(STYLE):
        fig, axes = plt.subplots(len(cases), 2, figsize=(10, 3.3 * len(cases)), squeeze=False)
        for row, (name, err, hor) in enumerate(cases):
            a, b = axes[row]
            gammas = sorted(err["gamma"].unique(), reverse=True)  # gamma = 0 drawn on top
            shades = plt.cm.viridis(np.linspace(0.0, 0.9, len(gammas)))
            for g, color in zip(gammas, shades, strict=True):
                m = err[(err["gamma"] == g) & (err["method"] == "mdtm")
                        & (err["M"] == pade_order)]
                if len(m) == 0:
                    m = err[(err["gamma"] == g) & (err["method"] == "mdtm")]
                a.semilogy(m["t"], np.maximum(m["error"], 1e-17), color=color, lw=0.8,
                           label=f"mdtm, $\\gamma$ = {g:g}")
                tay = err[(err["gamma"] == g) & (err["method"] == "taylor")]
                a.semilogy(tay["t"], np.maximum(tay["error"], 1e-17), color=color,
                           lw=0.6, ls=":")
            a.set(xlabel=r"$\tau$ (ND)", ylabel=r"$|x - x_{\mathrm{RK}}|$ (ND)",
                  title=f"{name}: mdtm M = {pade_order} (solid), taylor (dotted)",
                  ylim=(1e-16, 1e2))
            a.legend(fontsize=7, loc="lower right", ncol=2)
            t_max = float(err["t"].max())
            for M in sorted(hor.loc[hor["method"] == "mdtm", "M"].unique()):
                h = hor[(hor["method"] == "mdtm") & (hor["M"] == M)].sort_values("gamma")
                b.plot(h["gamma"], h["horizon"].fillna(t_max), "o-", ms=3, label=f"mdtm M = {M}")
            b.axhline(t_max, color="gray", lw=0.6, ls="--")
            dt = float(np.diff(np.unique(err["t"]))[0])
            b.set(xlabel=r"$\gamma$", ylabel=r"usable horizon $\tau$ (ND)",
                  title=f"{name}: first time the error exceeds 1 % of max $|x|$\n"
                  f"(dashed: whole run; resolution {dt:g})", yscale="log")
            b.legend(fontsize=7)
        fig.tight_layout()
    return fig


def appendix_b_figure(series, revolutions, w_d_mm, frequency_hz):
    """Fig. A1: tip displacement (mm) and plectrum motion (mm) against time (ms), SI units.

    The paper compares with the experiment of its Ref. [37]; that curve is not public, so the
    figure shows the model alone."""
    with plt.rc_context(STYLE):
        fig, (a, b) = plt.subplots(2, 1, figsize=(8, 5), sharex=True,
                                   height_ratios=[2, 1])
        a.plot(series["t_ms"], series["x_mm"], lw=0.6, color="tab:blue", label="model")
        for r in revolutions.itertuples():
            a.axvline(r.zone_entry_ms, color="tab:green" if r.plucked else "tab:red", lw=0.8,
                      ls="-" if r.plucked else "--")
        a.set(ylabel=r"tip displacement $\tilde w$ (mm)",
              title=f"Fig. A1 (model only; Ref. [37]'s measurement is not public): "
              f"{frequency_hz:g} Hz plucking, T = {1e3 / frequency_hz:.1f} ms")
        a.legend(loc="upper right")
        b.plot(series["t_ms"], series["u_mm"], lw=0.8, color="tab:gray")
        b.axhspan(0.0, w_d_mm, color="tab:orange", alpha=0.3, lw=0, label="contact zone")
        b.set(xlabel=r"time $\tilde t$ (ms)", ylabel="plectrum $u$ (mm)")
        b.legend(loc="lower right", fontsize=7)
        fig.tight_layout()
    return fig


# --- the command line's --plot ------------------------------------------------------------


def run_figure(series, title, columns=None, zone=None):
    """One run of ``plectrum single`` or ``plectrum periodic``: displacement with the plectrum,
    voltage and load power against time (one column of panels).

    ``columns`` maps the roles t, x, u, y, power to the table's column names and axis labels
    (dimensionless by default; the CLI passes the SI names with --units si). ``zone`` =
    (lo, hi) shades the contact zone on the displacement panel."""
    names = {"t": ("t", r"$\tau$ (ND)"), "x": ("x", r"$x$ (ND)"),
             "u": ("u", r"$u$ (ND)"), "y": ("y", r"$y$ (ND)"),
             "power": ("power", r"$P=(\rho/\theta_e)\,y^2$ (ND)")}
    names.update(columns or {})
    t = series[names["t"][0]]
    with plt.rc_context({**STYLE, "savefig.dpi": 200}):
        fig, axes = plt.subplots(3, 1, figsize=(7.0, 6.0), sharex=True)
        ax_x, ax_y, ax_p = axes
        ax_x.plot(t, series[names["x"][0]], lw=0.7, color="tab:blue", label="beam tip x")
        ax_x.plot(t, series[names["u"][0]], lw=0.7, color="tab:gray", ls="--",
                  label="plectrum u")
        if zone is not None:
            ax_x.axhspan(*zone, color="tab:orange", alpha=0.3, lw=0, label="contact zone")
        x = np.asarray(series[names["x"][0]], dtype=float)
        if x.size and np.all(np.isfinite(x)):  # keep the beam visible under a large plectrum
            span = max(float(np.max(np.abs(x))), 1e-12)
            ax_x.set_ylim(-1.5 * span, 1.5 * span)
        ax_x.set(ylabel=names["x"][1], title=title)
        ax_x.legend(loc="upper right", fontsize=7, frameon=True)
        ax_y.plot(t, series[names["y"][0]], lw=0.7, color="tab:purple")
        ax_y.set(ylabel=names["y"][1])
        ax_p.plot(t, series[names["power"][0]], lw=0.7, color="tab:green")
        ax_p.set(ylabel=names["power"][1], xlabel=names["t"][1])
        fig.tight_layout()
    return fig


def save_one(fig, path) -> Path:
    """Write one figure file (.png or .pdf, from the suffix) with fixed metadata."""
    path = Path(path)
    meta = ({"Software": None} if path.suffix == ".png" else
            {"CreationDate": None, "ModDate": None, "Producer": None, "Creator": None})
    fig.savefig(path, metadata=meta, bbox_inches="tight")
    plt.close(fig)
    return path

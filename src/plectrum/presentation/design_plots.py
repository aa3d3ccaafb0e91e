"""Figures of the design studies (plectrum.design): tables in, matplotlib figures out.

Power is the dimensionless load power P = (rho/theta_e) y^2 (docs/architecture.md); mean
power = harvested energy / elapsed time.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
from matplotlib.colors import BoundaryNorm, ListedColormap, LogNorm
from matplotlib.patches import Patch

from ..options import FRAGILE_MARGIN
from .plotting import STYLE, plt

__all__ = ["PATTERN_CLASSES", "PATTERN_COLORS", "gamma_study", "grid_table", "load_coupling",
           "optimum",
           "optimum_omega", "pattern_class", "pattern_map", "power_map", "robust", "sensitivity",
           "si_map"]

PATTERN_CLASSES = ("every", "every 2nd", "every 3rd", "every 4th", "every 5th",
                   "every 6th or rarer", "other periodic", "irregular", "none")
PATTERN_COLORS = ("#1a9850", "#91cf60", "#d9ef8b", "#fee08b", "#fdae61", "#f46d43",
                  "#74add1", "#999999", "#202020")


def pattern_class(pattern: str) -> int:
    """Index into PATTERN_CLASSES of a design.classify_pattern string.

    Parameters
    ----------
    pattern : str
        A pattern name: "every", "every 2nd", ..., "m in k", "irregular" or "none" [ND].

    Returns
    -------
    int
        Its class [ND]: every k-th with k >= 6 is "every 6th or rarer", "m in k" is
        "other periodic".

    Raises
    ------
    ValueError
        A string that is no pattern name.
    """
    if pattern in PATTERN_CLASSES[:5]:
        return PATTERN_CLASSES.index(pattern)
    if pattern.startswith("every "):
        return 5
    if " in " in pattern:
        return 6
    return PATTERN_CLASSES.index(pattern)


def grid_table(df: pd.DataFrame, x: str, y: str, value):
    """(x values, y values, 2-D array [y, x]) of a Cartesian-grid table.

    Parameters
    ----------
    df : pandas.DataFrame
        One row per grid cell [ND], columns ``x`` and ``y`` in their units.
    x, y : str
        The axis columns [ND].
    value : str or numpy.ndarray
        A column name, or one value per row [ND].

    Returns
    -------
    tuple of numpy.ndarray
        (sorted x values, sorted y values, the values on the grid, NaN where no row) [ND].
    """
    xs, ys = np.unique(df[x]), np.unique(df[y])
    z = np.full((ys.size, xs.size), np.nan)
    ix, iy = np.searchsorted(xs, df[x]), np.searchsorted(ys, df[y])
    z[iy, ix] = value if np.ndim(value) else df[value]
    return xs, ys, z


def _pattern_panel(ax, df, x, y):
    cls = np.array([pattern_class(p) for p in df["pattern"]], dtype=float)
    xs, ys, z = grid_table(df, x, y, cls)
    cmap = ListedColormap(PATTERN_COLORS)
    norm = BoundaryNorm(np.arange(len(PATTERN_CLASSES) + 1) - 0.5, cmap.N)
    ax.pcolormesh(xs, ys, z, cmap=cmap, norm=norm, shading="nearest", rasterized=True)
    present = sorted(set(cls.astype(int)))
    return [Patch(color=PATTERN_COLORS[i], label=PATTERN_CLASSES[i]) for i in present]


def _mark_points(ax, points):
    for i, (om, wd) in enumerate(points):
        ax.plot(om, wd, "o", ms=7, mfc="none", mec="white", mew=2.2)
        ax.plot(om, wd, "o", ms=7, mfc="none", mec="crimson", mew=1.2)
        ax.annotate(f"ω={om:g}", (om, wd), xytext=(3, 7 if i % 2 == 0 else -13),
                    textcoords="offset points", color="crimson", fontsize=7,
                    bbox={"boxstyle": "round,pad=0.1", "fc": "white", "ec": "none",
                          "alpha": 0.7})


def pattern_map(maps: dict[str, pd.DataFrame], points):
    """Pluck pattern (after the transient) over omega x w_d, one panel per zone.

    Parameters
    ----------
    maps : dict of str to pandas.DataFrame
        Zone -> its design map [ND] (omega [1/T], w_d [W], pattern, revolutions; the
        transient in ``attrs["transient"]``, default 10).
    points : sequence of tuple of float
        (omega [1/T], w_d [W]) points to mark (the paper's).

    Returns
    -------
    matplotlib.figure.Figure
        One panel per zone [ND].
    """
    with plt.rc_context(STYLE):
        fig, axes = plt.subplots(1, len(maps), figsize=(5.2 * len(maps), 4.2), squeeze=False,
                                 sharey=True)
        handles = {}
        for ax, (zone, df) in zip(axes[0], maps.items(), strict=True):
            for h in _pattern_panel(ax, df, "omega", "w_d"):
                handles[h.get_label()] = h
            _mark_points(ax, points)
            ax.set(title=f"{zone} zone: pluck pattern after pass {_transient(df)}",
                   xlabel=r"$\omega$ (plectrum frequency / $\omega_n$)")
            ax.grid(False)
        axes[0][0].set_ylabel(r"overlap $w_d$")
        order = [handles[c] for c in PATTERN_CLASSES if c in handles]
        fig.legend(handles=order, loc="lower center", ncol=min(len(order), 9), fontsize=7,
                   bbox_to_anchor=(0.5, -0.06))
        fig.tight_layout()
    return fig


def _transient(df) -> int:
    """Passes skipped before the pattern is read (design.classify_pattern's rule)."""
    from ..design.maps import transient_passes

    return transient_passes(int(df["revolutions"].iloc[0]), int(df.attrs.get("transient", 10)))


def power_map(maps: dict[str, pd.DataFrame], optima: pd.DataFrame, points):
    """Mean power over omega x w_d (log colour), with the optimum omega per w_d (among cells
    where every pass plucks: white dots).

    The colour scale spans at most four decades below the largest power; cells below are
    drawn at the floor.

    Parameters
    ----------
    maps : dict of str to pandas.DataFrame
        Zone -> its design map [ND] (omega [1/T], w_d [W], mean_power [E/T]).
    optima : pandas.DataFrame
        `plectrum.design.maps.optimum_per_overlap` [ND]: zone, w_d [W], omega_opt [1/T].
    points : sequence of tuple of float
        (omega [1/T], w_d [W]) points to mark.

    Returns
    -------
    matplotlib.figure.Figure
        One panel per zone and a shared colour bar [ND].
    """
    with plt.rc_context(STYLE):
        fig, axes = plt.subplots(1, len(maps), figsize=(5.6 * len(maps), 4.2), squeeze=False,
                                 sharey=True)
        vals = pd.concat(maps.values())["mean_power"]
        pos = vals[vals > 0]
        norm = LogNorm(vmin=max(pos.min(), pos.max() * 1e-4), vmax=pos.max())
        for ax, (zone, df) in zip(axes[0], maps.items(), strict=True):
            xs, ys, z = grid_table(df, "omega", "w_d", "mean_power")
            mesh = ax.pcolormesh(xs, ys, np.clip(z, norm.vmin, None), norm=norm,
                                 cmap="viridis", shading="nearest", rasterized=True)
            o = optima[optima["zone"] == zone]
            ax.plot(o["omega_opt"], o["w_d"], ".", color="white", ms=3,
                    label="optimum ω per w_d (every pass plucks)")
            _mark_points(ax, points)
            ax.set(title=f"{zone} zone: mean power", xlabel=r"$\omega$")
            ax.grid(False)
            ax.legend(loc="upper right", fontsize=7, labelcolor="white")
        axes[0][0].set_ylabel(r"overlap $w_d$")
        below = int((vals < norm.vmin).sum())
        fig.colorbar(mesh, ax=axes[0].tolist(), extend="min",
                     label=f"mean load power (ND)\n{below / len(vals):.0%} of the cells are "
                           f"below {norm.vmin:.2g}, drawn at the floor")
    return fig


def optimum_omega(optima_all: pd.DataFrame, optima_every: pd.DataFrame):
    """The omega that maximises the mean power at each w_d, and that power.

    Parameters
    ----------
    optima_all : pandas.DataFrame
        `plectrum.design.maps.optimum_per_overlap` over every cell [ND]: zone, w_d [W],
        omega_opt [1/T], mean_power [E/T].
    optima_every : pandas.DataFrame
        The same among the cells where every pass plucks [ND] (dashed).

    Returns
    -------
    matplotlib.figure.Figure
        The optimum omega (a) and its mean power (b) against w_d [ND].
    """
    with plt.rc_context(STYLE):
        fig, (a, b) = plt.subplots(1, 2, figsize=(9.5, 3.6))
        for i, zone in enumerate(sorted(set(optima_all["zone"]))):
            c = f"C{i}"
            for df, ls, what in ((optima_all, "-", "any pattern"),
                                 (optima_every, "--", "every pass plucks")):
                d = df[df["zone"] == zone]
                a.plot(d["w_d"], d["omega_opt"], ls, color=c, label=f"{zone}, {what}")
                b.plot(d["w_d"], d["mean_power"], ls, color=c, label=f"{zone}, {what}")
        a.set(xlabel=r"$w_d$", ylabel=r"optimum $\omega$",
              title="rotation rate of maximum mean power")
        b.set(xlabel=r"$w_d$", ylabel="mean power at the optimum (ND)", yscale="log",
              title="maximum mean power")
        a.legend(fontsize=7)
        fig.tight_layout()
    return fig


def load_coupling(load: pd.DataFrame, si: pd.DataFrame, base: dict):
    """Energy per pluck and mean power over rho x theta_e (optimal rho per theta_e), and the
    Table 1 harvester in SI: mean power over load x rotation speed (optimal load per speed).

    Parameters
    ----------
    load : pandas.DataFrame
        `plectrum.design.maps.load_coupling_map` [ND]: rho [ND], theta_e [ND],
        single_pluck_energy [E], mean_power [E/T].
    si : pandas.DataFrame
        `plectrum.design.maps.si_load_speed_map` [ND]: load_kohm [kΩ], rpm [rpm],
        mean_power_uw [µW], radius_mm and overlap_mm [mm] (SI).
    base : dict
        The baseline model's fields [ND] (its rho and theta_e are starred).

    Returns
    -------
    matplotlib.figure.Figure
        Three maps [ND].
    """
    from ..design.maps import optimal_rho

    with plt.rc_context(STYLE):
        fig, axes = plt.subplots(1, 3, figsize=(14.5, 4.0))
        for ax, q, label in ((axes[0], "single_pluck_energy", "energy of one pluck (ND)"),
                             (axes[1], "mean_power", "mean power, periodic (ND)")):
            xs, ys, z = grid_table(load, "rho", "theta_e", q)
            m = ax.pcolormesh(xs, ys, z, cmap="magma", shading="nearest", rasterized=True)
            o = optimal_rho(load, q)
            ax.plot(o["rho_opt"], o["theta_e"], "c.-", ms=4, label="optimal ρ per θ_e")
            ax.plot(base["rho"], base["theta_e"], "w*", ms=10, mec="k", mew=0.6, label="baseline")
            ax.set(xscale="log", yscale="log", xlabel=r"$\rho = 1/(R_{load} C_p \omega_n)$",
                   ylabel=r"$\theta_e$", title=label)
            ax.legend(fontsize=7, loc="lower left", frameon=True, facecolor="white", framealpha=0.9)
            ax.grid(False)
            fig.colorbar(m, ax=ax)
        ax = axes[2]
        xs, ys, z = grid_table(si, "load_kohm", "rpm", "mean_power_uw")
        m = ax.pcolormesh(xs, ys, z, cmap="magma", shading="nearest", rasterized=True)
        idx = si.groupby("rpm")["mean_power_uw"].idxmax()
        ax.plot(si.loc[idx, "load_kohm"], si.loc[idx, "rpm"], "c.", ms=4,
                label="optimal load per speed")
        ax.set(xscale="log", xlabel="load [kΩ]", ylabel="rotation speed [rpm]",
               title=f"Table 1 harvester, R = {si['radius_mm'].iloc[0]:g} mm, "
                     f"w_d = {si['overlap_mm'].iloc[0]:g} mm: mean power [µW]")
        ax.legend(fontsize=7, loc="lower left", frameon=True, facecolor="white", framealpha=0.9)
        ax.grid(False)
        fig.colorbar(m, ax=ax, label="mean power [µW]")
        fig.tight_layout()
    return fig


def gamma_study(single: pd.DataFrame, gmap: pd.DataFrame, points):
    """Single plucks against gamma (energy, separation time) and the pattern over gamma x omega.

    Parameters
    ----------
    single : pandas.DataFrame
        `plectrum.design.maps.gamma_single` [ND]: gamma [1/W^2], energy_per_pluck [E],
        separation_time [T].
    gmap : pandas.DataFrame
        `plectrum.design.maps.gamma_map` [ND]: omega [1/T], gamma [1/W^2], pattern.
    points : sequence of tuple of float
        (omega [1/T], w_d [W]) points; their omega is marked.

    Returns
    -------
    matplotlib.figure.Figure
        The single-pluck curves (a) and the pattern map (b) [ND].
    """
    with plt.rc_context(STYLE):
        fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.0), gridspec_kw={"width_ratios": [1, 1.4]})
        a.plot(single["gamma"], single["energy_per_pluck"], "C0.-")
        a.set(xlabel=r"$\gamma$", ylabel="energy of one pluck (ND)",
              title="one pluck at the baseline")
        a2 = a.twinx()
        a2.plot(single["gamma"], single["separation_time"], "C1.--")
        a2.set_ylabel(r"separation time $\tau_s$", color="C1")
        a2.grid(False)
        handles = _pattern_panel(b, gmap, "omega", "gamma")
        for i, (om, _) in enumerate(points):
            line = b.axvline(om, color="crimson", lw=0.8, ls=":")
            if i == 0:
                line.set_label("ω of the paper's Figs. 7–8")
                handles = [*handles, line]
        b.set(xlabel=r"$\omega$", ylabel=r"$\gamma$",
              title=r"pluck pattern over $\omega \times \gamma$ ($w_d$ of the baseline)")
        b.grid(False)
        b.legend(handles=handles, fontsize=6, loc="upper right", ncol=2)
        fig.tight_layout()
    return fig


def sensitivity(indices: pd.DataFrame):
    """First- and total-order Sobol indices with bootstrap confidence intervals.

    Parameters
    ----------
    indices : pandas.DataFrame
        `plectrum.design.sensitivity.sobol_indices`' indices [ND]: output, input, S1,
        S1_conf, ST, ST_conf.

    Returns
    -------
    matplotlib.figure.Figure
        One bar panel per output [ND].
    """
    outputs = list(dict.fromkeys(indices["output"]))
    with plt.rc_context(STYLE):
        fig, axes = plt.subplots(1, len(outputs), figsize=(5.2 * len(outputs), 3.6),
                                 squeeze=False, sharey=True)
        for ax, q in zip(axes[0], outputs, strict=True):
            d = indices[indices["output"] == q]
            x = np.arange(len(d))
            ax.bar(x - 0.2, d["S1"], 0.4, yerr=d["S1_conf"], capsize=2, label="first order S1")
            ax.bar(x + 0.2, d["ST"], 0.4, yerr=d["ST_conf"], capsize=2, label="total ST")
            ax.set_xticks(x, [SYMBOLS.get(n, n) for n in d["input"]])
            ax.set(title=q.replace("_", " "), ylim=(min(0, d["S1"].min() - 0.05), None))
        axes[0][0].set_ylabel("Sobol index")
        axes[0][0].legend(fontsize=7)
        fig.tight_layout()
    return fig


# the paper's symbols for the parameter names of the tables
SYMBOLS = {"omega": r"$\omega$", "w_d": r"$w_d$", "rho": r"$\rho$", "eta": r"$\eta$",
           "kappa": r"$\kappa$", "theta_e": r"$\theta_e$", "gamma": r"$\gamma$",
           "v_p": r"$v_p$", "dummy": "dummy"}


def optimum(table: pd.DataFrame, grid: pd.DataFrame):
    """Mean power on lines through the optimum (from the brute-force grid), feasible points
    filled, infeasible hollow; the optimum starred.

    Parameters
    ----------
    table : pandas.DataFrame
        The design table [ND], one row per ``design``, with the row "optimum": omega [1/T],
        w_d [W], rho [ND], mean_power [E/T].
    grid : pandas.DataFrame
        `plectrum.design.optimum.grid_check` [ND]: omega [1/T], w_d [W], rho [ND],
        mean_power [E/T], feasible.

    Returns
    -------
    matplotlib.figure.Figure
        One panel per design variable [ND].
    """
    opt = table.set_index("design").loc["optimum"]
    names = ("omega", "w_d", "rho")
    with plt.rc_context(STYLE):
        fig, axes = plt.subplots(1, 3, figsize=(12, 3.4), sharey=True)
        for ax, v in zip(axes, names, strict=True):
            others = [o for o in names if o != v]
            near = np.ones(len(grid), dtype=bool)
            for o in others:
                vals = np.unique(grid[o])
                c = vals[np.argmin(np.abs(vals - opt[o]))]
                near &= np.isclose(grid[o], c)
            d = grid[near].sort_values(v)
            ax.plot(d[v], d["mean_power"], "-", color="0.6")
            f = d[d["feasible"]]
            ax.plot(f[v], f["mean_power"], "o", color="C0", label="feasible")
            nf = d[~d["feasible"]]
            ax.plot(nf[v], nf["mean_power"], "o", mfc="none", color="C3", label="infeasible")
            ax.plot(opt[v], opt["mean_power"], "*", color="gold", mec="k", ms=12,
                    label="optimum")
            ax.set(xlabel=SYMBOLS[v], title=f"{SYMBOLS[v]} through the optimum")
        axes[0].set_ylabel("mean power (ND)")
        axes[0].legend(fontsize=7)
        fig.tight_layout()
    return fig


def si_map(df: pd.DataFrame, name: str, key: str = "mean_power_mw",
           fragile_margin: float = FRAGILE_MARGIN):
    """A device's design map in SI (`plectrum.design.devices.si_design_map`): ``key`` (mean
    power or band mean power, mW; log colour, cells with no power in grey) over rpm x overlap
    in mm, hatched where a limit fails, the fragile cells dotted and the best feasible cell
    starred.

    Parameters
    ----------
    df : pandas.DataFrame
        `plectrum.design.devices.si_design_map` [ND]: rpm [rpm], overlap_mm [mm], ``key``
        [mW], feasible, fragile.
    name : str
        The device's name, for the title [ND].
    key : str, default "mean_power_mw"
        The power column [ND] ("band_mean_power_mw" for a speed band).
    fragile_margin : float, default FRAGILE_MARGIN
        The entry margin below which a cell is fragile, for the legend [ND].

    Returns
    -------
    matplotlib.figure.Figure
        The map [ND].
    """
    with plt.rc_context(STYLE):
        fig, ax = plt.subplots(figsize=(6.4, 4.9))
        xs, ys, z = grid_table(df, "rpm", "overlap_mm", key)
        pos = z[np.isfinite(z) & (z > 0)]
        ax.set_facecolor("#d0d0d0")
        if pos.size:
            norm = LogNorm(vmin=max(pos.min(), pos.max() * 1e-4), vmax=pos.max())
            mesh = ax.pcolormesh(xs, ys, np.where(z > 0, np.clip(z, norm.vmin, None), np.nan),
                                 norm=norm, cmap="viridis", shading="nearest", rasterized=True)
            label = ("band mean power [mW]" if key.startswith("band") else "mean power [mW]")
            fig.colorbar(mesh, ax=ax, label=label + f" (floor {norm.vmin:.2g})")
        _, _, bad = grid_table(df, "rpm", "overlap_mm", (~df["feasible"]).astype(float).to_numpy())
        if np.nanmax(bad) > 0:
            ax.contourf(xs, ys, bad, levels=[0.5, 1.5], colors="none", hatches=["////"])
        handles = [Patch(facecolor="none", edgecolor="black", hatch="////",
                         label="a limit fails")]
        frag = df[df["fragile"]]
        if len(frag):
            handles.append(ax.plot(frag["rpm"], frag["overlap_mm"], ".", color="white", ms=3,
                                   mec="black", mew=0.3,
                                   label=f"fragile (entry margin < {fragile_margin:.2g})")[0])
        ok = df[df["feasible"]]
        if len(ok):
            best = ok.loc[ok[key].idxmax()]
            handles.append(ax.plot(best["rpm"], best["overlap_mm"], "*", color="crimson",
                                   ms=13, mec="white", label=f"best feasible: {best[key]:.3g} "
                                   "mW")[0])
        ax.set(xlabel="rotation speed [rpm]", ylabel="overlap $w_d$ [mm]",
               title=f"{name}: {'band ' if key.startswith('band') else ''}mean power")
        ax.grid(False)
        ax.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=3,
                  fontsize=7, frameon=False)
        fig.tight_layout()
    return fig


def robust(profile: pd.DataFrame, table: pd.DataFrame):
    """Mean power across the speed band omega (1 + s) of the nominal (knife-edge) and the
    robust optimum, each with its band mean (dashed).

    Parameters
    ----------
    profile : pandas.DataFrame
        `plectrum.design.optimum.band_profile` of the designs "optimum" and
        "robust_optimum" [ND]: design, s [ND], mean_power [E/T].
    table : pandas.DataFrame
        The design table [ND] with those two designs: omega [1/T], w_d [W], rho [ND],
        band_mean_power [E/T].

    Returns
    -------
    matplotlib.figure.Figure
        Mean power against the speed offset s in percent [ND].
    """
    names = {"optimum": ("nominal optimum", "C3"), "robust_optimum": ("robust optimum", "C0")}
    t = table.set_index("design")
    with plt.rc_context(STYLE):
        fig, ax = plt.subplots(figsize=(6.8, 3.8))
        for name, (label, color) in names.items():
            d = profile[profile["design"] == name]
            row = t.loc[name]
            ax.plot(100 * d["s"], d["mean_power"], ".-", color=color, ms=4,
                    label=f"{label}: ω = {row['omega']:.4g}, $w_d$ = {row['w_d']:.3g}, "
                          f"ρ = {row['rho']:.3g}")
            ax.axhline(row["band_mean_power"], color=color, ls="--", lw=1,
                       label=f"{label}: band mean {row['band_mean_power']:.3g}")
        ax.set(xlabel=r"speed offset $s$ [%] (plectrum at $\omega(1+s)$)",
               ylabel="mean power (ND)", title="power across the speed band")
        ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.2), ncol=2,
                  frameon=False)
        fig.tight_layout()
    return fig

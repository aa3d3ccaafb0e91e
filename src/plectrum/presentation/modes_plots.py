"""Figures of the beam-modes study (`plectrum.design.modes_study`): tables in, matplotlib
figures out, in SI."""

from __future__ import annotations

import numpy as np
import pandas as pd
from matplotlib.colors import LogNorm
from matplotlib.patches import Patch

from .design_plots import grid_table
from .plotting import STYLE, plt

__all__ = ["mode_convergence", "mode_maps", "mode_pluck"]


def mode_pluck(series: pd.DataFrame, name: str, window_ms: float):
    """One pluck of the device with each mode count: tip displacement, voltage and clamp
    strain against time over the first ``window_ms``.

    Parameters
    ----------
    series : pandas.DataFrame
        `plectrum.design.modes_study.mode_pluck_series` [ND]: modes, t_ms [ms], tip_mm
        [mm], voltage_v [V], clamp_strain [ND].
    name : str
        The device's name, for the title [ND].
    window_ms : float
        The time shown [ms] (> 0).

    Returns
    -------
    matplotlib.figure.Figure
        Three panels sharing the time axis [ND].
    """
    counts = sorted(series["modes"].unique())
    colors = plt.get_cmap("viridis")(np.linspace(0.0, 0.85, len(counts)))
    with plt.rc_context(STYLE):
        fig, axes = plt.subplots(3, 1, figsize=(6.4, 6.4), sharex=True)
        for n, c in zip(counts, colors, strict=True):
            g = series[(series["modes"] == n) & (series["t_ms"] <= window_ms)]
            label = f"N = {n} mode" + ("" if n == 1 else "s")
            axes[0].plot(g["t_ms"], g["tip_mm"], color=c, lw=1.0, label=label)
            axes[1].plot(g["t_ms"], g["voltage_v"], color=c, lw=1.0, label=label)
            axes[2].plot(g["t_ms"], g["clamp_strain"] * 1e3, color=c, lw=1.0, label=label)
        axes[0].set_ylabel("tip displacement $x$ [mm]")
        axes[1].set_ylabel("voltage $V$ [V]")
        axes[2].set_ylabel(r"clamp strain [$10^{-3}$]")
        axes[2].set_xlabel("time $t$ [ms]")
        fig.suptitle(f"{name}: one pluck with N beam modes", fontsize=9)
        handles, labels = axes[0].get_legend_handles_labels()
        fig.legend(handles, labels, fontsize=7, ncol=len(counts), loc="upper center",
                   bbox_to_anchor=(0.5, 0.965), frameon=False)
        fig.tight_layout(rect=(0, 0, 1, 0.95))
    return fig


def mode_convergence(table: pd.DataFrame, name: str):
    """Energy of one pluck, the peak clamp strain and the peak contact force against the
    number of modes N.

    Parameters
    ----------
    table : pandas.DataFrame
        `plectrum.design.modes_study.mode_convergence` [ND]: modes, energy_uj [µJ],
        max_clamp_strain [ND], max_contact_force_n [N].
    name : str
        The device's name, for the title [ND].

    Returns
    -------
    matplotlib.figure.Figure
        Three panels against N [ND].
    """
    with plt.rc_context(STYLE):
        fig, axes = plt.subplots(1, 3, figsize=(7.6, 2.9))
        n = table["modes"]
        for ax, col, label in ((axes[0], "energy_uj", "energy of one pluck [µJ]"),
                               (axes[1], "max_clamp_strain", r"peak clamp strain [$10^{-3}$]"),
                               (axes[2], "max_contact_force_n", "peak contact force [N]")):
            y = table[col] * (1e3 if col == "max_clamp_strain" else 1.0)
            ax.plot(n, y, "o-", ms=4, lw=1.0, color="tab:blue")
            ax.axhline(y.iloc[-1], color="gray", lw=0.8, ls="--",
                       label=f"N = {int(n.iloc[-1])} (every resolved mode)")
            ax.set(xlabel="beam modes $N$", ylabel=label)
            ax.set_xticks(list(n))
        axes[0].legend(fontsize=7)
        fig.suptitle(f"{name}: convergence in the number of modes", fontsize=9)
        fig.tight_layout()
    return fig


def mode_maps(maps: pd.DataFrame, name: str):
    """The device's design map with each mode count side by side: mean power over rpm x
    overlap (log colour, one scale), hatched where a limit fails, the best feasible cell
    starred.

    Parameters
    ----------
    maps : pandas.DataFrame
        `plectrum.design.modes_study.mode_maps` [ND]: modes, rpm [rpm], overlap_mm [mm],
        mean_power_mw [mW], feasible.
    name : str
        The device's name, for the title [ND].

    Returns
    -------
    matplotlib.figure.Figure
        One panel per mode count [ND].
    """
    counts = sorted(maps["modes"].unique())
    pos = maps["mean_power_mw"][maps["mean_power_mw"] > 0]
    with plt.rc_context(STYLE):
        fig, axes = plt.subplots(1, len(counts), figsize=(3.6 * len(counts) + 0.8, 3.9),
                                 sharey=True, squeeze=False)
        norm = LogNorm(vmin=max(pos.min(), pos.max() * 1e-4), vmax=pos.max())
        mesh = None
        for ax, n in zip(axes[0], counts, strict=True):
            df = maps[maps["modes"] == n]
            xs, ys, z = grid_table(df, "rpm", "overlap_mm", "mean_power_mw")
            ax.set_facecolor("#d0d0d0")
            mesh = ax.pcolormesh(xs, ys, np.where(z > 0, np.clip(z, norm.vmin, None), np.nan),
                                 norm=norm, cmap="viridis", shading="nearest", rasterized=True)
            _, _, bad = grid_table(df, "rpm", "overlap_mm",
                              (~df["feasible"]).astype(float).to_numpy())
            if np.nanmax(bad) > 0:
                ax.contourf(xs, ys, bad, levels=[0.5, 1.5], colors="none", hatches=["////"])
            ok = df[df["feasible"]]
            title = f"N = {n} mode" + ("" if n == 1 else "s")
            if len(ok):
                best = ok.loc[ok["mean_power_mw"].idxmax()]
                ax.plot(best["rpm"], best["overlap_mm"], "*", color="crimson", ms=13,
                        mec="white")
                title += (f": best {best['mean_power_mw']:.3g} mW at {best['rpm']:.0f} rpm, "
                          f"{best['overlap_mm']:.3g} mm")
            ax.set(xlabel="rotation speed [rpm]", title=title)
            ax.title.set_fontsize(8)
            ax.grid(False)
        axes[0][0].set_ylabel("overlap $w_d$ [mm]")
        fig.subplots_adjust(bottom=0.24, top=0.86, left=0.08, right=0.86, wspace=0.08)
        fig.colorbar(mesh, cax=fig.add_axes((0.88, 0.24, 0.018, 0.62)),
                     label=f"mean power [mW] (floor {norm.vmin:.2g})")
        handles = [Patch(facecolor="none", edgecolor="black", hatch="////",
                         label="a limit of the file fails"),
                   plt.Line2D([], [], marker="*", ls="none", color="crimson", ms=11, mec="white",
                              label="best feasible cell")]
        fig.legend(handles=handles, loc="lower center", ncol=2, fontsize=7, frameon=False)
        fig.suptitle(f"{name}: the design map with N beam modes", fontsize=9)
    return fig

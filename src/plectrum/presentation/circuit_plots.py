"""Figures of the interface-circuit studies (plectrum.design.circuit_study): tables in,
matplotlib figures out. Powers are mean powers, harvested energy / elapsed time, in the
paper's dimensionless units (the charging figure in SI)."""

from __future__ import annotations

import numpy as np
import pandas as pd
from matplotlib.colors import LogNorm
from matplotlib.ticker import FormatStrFormatter, LogLocator, NullFormatter

from .plotting import STYLE, plt

__all__ = ["CIRCUIT_COLORS", "charging", "compare", "gain", "voltage"]

CIRCUIT_COLORS = {"resistor": "tab:gray", "battery": "tab:blue", "storage": "tab:purple",
                  "sece": "tab:green", "sshi": "tab:orange"}
KIND_LABEL = {"battery": "bridge into a battery", "sshi": "SSHI"}


def _against_voltage(ax, sweep, quantity, mark):
    for kind, g in sweep.groupby("circuit", sort=False):
        g = g.sort_values("voltage")
        c = CIRCUIT_COLORS[kind]
        ax.plot(g["voltage"], g[quantity], "o-", ms=3, lw=1.0, color=c, label=KIND_LABEL[kind])
        used = g.loc[g[mark].idxmax()]
        ax.plot(used["voltage"], used[quantity], "*", ms=11, color=c, mec="black", mew=0.6,
                label=f"used in (a): y_b = {used['voltage']:.3g}")
    ax.set_xscale("log")
    ax.set_xlabel(r"sink voltage $y_b$ (ND)")
    ax.legend(fontsize=7, frameon=True)


def compare(df: pd.DataFrame, sweep: pd.DataFrame) -> plt.Figure:
    """(a) Mean power over the periodic run and energy of one pluck per circuit; the bridge's
    and SSHI's energy of one pluck (b) and mean power of the periodic run (c) against the
    sink voltage at the baseline speed, the voltage used in (a) (best for one pluck)
    starred.

    Parameters
    ----------
    df : pandas.DataFrame
        `plectrum.design.circuit_study.compare` [ND]: one row per circuit with label,
        circuit, mean_power [E/T], single_pluck_energy [E], relative_to_resistor [ND].
    sweep : pandas.DataFrame
        The baseline voltage sweep [ND]: circuit (battery, sshi), voltage [V],
        single_pluck_energy [E] and the periodic run's mean_power [E/T].

    Returns
    -------
    matplotlib.figure.Figure
        The three-panel figure [ND].
    """
    with plt.rc_context(STYLE):
        fig, (ax, bx, cx) = plt.subplots(1, 3, figsize=(12.0, 3.7),
                                         gridspec_kw={"width_ratios": [1.25, 1.0, 1.0]})
        x = np.arange(len(df))
        colors = [CIRCUIT_COLORS[c] for c in df["circuit"]]
        ax.bar(x - 0.2, df["mean_power"], 0.4, color=colors, label="mean power, periodic run")
        ax2 = ax.twinx()
        ax2.bar(x + 0.2, df["single_pluck_energy"], 0.4, color=colors, alpha=0.45,
                hatch="//", edgecolor="white", label="energy of one pluck")
        ax2.grid(False)
        ax.set_xticks(x, [s.replace(" (battery)", "\n(battery)").replace(" capacitor",
                                                                          "\ncapacitor")
                          for s in df["label"]], fontsize=8)
        ax.set(ylabel="mean power (ND)", title="(a) the circuits at the baseline speed")
        ax2.set_ylabel("harvested energy of one pluck (ND)")
        for xi, r, p in zip(x, df["relative_to_resistor"], df["mean_power"], strict=True):
            ax.annotate(f"{r:.2f}×", (xi - 0.2, p), xytext=(0, 2), textcoords="offset points",
                        ha="center", va="bottom", fontsize=7)
        h1, l1 = ax.get_legend_handles_labels()
        h2, l2 = ax2.get_legend_handles_labels()
        ax.legend(h1 + h2, l1 + l2, loc="upper left", fontsize=7, frameon=True)
        ax.set_ylim(0, 1.3 * df["mean_power"].max())
        ax2.set_ylim(0, 1.3 * df["single_pluck_energy"].max())
        _against_voltage(bx, sweep, "single_pluck_energy", "single_pluck_energy")
        bx.set(ylabel="harvested energy of one pluck (ND)", title="(b) one pluck from rest")
        _against_voltage(cx, sweep, "mean_power", "single_pluck_energy")
        cx.set(ylabel="mean power (ND)", title="(c) the periodic run")
        fig.tight_layout()
    return fig


def voltage(best: pd.DataFrame) -> plt.Figure:
    """The sink voltage best for one pluck from rest per plucking speed (a) and the energy
    harvested there (b), for the bridge and SSHI; an open marker is a best voltage at the end
    of the grid.

    Parameters
    ----------
    best : pandas.DataFrame
        `plectrum.design.circuit_study.best_voltage` of a pluck voltage sweep by circuit and
        speed [ND]: circuit, speed [W/T], voltage_opt [V], single_pluck_energy [E],
        at_grid_edge [ND].

    Returns
    -------
    matplotlib.figure.Figure
        The two-panel figure [ND].
    """
    with plt.rc_context(STYLE):
        fig, (ax, bx) = plt.subplots(1, 2, figsize=(9.0, 3.4))
        for kind, g in best.groupby("circuit", sort=False):
            g = g.sort_values("speed")
            c = CIRCUIT_COLORS[kind]
            ax.plot(g["speed"], g["voltage_opt"], "-", lw=1.0, color=c, label=KIND_LABEL[kind])
            inside = ~g["at_grid_edge"]
            ax.plot(g["speed"][inside], g["voltage_opt"][inside], "o", ms=3.5, color=c)
            ax.plot(g["speed"][~inside], g["voltage_opt"][~inside], "o", ms=5, mfc="none",
                    color=c)
            bx.plot(g["speed"], g["single_pluck_energy"], "o-", ms=3, lw=1.0, color=c,
                    label=KIND_LABEL[kind] + " at its best y_b")
        ax.set_yscale("log")
        ax.set(xlabel=r"plucking speed $v_p=R\omega$ (ND)",
               ylabel=r"best sink voltage $y_b$ (ND)", title="(a) the best sink voltage")
        if best["at_grid_edge"].any():
            ax.plot([], [], "o", ms=5, mfc="none", color="black", label="at the grid's end")
        ax.legend(fontsize=7, frameon=True)
        bx.set(xlabel=r"plucking speed $v_p=R\omega$ (ND)",
               ylabel="harvested energy of one pluck (ND)",
               title="(b) the energy at the best voltage")
        bx.legend(fontsize=7, frameon=True)
        fig.tight_layout()
    return fig


GAIN_CLIP = 100.0  # the gain maps' colour scale spans 1/GAIN_CLIP .. GAIN_CLIP (log)


def _gain_panel(ax, df, key, edge, title):
    xs, ys = np.unique(df["speed"]), np.unique(df["w_d"])
    z = np.full((ys.size, xs.size), np.nan)
    iy, ix = np.searchsorted(ys, df["w_d"]), np.searchsorted(xs, df["speed"])
    z[iy, ix] = df[key]
    z[~np.isfinite(z) | (z <= 0)] = np.nan
    finite = z[np.isfinite(z)]
    span = float(np.max(np.abs(np.log10(finite)))) if finite.size else 1.0
    m = 10 ** min(max(span, 0.1), np.log10(GAIN_CLIP))
    mesh = ax.pcolormesh(xs, ys, z, cmap="RdBu_r", norm=LogNorm(1.0 / m, m),
                         shading="nearest", rasterized=True)
    mesh.cmap.set_bad("black")
    flagged = df[edge].to_numpy(dtype=bool)
    if flagged.any():
        ax.plot(df["speed"][flagged], df["w_d"][flagged], "x", ms=4, color="black", mew=0.8,
                label="bridge's best y_b at the grid's end")
        ax.legend(fontsize=7, frameon=True, loc="upper right")
    ax.set(xlabel=r"plucking speed $v_p=R\omega$ (ND)", ylabel=r"overlap length $w_d$ (ND)",
           title=title)
    return mesh


def gain(df: pd.DataFrame) -> plt.Figure:
    """SECE's (a) and SSHI's (b) mean power over the bridge's, each at its best sink voltage,
    across v_p and w_d (red: the switching circuit harvests more, blue: less; black: the
    ratio is undefined, nothing harvested by either; crosses: the bridge's best voltage at
    the end of the grid, where the ratio is a bound).

    Parameters
    ----------
    df : pandas.DataFrame
        `plectrum.design.circuit_study.gain_map` [ND]: speed [W/T], w_d [W], sece_gain and
        sshi_gain [ND], bridge_at_edge [ND].

    Returns
    -------
    matplotlib.figure.Figure
        The two maps, colour scale log from 1/GAIN_CLIP to GAIN_CLIP at most [ND].
    """
    with plt.rc_context(STYLE):
        fig, axes = plt.subplots(1, 2, figsize=(9.5, 3.8), sharey=True)
        for ax, key, title in ((axes[0], "sece_gain", "(a) SECE / bridge"),
                               (axes[1], "sshi_gain", "(b) SSHI / bridge")):
            mesh = _gain_panel(ax, df, key, "bridge_at_edge", title)
            bar = fig.colorbar(mesh, ax=ax, label="mean power ratio", extend="both")
            bar.ax.yaxis.set_major_locator(LogLocator(subs=(1.0, 2.0, 5.0)))
            bar.ax.yaxis.set_major_formatter(FormatStrFormatter("%g"))
            bar.ax.yaxis.set_minor_formatter(NullFormatter())
        axes[1].set_ylabel("")
        fig.tight_layout()
    return fig


def _harvester_name(name) -> str:
    name = str(name)
    return f"the Table {name} harvester" if name in ("1", "A1") else f"harvester {name}"


def charging(series: pd.DataFrame, summary: dict) -> plt.Figure:
    """The capacitor's voltage against time (SI), the target voltage and the time it is
    reached; the piezo voltage behind it.

    Parameters
    ----------
    series : pandas.DataFrame
        The series of `plectrum.design.circuit_study.charging` [ND]: t_s [s],
        storage_voltage_v [V], piezo_voltage_v [V] (SI).
    summary : dict
        Its summary [ND]: harvester, capacitance_f [F], target_v [V], time_to_target_s [s]
        (NaN: never reached), rpm [rpm].

    Returns
    -------
    matplotlib.figure.Figure
        Voltage [V] against time [ms] (SI) [ND].
    """
    with plt.rc_context(STYLE):
        fig, ax = plt.subplots(figsize=(7.0, 3.4))
        t_ms = series["t_s"] * 1e3
        ax.plot(t_ms, series["piezo_voltage_v"], lw=0.4, color="tab:gray", alpha=0.6,
                label="piezo voltage")
        ax.plot(t_ms, series["storage_voltage_v"], lw=1.4, color=CIRCUIT_COLORS["storage"],
                label=f"capacitor, {summary['capacitance_f'] * 1e6:g} µF from 0 V")
        ax.axhline(summary["target_v"], color="black", lw=0.8, ls="--",
                   label=f"target {summary['target_v']:g} V")
        t_hit = summary["time_to_target_s"]
        if np.isfinite(t_hit):
            ax.axvline(t_hit * 1e3, color="tab:red", lw=0.8, ls=":",
                       label=f"reached after {t_hit * 1e3:.3g} ms")
        ax.set(xlabel="time (ms)", ylabel="voltage (V)",
               title=f"{_harvester_name(summary['harvester'])}, {summary['rpm']:.4g} rpm, "
                     "ideal diode bridge, no load")
        ax.legend(fontsize=7, frameon=True, loc="upper center", bbox_to_anchor=(0.5, -0.18),
                  ncol=4)
        fig.tight_layout()
    return fig

"""The report's interface-circuit section: every number read from the circuit tables."""

from __future__ import annotations

import html
import math

import numpy as np
import pandas as pd

from ..design.circuit_study import best_voltage
from . import numbers
from .design_report import figure_html, table_html

__all__ = ["findings", "section_html"]


def _g(v, digits=3) -> str:
    return numbers.fmt(v, digits)


def _compare_findings(compare: pd.DataFrame, sweep: pd.DataFrame, base: dict) -> list[str]:
    rows = compare.set_index("circuit")
    res = rows.loc["resistor"]
    best = compare.loc[compare["mean_power"].idxmax()]
    ranked = ", ".join(f"{r.label} {_g(r.mean_power)} ({_g(r.relative_to_resistor)}×)"
                       for r in compare.sort_values("mean_power", ascending=False)
                       .itertuples())
    out = [f"At the baseline (ω = {_g(base['omega'])}, v_p = {_g(base['omega'] * base['R'])}, "
           f"w_d = {_g(base['w_d'])}) the mean power over the periodic run ranks {ranked} "
           f"(× the resistor, ρ = {_g(base['rho'])}); the best is {html.escape(best.label)}."]
    ratio = compare["single_pluck_energy"] / res.single_pluck_energy
    out.append("One pluck from rest: " + ", ".join(
        f"{r.label} {_g(r.single_pluck_energy)} ({_g(q)}×)"
        for r, q in zip(compare.itertuples(), ratio, strict=True))
        + " (harvested energy, × the resistor's). The periodic ranking differs because the "
        "circuit changes which passes pluck: " + ", ".join(
            f"{r.label} {int(r.n_plucked)}" for r in compare.itertuples())
        + f" of {int(res.passes)} passes plucked.")
    for kind, name in (("battery", "the bridge"), ("sshi", "SSHI")):
        g = sweep[sweep["circuit"] == kind]
        one = best_voltage(g, quantity="single_pluck_energy").iloc[0]
        per = best_voltage(g).iloc[0]
        edge = " (at the end of the voltage grid: the optimum may lie beyond)" \
            if one["at_grid_edge"] else ""
        out.append(f"{name[0].upper()}{name[1:]}'s energy of one pluck peaks at y_b = "
                   f"{_g(one['voltage_opt'])}{edge} ({_g(one['single_pluck_energy'])}), the "
                   f"voltage used above. Its periodic mean power against y_b jumps with the "
                   f"pluck pattern ({_g(g['mean_power'].min())} to {_g(g['mean_power'].max())} "
                   f"over the grid; the largest, at y_b = {_g(per['voltage_opt'])}, is a spike "
                   "of one pattern, not a design).")
    if "sece" in rows.index and "battery" in rows.index:
        sece, bridge = rows.loc["sece"], rows.loc["battery"]
        out.append(f"From one pluck SECE harvests "
                   f"{_g(sece.single_pluck_energy / bridge.single_pluck_energy)}× the bridge at "
                   "its best voltage; the classical factor, for a motion of fixed amplitude "
                   "under weak coupling, is 4 (tests/test_circuits.py reproduces it), while a "
                   "plucked beam's ringing decays, and decays faster the more is extracted.")
    lossy = compare[compare["circuit_loss"] > 0]
    if len(lossy):
        share = lossy["circuit_loss"] / (lossy["circuit_loss"] + lossy["harvested_energy"])
        out.append("Circuit losses over the periodic run: " + ", ".join(
            f"{r.label} {_g(r.circuit_loss)} ({_g(f)} of what entered the circuit)"
            for r, f in zip(lossy.itertuples(), share, strict=True)) + ".")
    return out


def _speed_findings(speeds: pd.DataFrame) -> list[str]:
    best = best_voltage(speeds, ("circuit", "omega", "speed"), "single_pluck_energy")
    out = []
    for kind, name in (("battery", "the bridge"), ("sshi", "SSHI")):
        g = best[best["circuit"] == kind].sort_values("speed")
        if not len(g):
            continue
        lo, hi = g.iloc[0], g.iloc[-1]
        edge = int(g["at_grid_edge"].sum())
        out.append(f"One pluck from rest: {name}'s best sink voltage runs from "
                   f"{_g(lo['voltage_opt'])} at "
                   f"v_p = {_g(lo['speed'])} to {_g(hi['voltage_opt'])} at v_p = "
                   f"{_g(hi['speed'])} (between {_g(g['voltage_opt'].min())} and "
                   f"{_g(g['voltage_opt'].max())} over the {len(g)} speeds; {edge or 'none'} "
                   "at an end of the voltage grid).")
    return out


def _gain_findings(gain: pd.DataFrame) -> list[str]:
    out = []
    for key, name in (("sece_gain", "SECE"), ("sshi_gain", "SSHI")):
        g = gain[key].replace([np.inf, -np.inf], np.nan).dropna()
        if not len(g):
            continue
        above = float((g > 1.0).mean())
        out.append(f"Across the {len(g)} cells of v_p × w_d, {name} over the bridge (each at "
                   f"its best sink voltage): median {_g(g.median())}×, from {_g(g.min())}× to "
                   f"{_g(g.max())}×; {name} harvests more in {above:.0%} of the cells.")
    return out


def _charging_findings(meta: dict) -> list[str]:
    s = meta["summary"]
    t = s["time_to_target_s"]
    reach = (f"reaches {_g(s['target_v'])} V after {_g(t * 1e3)} ms" if math.isfinite(t)
             else f"does not reach {_g(s['target_v'])} V within {s['passes']} passes")
    name = str(s["harvester"])
    name = f"The Table {name} harvester" if name in ("1", "A1") else f"Harvester {name}"
    return [f"{html.escape(name)} at {_g(s['rpm'], 4)} rpm (the "
            f"baseline rotation rate) charging a {_g(s['capacitance_f'] * 1e6)} µF capacitor "
            f"(c_s = C_s/C_p = {_g(s['capacitance_ratio'])}) from 0 V through an ideal bridge: "
            f"it {reach}; after {s['passes']} passes ({_g(s['t_end_s'] * 1e3)} ms) it holds "
            f"{_g(s['final_voltage_v'])} V."]


def findings(compare, sweep, speeds, gain, charging_meta, base: dict) -> list[str]:
    """The section's statements, each computed from the tables.

    Parameters
    ----------
    compare : pandas.DataFrame
        `plectrum.design.circuit_study.compare` at the baseline [ND] (mean_power [E/T],
        energies [E]).
    sweep : pandas.DataFrame
        The baseline voltage sweep of the bridge and SSHI [ND]: circuit, voltage [V],
        mean_power [E/T], single_pluck_energy [E].
    speeds : pandas.DataFrame
        The pluck voltage sweeps per speed [ND]: circuit, omega [1/T], speed [W/T],
        voltage [V], single_pluck_energy [E].
    gain : pandas.DataFrame
        `plectrum.design.circuit_study.gain_map` [ND].
    charging_meta : dict
        The charging table's metadata; its ``summary`` in SI [ND].
    base : dict
        The baseline model's fields (omega [1/T], R [W], w_d [W], rho [ND]).

    Returns
    -------
    list of str
        The sentences, items of the section's HTML list [ND].
    """
    return [*_compare_findings(compare, sweep, base), *_speed_findings(speeds),
            *_gain_findings(gain), *_charging_findings(charging_meta)]


def section_html(compare, sweep, speeds, gain, charging_meta, base: dict, figures: dict,
                 captions: dict) -> str:
    """The circuit HTML section (figures embedded as data URIs).

    Parameters
    ----------
    compare, sweep, speeds, gain : pandas.DataFrame
        As for `findings` [ND].
    charging_meta, base : dict
        As for `findings` [ND].
    figures : dict
        Figure name -> image path [ND], in page order.
    captions : dict
        Figure name -> caption text [ND] (escaped here).

    Returns
    -------
    str
        The HTML fragment [ND]: heading, findings, the comparison table and the figures.
    """
    parts = ["<h2 id='circuits'>Beyond the paper: interface circuits</h2>",
             "<p>The baseline harvester into a diode bridge (a battery at y_b), a storage "
             "capacitor with a load, SECE and SSHI instead of the paper's resistor "
             "(plectrum.circuits; the energy balance and the SI mapping are in "
             "docs/architecture.md). Mean power = harvested energy (into the circuit's sink) "
             "over the elapsed time of periodic plucking from rest.</p><ul>"]
    parts += [f"<li>{s}</li>" for s in findings(compare, sweep, speeds, gain, charging_meta,
                                                base)]
    parts.append("</ul><h3>The circuits at the baseline speed</h3>")
    parts.append(table_html(compare[["label", "parameters", "mean_power",
                                     "relative_to_resistor", "n_plucked", "single_pluck_energy",
                                     "harvested_energy", "circuit_loss"]]))
    parts += [figure_html(name, path, captions.get(name, "")) for name, path in figures.items()]
    return "\n".join(parts)

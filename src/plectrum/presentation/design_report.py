"""The report's "Beyond the paper" section: every number read from the design tables."""

from __future__ import annotations

import base64
import html
from pathlib import Path

import numpy as np
import pandas as pd

from ..design.maps import FRAGILE_MARGIN, optimal_rho, optimum_per_overlap
from . import numbers
from .numbers import fmt

__all__ = ["figure_html", "findings", "img_html", "section_html", "table_html"]


def img_html(path: Path, alt: str) -> str:
    """An ``<img>`` tag with the PNG at ``path`` embedded as a data URI.

    Parameters
    ----------
    path : pathlib.Path
        A PNG file [ND].
    alt : str
        The alternative text [ND] (escaped).

    Returns
    -------
    str
        The HTML tag [ND].
    """
    data = base64.b64encode(Path(path).read_bytes()).decode()
    return f'<img alt="{html.escape(alt)}" src="data:image/png;base64,{data}">'


def figure_html(name: str, path: Path, caption: str) -> str:
    """A ``<figure>`` with the PNG embedded (`img_html`) and its caption (escaped).

    Parameters
    ----------
    name : str
        The figure's name, its element id and alternative text [ND].
    path : pathlib.Path
        The PNG file [ND].
    caption : str
        The caption [ND].

    Returns
    -------
    str
        The HTML element [ND].
    """
    return (f"<figure id='{name}'>{img_html(path, name)}<figcaption>"
            f"{html.escape(caption)}</figcaption></figure>")


def _fmt(v, digits=4):
    if isinstance(v, (float, np.floating)):
        return f"{v:.{digits}g}"
    return html.escape(str(v))


def table_html(df: pd.DataFrame) -> str:
    """A plain HTML table of ``df``: floats to 4 significant digits, the rest escaped.

    Parameters
    ----------
    df : pandas.DataFrame
        The table [ND], values in their columns' units (no index printed).

    Returns
    -------
    str
        The ``<table>`` element [ND].
    """
    head = "".join(f"<th>{html.escape(str(c))}</th>" for c in df.columns)
    body = "".join("<tr>" + "".join(f"<td>{_fmt(v)}</td>" for v in row) + "</tr>"
                   for row in df.itertuples(index=False))
    return f"<table><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>"


def _cell(df: pd.DataFrame, omega: float, w_d: float) -> pd.Series:
    """The grid cell nearest to (omega, w_d)."""
    d = (df["omega"] - omega).abs() / df["omega"].max() + (df["w_d"] - w_d).abs() / df[
        "w_d"].max()
    return df.loc[d.idxmin()]


def _passes(s: str, n: int = 8) -> str:
    p = s.split(",") if s else []
    return ",".join(p[:n]) + ("…" if len(p) > n else "") if p else "none"


def _violations(row, limits: dict) -> str:
    bad = []
    if row["pluck_fraction"] < 1.0:
        missed = f"plucks {int(row['n_plucked'])} of {int(row['revolutions'])} passes"
        if row.get("pattern") == "every":  # the pattern is read after the transient
            missed += " (every pass after the transient, hence its pattern 'every')"
        bad.append(missed)
    if limits and row["max_contact_force"] > limits["max_contact_force"]:
        bad.append(f"max force {fmt(row['max_contact_force'])} > {limits['max_contact_force']:g}")
    if limits and row["max_displacement"] > limits["max_displacement"]:
        bad.append(f"max |x| {fmt(row['max_displacement'])} > {limits['max_displacement']:g}")
    return "satisfies the limits" if not bad else "is infeasible: " + "; ".join(bad)


def findings(maps: dict[str, pd.DataFrame], load: pd.DataFrame, si: pd.DataFrame,
             gamma_single: pd.DataFrame, gamma_map: pd.DataFrame, sobol: pd.DataFrame,
             optimum: pd.DataFrame, grid: pd.DataFrame, points, base: dict,
             paper_points: pd.DataFrame | None = None, limits: dict | None = None,
             extra: dict | None = None) -> list[str]:
    """The section's statements, one sentence each, numbers from the tables.

    Parameters
    ----------
    maps : dict of str to pandas.DataFrame
        Zone -> its design map (`plectrum.design.maps.cells_table` columns: omega [1/T],
        w_d [W], pattern, mean_power [E/T], ...) [ND].
    load : pandas.DataFrame
        `plectrum.design.maps.load_coupling_map` [ND].
    si : pandas.DataFrame
        `plectrum.design.maps.si_load_speed_map` (mean_power_uw [µW], load_kohm [kΩ],
        rpm [rpm]) [ND].
    gamma_single : pandas.DataFrame
        `plectrum.design.maps.gamma_single` [ND].
    gamma_map : pandas.DataFrame
        `plectrum.design.maps.gamma_map` [ND].
    sobol : pandas.DataFrame
        Sobol indices (output, input, S1, S1_conf, ST, ST_conf) [ND].
    optimum : pandas.DataFrame
        The design table, one row per ``design`` ("optimum", "baseline", optionally
        "robust_optimum") [ND].
    grid : pandas.DataFrame
        `plectrum.design.optimum.grid_check` around the optimum [ND].
    points : sequence of tuple of float
        The paper's (omega [1/T], w_d [W]) points.
    base : dict
        The baseline model's fields [ND] (rho, theta_e).
    paper_points : pandas.DataFrame, optional
        `plectrum.design.maps.point_table` at those points, for the exact patterns [ND].
    limits : dict, optional
        The optimiser's limits (max_contact_force [W], max_displacement [W]).
    extra : dict, optional
        Each optional [ND]: the robust profile (``robust``), the maps' refinements
        (``refined``: zone -> rows), the device map (``device``, ``device_meta``) and the
        maps' ``fragile_margin``.

    Returns
    -------
    list of str
        HTML sentences, items of the section's list [ND].
    """
    extra = extra or {}
    return [*_optimum_findings(optimum, grid, limits),
            *_robust_findings(optimum, extra.get("robust")),
            *_fragile_findings(maps, extra.get("refined") or {},
                               extra.get("fragile_margin", FRAGILE_MARGIN)),
            *_device_findings(extra.get("device"), extra.get("device_meta") or {}),
            *_map_findings(maps, points, paper_points),
            *_load_findings(load, base), *_si_findings(si),
            *_gamma_findings(gamma_single, gamma_map), *_sobol_findings(sobol)]


def _optimum_findings(optimum, grid, limits) -> list[str]:
    out = []
    t = optimum.set_index("design")
    o, b = t.loc["optimum"], t.loc["baseline"]
    feasible_b = _violations(b, limits or {})
    out.append(
        f"<b>Best design.</b> Mean power {fmt(o['mean_power'])} at ω = {fmt(o['omega'])}, "
        f"w_d = {fmt(o['w_d'])}, ρ = {fmt(o['rho'])} (pattern: {o['pattern']}, max contact "
        f"force {fmt(o['max_contact_force'])}, max |x| {fmt(o['max_displacement'])}), "
        f"{fmt(o['gain_over_baseline'], 3)}× the paper's baseline (ω = {fmt(b['omega'])}, "
        f"w_d = {fmt(b['w_d'])}, ρ = {fmt(b['rho'])}: mean power {fmt(b['mean_power'])}, "
        f"the baseline {feasible_b}).")
    n_feas = int(grid["feasible"].sum())
    om = grid["omega"].to_numpy()
    line = grid[np.isclose(grid["w_d"], o["w_d"], rtol=1e-9) & np.isclose(
        grid["rho"], o["rho"], rtol=1e-9)] if len(grid) else grid
    if len(line) > 1:
        side = line[~np.isclose(line["omega"], o["omega"], rtol=1e-9)]
        out.append(
            f"<b>A narrow optimum.</b> On the grid line through it, ω within "
            f"±{(om.max() / o['omega'] - 1):.1%} of the optimum gives at most "
            f"{side['mean_power'].max() / o['mean_power']:.0%} of its power "
            f"({int((~side['feasible']).sum())} of {len(side)} such points infeasible): the "
            f"optimum is a narrow window of ω where every pass meets the beam in phase; w_d and "
            f"ρ matter little near it.")
    out.append(
        f"<b>Grid check.</b> {len(grid)} points around the optimum, {n_feas} feasible; "
        + (f"{int(grid['better'].sum())} feasible points beat it by more than 1e-4 relative "
           f"(largest gain found {fmt(grid.loc[grid['feasible'], 'gain_over_optimum'].max(), 2)})."
           if n_feas else "none of them is feasible, so none beats it."))
    return out


def _relative(a: float, b: float) -> str:
    """'12 % below' / '3 % above' / 'equal to': a against b, in words."""
    r = a / b - 1.0
    if abs(r) < 0.005:
        return "equal to"
    return f"{abs(r):.0%} {'below' if r < 0 else 'above'}"


def _band_converged(*rows) -> str:
    """Whether every band point of the designs converged, from their band_converged column."""
    ok = ["band_converged" in row and bool(row["band_converged"]) for row in rows]
    if all(ok):
        return ("Both are converged at every band point (an independent recomputation agrees "
                "to 1e-6).")
    return (f"{len(ok) - sum(ok)} of the {len(ok)} designs has a band point that is not "
            "converged (or was not checked).")


def _robust_findings(optimum, profile) -> list[str]:
    t = optimum.set_index("design")
    if "robust_optimum" not in t.index or profile is None:
        return []
    o, r = t.loc["optimum"], t.loc["robust_optimum"]
    b = profile["s"].abs().max()
    k = profile[profile["design"] == "optimum"]
    return [
        f"<b>A design that survives speed drift.</b> Over ±{b:.0%} of rotation speed the "
        f"nominal optimum (ω = {fmt(o['omega'])}) averages {fmt(o['band_mean_power'])} "
        f"({o['band_mean_power'] / o['mean_power']:.0%} of its nominal {fmt(o['mean_power'])}; "
        f"at worst {fmt(o['band_min_power'], 3)}, and at {int((k['pluck_fraction'] < 1).sum())} of "
        f"{len(k)} speeds of the band a pass is missed). The robust optimum, maximising the "
        f"band mean under the same force and displacement limits at every band point, is "
        f"ω = {fmt(r['omega'])}, w_d = {fmt(r['w_d'])}, ρ = {fmt(r['rho'])}: band mean "
        f"{fmt(r['band_mean_power'])} ({r['band_mean_power'] / o['band_mean_power']:.2f}× the "
        f"knife edge's), worst {fmt(r['band_min_power'], 3)}. Its band mean is "
        f"{_relative(r['band_mean_power'], o['mean_power'])} the knife edge's nominal power. "
        f"{_band_converged(o, r)} Its nominal cell is "
        f"{'fragile' if r['fragile'] else 'not fragile'} (entry margin "
        f"{fmt(r['entry_margin'], 2)})."]


def _fragile_findings(maps, refined, margin: float) -> list[str]:
    out = []
    for zone, df in maps.items():
        if "fragile" not in df:
            continue
        text = (f"<b>Fragile cells, {zone} zone.</b> {df['fragile'].mean():.1%} of the "
                f"{len(df)} cells have a pass decided by less than {fmt(margin, 2)} of the overlap "
                f"(|δ| at zone entry / w_d; the smallest margin "
                f"{fmt(df['entry_margin'].min(), 2)}): such a cell's pattern flips with a tiny "
                "change of speed or phase.")
        if "converged" in df:
            text += (f" {int((~df['converged'].astype(bool)).sum())} cells are unconverged (an "
                     "independent recomputation changes their plucked passes or their mean "
                     "power by more than 1e-6).")
        r = refined.get(zone)
        if r is not None and len(r):
            best_grid = df["mean_power"].max()
            best = max(best_grid, r["mean_power"].max())
            found = (f"finds a best mean power {fmt(best)}, {best / best_grid - 1:.0%} above "
                     f"the grid's {fmt(best_grid)}: the grid aliases its stripes"
                     if best > best_grid else
                     f"finds nothing above the grid's best {fmt(best_grid)}")
            text += (f" Refining the ω intervals where neighbours differ ({len(r)} extra "
                     f"cells) {found}.")
        out.append(text)
    return out


def _limits_text(lim: dict) -> str:
    """The device file's stated limits in words (a null limit is not stated)."""
    parts = [f"{label} {lim[key]:g}{unit}" for key, label, unit in (
        ("max_contact_force_n", "contact force", " N"),
        ("max_tip_displacement_mm", "tip", " mm"), ("max_strain", "strain", ""))
        if lim.get(key) is not None]
    return ", ".join(parts) if parts else "none stated"


def _device_findings(device, meta) -> list[str]:
    if device is None or not len(device):
        return []
    ok = device[device["feasible"]]
    key = "band_mean_power_mw" if "band_mean_power_mw" in device else "mean_power_mw"
    lim = meta.get("limits", {})
    text = (f"<b>Your own device: {html.escape(str(meta.get('harvester', '')))}.</b> "
            f"{len(device)} cells over {fmt(device['rpm'].min())}–{fmt(device['rpm'].max())} "
            f"rpm and {fmt(device['overlap_mm'].min(), 3)}–{fmt(device['overlap_mm'].max(), 3)} mm "
            f"overlap, {int(device['plectra'].iloc[0])} plectra, a "
            f"{fmt(device['load_kohm'].iloc[0], 3)} kΩ load; limits: "
            f"{_limits_text(lim)}. {len(ok)} cells meet them, "
            f"{device['fragile'].mean():.0%} are fragile.")
    if len(ok):
        b = ok.loc[ok[key].idxmax()]
        what = (f"band mean; nominal {fmt(b['mean_power_mw'], 3)} mW"
                if key == "band_mean_power_mw" else "mean power")
        text += (f" Best: {fmt(b[key], 3)} mW ({what}, "
                 f"{fmt(b['power_density_mw_cm3'], 3)} mW/cm³, "
                 f"{fmt(b['energy_per_pluck_uj'], 3)} µJ per pluck) at {fmt(b['rpm'])} rpm, "
                 f"{fmt(b['overlap_mm'], 3)} mm "
                 f"({b['pattern']}; peak strain {fmt(b['peak_strain'], 2)}, force "
                 f"{fmt(b['max_contact_force_n'], 3)} N).")
    return [text]


def _map_findings(maps, points, paper_points) -> list[str]:
    out = []
    for zone, df in maps.items():
        every = float((df["pluck_fraction"] == 1.0).mean())
        best = df.loc[df["mean_power"].idxmax()]
        counts = df["pattern"].value_counts(normalize=True)
        top = ", ".join(f"{k} {v:.0%}" for k, v in counts.head(4).items())
        pts = []
        for om, wd in points:
            c = _cell(df, om, wd)
            txt = f"nearest cell ω = {fmt(c['omega'])}: {c['pattern']}"
            if paper_points is not None:
                e = paper_points[(paper_points["zone"] == zone)
                                 & np.isclose(paper_points["omega"], om)
                                 & np.isclose(paper_points["w_d"], wd)]
                if len(e):
                    e = e.iloc[0]
                    txt = (f"{e['pattern']}, passes {_passes(e['plucked_passes'])}; " + txt)
            pts.append(f"ω = {om:g}, w_d = {wd:g}: {txt}")
        out.append(
            f"<b>Pluck map, {zone} zone.</b> Every pass plucks in {every:.0%} of the "
            f"{len(df)} cells (patterns: {top}). Highest mean power {fmt(best['mean_power'])} "
            f"at ω = {fmt(best['omega'])}, w_d = {fmt(best['w_d'])} ({best['pattern']}; max |x| "
            f"{fmt(best['max_displacement'])}, max force {fmt(best['max_contact_force'])}). At the "
            f"paper's points: {'; '.join(pts)}.")
    opt = optimum_per_overlap(pd.concat(maps.values()), every_pass=True)
    for zone, d in opt.groupby("zone"):
        out.append(
            f"<b>Optimum ω per w_d ({zone}, every pass plucking).</b> From "
            f"{fmt(d['omega_opt'].min(), 3)} to {fmt(d['omega_opt'].max(), 3)} (median "
            f"{fmt(d['omega_opt'].median(), 3)}).")
    return out


def _load_findings(load, base) -> list[str]:
    out = []
    th0 = load["theta_e"].iloc[(load["theta_e"] - base["theta_e"]).abs().argmin()]
    r_e = optimal_rho(load, "single_pluck_energy")
    r_p = optimal_rho(load, "mean_power")
    re0 = r_e.loc[r_e["theta_e"] == th0].iloc[0]
    rp0 = r_p.loc[r_p["theta_e"] == th0].iloc[0]
    out.append(
        f"<b>Load and coupling.</b> At θ_e = {fmt(th0, 3)} the energy of one pluck peaks at "
        f"ρ = {fmt(re0['rho_opt'], 3)} ({fmt(re0['single_pluck_energy'])}) and the mean power at "
        f"ρ = {fmt(rp0['rho_opt'], 3)} ({fmt(rp0['mean_power'])}); the baseline ρ is "
        f"{base['rho']:g}. Over θ_e "
        f"{fmt(load['theta_e'].min(), 3)}–{fmt(load['theta_e'].max(), 3)} "
        f"the optimal ρ for the energy runs from {fmt(r_e['rho_opt'].min(), 3)} to "
        f"{fmt(r_e['rho_opt'].max(), 3)}.")
    return out


def _si_findings(si) -> list[str]:
    out = []
    s = si.loc[si["mean_power_uw"].idxmax()]
    out.append(
        f"<b>Table 1 harvester (SI).</b> With R = {s['radius_mm']:g} mm and overlap "
        f"{s['overlap_mm']:g} mm the mean power peaks at "
        f"{numbers.si(s['mean_power_uw'] * 1e-6, 'W')} for a {fmt(s['load_kohm'], 3)} kΩ load at "
        f"{fmt(s['rpm'])} rpm ({s['pattern']}).")
    return out


def _gamma_findings(gamma_single, gamma_map) -> list[str]:
    out = []
    g0, g1 = gamma_single.iloc[0], gamma_single.iloc[-1]
    ref = gamma_map[gamma_map["gamma"] == gamma_map["gamma"].min()].set_index("omega")
    top = gamma_map[gamma_map["gamma"] == gamma_map["gamma"].max()].set_index("omega")
    changed = float((ref["pattern"] != top.loc[ref.index, "pattern"]).mean())
    e0, e1 = numbers.pair(g0["energy_per_pluck"], g1["energy_per_pluck"])
    s0, s1 = numbers.pair(g0["separation_time"], g1["separation_time"])
    out.append(
        f"<b>Nonlinearity.</b> From γ = {g0['gamma']:g} to {g1['gamma']:g} the energy of one "
        f"pluck goes from {e0} to {e1} and the separation time "
        + (f"from {s0} to {s1}; " if s0 != s1 else f"stays {s0}; ") +
        f"the pluck pattern differs from γ = 0 at {changed:.0%} of the ω values at "
        f"γ = {g1['gamma']:g}.")
    return out


def _sobol_findings(sobol) -> list[str]:
    out = []
    for q, d in sobol.groupby("output", sort=False):
        d = d.sort_values("ST", ascending=False)
        top = ", ".join(f"{r.input} (ST {r.ST:.2f} ± {r.ST_conf:.2f}, S1 {r.S1:.2f})"
                        for r in d.head(3).itertuples())
        dummy = d[d["input"] == "dummy"]
        dtxt = (f"; the dummy input gets ST {dummy['ST'].iloc[0]:.3f}" if len(dummy) else "")
        out.append(f"<b>Sensitivity of {q.replace('_', ' ')}.</b> Largest total indices: "
                   f"{top}{dtxt}.")
    return out


def section_html(maps, load, si, gamma_single, gamma_map, sobol, optimum, grid, points,
                 base: dict, figures: dict, captions: dict, paper_points=None,
                 limits: dict | None = None, extra: dict | None = None) -> str:
    """The "Beyond the paper" HTML section (figures embedded as data URIs).

    Parameters
    ----------
    maps, load, si, gamma_single, gamma_map, sobol, optimum, grid : pandas.DataFrame or dict
        As for `findings` (maps: a dict of tables) [ND].
    points : sequence of tuple of float
        As for `findings`: (omega [1/T], w_d [W]).
    base : dict
        As for `findings` [ND].
    figures : dict
        Figure name -> PNG path [ND], in page order.
    captions : dict
        Figure name -> caption text [ND] (escaped here).
    paper_points : pandas.DataFrame, optional
        As for `findings` [ND]; also printed as a table.
    limits, extra : dict, optional
        As for `findings` [ND].

    Returns
    -------
    str
        The HTML fragment [ND]: heading, findings, the design, paper-point and Sobol tables
        and the figures.
    """
    parts = ["<h2 id='beyond-the-paper'>Beyond the paper: design maps</h2>",
             "<p>Periodic plucking from rest over the design space (plectrum.design). Mean "
             "power = harvested load energy ∫(ρ/θ_e) y² dt over the elapsed time; "
             "efficiency = harvested energy / work done by the plectrum drive ∫f u′ dt.</p><ul>"]
    parts += [f"<li>{s}</li>" for s in findings(maps, load, si, gamma_single, gamma_map,
                                                sobol, optimum, grid, points, base,
                                                paper_points, limits, extra)]
    parts.append("</ul>")
    parts.append("<h3>Best design (nominal and robust), differential evolution and "
                 "baseline</h3>")
    cols = ["design", "omega", "w_d", "rho", "mean_power", "band_mean_power",
            "band_min_power", "gain_over_baseline", "pluck_fraction", "pattern",
            "max_contact_force", "max_displacement", "entry_margin", "converged",
            "nominal_feasible", "feasible"]
    parts.append(table_html(optimum[[c for c in cols if c in optimum]]))
    parts.append("<p>feasible: the limits hold at every speed of the band; nominal_feasible: "
                 "at the design's own speed with every pass plucking.</p>")
    if paper_points is not None:
        revs = (f"{int(paper_points['revolutions'].iloc[0])} passes from rest"
                if "revolutions" in paper_points and len(paper_points) else "from rest")
        parts.append(f"<h3>The paper's rotation rates, exactly ({revs})</h3>")
        pp = paper_points.assign(plucked_passes=paper_points["plucked_passes"].map(_passes))
        parts.append(table_html(pp[["zone", "omega", "w_d", "plucked_passes", "pattern",
                                "pluck_fraction", "mean_power", "max_contact_force",
                                "max_displacement"]]))
    parts.append("<h3>Sobol indices</h3>")
    parts.append(table_html(sobol))
    parts += [figure_html(name, path, captions.get(name, "")) for name, path in figures.items()]
    return "\n".join(parts)

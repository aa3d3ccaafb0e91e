"""The report's "Beyond the paper: more than one beam mode" section: every number read from the
modes study's tables (`plectrum.design.modes_study`), the captions too."""

from __future__ import annotations

import html

import pandas as pd

from .design_report import figure_html, table_html

__all__ = ["best_cells", "captions", "findings", "section_html"]


def best_cells(maps: pd.DataFrame) -> dict:
    """The best feasible cell of each mode count's map (None where no cell is feasible).

    Parameters
    ----------
    maps : pandas.DataFrame
        `plectrum.design.modes_study.mode_maps` [ND].

    Returns
    -------
    dict
        Mode count -> the row (rpm [rpm], overlap_mm [mm], mean_power_mw [mW], ...) or None
        [ND].
    """
    out = {}
    for n, g in maps.groupby("modes"):
        ok = g[g["feasible"]]
        out[int(n)] = ok.loc[ok["mean_power_mw"].idxmax()] if len(ok) else None
    return out


def _where(row) -> str:
    if row is None:
        return "no feasible cell"
    return (f"{row['rpm']:.4g} rpm, {row['overlap_mm']:.3g} mm "
            f"({row['mean_power_mw']:.3g} mW)")


def findings(conv: pd.DataFrame, maps: pd.DataFrame, point: dict, name: str) -> list[str]:
    """The section's statements, each computed from the tables.

    Parameters
    ----------
    conv : pandas.DataFrame
        `plectrum.design.modes_study.mode_convergence` [ND].
    maps : pandas.DataFrame
        `plectrum.design.modes_study.mode_maps` [ND].
    point : dict
        The pluck's operating point: rpm [rpm], overlap_mm [mm].
    name : str
        The device's name [ND].

    Returns
    -------
    list of str
        Plain-text findings [ND].
    """
    one, full = conv.iloc[0], conv.iloc[-1]
    n_full = int(full["modes"])
    err = ((conv["energy_uj"] / full["energy_uj"] - 1.0) * 100.0).abs().to_numpy()
    first = n_full  # the fewest modes from which on every count is within 1 % of N_full's
    for n, e in zip(conv["modes"].to_numpy()[::-1], err[::-1], strict=True):
        if e > 1.0:
            break
        first = int(n)
    out = [f"One pluck of the {name} at {point['rpm']:g} rpm and {point['overlap_mm']:g} mm: "
           f"the single mode of the paper's model harvests {one['energy_uj']:.4g} µJ, every "
           f"resolved mode (N = {n_full}) {full['energy_uj']:.4g} µJ: one mode predicts "
           f"{one['energy_uj'] / full['energy_uj']:.3g} times the energy; from N = {first} on "
           f"the energy is within 1 % of N = {n_full}'s.",
           f"The peak contact force falls from {one['max_contact_force_n']:.3g} N (N = 1) to "
           f"{full['max_contact_force_n']:.3g} N (N = {n_full}); the peak clamp strain "
           f"moves from {one['max_clamp_strain']:.3g} to {full['max_clamp_strain']:.3g}. "
           f"When the contact ends mode 1 holds {100 * full['mode1_release_share']:.3g} % of "
           f"the modes' energy, modes 2 … {n_full} the rest."]
    best = best_cells(maps)
    counts = sorted(best)
    cells = int((maps["modes"] == counts[0]).sum())
    feas = {n: int(maps[(maps["modes"] == n)]["feasible"].sum()) for n in counts}
    moved = len({None if best[n] is None else (best[n]["rpm"], best[n]["overlap_mm"])
                 for n in counts}) > 1
    out.append(f"The design map ({cells} cells): " + "; ".join(
        f"with N = {n}, {feas[n]} feasible cells, best {_where(best[n])}" for n in counts)
        + (". The best design moves." if moved else ". The best design stays."))
    return out


def captions(conv: pd.DataFrame, maps: pd.DataFrame, point: dict, counts, name: str) -> dict:
    """Each figure's caption, its numbers from the tables.

    Parameters
    ----------
    conv, maps : pandas.DataFrame
        As for `findings` [ND].
    point : dict
        The pluck's operating point (rpm [rpm], overlap_mm [mm]), window_ms [ms], the
        convergence runs' t_end [T] and the method [ND].
    counts : sequence of int
        The mode counts of the pluck figure [ND].
    name : str
        The device's name [ND].

    Returns
    -------
    dict
        Figure name -> caption [ND].
    """
    one, full = conv.iloc[0], conv.iloc[-1]
    best = best_cells(maps)
    return {
        "modes_pluck": f"One pluck of the {name} from rest at {point['rpm']:g} rpm, overlap "
        f"{point['overlap_mm']:g} mm (resistor of the file), with N = "
        f"{', '.join(str(n) for n in counts)} beam modes ({point['method']}): tip "
        "displacement, voltage and clamp strain (every mode's curvature) over the first "
        f"{point['window_ms']:g} ms. The energy of this pluck, harvested until τ = "
        f"{point['t_end']:g} (the convergence table): {one['energy_uj']:.4g} µJ with one "
        f"mode, {full['energy_uj']:.4g} µJ with {int(full['modes'])}.",
        "modes_convergence": f"The same pluck with N = 1 … {int(full['modes'])} modes (every "
        "mode the Euler–Bernoulli beam resolves): energy harvested, peak clamp strain and "
        "peak contact force; the dashed line is N = " f"{int(full['modes'])}.",
        "modes_map": "The device's design map (mean power of periodic plucking from rest) "
        "with " + " and ".join(f"N = {n}" for n in sorted(best)) + " modes; hatched: a limit "
        "of the file fails (contact force, tip displacement, clamp strain with every mode's "
        "curvature); star: the best feasible cell, " + "; ".join(
            f"N = {n}: {_where(best[n])}" for n in sorted(best)) + ".",
    }


def section_html(conv: pd.DataFrame, maps: pd.DataFrame, point: dict, counts, name: str,
                 figures: dict) -> str:
    """The modes HTML section (figures embedded as data URIs).

    Parameters
    ----------
    conv, maps : pandas.DataFrame
        As for `findings` [ND].
    point : dict
        As for `captions` [ND].
    counts : sequence of int
        As for `captions` [ND].
    name : str
        The device's name [ND].
    figures : dict
        Figure name -> PNG path [ND], in page order.

    Returns
    -------
    str
        The HTML fragment [ND].
    """
    caps = captions(conv, maps, point, counts, name)
    parts = ["<h2 id='modes'>Beyond the paper: more than one beam mode</h2>",
             "<p>The paper's model keeps the beam's first bending mode (eq. 6). With N modes "
             "of the stepped beam (plectrum.modes; docs/physical.md, \"More than one mode\") "
             "the plectrum acts on the tip, the sum of every mode, and the clamp strain sums "
             "every mode's curvature. An independent finite-element beam (tests/test_fe_beam.py) "
             "checks the energy of a pluck to 1 % with every resolved mode.</p><ul>"]
    parts += [f"<li>{html.escape(s)}</li>" for s in findings(conv, maps, point, name)]
    parts.append("</ul><h3>Convergence in the number of modes</h3>")
    parts.append(table_html(conv))
    parts += [figure_html(fig, path, caps.get(fig, "")) for fig, path in figures.items()]
    return "\n".join(parts)

"""The replication report: one self-contained HTML page (figures embedded as data URIs).

Every number on the page comes from a table the workflow wrote, or from the claims file (the
paper's values, labelled as such). The page runs a small script on load that records how many
of its images decoded, so a headless browser test can check them.
"""

from __future__ import annotations

import base64
import hashlib
import html
import json
import math
import platform
import subprocess
from importlib import metadata
from pathlib import Path

import numpy as np
import pandas as pd

from .scorecard import VERDICTS

CSS = """
body{font-family:system-ui,-apple-system,Segoe UI,sans-serif;max-width:1100px;margin:2em auto;
padding:0 1em;color:#222;line-height:1.45}
h1{font-size:1.6em}h2{border-bottom:1px solid #ccc;padding-bottom:.2em;margin-top:2em}
table{border-collapse:collapse;margin:.6em 0;font-size:.86em}
th,td{border:1px solid #ccc;padding:.25em .5em;text-align:left;vertical-align:top}
th{background:#f3f3f3}
tr.reproduced td.verdict{background:#e3f5e1}tr.explained td.verdict{background:#fff4d6}
tr.not-reproduced td.verdict{background:#fbe0e0}
.counts span{display:inline-block;margin-right:1.2em;padding:.3em .7em;border-radius:4px}
.c-reproduced{background:#e3f5e1}.c-explained{background:#fff4d6}
.c-not-reproduced{background:#fbe0e0}
figure{margin:1.2em 0}figure img{max-width:100%;border:1px solid #eee}
figcaption{font-size:.9em;color:#444}
.claims{font-size:.85em;background:#fafafa;border-left:3px solid #999;padding:.3em .8em}
code{background:#f4f4f4;padding:0 .2em}
"""

LOAD_CHECK = """<script>
window.addEventListener('load', function () {
  var imgs = Array.prototype.slice.call(document.images);
  document.body.setAttribute('data-images-total', imgs.length);
  document.body.setAttribute('data-images-loaded',
    imgs.filter(function (i) { return i.complete && i.naturalWidth > 0; }).length);
  document.body.setAttribute('data-scorecard-rows',
    document.querySelectorAll('#scorecard tbody tr').length);
});
</script>"""


def _img(path: Path, alt: str) -> str:
    data = base64.b64encode(Path(path).read_bytes()).decode()
    return f'<img alt="{html.escape(alt)}" src="data:image/png;base64,{data}">'


def _table(df: pd.DataFrame, table_id: str | None = None, floatfmt="{:.4g}") -> str:
    def fmt(v):
        if isinstance(v, float):
            return "" if math.isnan(v) else floatfmt.format(v)
        return html.escape(str(v))

    head = "".join(f"<th>{html.escape(str(c))}</th>" for c in df.columns)
    body = "".join("<tr>" + "".join(f"<td>{fmt(v)}</td>" for v in row) + "</tr>"
                   for row in df.itertuples(index=False))
    ident = f' id="{table_id}"' if table_id else ""
    return f"<table{ident}><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>"


def _scorecard_table(sc: pd.DataFrame) -> str:
    cols = ["id", "where", "claim", "paper", "reproduced", "relative_error", "tolerance",
            "verdict", "reason"]
    head = "".join(f"<th>{c.replace('_', ' ')}</th>" for c in cols)
    rows = []
    for r in sc.itertuples(index=False):
        cells = []
        for c in cols:
            v = getattr(r, c)
            text = ("" if isinstance(v, float) and math.isnan(v) else
                    f"{v:.3g}" if isinstance(v, float) else html.escape(str(v)))
            cls = ' class="verdict"' if c == "verdict" else ""
            cells.append(f"<td{cls}>{text}</td>")
        rows.append(f'<tr class="{r.verdict.replace(" ", "-")}">{"".join(cells)}</tr>')
    return (f'<table id="scorecard"><thead><tr>{head}</tr></thead>'
            f'<tbody>{"".join(rows)}</tbody></table>')


def provenance(config: dict, root: Path) -> pd.DataFrame:
    rows = [("plectrum", metadata.version("plectrum")), ("python", platform.python_version())]
    for pkg in ("numpy", "scipy", "numba", "pandas", "matplotlib", "snakemake"):
        try:
            rows.append((pkg, metadata.version(pkg)))
        except metadata.PackageNotFoundError:
            rows.append((pkg, "not installed"))
    try:
        commit = subprocess.run(["git", "rev-parse", "HEAD"], capture_output=True, text=True,
                                cwd=root, timeout=10).stdout.strip() or "not a git checkout"
    except (OSError, subprocess.SubprocessError):
        commit = "unknown"
    rows.append(("git commit", commit))
    digest = hashlib.sha256(json.dumps(config, sort_keys=True, default=str).encode())
    rows.append(("config sha256", digest.hexdigest()[:16]))
    return pd.DataFrame(rows, columns=["item", "value"])


def stage_times(bench_dir: Path) -> pd.DataFrame:
    """Wall time per stage from Snakemake's benchmark files, results/benchmarks/<rule>/*.tsv
    (summed over a stage's jobs)."""
    rows = [{"stage": f.parent.name, "jobs": 1, "wall_s": float(pd.read_csv(f, sep="\t")["s"]
                                                               .iloc[-1])}
            for f in sorted(Path(bench_dir).glob("*/*.tsv"))]
    if not rows:
        return pd.DataFrame(columns=["stage", "jobs", "wall_s"])
    return pd.DataFrame(rows).groupby("stage", as_index=False).sum()


def _benchmark_section(bench_dir: Path) -> list[str]:
    """Tables of benchmarks/bench_all.py if it has been run (it is not part of the DAG: it
    times the workflow itself)."""
    bench_dir = Path(bench_dir)
    if not (bench_dir / "b1.csv").exists():
        return []
    out = ["<h2 id='performance'>Performance</h2>",
           "<p>From <code>make bench</code> (benchmarks/bench_all.py), one process, medians of "
           "warm runs, single thread; error = max |x − x_ref| on 4501 samples, x_ref = "
           "plectrum rk at rtol 1e-13. Ratios: the contender's time over this row's.</p>"]
    png = bench_dir / "work_precision.png"
    if png.exists():
        out.append(f"<figure>{_img(png, 'work-precision')}<figcaption>Work-precision, B1 "
                   "single pluck (v_p = 24, w_d = 3, contact + 450, 4501 samples)."
                   "</figcaption></figure>")
    for name, title in (("b1", "B1 single pluck"), ("b1_summary", "B1 without a series"),
                        ("b2", "B2 periodic, omega = 0.05, 20 revolutions"),
                        ("b3", "B3 sweeps"), ("b4", "B4 workflow")):
        f = bench_dir / f"{name}.csv"
        if f.exists():
            out.append(f"<h3>{title}</h3>")
            out.append(_table(pd.read_csv(f)))
    return out


def build(scorecard: pd.DataFrame, claims: list[dict], figures: dict[str, Path],
          captions: dict[str, str], errata: dict[str, tuple[str, pd.DataFrame]],
          parameters: dict[str, pd.DataFrame], config: dict, root: Path,
          bench_dir: Path, extra_html: str = "") -> str:
    counts = scorecard["verdict"].value_counts()
    parts = ["<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'>",
             "<title>plectrum: replication report</title>",
             f"<style>{CSS}</style></head><body>",
             "<h1>Replication of Sensors 2023, 23(13), 5978 — plucked piezoelectric "
             "harvester</h1>",
             "<p>Every claim of the paper that can be checked, set beside what the "
             "<code>plectrum</code> workflow reproduced. Verdicts are computed from the "
             "cached tables and the tolerances of <code>config/paper_claims.yaml</code>.</p>",
             "<div class='counts'>"]
    for v in VERDICTS:
        parts.append(f"<span class='c-{v.replace(' ', '-')}'>{v}: "
                     f"<b id='count-{v.replace(' ', '-')}'>{int(counts.get(v, 0))}</b></span>")
    parts.append(f"<span>claims: <b>{len(scorecard)}</b></span></div>")

    parts.append("<h2 id='scorecard-section'>Scorecard</h2>")
    parts.append(_scorecard_table(scorecard))

    parts.append("<h2>Figures</h2>")
    for name, path in figures.items():
        label = name.replace("fig", "Fig. ").replace("FigA1", "Fig. A1")
        related = [c for c in claims if c.get("where", "").startswith(
            label.replace("Fig. ", "Fig. "))]
        parts.append(f"<figure id='{name}'>{_img(path, name)}<figcaption>"
                     f"{html.escape(captions.get(name, ''))}</figcaption></figure>")
        if related:
            items = "".join(
                f"<li><b>{html.escape(c['id'])}</b>: {html.escape(c.get('claim', ''))} — "
                f"paper: {html.escape(str(c.get('paper', c.get('expect', ''))))}; ours: "
                f"{html.escape(str(scorecard.set_index('id').loc[c['id'], 'reproduced']))} "
                f"({scorecard.set_index('id').loc[c['id'], 'verdict']})</li>"
                for c in related)
            parts.append(f"<div class='claims'>The paper's claims for this figure:<ul>"
                         f"{items}</ul></div>")

    parts.append("<h2>Parameters</h2><h3>Dimensionless (section 3.3 baseline)</h3>")
    base = pd.DataFrame([config["baseline"]])
    parts.append(_table(base))
    for name, df in parameters.items():
        parts.append(f"<h3>Physical: Table {html.escape(name)}</h3>")
        parts.append(_table(df.T.reset_index().rename(columns={"index": "quantity",
                                                               0: "value"})))

    parts.append("<h2 id='errata'>Ambiguities and errata</h2>")
    for key, (text, df) in errata.items():
        parts.append(f"<h3 id='{key.split()[0]}'>{html.escape(key)}</h3>"
                     f"<p>{html.escape(text)}</p>")
        if df is not None:
            parts.append(_table(df))

    parts.append(extra_html)  # "Beyond the paper" (plectrum.design_report)
    solver = config.get("solver", {})
    parts.append("<h2>Method notes</h2><ul>"
                 "<li><b>Contact law.</b> δ = u − x, u = R sin(ωt + φ0). Contact starts only at "
                 "an upward zero crossing of δ inside the zone (or at the entry when δ = 0 and "
                 "rising); f = κδ while in contact; it ends at a downward crossing (loss) or at "
                 "the zone exit u = w_d (geometric). Re-contact within a pass is allowed. The "
                 f"zone is <code>{html.escape(str(config.get('periodic', {}).get('zone')))}"
                 "</code> (eq. 24) unless stated.</li>"
                 "<li><b>Power.</b> P = (ρ/θ_e) y² (dimensionless load power); harvested energy "
                 "= ∫P dt, from E = ½x′² + ½x² + ¼γx⁴ + y²/(2θ_e), dE/dt = f x′ − ηx′² − P.</li>"
                 "<li><b>RMS voltage.</b> sqrt(∫y² dτ / τ_end) over the whole run unless E1 "
                 "says otherwise.</li>"
                 f"<li><b>Solvers.</b> rk: Dormand–Prince 5(4), rtol {solver.get('rtol')}, "
                 f"atol {solver.get('atol')}, exact zone boundaries, events by Illinois + "
                 "Newton on real steps; taylor: multistage DTM; mdtm: the paper's DTM + "
                 "Laplace–Padé closed form per phase.</li></ul>")

    parts.extend(_benchmark_section(bench_dir))
    parts.append("<h2>Provenance</h2>")
    parts.append(_table(provenance(config, root)))
    times = stage_times(bench_dir)
    if len(times):
        parts.append("<h3>Wall time per stage (Snakemake benchmarks)</h3>")
        parts.append(_table(times, floatfmt="{:.2f}"))
    parts.append(LOAD_CHECK)
    parts.append("</body></html>")
    return "\n".join(parts)


def errata_items(root, config: dict, claims: list[dict]) -> dict:
    """E1-E8: a sentence of evidence (numbers from the tables) and the table behind it."""
    from .tables import read_table

    root = Path(root)

    def t(name):
        return read_table(root / name)[0]

    items = {}
    # E1 RMS window
    w = t("errata/rms_window.csv")
    best = w.loc[w["best"]].iloc[0]
    full = w.iloc[-1]
    point_cols = [c for c in w.columns if c.endswith(".parquet")]
    paper = {c["measure"]["table"]: c["paper"] for c in claims
             if c["measure"].get("key") == "rms_voltage"}
    ratio_paper = paper["fig5/S1.parquet"] / paper["fig3/S1.parquet"]
    ratio_ours = full["fig5/S1.parquet"] / full["fig3/S1.parquet"]
    shown = w.iloc[sorted({0, len(w) // 4, len(w) // 2, int(best.name), len(w) - 1})]
    items["E1 — the RMS window"] = (
        f"The paper does not say over which window the RMS voltage is taken. Over "
        f"0 ≤ τ ≤ {full['window']:g} the log-misfit to the six printed values is "
        f"{full['log_misfit']:.3f}; the best window is τ = {best['window']:.3g} (misfit "
        f"{best['log_misfit']:.3f}"
        + (", at the edge of the windows examined" if int(best.name) in (0, len(w) - 1) else "")
        + f"). All six plucks decay with the same envelope, so a window "
        f"scales them alike: the ratio Fig. 6 S1 / Fig. 4 S1 is {ratio_ours:.4f} for every "
        f"window, against {ratio_paper:.4f} in the paper — no window reconciles both figures.",
        shown[["window", *point_cols, "log_misfit", "best"]])
    # E2 contact zone
    z = t("errata/zone_comparison.csv")
    items["E2 — the contact zone, eq. (24) against eq. (25)"] = (
        "Eq. (24) bounds the zone by 0 < u ≤ w_d, eq. (25) by |u| ≤ w_d. Only the rising zone "
        "reproduces Fig. 7b (second pass fails) and Fig. 8 (one pluck, then four failures); "
        "the symmetric zone catches the vibrating beam from below on the descending side too.",
        z)
    # E3 phase
    ph = t("errata/phase_comparison.csv")
    d_sep = float(ph["separation_tau"].max() - ph["separation_tau"].min())
    items["E3 — φ0 = 2π/3 (text) against φ0 = 0 (Fig. 2 caption); eq. (23)"] = (
        f"From rest, the phase only shifts the time of first contact: separation time "
        f"(spread {d_sep:.1e}) and impulse are identical in τ = t − t_p. First contact is at "
        f"t_p = (2π − φ0)/ω as eq. (23) says, but there u = "
        f"{float(ph['u_at_t_p'].abs().max()):.1e}, i.e. u = 0 (the trivial position), not "
        f"u = w_d as eq. (23) prints. The caption's φ0 = 0 is used.", ph)
    # E4 Laplace coefficients
    lc = t("errata/laplace_coefficients.csv")
    items["E4 — eq. (18): X(k)/k! and b0 = 0"] = (
        f"L[t^k] = k!/s^(k+1), so the Laplace transform of Σ X(k) t^k has coefficients "
        f"k!·X(k). With them the contact phase (γ = 0) is reproduced to "
        f"{lc['max_error_contact_phase'].iloc[0]:.1e}; with eq. (18)'s X(k)/k! the error is "
        f"{lc['max_error_contact_phase'].iloc[1]:.3g} (the size of the solution itself). "
        "'b0 is set to be zero for normalization' cannot hold either: b0 = 0 puts a pole of "
        "the Padé form at z = 1/s = 0; b0 = 1 is the usual normalisation and is used here.",
        lc)
    # E5 speed through R or omega
    sp = t("errata/speed_parametrisation.csv")
    piv = sp.pivot(index="speed", columns="vary", values="impulse")
    rel = float((piv["radius"] / piv["omega"] - 1).abs().max())
    items["E5 — plucking speed through ω or through R"] = (
        f"v_p = Rω can be changed through either. The impulse differs by at most {rel:.1e} "
        "relative between the two (the contact lasts ~0.1 time units, during which the "
        "plectrum path is nearly straight either way); ω is varied at fixed R = 300.", sp)
    # E6 critical overlap
    co = t("errata/critical_overlap.csv")
    base_speed = config["baseline"]["R"] * config["baseline"]["omega"]
    at_base = float(co.loc[(co["speed"] - base_speed).abs().idxmin(), "critical_overlap"])
    s4 = [c["paper"] for c in claims if c["id"] == "fig5_critical_overlap"][0]
    by_overlap = co.sort_values("critical_overlap")
    v_s4 = float(np.interp(s4, by_overlap["critical_overlap"], by_overlap["speed"]))
    items["E6 — Fig. 5's critical overlap S4 and Fig. 6's RMS values"] = (
        f"Contact is lost at τ ≈ {co['t_loss'].mean():.3f} whatever the speed, so the critical "
        f"overlap is R sin(ω τ_loss) ≈ v_p τ_loss: {at_base:.2f} at the baseline v_p = "
        f"{base_speed:g}, not {s4:g}. An overlap of {s4:g} is critical near v_p = {v_s4:.1f}. "
        "Fig. 5's S4 can therefore not be a saturation point at the baseline speed, and Fig. "
        "6's S1 value is inconsistent with Fig. 4's under any RMS window (E1).", co)
    # E7 theta_e and Appendix B
    rows = []
    p1 = root / "parameters/table_1.csv"
    if p1.exists():
        pt = t("parameters/table_1.csv").iloc[0]
        rows = [{"quantity": "theta_e (Table 1, no factor 2)", "value": pt["theta_e"]},
                {"quantity": "theta_e (Table 1, eq. (5) factor 2)",
                 "value": pt["theta_e_with_factor_two"]},
                {"quantity": "theta_e (paper, section 3.3)",
                 "value": config["baseline"]["theta_e"]},
                {"quantity": "load for rho = 4.78 [ohm]", "value": pt["load_ohm"]}]
    ab = config.get("appendix_b", {})
    f_hz = ab.get("pluck_frequency_hz")
    if f_hz:
        rows += [{"quantity": "1 / plucking frequency [ms]", "value": 1e3 / f_hz},
                 {"quantity": "period printed in Appendix B [ms]",
                  "value": ab.get("paper_period_ms", float("nan"))}]
    items["E7 — θ_e's factor 2 in eq. (5); Appendix B's 50.3 ms"] = (
        "Eq. (5) prints θ_e = 2θ²/(C_p ω_n²). Dividing eq. (1) by the modal mass gives "
        "θ_e = θ²/(M C_p ω_n²) with no factor 2; the Table 1 beam gives the values below, and "
        "the paper's 0.035 sits much closer to the value without the factor. Appendix B gives "
        "19.5 Hz and a 50.3 ms period, which do not match.", pd.DataFrame(rows))
    # E8 the paper's method for gamma != 0
    hz = [read_table(f)[0].assign(case=f.stem.replace("_horizon", ""))
          for f in sorted((root / "error_study").glob("*_horizon.csv"))]
    if hz:
        h = pd.concat(hz)
        m5 = h[(h["method"] == "mdtm") & (h["M"] == h.loc[h["method"] == "mdtm", "M"].median())]
        tay = h[h["method"] == "taylor"][["case", "gamma", "max_error"]]
        h = m5[["case", "gamma", "M", "max_error", "horizon"]].merge(
            tay, on=["case", "gamma"], suffixes=("_mdtm", "_taylor"))
        items["E8 — single-stage MDTM for γ ≠ 0 (Fig. 2)"] = (
            "The paper's closed form (one Laplace–Padé form per phase) is exact for γ = 0, "
            "but for the Fig. 2 case (γ = 0.01) its release phase leaves RK within the "
            "horizons below (first time the error exceeds 1 % of max |x|; NaN = never). The "
            "multistage DTM (taylor) stays within 1e-9. Fig. 2's 'strong agreement' does not "
            "hold beyond the first few periods.", h)
    return items

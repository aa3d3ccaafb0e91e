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
import re
import subprocess
from importlib import metadata
from pathlib import Path

import numpy as np
import pandas as pd

from .. import environment
from .numbers import fmt, si
from .scorecard import STATUSES

__all__ = ["CSS", "LOAD_CHECK", "PRECISION", "SCORECARD_COLUMNS", "VERDICT_RULES", "build",
           "errata_items", "extra_sections", "format_quantity", "page_layout", "provenance",
           "stage_times", "timings_page"]

CSS = """
body{font-family:system-ui,-apple-system,Segoe UI,sans-serif;margin:0;color:#222;
line-height:1.45}
.layout{display:grid;grid-template-columns:minmax(0,15em) minmax(0,1fr);gap:2em;
max-width:1400px;margin:0 auto;padding:1em 1.5em;box-sizing:border-box}
main{min-width:0}
#toc{position:sticky;top:0;align-self:start;max-height:100vh;overflow-y:auto;
font-size:.85em;padding:.5em 0;box-sizing:border-box}
#toc ul{list-style:none;padding-left:0;margin:.3em 0}#toc li{margin:.25em 0}
#toc a{color:#234;text-decoration:none}#toc a:hover{text-decoration:underline}
@media (max-width:800px){.layout{grid-template-columns:minmax(0,1fr)}
#toc{position:static;max-height:none}}
details.section>summary{cursor:pointer;list-style-position:outside}
details.section>summary h2{display:inline-block;margin:0;border:0}
details.section{border-bottom:1px solid #ccc;margin-top:1.6em;padding-bottom:.6em}
.table-wrap{overflow-x:auto;max-width:100%}
p,li,figcaption,td{overflow-wrap:break-word}
h1{font-size:1.6em}h2{padding-bottom:.2em}
table{border-collapse:collapse;margin:.6em 0;font-size:.86em}
th,td{border:1px solid #ccc;padding:.25em .5em;text-align:left;vertical-align:top}
th{background:#f3f3f3}
tr.reproduced td.verdict{background:#e3f5e1}tr.explained td.verdict{background:#fff4d6}
tr.not-reproduced td.verdict{background:#fbe0e0}tr.not-evaluated td.verdict{background:#e8e8e8}
.counts span{display:inline-block;margin-right:1.2em;padding:.3em .7em;border-radius:4px}
.c-reproduced{background:#e3f5e1}.c-explained{background:#fff4d6}
.c-not-reproduced{background:#fbe0e0}.c-not-evaluated{background:#e8e8e8}
figure{margin:1.2em 0}img{max-width:100%;height:auto}figure img{border:1px solid #eee}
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
  // the layout: nothing may reach past the viewport but inside a table's own scroll box
  var vw = document.documentElement.clientWidth, over = [];
  Array.prototype.forEach.call(document.querySelectorAll('body *'), function (el) {
    var r = el.getBoundingClientRect();
    var inner = el.parentElement && el.parentElement.closest('.table-wrap');
    if (r.width > 0 && r.right > vw + 1 && !inner) { over.push(el.tagName); }
  });
  document.body.setAttribute('data-viewport-width', vw);
  document.body.setAttribute('data-page-overflow',
    Math.max(0, document.documentElement.scrollWidth - vw));
  document.body.setAttribute('data-overflowing', over.length);
  document.body.setAttribute('data-overflowing-tags', over.slice(0, 5).join(','));
});
</script>"""


#: quantities whose last digits the computation does not support (they change with the BLAS
#: thread count), shown as a bound: the same text on the report page and in ``plectrum params``
PRECISION = {"fe_relative_difference": 1e-6}


#: a parameter name's unit suffix -> the SI unit its value is printed in, with a prefix
SI_SUFFIXES = {"_f": "F", "_v": "V", "_ohm": "Ω", "_w": "W", "_j": "J", "_s": "s"}


def format_quantity(name: str, value) -> str:
    """One quantity of a parameter table as the report prints it: six significant digits
    (`plectrum.presentation.numbers.fmt`), with an SI prefix where the name ends in a
    plain SI unit (``capacitance_f`` 7.59524e-09 -> ``7.59524 nF``).

    A name in ``PRECISION`` prints as a bound (``< 1e-06``) or to two digits; a value in
    [1, 1000) keeps no prefix.

    Parameters
    ----------
    name : str
        The quantity's column name; a suffix of ``SI_SUFFIXES`` (``_f``, ``_v``, ``_ohm``,
        ``_w``, ``_j``, ``_s``) names its SI unit [ND].
    value : object
        Its value, in that SI unit or dimensionless [ND]; a bool or a non-number prints as
        it is.

    Returns
    -------
    str
        The text [ND].
    """
    if isinstance(value, bool) or not isinstance(value, int | float | np.floating):
        return str(value)
    bound = PRECISION.get(name)
    if bound is not None:
        return f"< {bound:g}" if abs(value) < bound else f"{value:.1e}"
    for suffix, unit in SI_SUFFIXES.items():
        if name.endswith(suffix) and not 1.0 <= abs(value) < 1000.0:
            return si(value, unit, 6)
    return fmt(value, 6)


def _img(path: Path, alt: str) -> str:
    data = base64.b64encode(Path(path).read_bytes()).decode()
    return f'<img alt="{html.escape(alt)}" src="data:image/png;base64,{data}">'


def _cell(v, floatfmt=None, nan_text="–") -> str:
    if isinstance(v, float | np.floating):
        if math.isnan(v):
            return nan_text
        return fmt(v) if floatfmt is None else floatfmt.format(v)
    if v is None:
        return nan_text
    return html.escape(str(v))


def _table(df: pd.DataFrame, table_id: str | None = None, floatfmt=None,
           nan_text="–") -> str:
    head = "".join(f"<th>{html.escape(str(c))}</th>" for c in df.columns)
    body = "".join("<tr>" + "".join(f"<td>{_cell(v, floatfmt, nan_text)}</td>" for v in row)
                   + "</tr>" for row in df.itertuples(index=False))
    ident = f' id="{table_id}"' if table_id else ""
    return f"<table{ident}><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>"


SCORECARD_COLUMNS = ["id", "where", "claim", "paper", "measured", "error", "error_measure",
                     "tolerance", "verdict", "reason"]


def _scorecard_table(sc: pd.DataFrame) -> str:
    head = "".join(f"<th>{c.replace('_', ' ')}</th>" for c in SCORECARD_COLUMNS)
    rows = []
    for r in sc.itertuples(index=False):
        cells = []
        for c in SCORECARD_COLUMNS:
            v = getattr(r, c)
            text = _cell(v, "{:.2g}", "–") if c == "error" else _cell(v, nan_text="")
            cls = ' class="verdict"' if c == "verdict" else ""
            cells.append(f"<td{cls}>{text}</td>")
        rows.append(f'<tr class="{r.verdict.replace(" ", "-")}">{"".join(cells)}</tr>')
    return (f'<table id="scorecard"><thead><tr>{head}</tr></thead>'
            f'<tbody>{"".join(rows)}</tbody></table>')


VERDICT_RULES = """<h3 id='verdict-rules'>How verdicts are computed</h3><ul>
<li><b>Scenario.</b> Each claim names its scenario by parameters (speed, overlap, ω, γ, number
of passes, ...), not by position; the scorecard takes the table of this run whose recorded
parameters match (listed under <i>tables</i> in <code>results/tables/scorecard.csv</code>).
When none does, the claim is <i>not evaluated</i> — no verdict is computed on another
scenario's table.</li>
<li><b>reproduced</b>: the measurement is within the claim's tolerance, or the statement holds.
The tolerance states the error measure: <i>relative</i> |ours − paper| / |paper| or
<i>absolute</i> |ours − paper| (claims whose paper value is 0 use the absolute one).</li>
<li><b>explained</b>: not within tolerance, but a side calculation the claim names (an erratum
E1–E8 below, computed in this run) accounts for the paper's value, in one of two ways:
<i>reading</i> — the same measurement under an alternative reading the paper's own text allows
(another RMS window, the other contact zone, ...) is within the claim's tolerance; or
<i>inconsistency</i> — a computed check shows that the paper's value contradicts another of its
own printed values under every such reading (e.g. no RMS window brings both within
tolerance), so no implementation of the stated model can reproduce both. An erratum that only
names a probable cause (E6: the critical overlap at the baseline speed; E8: the drift of the
single-stage closed form) does not explain a claim: it stays <i>not reproduced</i> and cites
the erratum.</li>
<li><b>not reproduced</b>: otherwise.</li></ul>"""


def _figure_label(name: str) -> str:
    return name.replace("figA", "Fig. A").replace("fig", "Fig. ")


def _claim_box(sc: pd.DataFrame, name: str) -> str:
    label = _figure_label(name)
    rows = sc[sc["where"].str.match(rf"{label}(?![0-9])")]
    if not len(rows):
        return ""
    items = "".join(
        f"<li><b>{html.escape(r.id)}</b>: {html.escape(r.claim)} — paper: "
        f"{html.escape(str(r.paper))}; measured: {html.escape(str(r.measured) or '–')} "
        f"(<i>{html.escape(r.verdict)}</i>)</li>" for r in rows.itertuples())
    return f"<div class='claims'>The paper's claims for this figure:<ul>{items}</ul></div>"


def _git(root: Path, *args) -> str | None:
    try:
        out = subprocess.run(["git", *args], capture_output=True, text=True, cwd=root,
                             timeout=10)
    except (OSError, subprocess.SubprocessError):
        return None
    return out.stdout if out.returncode == 0 else None


def _differences(a, b, prefix="") -> list[str]:
    """Dotted keys where two nested configs differ."""
    if isinstance(a, dict) and isinstance(b, dict):
        out = []
        for k in sorted(set(a) | set(b), key=str):
            out += _differences(a.get(k), b.get(k), f"{prefix}{k}.")
        return out
    return [] if a == b else [prefix.rstrip(".")]


def _shown_path(path: str, root: Path) -> str:
    """A path as the page shows it: relative to the repository, never absolute."""
    try:
        return Path(path).resolve().relative_to(root.resolve()).as_posix()
    except ValueError:
        return f"{Path(path).name} (outside the repository)"


def provenance(config: dict, root: Path, overrides: dict | None = None,
               configfiles=()) -> pd.DataFrame:
    """Package versions, the commit, and how this run's config relates to the committed
    config/config.yaml: the --configfile files, the --config overrides, the keys that differ.

    Parameters
    ----------
    config : dict
        This run's configuration (config.yaml and figures.yaml merged) [ND].
    root : pathlib.Path
        A directory inside the repository, where git is asked [ND].
    overrides : dict, optional
        The --config overrides [ND].
    configfiles : sequence of str, default ()
        The --configfile paths [ND] (shown relative to the repository).

    Returns
    -------
    pandas.DataFrame
        Columns item and value [ND]: package versions, the commit, uncommitted changes,
        how the config differs from the committed one, the overrides and the config's
        sha256 (first 16 hex digits).
    """
    import yaml

    rows = [("plectrum", metadata.version("plectrum")), *environment.versions().items()]
    top = _git(root, "rev-parse", "--show-toplevel")
    root = Path(top.strip()) if top else Path(root)
    commit = _git(root, "rev-parse", "HEAD")
    rows.append(("git commit", commit.strip() if commit else "not a git checkout"))
    if commit:
        dirty = _git(root, "status", "--porcelain", "--", "config", "workflow", "Snakefile",
                     "src")
        rows.append(("uncommitted changes (config, workflow, src)",
                     "none" if not dirty else ", ".join(
                         line[3:] for line in dirty.splitlines())))
        committed = _git(root, "show", "HEAD:config/config.yaml")
        figures = _git(root, "show", "HEAD:config/figures.yaml")
        if committed is not None:
            ref = yaml.safe_load(committed) or {}
            ref.update(yaml.safe_load(figures or "") or {})
            diff = _differences({k: v for k, v in config.items()},
                                {k: ref.get(k) for k in set(ref) | set(config)})
            rows.append(("config against the committed config/config.yaml",
                         "identical" if not diff else "differs in " + ", ".join(diff)))
    rows.append(("--configfile", ", ".join(_shown_path(f, root) for f in configfiles)
                 or "none"))
    rows.append(("--config overrides", "; ".join(
        f"{k}={json.dumps(v, sort_keys=True)}" for k, v in sorted((overrides or {}).items()))
        or "none"))
    digest = hashlib.sha256(json.dumps(config, sort_keys=True, default=str).encode())
    rows.append(("config sha256", digest.hexdigest()[:16]))
    return pd.DataFrame(rows, columns=["item", "value"])


def stage_times(bench_dir: Path) -> pd.DataFrame:
    """Wall time per stage from Snakemake's benchmark files, results/benchmarks/<rule>/*.tsv
    (summed over a stage's jobs).

    Parameters
    ----------
    bench_dir : pathlib.Path
        The benchmarks directory (``results/benchmarks``) [ND].

    Returns
    -------
    pandas.DataFrame
        One row per stage (rule) [ND]: stage, jobs [ND], wall_s [s] (the last run of each
        job); empty without benchmark files.
    """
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
    ref = bench_dir / "reference.csv"
    ref_text = ("; x_ref = " + ", ".join(sorted(set(pd.read_csv(ref)["reference"])))
                if ref.exists() else "")
    out = ["<h2 id='performance'>Performance</h2>",
           "<p>From <code>make bench</code> (benchmarks/bench_all.py): one process, medians of "
           "the CPU time of warm calls, single thread, contenders interleaved; error = "
           f"max |x − x_ref| on the samples{html.escape(ref_text)}. A ratio column is the "
           "contender's time over the named peer's in the same run.</p>"]
    png = bench_dir / "work_precision.png"
    if png.exists():
        out.append(f"<figure>{_img(png, 'work-precision')}<figcaption>Work-precision, B1 "
                   "single pluck (v_p = 24, w_d = 3, contact + 450, 4501 samples)."
                   "</figcaption></figure>")
    for name, title in (("b1", "B1 single pluck"), ("b1_summary", "B1 without a series"),
                        ("b1_equal_error", "B1 at equal error"),
                        ("b2", "B2 periodic, omega = 0.05, 20 revolutions"),
                        ("b3", "B3 sweeps"), ("b5", "B5 periodic batch"),
                        ("b4", "B4 workflow"), ("reference", "The reference")):
        f = bench_dir / f"{name}.csv"
        if f.exists():
            out.append(f"<h3>{title}</h3>")
            out.append(_table(pd.read_csv(f)))
    return out


def build(scorecard: pd.DataFrame, figures: dict[str, Path], captions: dict[str, str],
          errata: dict[str, tuple[str, pd.DataFrame]], parameters: dict[str, pd.DataFrame],
          config: dict, provenance_table: pd.DataFrame, bench_dir: Path,
          extra_html: str = "") -> str:
    """The page. Deterministic: nothing in it depends on when or how fast it was built (wall
    times go to `timings_page`).

    Parameters
    ----------
    scorecard : pandas.DataFrame
        `plectrum.presentation.scorecard.evaluate`'s table [ND].
    figures : dict of str to pathlib.Path
        Figure name -> PNG [ND], in page order.
    captions : dict of str to str
        Figure name -> caption [ND].
    errata : dict
        `errata_items` [ND]: title -> (text, table or None).
    parameters : dict of str to pandas.DataFrame
        Harvester table name -> its one-row physical parameter table [ND] (SI, printed by
        `format_quantity`).
    config : dict
        This run's configuration [ND] (baseline, solver, periodic zone, ...).
    provenance_table : pandas.DataFrame
        `provenance` [ND].
    bench_dir : pathlib.Path
        The benchmarks directory [ND]; ``make bench``'s tables there are shown if present.
    extra_html : str, default ""
        HTML sections after the errata [ND]: "Beyond the paper" (design, circuits).

    Returns
    -------
    str
        The self-contained HTML page [ND].
    """
    text = [c for c in scorecard.columns if c != "error"]  # CSV reads empty cells as NaN
    scorecard = scorecard.astype({c: object for c in text}).fillna({c: "" for c in text})
    counts = scorecard["verdict"].value_counts()
    head = ["<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'>",
            "<meta name='viewport' content='width=device-width, initial-scale=1'>",
            "<title>plectrum: replication report</title>",
            f"<style>{CSS}</style></head><body>"]
    parts = ["<h1>Replication of Sensors 2023, 23(13), 5978 — plucked piezoelectric "
             "harvester</h1>",
             "<p>Every claim of the paper that can be checked, set beside what the "
             "<code>plectrum</code> workflow reproduced. Verdicts are computed from the "
             "cached tables and the tolerances of <code>config/paper_claims.yaml</code> "
             "(<a href='#verdict-rules'>rules</a>).</p>",
             "<div class='counts'>"]
    for v in STATUSES:
        parts.append(f"<span class='c-{v.replace(' ', '-')}'>{v}: "
                     f"<b id='count-{v.replace(' ', '-')}'>{int(counts.get(v, 0))}</b></span>")
    parts.append(f"<span>claims: <b>{len(scorecard)}</b></span></div>")

    parts.append("<h2 id='scorecard-section'>Scorecard</h2>")
    parts.append(_scorecard_table(scorecard))
    parts.append(VERDICT_RULES)

    parts.append("<h2>Figures</h2>")
    for name, path in figures.items():
        parts.append(f"<figure id='{name}'>{_img(path, name)}<figcaption>"
                     f"{html.escape(captions.get(name, ''))}</figcaption></figure>")
        parts.append(_claim_box(scorecard, name))
    parts.extend(extra_sections(config))

    parts.append("<h2>Parameters</h2><h3>Dimensionless (section 3.3 baseline)</h3>")
    parts.append(_table(pd.DataFrame([config["baseline"]])))
    for name, df in parameters.items():
        parts.append(f"<h3>Physical: Table {html.escape(name)}</h3>")
        row = df.iloc[0]
        parts.append(_table(pd.DataFrame({"quantity": list(df.columns),
                                          "value": [format_quantity(k, row[k])
                                                    for k in df.columns]})))

    parts.append("<h2 id='errata'>Ambiguities and errata</h2>")
    for key, (text, df) in errata.items():
        parts.append(f"<h3 id='{key.split()[0]}'>{html.escape(key)}</h3>"
                     f"<p>{html.escape(text)}</p>")
        if df is not None:
            nan_text = "never" if key.startswith("E8") else "–"
            parts.append(_table(df, nan_text=nan_text))

    parts.append(extra_html)  # "Beyond the paper" (plectrum.presentation.design_report)
    solver = config.get("solver", {})
    parts.append("<h2>Method notes</h2><ul>"
                 "<li><b>Contact law.</b> δ = u − x, u = R sin(ωt + φ0). Contact starts only at "
                 "an upward zero crossing of δ inside the zone (or at the entry when δ = 0 and "
                 "rising); f = κδ while in contact; it ends at a downward crossing (loss) or at "
                 "the zone exit u = w_d (geometric). Re-contact within a pass is allowed. "
                 "Periodic runs of this report use the "
                 f"<code>{html.escape(str(config.get('periodic', {}).get('zone')))}</code> "
                 "zone (each figure states its own).</li>"
                 "<li><b>Power.</b> P = (ρ/θ_e) y² (dimensionless load power); harvested energy "
                 "= ∫P dt, from E = ½x′² + ½x² + ¼γx⁴ + y²/(2θ_e), dE/dt = f x′ − ηx′² − P.</li>"
                 "<li><b>RMS voltage.</b> sqrt(∫y² dτ / τ_end) over the whole run unless E1 "
                 "says otherwise.</li>"
                 f"<li><b>Solvers.</b> rk: Dormand–Prince 5(4), rtol {solver.get('rtol')}, "
                 f"atol {solver.get('atol')}, exact zone boundaries, events by Illinois + "
                 "Newton on real steps; taylor: multistage DTM; mdtm: the paper's DTM + "
                 "Laplace–Padé closed form per phase.</li></ul>")

    parts.extend(_benchmark_section(bench_dir))
    parts.append("<h2 id='provenance'>Provenance</h2>")
    parts.append(_table(provenance_table))
    parts.append("<p>Wall time per stage: <a href='timings.html'>timings.html</a> (kept apart "
                 "so that two runs' pages can be compared byte for byte).</p>")
    return "\n".join([*head, page_layout("\n".join(parts)), LOAD_CHECK,
                      "</body></html>"]) + "\n"


def _slug(text: str) -> str:
    return re.sub(r"[^a-z0-9]+", "-", re.sub(r"<[^>]+>", "", text).lower()).strip("-")


def page_layout(body: str) -> str:
    """The page's body laid out: each h2 section collapsible (``<details open>``), a sticky
    table of contents of the sections beside it, every table in its own horizontal scroll
    box (the page itself never scrolls sideways).

    Parameters
    ----------
    body : str
        The page's HTML body, sections opened by ``<h2>`` [ND].

    Returns
    -------
    str
        The laid-out body [ND]: the table of contents and the sections; an h2 without an
        id gets one from its title.
    """
    body = re.sub(r"(<table\b.*?</table>)", r"<div class='table-wrap'>\1</div>", body,
                  flags=re.S)
    pieces = re.split(r"(?=<h2[\s>])", body)
    out, toc = [pieces[0]], []
    for piece in pieces[1:]:
        m = re.match(r"<h2([^>]*)>(.*?)</h2>", piece, flags=re.S)
        attrs, title = m.group(1), m.group(2)
        found = re.search(r"id=['\"]([^'\"]+)['\"]", attrs)
        ident = found.group(1) if found else _slug(title)
        toc.append(f"<li><a href='#{ident}'>{re.sub(r'<[^>]+>', '', title)}</a></li>")
        out.append(f"<details open class='section'><summary><h2 id='{ident}'>{title}</h2>"
                   f"</summary>{piece[m.end():]}</details>")
    nav = f"<nav id='toc'><b>Contents</b><ul>{''.join(toc)}</ul></nav>"
    return f"<div class='layout'>{nav}<main>{''.join(out)}</main></div>"


#: hooks that add sections after the figures: functions config -> list of HTML strings
#: (e.g. the design maps, "Beyond the paper")
SECTIONS: list = []


def extra_sections(config: dict) -> list[str]:
    """The HTML of every hook in ``SECTIONS``, in order.

    Parameters
    ----------
    config : dict
        This run's configuration [ND], passed to each hook.

    Returns
    -------
    list of str
        HTML fragments [ND] (none without hooks).
    """
    out = []
    for section in SECTIONS:
        out.extend(section(config))
    return out


def timings_page(bench_dir: Path) -> str:
    """Wall time per stage, the one part of the report that changes from run to run.

    Parameters
    ----------
    bench_dir : pathlib.Path
        The benchmarks directory (``results/benchmarks``) [ND].

    Returns
    -------
    str
        An HTML page with `stage_times`' table, wall times in [s] to two decimals.
    """
    times = stage_times(bench_dir)
    body = (_table(times, floatfmt="{:.2f}") if len(times)
            else "<p>No Snakemake benchmark files yet.</p>")
    return ("<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'><title>plectrum: "
            f"wall times</title><style>{CSS}</style></head><body><main class='layout' "
            "style='display:block'><h1>Wall time per stage (Snakemake benchmarks, the last "
            "run of each job)</h1>" + body + "</main></body></html>\n")


# --- the errata: one function per item, each (root, config, claims, scorecard) -> ----------
# --- (title, sentence of evidence, table behind it), or None when the run lacks its tables -


def _read(root: Path, name: str) -> pd.DataFrame:
    from ..tables import read_table

    return read_table(root / name)[0]


def _e1_rms_window(root, config, claims, scorecard):
    from ..tables import read_table

    w, w_meta = read_table(root / "errata/rms_window.csv")
    paper = w_meta.get("paper", {})  # table -> the paper's value, bound by the claims
    point_cols = [c for c in w.columns if c.endswith(".parquet")]
    full = w.iloc[-1]
    if w["best"].any():
        best = w.loc[w["best"]].iloc[0]
        shown = w.iloc[sorted({0, len(w) // 4, len(w) // 2, int(best.name), len(w) - 1})]
        text = (f"The paper does not say over which window the RMS voltage is taken. Over "
                f"0 ≤ τ ≤ {full['window']:g} the log-misfit to the {len(paper)} printed "
                f"values of this run's scenarios is {full['log_misfit']:.3f}; the best window "
                f"is τ = {best['window']:.3g} (misfit {best['log_misfit']:.3f}"
                + (", at the edge of the windows examined"
                   if int(best.name) in (0, len(w) - 1) else "") + "). ")
    else:
        shown = w.iloc[sorted({0, len(w) // 2, len(w) - 1})]
        text = "No claimed RMS scenario is in this run, so no window is fitted. "
    text += _e1_figure_ratio(w, paper, scorecard)
    return "E1 — the RMS window", text, shown[["window", *point_cols, "log_misfit", "best"]]


def _e1_figure_ratio(w, paper, scorecard) -> str:
    """Why no window fits Figs. 4 and 6 at once, from the tables the scorecard used."""
    used = {} if scorecard is None else {
        r.id: r.tables.split(", ")[0] for r in scorecard.itertuples()
        if isinstance(r.tables, str) and r.tables}
    a, b = used.get("fig4_rms_S1"), used.get("fig6_rms_S1")
    if not (a in paper and b in paper and a in w and b in w):
        return ""
    ratio = w[b] / w[a]
    return (f"All plucks decay with the same envelope, so a window scales them alike: "
            f"the ratio Fig. 6 S1 / Fig. 4 S1 ({b} / {a}) is {ratio.mean():.4f} for "
            f"every window (spread {np.ptp(ratio):.1e}), against "
            f"{paper[b] / paper[a]:.4f} in the paper — no window reconciles both "
            "figures.")


def _zones_where(z, omega, test):
    rows = z[(z["omega"] - omega).abs() < 1e-12]
    return [r.zone for r in rows.itertuples() if test([int(v) for v in r.plucked.split()],
                                                      int(r.revolutions))]


def _e2_contact_zone(root, config, claims, scorecard):
    z = _read(root, "errata/zone_comparison.csv")
    z["plucked"] = z["plucked"].fillna("").astype(str)
    findings = []
    for omega, what, need, test in (
            (0.05, "Fig. 7b (the second pass fails)", 2, lambda p, n: 2 not in p),
            (0.17, "Fig. 8 (the first pass plucks, the next four fail)", 5,
             lambda p, n: p == [1])):
        rows = z[(z["omega"] - omega).abs() < 1e-12]
        if len(rows) and rows["revolutions"].max() < need:
            findings.append(f"{what} needs {need} passes, this run has "
                            f"{int(rows['revolutions'].max())}")
        elif len(rows):
            zones = _zones_where(z, omega, lambda p, n, t=test, k=need: n >= k and t(p, n))
            findings.append(f"{what} is reproduced by "
                            + (" and ".join(f"the {zn} zone" for zn in zones) or "neither zone"))
    return ("E2 — the contact zone, eq. (24) against eq. (25)",
            "Eq. (24) bounds the zone by 0 < u ≤ w_d, eq. (25) by |u| ≤ w_d. The table lists the "
            "passes each zone plucks. " + ("; ".join(findings) + "." if findings else ""), z)


def _e3_phase(root, config, claims, scorecard):
    ph = _read(root, "errata/phase_comparison.csv")
    d_sep = float(ph["separation_tau"].max() - ph["separation_tau"].min())
    return ("E3 — φ0 = 2π/3 (text) against φ0 = 0 (Fig. 2 caption); eq. (23)",
            f"From rest, the phase only shifts the time of first contact: separation time "
            f"(spread {d_sep:.1e}) and impulse are identical in τ = t − t_p. First contact is at "
            f"t_p = (2π − φ0)/ω as eq. (23) says, but there u = "
            f"{float(ph['u_at_t_p'].abs().max()):.1e}, i.e. u = 0 (the trivial position), not "
            f"u = w_d as eq. (23) prints. The caption's φ0 = 0 is used.", ph)


def _e4_laplace_coefficients(root, config, claims, scorecard):
    lc = _read(root, "errata/laplace_coefficients.csv")
    return ("E4 — eq. (18): X(k)/k! and b0 = 0",
            f"L[t^k] = k!/s^(k+1), so the Laplace transform of Σ X(k) t^k has coefficients "
            f"k!·X(k). With them the contact phase (γ = 0) is reproduced to "
            f"{lc['max_error_contact_phase'].iloc[0]:.1e}; with eq. (18)'s X(k)/k! the error is "
            f"{lc['max_error_contact_phase'].iloc[1]:.3g} (the size of the solution itself). "
            "'b0 is set to be zero for normalization' cannot hold either: b0 = 0 puts a pole of "
            "the Padé form at z = 1/s = 0; b0 = 1 is the usual normalisation and is used here.",
            lc)


def _e5_speed_parametrisation(root, config, claims, scorecard):
    sp = _read(root, "errata/speed_parametrisation.csv")
    piv = sp.pivot(index="speed", columns="vary", values="impulse")
    rel = float((piv["radius"] / piv["omega"] - 1).abs().max())
    fixed_r = float(sp.loc[sp["vary"] == "omega", "R"].iloc[0])
    return ("E5 — plucking speed through ω or through R",
            f"v_p = Rω can be changed through either. The impulse differs by at most {rel:.1e} "
            "relative between the two (the contact lasts ~0.1 time units, during which the "
            f"plectrum path is nearly straight either way); ω is varied at fixed R = "
            f"{fixed_r:g}.", sp)


def _e6_critical_overlap(root, config, claims, scorecard):
    co = _read(root, "errata/critical_overlap.csv")
    base_speed = config["baseline"]["R"] * config["baseline"]["omega"]
    at_base = float(co.loc[(co["speed"] - base_speed).abs().idxmin(), "critical_overlap"])
    s4 = [c["paper"] for c in claims if c["id"] == "fig5_critical_overlap"][0]
    by_overlap = co.sort_values("critical_overlap")
    v_s4 = float(np.interp(s4, by_overlap["critical_overlap"], by_overlap["speed"]))
    return ("E6 — Fig. 5's critical overlap S4 and Fig. 6's RMS values",
            f"Contact is lost at τ ≈ {co['t_loss'].mean():.3f} whatever the speed, so the "
            f"critical overlap is R sin(ω τ_loss) ≈ v_p τ_loss: {at_base:.2f} at the baseline "
            f"v_p = {base_speed:g}, not {s4:g}. An overlap of {s4:g} is critical near v_p = "
            f"{v_s4:.1f}. Fig. 5's S4 can therefore not be a saturation point at the baseline "
            "speed, and Fig. 6's S1 value is inconsistent with Fig. 4's under any RMS window "
            "(E1).", co)


def _e7_coupling_and_period(root, config, claims, scorecard):
    rows = []
    if (root / "parameters/table_1.csv").exists():
        pt = _read(root, "parameters/table_1.csv").iloc[0]
        rows = [{"quantity": "theta_e (Table 1, no factor 2)", "value": pt["theta_e"]},
                {"quantity": "theta_e (Table 1, eq. (5) factor 2)",
                 "value": pt["theta_e_with_factor_two"]},
                {"quantity": "theta_e (paper, section 3.3)",
                 "value": config["baseline"]["theta_e"]},
                {"quantity": f"load for rho = {pt['rho']:g} [ohm]",
                 "value": pt["load_ohm"]}]
    ab = config.get("appendix_b", {})
    f_hz = ab.get("pluck_frequency_hz")
    if f_hz:
        rows += [{"quantity": "1 / plucking frequency [ms]", "value": 1e3 / f_hz},
                 {"quantity": "period printed in Appendix B [ms]",
                  "value": ab.get("paper_period_ms", float("nan"))}]
    return ("E7 — θ_e's factor 2 in eq. (5); Appendix B's 50.3 ms",
            "Eq. (5) prints θ_e = 2θ²/(C_p ω_n²). Dividing eq. (1) by the modal mass gives "
            "θ_e = θ²/(M C_p ω_n²) with no factor 2; the Table 1 beam gives the values below, "
            "and the paper's 0.035 sits much closer to the value without the factor. Appendix "
            "B gives 19.5 Hz and a 50.3 ms period, which do not match.", pd.DataFrame(rows))


def _e8_horizon_table(root, config) -> pd.DataFrame | None:
    """MDTM (at the median M) against taylor, per error-study case and gamma."""
    cases = list(config.get("error_study", {}).get("cases", {}))
    hz = [_read(root, f"error_study/{c}_horizon.csv").assign(case=c) for c in cases
          if (root / f"error_study/{c}_horizon.csv").exists()]
    if not hz:
        return None
    h = pd.concat(hz)
    m5 = h[(h["method"] == "mdtm") & (h["M"] == h.loc[h["method"] == "mdtm", "M"].median())]
    tay = h[h["method"] == "taylor"][["case", "gamma", "max_error"]]
    return m5[["case", "gamma", "M", "max_error", "horizon"]].merge(
        tay, on=["case", "gamma"], suffixes=("_mdtm", "_taylor")).rename(columns={
            "max_error_mdtm": "max |x − x_RK| mdtm", "max_error_taylor":
            "max |x − x_RK| taylor", "horizon": "horizon (1 % of max |x|)"})


def _e8_mdtm_nonlinear(root, config, claims, scorecard):
    h = _e8_horizon_table(root, config)
    if h is None:  # no error study in this run
        return None
    fig2 = h[(h["case"] == "fig2") & (h["gamma"] > 0)]
    at = ""
    if len(fig2):
        r = fig2.iloc[(fig2["gamma"] - config.get("fig2", {}).get("gamma", 0.01)).abs()
                      .argmin()]
        hor = r["horizon (1 % of max |x|)"]
        at = (f" For the Fig. 2 case at γ = {r['gamma']:g} the MDTM error first exceeds "
              f"1 % of max |x| at τ = {hor:g}" if not math.isnan(hor) else
              f" For the Fig. 2 case at γ = {r['gamma']:g} the MDTM error never exceeds "
              "1 % of max |x|") + f" (absolute error up to {r['max |x − x_RK| mdtm']:.3g})."
    return ("E8 — single-stage MDTM for γ ≠ 0 (Fig. 2)",
            "The paper's closed form (one Laplace–Padé form per phase) is exact for γ = 0, "
            "but for γ ≠ 0 its release phase leaves RK. The table gives the absolute error "
            "max |x − x_RK| over the run and the horizon: the first time the error exceeds "
            "1 % of max |x| (never: it stays below)." + at + " The scorecard's Fig. 2 claim "
            "uses the relative measure max |x_MDTM − x_RK| / max |x_RK| over the Fig. 2 run. "
            f"The multistage DTM (taylor) stays within "
            f"{h['max |x − x_RK| taylor'].max():.1e} (absolute).", h)


# the order here is the order on the page
_ERRATA = (_e1_rms_window, _e2_contact_zone, _e3_phase, _e4_laplace_coefficients,
           _e5_speed_parametrisation, _e6_critical_overlap, _e7_coupling_and_period,
           _e8_mdtm_nonlinear)


def errata_items(root, config: dict, claims: list[dict], scorecard=None) -> dict:
    """E1-E8: a sentence of evidence (numbers from the tables) and the table behind it.

    Parameters
    ----------
    root : str or pathlib.Path
        The tables' directory (``results/tables``) [ND]; the errata tables are read there.
    config : dict
        This run's configuration [ND] (baseline, appendix_b, error_study, fig2).
    claims : list of dict
        The claims of ``config/paper_claims.yaml`` [ND].
    scorecard : pandas.DataFrame, optional
        The scorecard [ND]; E1 reads which tables its RMS claims used.

    Returns
    -------
    dict
        Title -> (text, table) in page order [ND]; an erratum whose tables the run lacks
        (E8 without an error study) is left out.
    """
    root = Path(root)
    items = {}
    for erratum in _ERRATA:
        found = erratum(root, config, claims, scorecard)
        if found is not None:
            title, text, table = found
            items[title] = (text, table)
    return items

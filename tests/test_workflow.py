"""The Snakemake workflow: the dry run knows every figure target."""

import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def _registry():
    """The workflow's figure registry (config/figures.yaml): the targets come from there."""
    import yaml

    return yaml.safe_load((ROOT / "config/figures.yaml").read_text())["figures"]


FIGURES = list(_registry())

pytestmark = pytest.mark.skipif(shutil.which("snakemake") is None and
                                not (Path(sys.executable).parent / "snakemake").exists(),
                                reason="snakemake not installed (pip install -e '.[workflow]')")


def _snakemake(*args, cwd=ROOT):
    exe = shutil.which("snakemake") or str(Path(sys.executable).parent / "snakemake")
    return subprocess.run([exe, *args], cwd=cwd, capture_output=True, text=True, timeout=600)


def test_every_registered_figure_is_a_target_rule():
    out = _snakemake("--list-target-rules")
    assert out.returncode == 0, out.stderr[-2000:]
    rules = set(out.stdout.split())
    for fig in FIGURES:
        assert {fig, f"plot_{fig}"} <= rules, fig


@pytest.mark.parametrize("target", FIGURES)
def test_dry_run_lists_figure_target(target, tmp_path):
    out = _snakemake(target, "-n", "--directory", str(tmp_path), "--snakefile",
                     str(ROOT / "Snakefile"), "--configfile", str(ROOT / "config/config.yaml"))
    assert out.returncode == 0, out.stderr[-2000:]
    assert f"results/figures/{target}.png" in out.stdout


def test_config_override_is_validated(tmp_path):
    out = _snakemake("fig8", "-n", "--directory", str(tmp_path), "--snakefile",
                     str(ROOT / "Snakefile"), "--configfile", str(ROOT / "config/config.yaml"),
                     "--config", "periodic={zone: sideways}")
    assert out.returncode != 0
    assert "sideways" in out.stdout + out.stderr


def test_device_file_override_is_validated_and_runs_the_device_study(tmp_path):
    """`snakemake design --config harvester=FILE`: a bad file stops the run naming the file's
    field; a good one (outside the checkout) becomes the design_device job's input."""
    import yaml

    data = yaml.safe_load((ROOT / "config/harvesters/pzt5h_bimorph.yaml").read_text())
    data["piezo"]["density_kg_m3"] = -1.0
    bad = tmp_path / "mine.yaml"
    bad.write_text(yaml.safe_dump(data))
    common = ["-n", "--directory", str(tmp_path), "--snakefile", str(ROOT / "Snakefile"),
              "--configfile", str(ROOT / "config/config.yaml")]
    out = _snakemake("design", *common, "--config", f"harvester={bad}")
    assert out.returncode != 0
    assert "mine.yaml.piezo.density_kg_m3" in out.stdout + out.stderr
    data["piezo"]["density_kg_m3"] = 7800.0
    good = tmp_path / "good.yaml"
    good.write_text(yaml.safe_dump(data))
    out = _snakemake("design", *common, "--config", f"harvester={good}")
    assert out.returncode == 0, out.stderr[-2000:]
    assert "rule design_device:" in out.stdout and str(good) in out.stdout


def _dry_run_jobs(*args, env=None, cwd=ROOT):
    """(rule names, warm-up families) of the jobs a dry run would run."""
    import os
    import re

    exe = shutil.which("snakemake") or str(Path(sys.executable).parent / "snakemake")
    out = subprocess.run([exe, "-n", *args], cwd=cwd, capture_output=True, text=True,
                         timeout=600, env=env or dict(os.environ))
    assert out.returncode == 0, out.stderr[-2000:]
    rules = set(re.findall(r"^(?:local)?rule (\w+):", out.stdout, re.M))
    families = set(re.findall(r"wildcards: family=(\w+)", out.stdout))
    return rules, families


@pytest.mark.parametrize(("target", "families"), [
    ("fig3", {"rk"}), ("fig8", {"rk"}), ("fig2", {"rk", "mdtm", "taylor"}),
    ("design", {"batch_exact", "batch_taylor", "exact", "sweep_exact", "taylor"}),
    ("circuits", {"batch_exact", "batch_taylor", "taylor"}),
    ("modes", {"batch_exact", "batch_taylor", "taylor"})])
def test_a_target_warms_only_the_kernels_its_jobs_call(target, families, tmp_path):
    """One warm-up job per kernel family, each a dependency of the rules that call it: a
    fresh clone's `snakemake fig3` compiles the rk kernels only."""
    _, warmed = _dry_run_jobs(target, "--directory", str(tmp_path), "--snakefile",
                              str(ROOT / "Snakefile"), "--configfile",
                              str(ROOT / "config/config.yaml"))
    assert warmed == families


SERIES_COLUMNS = ["t", "x", "v", "y", "u", "force", "power", "impulse", "harvested_energy"]
SWEEP_COLUMNS = ["speed", "w_d", "separation_time", "contact_end", "impulse",
                 "max_contact_force", "release_x", "release_v", "release_y", "rms_voltage",
                 "harvested_energy"]
PASS_COLUMNS = ["pass", "zone_entry", "zone_exit", "plucked", "n_contacts", "contact_start",
                "separation_time", "contact_end", "impulse", "max_contact_force",
                "pass_harvested_energy", "beam_work", "plectrum_work", "entry_delta"]


@pytest.fixture(scope="module")
def small_run(tmp_path_factory):
    """The whole workflow on .test/config.yaml (coarse sweeps, short runs)."""
    work = tmp_path_factory.mktemp("workflow")
    common = ["--directory", str(work), "--snakefile", str(ROOT / "Snakefile"),
              "--configfile", str(ROOT / ".test/config.yaml")]
    out = _snakemake("--cores", "2", *common)
    assert out.returncode == 0, out.stderr[-3000:]
    # the run ends by saying where the report it built is
    assert f"plectrum: the report is at {work / 'results/report/index.html'}" in \
        out.stdout + out.stderr
    return work, common


def test_small_run_produces_every_figure_and_table(small_run):
    from plectrum.tables import read_table

    work, _ = small_run
    for fig in FIGURES:
        for ext in ("png", "pdf"):
            assert (work / f"results/figures/{fig}.{ext}").stat().st_size > 1000
    for path in sorted((work / "results/tables").rglob("*.parquet")):
        if {"error_study", "figA1", "contact", "design", "modes"} & set(path.parts):
            continue  # not time series (design maps: tests/test_design.py; modes: below)
        df, meta = read_table(path)
        if "circuits" in path.parts:  # the capacitor's charging, an SI series
            assert list(df.columns) == ["t_s", "storage_voltage_v", "stored_energy_uj",
                                        "piezo_voltage_v"], path
            assert {"params", "method", "summary"} <= set(meta), path
            continue
        assert list(df.columns) == SERIES_COLUMNS, path
        assert {"params", "method", "summary"} <= set(meta), path
    for fig in ("fig3", "fig5"):
        df, meta = read_table(work / f"results/tables/{fig}/sweep.csv")
        assert list(df.columns) == SWEEP_COLUMNS and len(df) == 6
        assert meta["params"]["kappa"] == 316.23
    for case in ("a", "b", "fig8"):
        df, _ = read_table(work / f"results/tables/periodic/{case}_passes.csv")
        assert list(df.columns) == PASS_COLUMNS
    from plectrum.design import modes_study

    modes = work / "results/tables/modes"
    conv, meta = read_table(modes / "convergence.csv")
    assert list(conv.columns) == list(modes_study.MODE_CONVERGENCE_COLUMNS)
    assert list(conv["modes"]) == list(range(1, 10)) and meta["harvester"] == "PZT-5H bimorph"
    series, _ = read_table(modes / "pluck_series.parquet")
    assert sorted(series["modes"].unique()) == [1, 2, 4]
    maps, _ = read_table(modes / "maps.parquet")
    assert sorted(maps["modes"].unique()) == [1, 2] and len(maps) == 12
    page = (work / "results/report/index.html").read_text()
    assert "Beyond the paper: more than one beam mode" in page


# "Not applicable" cells, by definition, not numerics: the contact times of a pass that did
# not pluck, the usable horizon of a method that never leaves the 1 % band, and the numeric
# error of a claim that is a statement (its verdict is true/false) or was not evaluated.
NOT_APPLICABLE = [("*_passes.csv", "contact_start"), ("*_passes.csv", "separation_time"),
                  ("*_passes.csv", "contact_end"), ("figA1/passes.csv", "contact_start"),
                  ("figA1/passes.csv", "separation_time"), ("figA1/passes.csv", "contact_end"),
                  ("*_horizon.csv", "horizon"),
                  ("scorecard.csv", "error")]


def test_no_table_holds_nan_or_inf(small_run, nonfinite_cells):
    work, _ = small_run
    assert nonfinite_cells(work / "results", allow=NOT_APPLICABLE) == []


def test_rerun_does_nothing_and_report_builds(small_run):
    work, common = small_run
    out = _snakemake("-n", *common)
    assert out.returncode == 0
    assert "Nothing to be done" in out.stdout + out.stderr
    assert "the report is at" not in out.stdout + out.stderr  # nothing built, nothing said
    out = _snakemake(*common, "--report", str(work / "report.html"))
    assert out.returncode == 0, out.stderr[-2000:]
    html = (work / "report.html").read_text()
    assert "fig3.png" in html


def test_no_job_records_an_absolute_path_of_the_checkout(small_run):
    """Snakemake reruns a job whose recorded inputs or params changed: a path of the
    checkout recorded absolute (config/paper_claims.yaml was) makes a finished workflow
    copied to another folder run again. Every recorded path is relative."""
    import json
    import re

    work, _ = small_run
    records = list((work / ".snakemake" / "metadata").iterdir())
    assert records
    # an absolute path starts a string; a relative one may pass through the same folders
    absolute = re.compile(rf"(^|[^.\w])({re.escape(str(ROOT))}|{re.escape(str(work))})")
    for path in records:
        record = json.loads(path.read_text())
        text = json.dumps({k: record.get(k) for k in ("input", "params", "log")})
        assert not absolute.search(text), (record.get("rule"), text)


def test_figures_are_byte_reproducible(small_run):
    work, common = small_run
    before = {p.name: p.read_bytes() for p in (work / "results/figures").iterdir()}
    page = (work / "results/report/index.html").read_bytes()
    out = _snakemake("--cores", "2", *common, "--forcerun", "plot_fig3", "plot_fig8", "report")
    assert out.returncode == 0, out.stderr[-2000:]
    for name in ("fig3.png", "fig3.pdf", "fig3.rst", "fig8.png", "fig8.pdf", "fig8.rst"):
        assert (work / "results/figures" / name).read_bytes() == before[name], name
    # the page has no wall time in it (timings.html has): two runs' pages are identical
    assert (work / "results/report/index.html").read_bytes() == page


def test_figures_fit_print(small_run):
    """PNGs at >= 200 dpi: at least 1500 pixels across for the wide figures."""
    import struct

    work, _ = small_run
    for fig in FIGURES:
        head = (work / f"results/figures/{fig}.png").read_bytes()[:24]
        width = struct.unpack(">I", head[16:20])[0]
        assert width >= 1500, (fig, width)


def test_lint_reports_only_conda_advice():
    out = _snakemake("--lint")
    text = out.stdout + out.stderr
    lints = {line.strip() for line in text.splitlines() if line.strip().startswith("* ")}
    assert lints <= {"* Specify a conda environment or container for each rule.:"}, lints


def _chromium():
    import os

    exe = shutil.which("chromium") or shutil.which("chromium-browser")
    if exe is None:
        if os.environ.get("CI"):
            pytest.fail("CI must install chromium (.ci/run does)")
        pytest.skip("chromium not installed (apt-get install chromium)")
    return exe


def _render(page, tmp_path, width):
    """The page's DOM after load in headless Chromium at a ``width`` px wide window, and the
    data attributes its load check (report.LOAD_CHECK) set on the body."""
    import re

    out = subprocess.run(
        [_chromium(), "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
         "--no-first-run", "--disable-background-networking", "--disable-component-update",
         "--disable-sync", f"--user-data-dir={tmp_path / f'profile-{width}'}",
         f"--window-size={width},900", "--virtual-time-budget=20000", "--dump-dom",
         page.as_uri()],
        capture_output=True, text=True, timeout=180)
    assert out.returncode == 0, out.stderr[-2000:]
    body = re.search(r"<body([^>]*)>", out.stdout).group(1)
    return out.stdout, dict(re.findall(r'data-([\w-]+)="([^"]*)"', body))


@pytest.mark.parametrize("width", [1024, 1440])
def test_report_layout_fits_the_window(small_run, tmp_path, width):
    """At 1024 and 1440 px nothing reaches past the viewport (wide tables scroll inside their
    own box), the page does not scroll sideways, and the table of contents lists every
    section, each collapsible."""
    import re

    work, _ = small_run
    page = work / "results/report/index.html"
    dom, attrs = _render(page, tmp_path, width)
    assert int(attrs["viewport-width"]) <= width
    assert int(attrs["viewport-width"]) > 0.9 * width  # the window size took effect
    assert attrs["page-overflow"] == "0", attrs
    assert attrs["overflowing"] == "0", attrs
    sections = re.findall(r"<details open=\"\" class=\"section\"><summary><h2 id=\"([^\"]+)\"",
                          dom)
    toc = re.findall(r'<nav id="toc">.*?</nav>', dom, flags=re.S)[0]
    assert len(sections) >= 6 and sections == re.findall(r'href="#([^"]+)"', toc)


def test_report_page_in_headless_chromium(small_run, tmp_path):
    """The page loads, every image decodes, the scorecard has one row per claim."""
    import re

    import yaml

    work, _ = small_run
    page = work / "results/report/index.html"
    assert page.exists()
    dom, attrs = _render(page, tmp_path, 1280)
    claims = yaml.safe_load((ROOT / "config/paper_claims.yaml").read_text())["claims"]
    beyond = [*(work / "results/figures").glob("design_*.png"),  # "Beyond the paper"
              *(work / "results/figures").glob("circuits_*.png"),
              *(work / "results/figures").glob("modes_*.png")]
    assert int(attrs["images-total"]) == len(FIGURES) + len(beyond)
    assert attrs["images-loaded"] == attrs["images-total"]
    assert int(attrs["scorecard-rows"]) == len(claims)
    text = re.sub(r"<(script|style)\b.*?</\1>", " ", dom, flags=re.S)
    text = re.sub(r"<[^>]+>", " ", text)  # the text a reader sees (no image data, no tags)
    for word in ("ERROR", "NaN", "Undefined substitution"):
        assert word not in text, word
    assert not re.search(r"\binf\b", text)


def test_failed_claims_have_reasons_and_errata_resolve(small_run):
    """Every errata reference of the claims file is a section of the page, and every
    'not reproduced' row carries a reason (the small config fails more claims than the full
    run: two revolutions cannot show Fig. 7b's pattern)."""
    import yaml

    from plectrum.tables import read_table

    work, _ = small_run
    sc, _ = read_table(work / "results/tables/scorecard.csv")
    html = (work / "results/report/index.html").read_text()
    for row in sc[sc["verdict"] != "reproduced"].itertuples():
        assert isinstance(row.reason, str) and len(row.reason) > 10, row.id
    assert set(sc["verdict"]) <= {"reproduced", "explained", "not reproduced",
                                  "not evaluated"}
    claims = yaml.safe_load((ROOT / "config/paper_claims.yaml").read_text())["claims"]
    for c in claims:
        if "failure" in c:
            assert c.get("errata"), c["id"]
        for ref in str(c.get("errata", "")).split(","):
            if ref.strip():
                assert f"id='{ref.strip()}'" in html, (c["id"], ref)


def test_report_page_is_deterministic_and_paths_are_relative(small_run):
    """The page keeps wall times apart (timings.html); no absolute path leaks into the
    scorecard's sidecar or the page."""
    work, _ = small_run
    page = (work / "results/report/index.html").read_text()
    assert "timings.html" in page and "wall_s" not in page
    assert (work / "results/report/timings.html").exists()
    meta = (work / "results/tables/scorecard.csv.meta.json").read_text()
    for text in (page, meta):
        assert str(ROOT) not in text and str(work) not in text
    assert "--configfile" in page and ".test/config.yaml" in page


@pytest.fixture(scope="module")
def edited_run(small_run, tmp_path_factory):
    """A copy of the small run with an edited scenario list and another contact zone."""
    work, _ = small_run
    copy = tmp_path_factory.mktemp("edited") / "work"
    shutil.copytree(work, copy, symlinks=True)
    # the edited list as a second config file (--config parses numbers in lists as strings)
    (copy / "edited.yaml").write_text("fig3: {speeds: [10.0, 20.0, 28.0, 36.0, 50.0]}\n")
    common = ["--directory", str(copy), "--snakefile", str(ROOT / "Snakefile"),
              "--configfile", str(ROOT / ".test/config.yaml"), str(copy / "edited.yaml")]
    out = _snakemake("results/report/index.html", "--cores", "2", *common, "--config",
                     "periodic={zone: symmetric}")
    assert out.returncode == 0, out.stderr[-3000:]
    return copy


def test_edited_scenarios_give_no_verdict_on_mismatched_tables(edited_run):
    from plectrum.tables import read_table

    sc, _ = read_table(edited_run / "results/tables/scorecard.csv")
    sc = sc.set_index("id")
    for cid in ("fig4_rms_S1", "fig4_rms_S3", "fig4_rms_S4", "fig4_S3_largest"):
        assert sc.loc[cid, "verdict"] == "not evaluated", cid
        assert "scenario not in this run" in sc.loc[cid, "reason"]
    page = (edited_run / "results/report/index.html").read_text()
    assert "fig3.speeds" in page and "edited.yaml (outside the repository)" in page
    assert "periodic={&quot;zone&quot;: &quot;symmetric&quot;}" in page


def test_zone_override_reaches_the_fig8_caption_and_annotation(edited_run):
    from plectrum.presentation import plotting

    rev = plotting.load(edited_run / "results/tables/periodic/fig8_passes.csv")
    series = plotting.load(edited_run / "results/tables/periodic/fig8.parquet")
    assert series.attrs["meta"]["zone"] == "symmetric"
    caption = (edited_run / "results/figures/fig8.rst").read_text()
    assert "symmetric zone" in caption and "rising" not in caption
    assert plotting.describe_passes(rev) in caption
    fig, facts = plotting.FIGURES["periodic"]([series], [rev])
    texts = [t.get_text() for ax in fig.axes for t in ax.texts + [ax.title]]
    texts += [t.get_text() for ax in fig.axes if ax.get_legend()
              for t in ax.get_legend().get_texts()]
    assert any("symmetric zone" in t for t in texts)
    assert any("-w_d" in t for t in texts)  # the zone band's lower boundary is marked
    page = (edited_run / "results/report/index.html").read_text()
    assert caption.strip() in page


def _edited_package(tmp_path, module):
    """A copy of the plectrum package with one module's source changed (a comment), to be
    imported by the workflow through PYTHONPATH."""
    import os

    pkg = tmp_path / "pkg"
    shutil.copytree(ROOT / "src/plectrum", pkg / "plectrum",
                    ignore=shutil.ignore_patterns("__pycache__"))
    path = pkg / "plectrum" / f"{module.replace('.', '/')}.py"
    path.write_text(path.read_text() + "\n# restyled\n")
    return {**os.environ, "PYTHONPATH": str(pkg)}


SIMULATIONS = {"fig2_pluck", "pluck_point", "sweep", "periodic", "error_study", "errata",
               "appendix_b", "design_chunk", "design_studies", "design_sensitivity",
               "design_optimum", "numba_warmup"}


@pytest.mark.parametrize(("module", "reruns_simulations"),
                         [("presentation.design_plots", False),
                          ("presentation.design_report", False),
                          ("presentation.plotting", False), ("kernels.exact", True),
                          ("design.maps", True)])
def test_editing_a_presentation_module_reruns_no_simulation(small_run, tmp_path, module,
                                                            reruns_simulations):
    """Restyling a figure (or the design report) reruns figure and report jobs only: every
    module under plectrum/presentation/ is presentation by its folder. Editing a kernel or a
    design module (the controls) reruns the simulations."""
    work, common = small_run
    rules, _ = _dry_run_jobs(*common, env=_edited_package(tmp_path, module))
    assert rules, "the edit triggered nothing"
    assert bool(rules & SIMULATIONS) == reruns_simulations, sorted(rules)

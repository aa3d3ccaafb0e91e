"""The report page: scorecard, figures with captions and claims, parameters, errata."""

import sys
from pathlib import Path

import yaml

from plectrum import report
from plectrum.tables import read_table

sm = snakemake  # noqa: F821
sys.stderr = open(sm.log[0], "w")
claims = yaml.safe_load(open(sm.input.claims))["claims"]
scorecard, _ = read_table(sm.input.scorecard)
figures = {Path(f).stem: Path(f) for f in sm.input.figures}
captions = {}
for name in figures:
    rst = Path(sm.params.captions) / f"{name}.rst"
    captions[name] = " ".join(rst.read_text().split()) if rst.exists() else ""
parameters = {Path(f).stem.replace("table_", ""): read_table(f)[0] for f in sm.input.parameters}
root = Path(sm.input.scorecard).parent  # results/tables
page = report.build(scorecard, claims, figures, captions,
                    report.errata_items(root, sm.params.config, claims), parameters,
                    sm.params.config, Path.cwd(), root.parent / "benchmarks",
                    extra_html=Path(sm.input.design).read_text() if "design" in sm.input.keys()
                    else "")
Path(sm.output[0]).parent.mkdir(parents=True, exist_ok=True)
Path(sm.output[0]).write_text(page)

"""The report page: scorecard, figures with captions and claims, parameters, errata; the wall
times on a page of their own."""

import sys
from pathlib import Path

import yaml

from plectrum.presentation import report
from plectrum.tables import read_table

sm = snakemake  # noqa: F821
sys.stderr = open(sm.log[0], "w")
claims = yaml.safe_load(open(sm.input.claims))["claims"]
scorecard, _ = read_table(sm.input.scorecard)
figures = {Path(f).stem: Path(f) for f in sm.input.figures}
captions = {Path(f).stem: " ".join(Path(f).read_text().split()) for f in sm.input.captions}
parameters = {Path(f).stem.replace("table_", ""): read_table(f)[0] for f in sm.input.parameters}
root = Path(sm.input.scorecard).parent  # results/tables
source = Path(sm.input.claims).parent  # inside the repository: provenance asks git there
provenance = report.provenance(sm.params.config, source, sm.params.overrides,
                               sm.params.configfiles)
page = report.build(scorecard, figures, captions,
                    report.errata_items(root, sm.params.config, claims, scorecard), parameters,
                    sm.params.config, provenance, root.parent / "benchmarks",
                    extra_html="\n".join(Path(sm.input[k]).read_text()
                                          for k in ("design", "circuits", "modes")
                                          if k in sm.input.keys()))
Path(sm.output.page).parent.mkdir(parents=True, exist_ok=True)
Path(sm.output.page).write_text(page)
Path(sm.output.timings).write_text(report.timings_page(root.parent / "benchmarks"))

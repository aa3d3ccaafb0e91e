"""The report's circuit section as an HTML fragment (numbers from the tables)."""

import sys
from pathlib import Path

from plectrum.presentation import circuit_report
from plectrum.tables import read_table

sm = snakemake  # noqa: F821
sys.stderr = open(sm.log[0], "w")
figures = {Path(f).stem: Path(f) for f in sm.input.figures}
captions = {}
for name in figures:
    rst = Path(sm.params.captions) / f"{name}.rst"
    captions[name] = " ".join(rst.read_text().split()) if rst.exists() else ""
_, charging_meta = read_table(sm.input.charging)
page = circuit_report.section_html(
    read_table(sm.input.compare)[0], read_table(sm.input.baseline_voltages)[0],
    read_table(sm.input.speeds)[0], read_table(sm.input.gain)[0], charging_meta,
    sm.params.base, figures, captions)
Path(sm.output[0]).parent.mkdir(parents=True, exist_ok=True)
Path(sm.output[0]).write_text(page)

"""The report's modes section as an HTML fragment (numbers and captions from the tables)."""

import sys
from pathlib import Path

from plectrum.presentation import modes_report
from plectrum.tables import read_table

sm = snakemake  # noqa: F821
sys.stderr = open(sm.log[0], "w")
conv, meta = read_table(sm.input.convergence)
p = sm.params.modes["pluck"]
point = {"rpm": p["rpm"], "overlap_mm": p["overlap_mm"], "window_ms": p["window_ms"],
         "t_end": p["t_end"], "method": sm.params.modes["method"]}
figures = {Path(f).stem: Path(f) for f in sm.input.figures}
page = modes_report.section_html(conv, read_table(sm.input.maps)[0], point, p["modes"],
                                 meta["harvester"], figures)
Path(sm.output[0]).parent.mkdir(parents=True, exist_ok=True)
Path(sm.output[0]).write_text(page)

"""The report's "Beyond the paper" section as an HTML fragment (numbers from the tables)."""

import sys
from pathlib import Path

from plectrum.presentation import design_report
from plectrum.tables import read_table

sm = snakemake  # noqa: F821
sys.stderr = open(sm.log[0], "w")
tables = {Path(p).stem: read_table(p) for p in sm.input.maps}
maps = {meta["zone"]: df for name, (df, meta) in tables.items() if name.startswith("map_")}
load = next(df for name, (df, _) in tables.items() if name.startswith("load_"))
gmap = next(df for name, (df, _) in tables.items() if name.startswith("gamma_"))
figures = {Path(f).stem: Path(f) for f in sm.input.figures}
captions = {}
for name in figures:
    rst = Path(sm.params.captions) / f"{name}.rst"
    captions[name] = " ".join(rst.read_text().split()) if rst.exists() else ""
page = design_report.section_html(
    maps, load, read_table(sm.input.si)[0], read_table(sm.input.gamma_single)[0], gmap,
    read_table(sm.input.sobol)[0], read_table(sm.input.optimum)[0],
    read_table(sm.input.optimum_grid)[0], [tuple(p) for p in sm.params.design["paper_points"]],
    sm.params.base, figures, captions, paper_points=read_table(sm.input.paper_points)[0],
    limits=sm.params.design["optimum"]["limits"], extra={
        "robust": read_table(sm.input.robust)[0],
        "refined": {meta["zone"]: df for df, meta in map(read_table, sm.input.refined)},
        "device": (dev := read_table(sm.input.device))[0], "device_meta": dev[1],
        "fragile_margin": sm.params.design["fragile_margin"]})
Path(sm.output[0]).parent.mkdir(parents=True, exist_ok=True)
Path(sm.output[0]).write_text(page)

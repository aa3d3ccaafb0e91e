"""A figure of the registry: its named tables -> plectrum.presentation.plotting.FIGURES[plot]
-> PNG, PDF and the caption (its template filled with the facts the plotting function read)."""

import sys
from pathlib import Path

from plectrum.presentation import plotting

sm = snakemake  # noqa: F821
sys.stderr = open(sm.log[0], "w")  # warnings and progress bars go to the job log
tables = {name: plotting.load(sm.input[name]) for name in sm.input.keys()}
fig, facts = plotting.FIGURES[sm.params.plot](**tables, **sm.params.options)
plotting.save(fig, Path(sm.output.png).with_suffix(""))
Path(sm.output.caption).write_text(plotting.caption(Path(sm.params.template).read_text(), facts))

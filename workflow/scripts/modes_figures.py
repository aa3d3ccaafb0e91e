"""The modes figures from the modes tables (PNG + PDF, fixed metadata)."""

import sys
from pathlib import Path

from plectrum.presentation import modes_plots
from plectrum.presentation.plotting import save
from plectrum.tables import read_table

sm = snakemake  # noqa: F821
sys.stderr = open(sm.log[0], "w")
series, meta = read_table(sm.input.series)
name = meta["harvester"]
out = Path(sm.output.modes_pluck).parent
figures = {
    "modes_pluck": modes_plots.mode_pluck(series, name, sm.params.modes["pluck"]["window_ms"]),
    "modes_convergence": modes_plots.mode_convergence(read_table(sm.input.convergence)[0],
                                                      name),
    "modes_map": modes_plots.mode_maps(read_table(sm.input.maps)[0], name),
}
for fig_name, fig in figures.items():
    save(fig, out / fig_name)

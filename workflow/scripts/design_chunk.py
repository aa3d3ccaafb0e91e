"""One chunk of a design grid map -> Parquet (the rows of that chunk, in grid order)."""

import sys

import plectrum
from plectrum import design
from plectrum.tables import write_table

sm = snakemake  # noqa: F821
terminal = sys.__stderr__
sys.stderr = open(sm.log[0], "w")  # warnings go to the job log
grid = sm.params.grid
axes = {name: design.axis_values(spec) for name, spec in grid["axes"].items()}
base = plectrum.Parameters(**sm.params.base)
chunk = int(sm.wildcards.chunk)
# a progress bar only when someone watches a terminal
progress = terminal if terminal is not None and terminal.isatty() else False
df = design.grid_map(base, axes, grid["revolutions"], sm.wildcards.zone, chunk=chunk,
                     n_chunks=int(sm.params.n_chunks), method=grid["method"],
                     dt_sample=sm.params.dt_sample, transient=sm.params.transient,
                     single_t_end=grid["single_t_end"], progress=progress,
                     fragile_margin=sm.params.fragile_margin, check=grid.get("check", False),
                     **sm.params.solver)
write_table(df, sm.output[0], params=base, method=grid["method"],
            extra={"study": sm.wildcards.study, "zone": sm.wildcards.zone, "grid": grid,
                   "chunk": chunk, "n_chunks": int(sm.params.n_chunks)})

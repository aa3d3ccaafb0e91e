"""The circuit figures from the circuit tables (PNG + PDF, fixed metadata)."""

import sys
from pathlib import Path

from plectrum.design import circuit_study as cs
from plectrum.presentation import circuit_plots
from plectrum.presentation.plotting import save
from plectrum.tables import read_table

sm = snakemake  # noqa: F821
sys.stderr = open(sm.log[0], "w")
compare = read_table(sm.input.compare)[0]
baseline = read_table(sm.input.baseline_voltages)[0]
speeds = read_table(sm.input.speeds)[0]
best = cs.best_voltage(speeds, ("circuit", "omega", "speed"), "single_pluck_energy")
series, meta = read_table(sm.input.charging)
out = Path(sm.output.circuits_compare).parent
figures = {
    "circuits_compare": circuit_plots.compare(compare, baseline),
    "circuits_voltage": circuit_plots.voltage(best),
    "circuits_gain": circuit_plots.gain(read_table(sm.input.gain)[0]),
    "circuits_charging": circuit_plots.charging(series, meta["summary"]),
}
for name, fig in figures.items():
    save(fig, out / name)

"""E1: RMS voltage over [0, window] for the six RMS plucks; paper values from the claims,
each bound to its pluck by the scenario the claim names (not by position)."""

import sys
from pathlib import Path

import numpy as np
import yaml

from plectrum.presentation import scorecard
from plectrum.replication import errata
from plectrum.tables import read_table, write_table

sm = snakemake  # noqa: F821
sys.stderr = open(sm.log[0], "w")
root = Path(sm.output[0]).parent.parent  # results/tables
claims = yaml.safe_load(open(sm.input.claims))["claims"]
names = [Path(p).relative_to(root).as_posix() for p in sm.input.points]
tables = scorecard.Tables(root, names)
paper = {}
for c in claims:
    m = c["measure"]
    if m.get("name") == "summary" and m.get("key") == "rms_voltage":
        try:
            paper[tables.select(m["table"])] = c["paper"]
        except scorecard.NotEvaluated:  # that claim's scenario is not in this run
            pass
series, meta = {}, None
for name in names:
    df, meta = read_table(root / name)
    series[name] = df
w = sm.params.windows
windows = np.linspace(w["min"], w["max"], w["n"])
table = errata.rms_window(series, paper, meta["params"]["rho"], meta["params"]["theta_e"],
                          windows)
write_table(table, sm.output[0], extra={"paper": paper})

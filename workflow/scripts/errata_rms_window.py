"""E1: RMS voltage over [0, window] for the six RMS plucks; paper values from the claims."""

import sys
from pathlib import Path

import numpy as np
import yaml

from plectrum import errata
from plectrum.tables import read_table, write_table

sm = snakemake  # noqa: F821
sys.stderr = open(sm.log[0], "w")
root = Path(sm.output[0]).parent.parent  # results/tables
claims = yaml.safe_load(open(sm.input.claims))["claims"]
paper = {c["measure"]["table"]: c["paper"] for c in claims
         if c["measure"].get("name") == "summary" and c["measure"].get("key") == "rms_voltage"}
series, meta = {}, None
for path in sm.input.points:
    df, meta = read_table(path)
    series[str(Path(path).relative_to(root))] = df
w = sm.params.windows
windows = np.linspace(w["min"], w["max"], w["n"])
table = errata.rms_window(series, paper, meta["params"]["rho"], meta["params"]["theta_e"],
                          windows)
write_table(table, sm.output[0], extra={"paper": paper})

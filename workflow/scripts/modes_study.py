"""One table of the modes study (plectrum.design.modes_study), chosen by the output's name."""

import sys
from pathlib import Path

from plectrum import design
from plectrum.tables import write_table

sm = snakemake  # noqa: F821
sys.stderr = open(sm.log[0], "w")
cfg, dcfg = sm.params.modes, sm.params.design
device = design.load_device(sm.input.harvester)
p = cfg["pluck"]
name = Path(sm.output[0]).name
if name.startswith("pluck_series"):
    df = design.mode_pluck_series(device, p["rpm"], p["overlap_mm"], p["modes"], p["window_ms"],
                                  p["n_samples"], method=cfg["method"])
elif name.startswith("convergence"):
    df = design.mode_convergence(device, p["rpm"], p["overlap_mm"], p["t_end"],
                                 method=cfg["method"])
else:
    m = cfg["map"]
    df = design.mode_maps(device, design.axis_values(m["rpm"]),
                          design.axis_values(m["overlap_mm"]), m["modes"],
                          revolutions=m["revolutions"], zone=dcfg["zones"][0],
                          dt_sample=dcfg["dt_sample"], transient=dcfg["transient"],
                          fragile_margin=dcfg["fragile_margin"], **sm.params.solver)
write_table(df, sm.output[0], method=cfg["method"],
            extra={"harvester": device.harvester.name, "file": str(sm.input.harvester),
                   "modes": cfg, "limits": vars(device.limits)})

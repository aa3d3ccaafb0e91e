"""The device file's design map in SI (plectrum.design.si_design_map), with its speed band."""

import sys

from plectrum import design
from plectrum.tables import write_table

sm = snakemake  # noqa: F821
sys.stderr = open(sm.log[0], "w")
cfg, dev = sm.params.design, sm.params.device
device = design.load_device(sm.input.harvester)
df = design.si_design_map(device, design.axis_values(dev["rpm"]),
                          design.axis_values(dev["overlap_mm"]), revolutions=dev["revolutions"],
                          zone=cfg["zones"][0], speed_band=dev["speed_band"],
                          band_points=dev["band_points"], method=cfg["method"],
                          dt_sample=cfg["dt_sample"], transient=cfg["transient"],
                          fragile_margin=cfg["fragile_margin"], **sm.params.solver)
write_table(df, sm.output[0], method=cfg["method"],
            extra={"harvester": device.harvester.name, "source": device.harvester.source,
                   "file": str(sm.input.harvester), "device": dev,
                   "limits": vars(device.limits), "rotor": vars(device.rotor),
                   "volume_cm3": device.volume_cm3})

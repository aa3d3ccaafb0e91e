"""Small design studies: SI load x speed map of the Table 1 harvester; plucks against gamma;
the map quantities at the paper's exact rotation rates."""

import sys

import plectrum
from plectrum import design
from plectrum.tables import write_table

sm = snakemake  # noqa: F821
sys.stderr = open(sm.log[0], "w")
base = plectrum.Parameters(**sm.params.base)
cfg = sm.params.design
study = sm.wildcards.study
if study == "si_load_speed":
    c = cfg["si"]
    length = sm.config["parameters"]["length_scale_m"]
    df = design.si_load_speed_map(base, c["table"], design.axis_values(c["loads_kohm"]),
                                  design.axis_values(c["rpm"]), c["revolutions"],
                                  cfg["zones"][0], length_scale=length,
                                  method=cfg["method"], dt_sample=cfg["dt_sample"],
                                  **sm.params.solver)
    extra = {"table": c["table"], "length_scale_m": length, "zone": cfg["zones"][0]}
elif study == "paper_points":
    df = design.point_table(base, cfg["paper_points"], cfg["map"]["revolutions"],
                            cfg["zones"], method=cfg["method"], dt_sample=cfg["dt_sample"],
                            transient=cfg["transient"], **sm.params.solver)
    extra = {"points": cfg["paper_points"], "zones": cfg["zones"]}
else:
    c = cfg["gamma"]
    df = design.gamma_single(base, design.axis_values(c["gammas"]), c["t_single"])
    extra = {"t_single": c["t_single"]}
write_table(df, sm.output[0], params=base, method="taylor" if study == "gamma_single"
            else cfg["method"], extra={"study": study, **extra})

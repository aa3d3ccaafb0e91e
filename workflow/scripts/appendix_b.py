"""Appendix B: the Table A1 harvester plucked periodically -> SI series and revolutions."""

import math
import sys

import plectrum
from plectrum import physical
from plectrum.tables import write_table

sm = snakemake  # noqa: F821
sys.stderr = open(sm.log[0], "w")
case = sm.params.case
base = plectrum.Parameters(**sm.params.base)
params, scales = physical.si_model(case["table"], base, length_scale=sm.params.length_scale)
omega = 2 * math.pi * case["pluck_frequency_hz"] * scales.T  # Omega / omega_n
params = params.replace(omega=omega)
passes = case["revolutions"]
entries, exits = plectrum.kernels.contact.zone_passes(params, case["zone"], 0.0, passes)
t_end = exits[-1] + case["free_periods"] * params.period
res = plectrum.periodic_pluck(params, revolutions=passes, zone=case["zone"], t_end=t_end,
                              dt_sample=case["dt_ms"] * 1e-3 / scales.T, **sm.params.solver)
s = res.series
si = s.assign(t_ms=s["t"] * scales.T * 1e3, x_mm=s["x"] * scales.W * 1e3,
              u_mm=s["u"] * scales.W * 1e3, voltage_v=s["y"] * scales.V,
              power_mw=scales.power(s["y"]) * 1e3)
extra = {"summary": physical.periodic_summary_si(res.summary(), params, scales),
         "scales": {"T_s": scales.T, "W_m": scales.W, "V_v": scales.V,
                    "load_ohm": scales.load_ohm},
         "pluck_frequency_hz": case["pluck_frequency_hz"], "zone": case["zone"]}
write_table(si, sm.output.series, params=params, method=res.method, extra=extra)
write_table(res.passes.assign(zone_entry_ms=res.passes["zone_entry"] * scales.T * 1e3),
            sm.output.passes, params=params, method=res.method, extra=extra)

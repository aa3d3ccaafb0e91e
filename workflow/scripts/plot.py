"""Figure rules: read only tables, write PNG + PDF through plectrum.plotting."""

import sys
from pathlib import Path

from plectrum import plotting
from plectrum.tables import read_table

sm = snakemake  # noqa: F821
sys.stderr = open(sm.log[0], "w")  # warnings and progress bars go to the job log
fig_name = sm.params.figure


def load(path):
    df, meta = read_table(path)
    df.attrs.update(meta.get("summary", {}))
    df.attrs["meta"] = meta
    return df


def points(paths):
    return [load(p) for p in paths]


if fig_name == "fig2":
    rk, mdtm = load(sm.input.rk), load(sm.input.mdtm)
    fig = plotting.fig2(rk, mdtm, rk.attrs["separation_time"], load(sm.input.rk_contact),
                        load(sm.input.mdtm_contact))
elif fig_name in ("fig3", "fig5"):
    traces = points(sm.input.points)
    sweep, _ = read_table(sm.input.sweep)
    if fig_name == "fig3":
        labels = [f"$v_p$ = {t.attrs['meta']['speed']:g}" for t in traces]
        xcol, xlabel = "speed", r"plucking speed $v_p=R\omega$ (ND)"
        # critical speed: the largest speed whose contact still ends by loss of contact
        loss = sweep[sweep["contact_end"] == "loss"]
        crit = loss.iloc[-1] if len(loss) else None
        best = sweep.loc[sweep["impulse"].idxmax()]
        critical = (crit["speed"], crit["separation_time"]) if crit is not None else None
        optimum = (best["speed"], best["impulse"])
    else:
        labels = [f"$w_d$ = {t.attrs['meta']['params']['w_d']:g}" for t in traces]
        xcol, xlabel = "w_d", r"overlap length $w_d$ (ND)"
        loss = sweep[sweep["contact_end"] == "loss"]
        crit = loss.iloc[0] if len(loss) else None
        critical = (crit["w_d"], crit["separation_time"]) if crit is not None else None
        optimum = None
    fig = plotting.sweep_figure(traces, labels, sweep, xcol, xlabel, critical, optimum)
elif fig_name in ("fig4", "fig6"):
    traces = points(sm.input.points)
    idx = [i + 1 for i in sm.params.points]
    if fig_name == "fig4":
        titles = [f"S{i}: $v_p$ = {t.attrs['meta']['speed']:g}"
                  for i, t in zip(idx, traces, strict=True)]
    else:
        titles = [f"S{i}: $w_d$ = {t.attrs['meta']['params']['w_d']:g}"
                  for i, t in zip(idx, traces, strict=True)]
    fig = plotting.response_grid(traces, titles, [t.attrs["rms_voltage"] for t in traces])
elif fig_name == "figA1":
    series = load(sm.input.series)
    rev, _ = read_table(sm.input.revolutions)
    meta = series.attrs["meta"]
    w_d_mm = meta["params"]["w_d"] * meta["scales"]["W_m"] * 1e3
    fig = plotting.appendix_b_figure(series, rev, w_d_mm, meta["pluck_frequency_hz"])
elif fig_name == "mdtm_error":
    cases = []
    for e_path, h_path in zip(sm.input.errors, sm.input.horizons, strict=True):
        err, _ = read_table(e_path)
        hor, _ = read_table(h_path)
        cases.append((Path(e_path).stem, err, hor))
    fig = plotting.error_study_figure(cases)
else:
    cases = []
    names = ["(a)", "(b)"] if fig_name == "fig7" else [""]
    for name, s_path, r_path in zip(names, sm.input.series, sm.input.revolutions,
                                    strict=True):
        series = load(s_path)
        rev, _ = read_table(r_path)
        p = series.attrs["meta"]["params"]
        cases.append((name or "Fig. 8", series, rev, p["omega"], p["w_d"]))
    fig = plotting.periodic_figure(cases)

plotting.save(fig, Path(sm.output.png).with_suffix(""))

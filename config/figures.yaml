# The figure registry: every figure the workflow draws, in order. The Snakefile reads this
# file from beside itself after config/config.yaml, so a --configfile run draws the same
# figures. Each entry names its plotting function (plectrum.presentation.plotting.FIGURES) and the
# tables it reads, under results/tables/. A table entry is a path, a list of paths, or {pattern, each|pick|keys}:
# `each: fig3.speeds` expands {i} = 1..len(list), `pick: fig4.points` expands {i} = p + 1
# for each 0-based position p, `keys: fig7` expands {key} over a mapping's keys. The caption
# template is workflow/report/<figure>.rst. Adding a figure: an entry here, a plotting
# function, a caption template (and claims, if the paper makes any).
figures:
  fig2:
    plot: fig2
    tables: {rk: fig2/rk.parquet, mdtm: fig2/mdtm.parquet, rk_contact: fig2/contact/rk.parquet,
             mdtm_contact: fig2/contact/mdtm.parquet}
  fig3:
    plot: sweep
    tables: {points: {pattern: "fig3/contact/S{i}.parquet", each: fig3.speeds},
             sweep: fig3/sweep.csv}
  fig4:
    plot: response
    tables: {points: {pattern: "fig3/S{i}.parquet", pick: fig4.points}}
  fig5:
    plot: sweep
    tables: {points: {pattern: "fig5/contact/S{i}.parquet", each: fig5.overlaps},
             sweep: fig5/sweep.csv}
  fig6:
    plot: response
    tables: {points: {pattern: "fig5/S{i}.parquet", pick: fig6.points}}
  fig7:
    plot: periodic
    tables: {series: {pattern: "periodic/{key}.parquet", keys: fig7},
             passes: {pattern: "periodic/{key}_passes.csv", keys: fig7}}
  fig8:
    plot: periodic
    tables: {series: [periodic/fig8.parquet], passes: [periodic/fig8_passes.csv]}
  figA1:
    plot: appendix_b
    tables: {series: figA1/series.parquet, passes: figA1/passes.csv}
  mdtm_error:
    plot: error_study
    tables: {errors: {pattern: "error_study/{key}.parquet", keys: error_study.cases},
             horizons: {pattern: "error_study/{key}_horizon.csv", keys: error_study.cases}}
